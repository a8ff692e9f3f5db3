# flat_walker_fast_sym.yaml on the official start ring only (spawn 9.5–11.5 m): the symmetric fast
# walker's held-out falls are roll-overs in its first 2 s, turning from a standstill toward a far
# target, a start that the 1–11.5 m training ring rarely gives it.
env_id: vbot_navigation_section001
reward: flat_nav_v8
num_envs: 512
ppo: {min_noise_std: 0.05, symmetry_augmentation: true}
env_overrides:
  observation: {height_scan: true}
  task: {spawn_radius: [9.5, 11.5]}
  termination: {episode_seconds: 20.0}
  randomization: {push_interval_s: 4.0, push_velocity: 0.4}
