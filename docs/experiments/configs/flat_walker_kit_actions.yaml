# The turn-then-run walker (flat_nav_v10) under the organisers' kit's action interface: the kit feeds
# raw policy outputs through the control law unclipped, where this project clips at ±1 by default
# (the spec's stated range). Every fast walker so far held 65-85% of its raw actions beyond ±1 while
# cruising at ~1 m/s: the clip, not the reward, may be what caps its stride.
env_id: vbot_navigation_section001
reward: flat_nav_v10
num_envs: 1024
ppo: {min_noise_std: 0.05}
env_overrides:
  control: {action_clip: null}
  observation: {height_scan: true}
  task: {spawn_radius: [1.0, 11.5]}
  termination: {episode_seconds: 20.0}
  randomization: {push_interval_s: 4.0, push_velocity: 0.4}
