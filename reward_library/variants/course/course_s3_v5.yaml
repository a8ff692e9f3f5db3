name: course_s3_v5
based_on: course_s2_river_v2
content_hash: 25c86e286072947b
status: candidate
hypothesis: 'Under the ±2 clip a turn in place on the finish platform tipped 24 of 35 finishers (course-9''s
  stairs, the celebration paid): section 3''s 10 / 25 minimum needs the ball zone and the terrain crossed
  without a fall, so its first training pays the stand, not the 5-point turn, and keeps the warm start''s
  critic scale'
notes: 'course_s2_river_v2 (the terms section 3''s starting checkpoint trained under: fall -150, the clip''s
  excess charged, the stand terms on the finish platform) with section 3''s zones; no celebration terms'
tags:
- flat
- navigation
envs:
- vbot_navigation_section03
scale_by_dt: true
clip_negative: false
terms:
  progress:
    weight: 10.0
  approach_velocity:
    weight: 8.0
    params:
      max_speed: 1.5
      gain: 3.0
      sigma: 1.0
      align_exponent: 2.0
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
    weight: 2.0
    params:
      sigma: 0.1
      include_yaw: true
  pose_at_target:
    weight: -0.2
  orientation:
    weight: -2.0
  lin_vel_z:
    weight: -1.0
  ang_vel_xy:
    weight: -0.02
  base_height:
    weight: -20.0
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
      target: 0.2
      max_time: 0.5
      min_speed: 0.3
  foot_slip:
    weight: -0.05
  leg_collision:
    weight: -2.0
  joint_limits:
    weight: -2.0
    params:
      soft_fraction: 0.9
  alive:
    weight: 1.0
  termination:
    weight: -150.0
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
  foot_clearance:
    weight: -1.0
    params:
      target: 0.08
  zones:
    weight: 4.0
    term: zone_entries
    params:
      events:
      - random_terrain
      - platform_zhongguojie
  action_excess:
    weight: -0.05
    params:
      limit: 2.0
  feet_off_ground_after_arrival:
    weight: -1.0
  body_rates_after_arrival:
    weight: -0.3
phases: []
