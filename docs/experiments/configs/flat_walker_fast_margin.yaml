# A safety margin for the fast walker: train with the tilt limit at 35° instead of the official 60°.
# Its falls are roll-overs (tilt, never body contact) that start from ~17° of roll while turning at
# speed; ending the episode at 35° makes near-tipping states cost a fall, so the policy keeps margin.
# Evaluation uses the official env (60°). Warm-started from the v6 fast walker.
env_id: vbot_navigation_section001
reward: flat_nav_v6
num_envs: 512
ppo: {min_noise_std: 0.05}
env_overrides:
  observation: {height_scan: true}
  task: {spawn_radius: [1.0, 11.5]}
  termination: {episode_seconds: 20.0, tilt_limit_deg: 35.0}
