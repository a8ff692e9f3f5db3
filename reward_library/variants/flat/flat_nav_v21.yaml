name: flat_nav_v21
based_on: flat_nav_v20
content_hash: 550e57b2a1c82203
status: candidate
hypothesis: 'The shipped walker (v20) runs into the 0.3 m circle at 1.44 m/s (automl eval''s speed on arriving,
  median, seeds 5 and 6; a scratch trace of 500 official episodes: 1.46 at 0.6 m, 1.50 at 1 m) and brakes entirely inside it, standing at up to 0.31 rad of tilt
  afterwards; every stop failure left tips over from such a stand 1.5-2.5 s after arriving. Asking for
  speed within 0.2 + sqrt(2 d) m/s (0.97 m/s at the circle, 1.30 at 0.6 m) moves the braking out in front
  of the circle: a gentler stop for ~0.2 s.'
notes: 'v20 + arrival_speed_excess (-20, decel 1.0 m/s², min_speed 0.2 m/s; nothing else). Leg (runs/walker_kit_brake,
  warm start from runs/soup_666_grip900.pt, official ring, 14 s episodes, facing_away_share 0.5 with min_error 2.7,
  pushes on, friction 0.5-1.1, adaptive LR at its 1e-5 floor, seed 71, 1551 it / 38.1 M steps in 75 min): model_001200
  arrives at 1.24 m/s (median over 7000 official episodes; shipped v20 walker 1.44) and reaches the centre in 7.02 s
  (6.83); it fell 0 of 1000 on each of seeds 0-4, 2 on seed 5 and 1 on seed 6, and 2 dogs lay down at the launch
  (seeds 1, 2): 5 failures in 7000, level with the shipped walker (3 falls, 2 lying). Its stop failures arrived no
  faster than the rest (1.27, 1.38 m/s) and tipped over 0.45 m off the spot 5-6 s later: hard braking is not the
  cause. Not shipped.'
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
  arrival_speed_excess:
    weight: -20.0
    params:
      decel: 1.0
      min_speed: 0.2
phases: []
