# A from-scratch fast walker that keeps its action means where exploration acts and practises
# recovering: reward flat_nav_v8 (flat_nav_v6 + action_excess, so means do not drift past the ±1
# clip where Gaussian noise changes nothing) and horizontal kicks of up to ±0.4 m/s every 4 s.
# Otherwise flat_walker_fast.yaml's distribution.
env_id: vbot_navigation_section001
reward: flat_nav_v8
num_envs: 512
ppo: {min_noise_std: 0.05}
env_overrides:
  observation: {height_scan: true}
  task: {spawn_radius: [1.0, 11.5]}
  termination: {episode_seconds: 20.0}
  randomization: {push_interval_s: 4.0, push_velocity: 0.4}
