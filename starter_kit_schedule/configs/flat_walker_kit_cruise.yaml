# The kit-action fast walker asked for a steadier cruise (flat_nav_v14: the reward's optimum near
# 1.7 m/s, where v12's grew with speed without limit). Same env as flat_walker_kit_actions.yaml:
# raw actions unclipped, height scan, spawns from 1 to 11.5 m, 20 s episodes, 0.4 m/s pushes.
env_id: vbot_navigation_section001
reward: flat_nav_v14
num_envs: 1024
ppo: {min_noise_std: 0.05}
env_overrides:
  control: {action_clip: null}
  observation: {height_scan: true}
  task: {spawn_radius: [1.0, 11.5]}
  termination: {episode_seconds: 20.0}
  randomization: {push_interval_s: 4.0, push_velocity: 0.4}
