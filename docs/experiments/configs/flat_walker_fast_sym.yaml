# flat_walker_fast_bounded_push.yaml with symmetry augmentation: PPO learns from every mini-batch
# and its left-right mirror (starter_kit.symmetry), so turning left and turning right are learned
# together, and a gait that rolls over one way cannot hide behind one that does not.
env_id: vbot_navigation_section001
reward: flat_nav_v8
num_envs: 512
ppo: {min_noise_std: 0.05, symmetry_augmentation: true}
env_overrides:
  observation: {height_scan: true}
  task: {spawn_radius: [1.0, 11.5]}
  termination: {episode_seconds: 20.0}
  randomization: {push_interval_s: 4.0, push_velocity: 0.4}
