name: course_long_v4
based_on: course_long_v3
content_hash: 51307b879ac4e3bb
status: candidate
hypothesis: 'The stage warm-starts from section 2''s champion (course_s2_river_v2: a fall -150, the excess
  charged): the same fall cost keeps its critic''s scale, and at -50 a fall cost under a fifth of a finished
  route (course-10''s stairs trial fell in 73.5 % of its MotrixSim episodes)'
notes: course_long_v3 with the stairs' fall cost (-150, course_stairs_v5) and the ±2 clip's excess charged
  (course_stairs_v4)
tags:
- flat
- navigation
envs:
- vbot_navigation_long_course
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
    weight: 1.0
    params:
      sigma: 0.1
      include_yaw: false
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
    weight: -1.0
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
  celebration_spin:
    weight: 3.0
    params:
      max_rate: 1.5
      until_celebrated: true
  foot_clearance:
    weight: -0.5
    params:
      target: 0.08
  zones:
    weight: 4.0
    term: zone_entries
    params:
      events:
      - smiley_1
      - smiley_2
      - smiley_3
      - stairs
      - bridge
      - far_left_landing
      - platform_bingwu
      - random_terrain
      - platform_zhongguojie
  packets:
    weight: 2.0
    term: zone_entries
    params:
      events:
      - packet_1
      - packet_2
      - packet_3
  celebrate:
    weight: 10.0
    term: zone_entries
    params:
      events:
      - celebrate_platform_2026
      - celebrate_platform_bingwu
      - celebrate_platform_zhongguojie
  still_after_celebration:
    weight: 3.0
    params:
      sigma: 0.1
  action_excess:
    weight: -0.05
    params:
      limit: 2.0
phases: []
