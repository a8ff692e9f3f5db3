name: flat_nav_v8
based_on: flat_nav_v6
content_hash: 68aaa08eed2935ee
status: rejected
hypothesis: 'The fast walker''s action means sit far outside the ±1 clip (median |a| 2.1, 22% above 3,
  noise std 0.35): there Gaussian noise explores nothing, and the drift of those means is KL that keeps
  the adaptive LR at its 1e-5 floor. Penalising only the part beyond ±1 brings the means back where noise
  acts, so PPO can refine balance and reduce falls.'
notes: 'Warm start from the v6 fast walker; action_excess costs nothing for actions inside ±1.

  rejected: Warm-started from the v6 fast walker (seed 16, 5.5 M steps): action_excess per episode fell
  23 → 10 but the adaptive LR stayed near its 1e-5 floor and held-out falls were 17% (100 eps) vs 7.5%
  before; no speed gain (10.7 s).'
tags:
- flat
- navigation
envs:
- vbot_navigation_section001
scale_by_dt: true
clip_negative: false
terms:
  progress:
    weight: 10.0
  approach_velocity:
    weight: 6.0
    params:
      max_speed: 2.0
      gain: 5.0
      sigma: 2.0
  heading:
    weight: 0.3
    params:
      sigma: 0.5
      min_distance: 0.5
  fine_position:
    weight: 1.0
    params:
      sigma: 0.05
  stand_still:
    weight: 1.0
    params:
      sigma: 0.1
  pose_at_target:
    weight: -0.2
  centre_bonus:
    weight: 10.0
    term: task_event
    params:
      event: centre
  fence_bonus:
    weight: 2.0
    term: task_event
    params:
      event: inner_fence
  orientation:
    weight: -2.0
  lin_vel_z:
    weight: -1.0
  ang_vel_xy:
    weight: -0.02
  base_height:
    weight: -50.0
    params:
      target: 0.26
  torques:
    weight: -2.0e-05
  joint_acc:
    weight: -1.0e-08
  action_rate:
    weight: -0.1
  feet_air_time:
    weight: 0.5
    params:
      target: 0.1
      max_time: 0.5
      min_speed: 0.3
  foot_slip:
    weight: -0.05
  leg_collision:
    weight: -1.0
  joint_limits:
    weight: -2.0
    params:
      soft_fraction: 0.9
  alive:
    weight: 1.0
  termination:
    weight: -10.0
  action_excess:
    weight: -0.1
phases: []
