# A speed leg for the shipped walker: reward flat_nav_v5 (speed paid twice, 0.1 s air-time break-even)
# on the walker's own training distribution. The noise floor keeps the two action dimensions whose
# noise collapsed (0.004, 0.018) from driving rsl-rl's adaptive LR to its 1e-5 minimum.
env_id: vbot_navigation_section001
reward: flat_nav_v5
num_envs: 512
ppo: {min_noise_std: 0.05}
env_overrides:
  observation: {height_scan: true}
  task: {spawn_radius: [1.0, 11.5]}
  termination: {episode_seconds: 20.0}
