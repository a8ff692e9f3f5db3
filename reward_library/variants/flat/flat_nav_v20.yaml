name: flat_nav_v20
based_on: flat_nav_v19
content_hash: d96b4d6c88395c13
status: candidate
hypothesis: 'v19''s walker (runs/walker_kit_fallstop model_000900) falls after the centre by tipping over
  from a leaning, shuffling stand: 1.5-2.3 s after arriving at ~1.55 m/s it stands nearly still at 0.30
  rad tilt, then sways sideways and falls (scratch trace, 2 of 1000 dogs). Its survivors stand at 0.11
  rad tilt (median, p90 0.19) and 0.1 m/s; over a 40 s episode orientation costs only 2.9 and the stand''s
  pose 11.7 against stand_still''s 84. Three times the level cost and 2.5x the square-stand cost make
  a level, square stand worth keeping.'
notes: 'v19 + orientation -4 -> -12, pose_at_target -0.2 -> -0.5 (nothing else). Leg (runs/walker_kit_square, warm
  start from runs/walker_kit_fallstop model_000900, official ring, 14 s episodes, facing_away_share 0.5 with
  min_error 2.7, pushes on, adaptive LR at its 1e-5 floor, seed 63, 666 it / 16.4 M steps in 42 min): model_000666
  fell 0 of 1000 official episodes on seeds 0 and 3 each (100% centre, 6.83 s, official 20.00 / worst 20)
  and 1 of 1000 on seed 1 (after the centre, 9.58 s);
  2 of 2000 twelve-second episodes (seed 7, both launches, target ~3.1 rad to the left) and 2 of 4000 face-away
  launches; largest drift after reaching the centre 0.16 m (v19: 0.68), standing tilt per dog at most 0.19 rad
  (v19: 0.50). Shipped as pretrained/flat_walker_kit_fast.pt. A longer leg from it (runs/walker_kit_steady,
  seed 64, 2394 it / 58.8 M steps in 100 min) did not help: its best on the probes, model_001200, fell 2 of 1000 on
  each of seeds 0, 1 and 3. A leg with the ground friction randomised (terrain_friction_scale 0.5-1.1,
  runs/walker_kit_grip, seed 66, 1878 it / 46.2 M steps in 75 min): model_000900 launched better (1 launch
  failure in 5000 official episodes against 3) but fell after the centre 6 times (against 1): 0 / 5 / 0 of
  1000 on seeds 0, 1, 3 and 1 each on 2 and 4; not shipped. Legs with the target moved after each stop
  (task.target_moves; runs/walker_kit_moves 1.5-6 m, then runs/walker_kit_near 0.3-3 m, seed 69, 1039 it /
  25.5 M steps in 50 min): re-launches toward a target close behind (mostly on the left) fell 43 -> 24 of 128
  in a replay, but model_001039 failed 4 / 0 / 0 of 1000 on seeds 0, 1, 3 and 2 each on 2 and 4 (8 in 5000,
  shipped 4); not shipped.'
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
    weight: -0.5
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
    weight: -12.0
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
    weight: -300.0
  action_excess:
    weight: -0.1
  yaw_rate_excess:
    weight: -1.0
    params:
      max_rate: 1.5
phases: []
