name: course_s2_river_v2
based_on: course_stairs_v6
content_hash: c95caf861c3caa71
status: candidate
hypothesis: 'The stairs stage''s best went on from course_stairs_v5/v6 terms: section 2 warm-started from
  it keeps the critic''s scale and the finish-platform stand it learned; v1''s -50 fall and missing stand
  terms would pay a trot-stand on the same platform that MotrixSim tips over'
notes: course_stairs_v6 (fall -150, the ±2 clip's excess charged, the walker's stand terms on the finish
  platform) with section 2's right-hand route zones (as course_s2_river_v1)
tags:
- flat
- navigation
envs:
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
      - right_stairs
      - riverbed
      - far_right_landing
      - platform_bingwu
  action_excess:
    weight: -0.05
    params:
      limit: 2.0
  feet_off_ground_after_arrival:
    weight: -1.0
  body_rates_after_arrival:
    weight: -0.3
phases: []
