# The last leg of the shipped walker's recipe: the official 40 s episodes from the official ring,
# so that standing still on the centre for the rest of the episode is practised (with 20 s training
# episodes the walker fell in 1.5% of held-out episodes, always after arriving).
env_id: vbot_navigation_section001
reward: flat_nav_v4
num_envs: 512
env_overrides:
  observation: {height_scan: true}
  task: {spawn_radius: [6.0, 11.5]}
  termination: {episode_seconds: 40.0}
