name: course_s3_v1
based_on: course_nav_v1
content_hash: c3992a8706bab3f2
status: candidate
hypothesis: Cross the ball zone and the random terrain; bonuses where the official points are.
notes: Section 3.
tags:
- flat
- navigation
envs:
- vbot_navigation_section03
scale_by_dt: true
clip_negative: false
terms:
  progress:
    weight: 2.0
  approach_velocity:
    weight: 2.0
    params:
      max_speed: 1.8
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
      include_yaw: false
  pose_at_target:
    weight: -0.2
  orientation:
    weight: -1.0
  lin_vel_z:
    weight: -1.0
  ang_vel_xy:
    weight: -0.05
  base_height:
    weight: -20.0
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
      target: 0.2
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
  waypoint_bonus:
    weight: 3.0
    term: task_event
    params:
      event: waypoint
  finish_bonus:
    weight: 10.0
    term: task_event
    params:
      event: route_done
  celebration_spin:
    weight: 0.5
  foot_clearance:
    weight: -0.5
    params:
      target: 0.08
  zones:
    weight: 5.0
    term: zone_entries
    params:
      events:
      - random_terrain
      - platform_zhongguojie
  celebrate:
    weight: 5.0
    term: zone_entries
    params:
      events:
      - celebrate_platform_zhongguojie
phases: []
