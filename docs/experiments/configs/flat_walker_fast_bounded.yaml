# The fast walker with its action means pulled back inside the ±1 clip: reward flat_nav_v8
# (flat_nav_v6 + action_excess). Same training distribution as flat_walker_fast.yaml.
env_id: vbot_navigation_section001
reward: flat_nav_v8
num_envs: 512
ppo: {min_noise_std: 0.05}
env_overrides:
  observation: {height_scan: true}
  task: {spawn_radius: [1.0, 11.5]}
  termination: {episode_seconds: 20.0}
