name: flat_nav_v6
based_on: flat_nav_v5
content_hash: 11ff70a10fd9479a
status: candidate
hypothesis: 'The v5 speed leg showed what caps speed: over a 40 s episode joint_acc (-20) and ang_vel_xy
  (-19) cost as much as a third of progress (+107), and joint acceleration grows with cadence to the fourth
  power, so a faster trot loses reward. Penalise vigour less (joint_acc /10, ang_vel_xy /2.5, torques
  /2.5, action_rate /2.5) and train from scratch so that a fast gait is found before a slow one settles.'
notes: For a from-scratch walker (issue 3 speed target); posture (base_height, orientation) and safety
  terms unchanged.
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
phases: []
