name: course_stairs_v5
based_on: course_stairs_v4
content_hash: 46af91a174d7cb01
status: candidate
hypothesis: 'course-10''s stairs trial (course_stairs_v4) finished 36.5 % of 200 MotrixSim episodes at
  difficulty 1.0 and fell in 73.5 % (down flight 55, up flight 41, finish platform 27, strip 18), about
  half its training episodes ending in a fall: a fall cost 50, under a fifth of what a finished route
  pays (~280: progress 120, approach ~120, bonuses 41), so speed that risks a fall paid. At 150 a careful
  climb and descent should pay more than a fast one that falls.'
notes: course_stairs_v4 with a fall charged 150 (from 50)
tags:
- flat
- navigation
envs:
- vbot_navigation_stairs
- vbot_navigation_section02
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
      - stairs
      - bridge
      - far_left_landing
      - platform_bingwu
  action_excess:
    weight: -0.05
    params:
      limit: 2.0
phases: []
