name: course_stairs_v6
based_on: course_stairs_v5
content_hash: 19cdca17098a4650
status: candidate
hypothesis: course-10's stairs dogs stand on the finish platform by trotting in place, crouched (base
  0.19-0.21 m, 1-3 feet down, roll rate +-3-4 rad/s, actions past the +-2 clip; MotrixSim probe of leg
  2's iteration 150, eval seed 0, 40 worlds), and MotrixSim tips that over 5-15 s after arrival (5 of
  40). stand_still charges neither roll rate nor lifted feet; at ~5.7 per second of trotting against +2
  for a still stand, the still stand pays.
notes: 'course_stairs_v5 with the walker''s stand terms (v25/v26): feet off the ground and roll/pitch
  rate² charged once arrived at the finish'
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
  feet_off_ground_after_arrival:
    weight: -1.0
  body_rates_after_arrival:
    weight: -0.3
phases: []
