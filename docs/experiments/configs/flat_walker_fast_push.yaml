# The fast walker with random pushes: every 4 s of an episode a horizontal velocity kick of up to
# ±0.4 m/s per axis. Its falls are roll-overs from which it never recovers; kicks make it practise
# recovering. Same reward (flat_nav_v6) and distribution as flat_walker_fast.yaml.
env_id: vbot_navigation_section001
reward: flat_nav_v6
num_envs: 512
ppo: {min_noise_std: 0.05}
env_overrides:
  observation: {height_scan: true}
  task: {spawn_radius: [1.0, 11.5]}
  termination: {episode_seconds: 20.0}
  randomization: {push_interval_s: 4.0, push_velocity: 0.4}
