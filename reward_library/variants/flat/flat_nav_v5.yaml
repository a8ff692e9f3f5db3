name: flat_nav_v5
based_on: flat_nav_v4
content_hash: 80eda4314e04c5c6
status: candidate
hypothesis: 'flat_nav_v4''s walker reaches the centre (99.8%) but at ~0.55 m/s (19.2 s mean): the 0.2
  s air-time break-even caps cadence, and speed pays too little against the penalties. Pay speed twice
  as much (progress ×2, approach ×2) and break even at 0.1 s swings so that a faster trot is not penalised.'
notes: Fine-tunes the shipped walker (flat_nav_v4).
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
    weight: -0.05
  base_height:
    weight: -50.0
    params:
      target: 0.26
  torques:
    weight: -5.0e-05
  joint_acc:
    weight: -1.0e-07
  action_rate:
    weight: -0.25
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
