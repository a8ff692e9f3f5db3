name: flat_nav_v15
based_on: flat_nav_v14
content_hash: ea5597167bd34b7b
status: rejected
hypothesis: 'v14 model_001850 falls in 0.5% of 1000 held-out eps, 4 of 5 in the acceleration from standing
  (0.8-1.8 s in): a trace of 2000 spawns shows the fallers pitch beyond 0.26-0.3 and dive within 0.3 s,
  where 99% of the survivors stay under 0.26 in the first 1.5 s. v13''s tilt term (linear beyond 0.25)
  halved v12''s start-up falls but came with more en-route dives at 2 m/s; v14''s slower cruise has none,
  so the two may add up.'
notes: 'v14 + tilt_excess (-10, free up to 0.25), as v13 added to v12.

  rejected: Leg from v14 model_001850 (configs/flat_walker_kit_actions.yaml --reward flat_nav_v15, seed
  47, runs/walker_kit_level, 17.2 M steps in 28 min): training falls 3.2-4.8%, no better than v14''s 2.9-3.8%
  late in its leg; automl rank (last 4, every 3, 200 eps, seed 3) best model_000550 0/200 falls, but on
  the 1000 held-out eps (seed 0) it fell in 0.7% (start-up / en route / after the centre 3/3/1; 1 out
  of bounds), 98.3% centre, 6.70 s, official 19.64 / worst 16 vs v14 model_001850 0.5% (4/0/1), 99.2%,
  6.67 s, 19.82 / 18. The tilt term moved falls from the start to en route again, as in v13.'
tags:
- flat
- navigation
envs:
- vbot_navigation_section001
scale_by_dt: true
clip_negative: false
terms:
  progress:
    weight: 4.0
  approach_velocity:
    weight: 8.0
    params:
      max_speed: 1.6
      gain: 1.0
      sigma: 0.5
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
    weight: 4.0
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
    weight: -4.0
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
    weight: -60.0
  action_excess:
    weight: -0.1
  yaw_rate_excess:
    weight: -1.0
    params:
      max_rate: 1.5
  tilt_excess:
    weight: -10.0
    params:
      max_tilt: 0.25
phases: []
