name: flat_nav_v7
based_on: flat_nav_v6
content_hash: fddb1f12c3c4f159
status: rejected
hypothesis: The v6 walker (from scratch) got faster (16.7 s to centre at 3.7 M steps, 13.1 at 8.1 M, 11.4
  at 12.9 M) but slows its gains; pay speed twice as much (progress 10 to 20) for the finishing leg, and
  a fall twice as much (termination -10 to -20) because 40 s episodes add standing time in which the 20
  s-trained walker fell.
notes: 'Finishing leg of the fast walker (issue 3 speed target).

  rejected: Finishing leg from the v6 walker (model_001350, 22.5% falls in 200 held-out episodes, seed 3):
  falls rose to 36-40% (50 held-out episodes, seed 3) with no speed gain (10.8 s)'
tags:
- flat
- navigation
envs:
- vbot_navigation_section001
scale_by_dt: true
clip_negative: false
terms:
  progress:
    weight: 20.0
  approach_velocity:
    weight: 6.0
    params:
      max_speed: 2.0
      gain: 5.0
      sigma: 2.0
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
phases: []
