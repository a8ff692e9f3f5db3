name: course_stairs_v7
based_on: course_stairs_v6
content_hash: 8c63073871761ead
status: candidate
hypothesis: 'MotrixSim traces of course-10''s stage best (leg 2, iteration 150; eval seed 0): its commonest
  fall (up the near flight) is a stall on the first riser, the front feet raised 0.3-0.5 m, the hips at
  the +-2 action clip (splayed 0.5 rad), standing on one hind foot while it rolls over in ~0.5 s (3 of
  3 traced); 8 of 35 falls in 60 worlds were nose-dives on the down flight, pitched 30-60 degrees forward
  at 1.6-2.1 m/s. Time only breaks ties in the ranking: at 1.0 m/s asked, 2 m/s pays 37 % of the kernel''s
  top (v6: 78 %); a splayed stance costs ~0.75 a second.'
notes: course_stairs_v6 asking 1.0 m/s of the approach (not 1.5), and the hips' splay charged (hip_splay
  -1)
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
      max_speed: 1.0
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
  hip_splay:
    weight: -1.0
phases: []
