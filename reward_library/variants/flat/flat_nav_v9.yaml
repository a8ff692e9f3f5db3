name: flat_nav_v9
based_on: flat_nav_v8
content_hash: 434ca52eb1da429d
status: rejected
hypothesis: The fast walkers fall rolling over in turns, and the symmetric one in the start-up turn, because
  approach_velocity asks for full speed toward the target whatever the heading (run sideways or backwards
  while turning) and its wide kernel (sigma 2) pays little for more speed. Gate speed and pay by cos²
  of the heading error (turn, then run; standing while facing away earns nothing), tighten the kernel
  to sigma 1 so 1.5 m/s pays clearly more than 1, and double the fall penalty.
notes: 'From scratch with kicks (configs/flat_walker_aligned.yaml). gain 5 -> 3: slow down from 0.7 m
  out instead of 0.4 (7 of 22 falls of the v6 fast walker were while stopping).

  rejected: From scratch (configs/flat_walker_aligned.yaml, seed 31, 26.3 M steps): no start-up-turn falls
  in 100 held-out episodes, but 4 of 5 falls on arrival, where the gate follows a swinging bearing; 97.5%
  centre / 4.5% falls / 11.70 s (200 eps). Superseded by flat_nav_v10 (no gate inside 1 m).'
tags:
- flat
- navigation
envs:
- vbot_navigation_section001
scale_by_dt: true
clip_negative: false
terms:
  progress:
    weight: 10.0
  approach_velocity:
    weight: 8.0
    params:
      max_speed: 2.0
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
  pose_at_target:
    weight: -0.2
  centre_bonus:
    weight: 10.0
    term: task_event
    params:
      event: centre
  fence_bonus:
    weight: 2.0
    term: task_event
    params:
      event: inner_fence
  orientation:
    weight: -2.0
  lin_vel_z:
    weight: -1.0
  ang_vel_xy:
    weight: -0.02
  base_height:
    weight: -50.0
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
      target: 0.1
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
    weight: -20.0
  action_excess:
    weight: -0.1
phases: []
