# A from-scratch fast walker that turns before it runs: reward flat_nav_v9 (v8 with approach_velocity
# gated by the heading alignment, a tighter speed kernel and a doubled fall penalty) with the kicks of
# flat_walker_fast_bounded_push.yaml, and 1024 worlds: twice the samples per PPO update, because the
# 512-world runs' fall rates swung from checkpoint to checkpoint.
env_id: vbot_navigation_section001
reward: flat_nav_v9
num_envs: 1024
ppo: {min_noise_std: 0.05}
env_overrides:
  observation: {height_scan: true}
  task: {spawn_radius: [1.0, 11.5]}
  termination: {episode_seconds: 20.0}
  randomization: {push_interval_s: 4.0, push_velocity: 0.4}
