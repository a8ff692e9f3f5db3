name: course_stairs_v3
based_on: course_stairs_v2
content_hash: 426501945bfceae7
status: candidate
hypothesis: 'course-9''s leg 1 (course_stairs_v2) still ends 92 % of its training episodes in a fall;
  at difficulty 0 (40 MuJoCo episodes, leg 1''s latest checkpoint) 35 finished and 24 of them then fell
  on 丙午大吉 within 1-20 s, moving at 0.4-0.9 m/s and turning ~1 rad/s: the turn in place under the ±2 clip
  tips the dog, paid or after. The stairs'' minimum is the route finished without a fall; the celebration
  waits until the climb works (a later polish with finish spawns).'
notes: 'No celebration on the stairs: a still stand on the last platform (2 / s, the turn charged too).'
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
phases: []
