name: flat_nav_v26
based_on: flat_nav_v25
content_hash: 187e85cc2d46f17b
status: candidate
hypothesis: 'A walker learnt from nothing in MotrixSim (the judges'' engine, their timing), with the spec''s
  action clip, never learns MuJoCo''s rocking stand that wip4 carries there (0.9 % falls in 1000 MotrixSim
  episodes after six fine-tunes). v25''s stand terms stay; progress 4 -> 10 (the flat walkers'' from-scratch
  strength, so the first steps pay) and falls -300 -> -50 (a from-scratch policy falls often at first:
  -300 per fall would teach it to stay put).'
notes: Plan judge_scratch (issue 32, section 5).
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
    weight: -2.0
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
    weight: -0.05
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
    weight: -50.0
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
