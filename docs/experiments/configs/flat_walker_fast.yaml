# A from-scratch walker for speed: reward flat_nav_v6 (vigour penalised less, speed paid as in v5)
# on the shipped walker's training distribution (spawn 1–11.5 m, 20 s episodes, height scan on).
# The noise floor keeps rsl-rl's adaptive LR from collapsing once some action noise dies out.
env_id: vbot_navigation_section001
reward: flat_nav_v6
num_envs: 512
ppo: {min_noise_std: 0.05}
env_overrides:
  observation: {height_scan: true}
  task: {spawn_radius: [1.0, 11.5]}
  termination: {episode_seconds: 20.0}
