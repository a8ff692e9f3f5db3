name: flat_nav_v24
based_on: flat_nav_v23
content_hash: 76b0c7310a6633ef
status: candidate
hypothesis: 'judge-flat-3 (v23, 6 M MotrixSim steps) raised the feet down while standing from 2.34 to
  2.70 but not the falls (re-evaluation 14.6 / 20 against the candidate''s 14.8): its stand still rocks
  at |roll rate| 2.7 rad/s on average (3.4 in MuJoCo), as the shipped walker''s does (scratch probe, 50
  worlds x 15 s). At 3 rad/s the new term costs 2.7/s, on the scale of stand_still''s 4/s, so a rocking
  stand pays for itself only if it is damped.'
notes: v23 + body_rates_after_arrival (-0.3 per (rad/s)² of roll and pitch rate once arrived; nothing
  else)
tags:
- flat
- navigation
envs:
- vbot_navigation_section001
scale_by_dt: true
clip_negative: false
terms:
  progress:
    weight: 4.0
  approach_velocity:
    weight: 8.0
    params:
      max_speed: 1.6
      gain: 1.0
      sigma: 0.5
      align_exponent: 2.0
      align_min_distance: 1.0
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
    weight: 4.0
    params:
      sigma: 0.1
  pose_at_target:
    weight: -0.5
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
    weight: -12.0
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
    weight: -300.0
  action_excess:
    weight: -0.1
  yaw_rate_excess:
    weight: -1.0
    params:
      max_rate: 1.5
  drift_after_arrival:
    weight: -5.0
  feet_off_ground_after_arrival:
    weight: -1.0
  body_rates_after_arrival:
    weight: -0.3
phases: []
