# The kit-action fast walker (flat_walker_kit_actions.yaml) trained against its last failure: the
# v12 walker's start-up falls all began facing away from the centre. Over-sample that start (30% of
# spawns drawn facing away on top of the uniform draw: ~53% in all) under flat_nav_v13, which makes
# a nose-down dive cost. Tried once (README, runs/walker_kit_upright): no better than v12 on 1000 eps.
env_id: vbot_navigation_section001
reward: flat_nav_v13
num_envs: 1024
ppo: {min_noise_std: 0.05}
env_overrides:
  control: {action_clip: null}
  observation: {height_scan: true}
  task: {spawn_radius: [1.0, 11.5], facing_away_share: 0.3}
  termination: {episode_seconds: 20.0}
  randomization: {push_interval_s: 4.0, push_velocity: 0.4}
