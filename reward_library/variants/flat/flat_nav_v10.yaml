name: flat_nav_v10
based_on: flat_nav_v9
content_hash: c728eaa0006a1e36
status: candidate
hypothesis: 'The v9 walker (flat_walker_aligned, model_001000) no longer falls in the start-up turn, but
  4 of its 5 falls in 100 held-out episodes came on arrival (0.24-0.30 m from the centre, 22-25° of roll
  and 1-1.7 rad/s of yaw rate 0.3 s before): the alignment gate follows a bearing that swings as the dog
  nears the target and asks for sharp turns there. Switch the gate off inside 1 m.'
notes: 'Warm start from the v9 walker (runs/walker_aligned). Result (leg warm-started from model_001050,
  runs/walker_aligned_arrival, 31.2 M steps): arrival falls gone, start-up falls back; best by rank model_001000
  98.5% / 2.0% / 11.44 s on 200 eps (seed 3), 95.8% / 4.7% / 11.36 s on 1000 (seed 0). Candidate: the
  best of the aligned line, not shipped.'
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
      align_min_distance: 1.0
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
