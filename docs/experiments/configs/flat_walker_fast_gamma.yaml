# The fast walker (flat_walker_fast.yaml) with a longer horizon: γ 0.995 sees about 2 s ahead at
# 100 Hz (γ 0.99 about 1 s), to test whether a fall is penalised too late to be avoided.
env_id: vbot_navigation_section001
reward: flat_nav_v6
num_envs: 512
ppo: {min_noise_std: 0.05, gamma: 0.995}
env_overrides:
  observation: {height_scan: true}
  task: {spawn_radius: [1.0, 11.5]}
  termination: {episode_seconds: 20.0}
