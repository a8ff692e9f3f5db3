name: course_stairs_v2
based_on: course_stairs_v1
content_hash: 43aa6b92f03c941b
status: candidate
hypothesis: 'course-9''s stairs trial (action clip 2) celebrated in 20-29 % of its training episodes,
  but celebration_spin paid every step of turning on the last waypoint, so the dogs kept turning until
  they fell there (26 of 40 MuJoCo episodes at difficulty 0 fell on 丙午大吉 after finishing; 92 % of the
  training episodes ended in a fall): paying the turn only until it is done and a still stand after it
  keeps the celebration and the dog.'
notes: The turn on the last platform is paid until the celebration is done, then a still stand (3 / s).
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
  celebration_spin:
    weight: 3.0
    params:
      max_rate: 1.5
      until_celebrated: true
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
  celebrate:
    weight: 10.0
    term: zone_entries
    params:
      events:
      - celebrate_platform_bingwu
  still_after_celebration:
    weight: 3.0
    params:
      sigma: 0.1
phases: []
