# The finishing leg of the fast walker (flat_walker_fast.yaml): as flat_walker_finish.yaml, the
# official 40 s episodes from the outer part of the field, so that standing still on the centre for
# the rest of the episode is practised; speed and falls are paid twice as much as in the first leg
# (flat_nav_v7, rejected: falls rose, README "Towards speed").
env_id: vbot_navigation_section001
reward: flat_nav_v7
num_envs: 512
ppo: {min_noise_std: 0.05}
env_overrides:
  observation: {height_scan: true}
  task: {spawn_radius: [6.0, 11.5]}
  termination: {episode_seconds: 40.0}
