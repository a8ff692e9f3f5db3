name: flat_nav_v2
based_on: flat_nav_v1
content_hash: 95bb5a825bf254c6
status: rejected
hypothesis: 'v1 learned a slow (0.3 m/s), crouched gait: its wide velocity kernel (sigma 2) pays 20% for
  standing still and its posture costs were too weak to matter. A narrower kernel around a reachable 1.5
  m/s, turning as the official yaw command asks, and stronger height/orientation costs should give an
  upright trot at speed.'
notes: 'After walker_try3 (flat_nav_v1, 9M steps): 30% centre reach in training, crouched posture in the
  video.

  rejected: walker_v2hs (7M steps): 3% centre reach vs 30% for flat_nav_v1 at equal steps; the sigma-0.5
  kernel gives no gradient at low speed and yaw tracking pays 17/episode for turning in place'
tags:
- flat
- navigation
envs:
- vbot_navigation_section001
scale_by_dt: true
clip_negative: false
terms:
  progress:
    weight: 2.0
  approach_velocity:
    weight: 3.0
    params:
      max_speed: 1.5
      gain: 5.0
      sigma: 0.5
  heading:
    weight: 0.5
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
    weight: -3.0
  lin_vel_z:
    weight: -1.0
  ang_vel_xy:
    weight: -0.05
  base_height:
    weight: -100.0
    params:
      target: 0.26
  torques:
    weight: -5.0e-05
  joint_acc:
    weight: -1.0e-07
  action_rate:
    weight: -0.25
  feet_air_time:
    weight: 1.0
    params:
      target: 0.3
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
  yaw_rate_tracking:
    weight: 1.0
    params:
      sigma: 0.25
phases: []
