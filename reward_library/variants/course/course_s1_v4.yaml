name: course_s1_v4
based_on: course_s1_v3
content_hash: 34deeb8ed153934c
status: candidate
hypothesis: 'course-6''s champion never celebrates (0 % of 200 episodes in both engines: 2 of 20 points
  unsought): course_s1_v3 paid a turn on the platform 0.5 / s at 2 rad/s, less than what standing still
  there earns (stand_still 1, fine_position 1). 3 / s at 1.5 rad/s (one full turn in 4.2 s, inside the
  6 s window) pays the turn above standing, and the 2π event 10.'
notes: 'Section 1 polish (course-7): the celebration and the falls.'
tags:
- flat
- navigation
envs:
- vbot_navigation_section01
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
    weight: -50.0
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
phases: []
