name: flat_nav_v17
based_on: flat_nav_v14
content_hash: bd170dbee2d08e4f
status: rejected
hypothesis: 'The fast walker''s remaining falls are launches: in the face-away probe (every spawn facing
  away, 3 s) it turns round at 3-4.5 rad/s peak (median 3.1 rad/s at 0.6 s) while sliding sideways at
  0.5-1.2 m/s and speeding up to 1.5 m/s within 1 s; the fallers tilt past 0.3-0.5 during that sweep.
  yaw_rate_excess -1 costs 2.25/s at 3 rad/s against ~15/s of tracking pay for every second saved, so
  it hardly bites; -4 puts the optimum near 2.3-2.5 rad/s (a ~0.3 s slower turn, inside the 8 s target).'
notes: 'v14 + yaw_rate_excess -1 -> -4 (max_rate 1.5 unchanged). Three legs from the
  shipped walker moved the turn too little, broke it, or made it less stable. Leg A (configs/flat_walker_kit_actions.yaml --reward
  flat_nav_v17, spawns [10, 11.5] m, facing_away_share 0.5, 10 s episodes, --lr 1e-4 --schedule adaptive
  --freeze-normalizer, seed 54, runs/walker_kit_slowturn, 380 it / 9.3 M steps in 17 min; the adaptive
  LR sat at its 1e-5 floor): peak yaw rate in the face-away launch (median) 3.88 -> 3.75 rad/s, aligned
  0.92 -> 0.97 s; face-away launch falls 8/2000 (seed 8) against the shipped walker''s 11, training falls
  1.6-1.8%. Leg B from leg A''s last checkpoint at a fixed 5e-5 (seed 55, runs/walker_kit_slowturn2, 350
  it): training falls rose to 2.7-3.3% and model_000325 fell in 22 of 1000 face-away launches (shipped:
  5 of the same 1000). Leg C from leg A''s last at a fixed 2e-5 (seed 56, runs/walker_kit_slowturn3, 728
  it / 17.9 M steps in 40 min): training falls 1.3-1.9%, the turn a little slower (peak 3.62 rad/s, aligned
  1.02 s) but the face-away launch falls doubled: 66/4000 (seed 9; the mean of its last 8 checkpoints
  50/4000) against the shipped walker''s 25/4000. Rejected: a slower turn learned this way is a less stable
  one.

  rejected: three legs from the shipped walker: neutral at the 1e-5 LR floor, broke at 5e-5, and at 2e-5
  over 40 min the turn slowed (peak 3.88 -> 3.62 rad/s) but face-away launch falls doubled (66/4000 vs
  25/4000)'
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
    weight: -4.0
    params:
      max_rate: 1.5
phases: []
