name: flat_nav_v14
based_on: flat_nav_v12
content_hash: 80518267fb55a9b2
status: candidate
hypothesis: 'The v12 fast walker (model_001653) falls in 1.7% of 1000 held-out eps; its en-route fallers
  nose-dive at full cruise, 1.9-2.1 m/s. v12 pays speed without a limit: progress (10 per m/s) outgrows the
  approach kernel''s loss at any speed (the kernel''s slope peaks at 8 x 2x/sigma x exp(-x^2/sigma) = 6.9 < 10),
  so the gait, not the reward, sets the cruise. Progress 4 and a kernel at 1.6 m/s with sigma 0.5 put the
  optimum near 1.73 m/s (~7 s to the centre from 10-11.5 m, inside the 8 s target) and leave the penalties
  relatively heavier. stand_still 1 -> 4 keeps the centre worth more than hovering outside it (audit: walk+stop
  188 vs hover 146; without it progress 3 gave 140 vs 146, flagged).'
notes: 'v12 + progress 10 -> 4, approach max_speed 2.0 -> 1.6 and sigma 1.0 -> 0.5, stand_still 1 -> 4.
  Result (configs/flat_walker_kit_actions.yaml --reward flat_nav_v14, leg warm-started from v12 model_001653, runs/walker_kit_cruise,
  50.6 M steps in 85 min): on 1000 held-out eps (seed 0) falls 1.7% -> 0.5% (model_001850; start-up / en route /
  after the centre 11/5/1 -> 4/0/1), centre 97.7% -> 99.2%, time to centre 5.34 -> 6.67 s, official 19.52 -> 19.82,
  worst 16 -> 18. The en-route dives are gone, the start-up falls are not. Shipped as pretrained/flat_walker_kit_fast.pt.

  Leg 8, same reward, launches sampled more (--set env_overrides.task.spawn_radius=[10,11.5] --set
  env_overrides.termination.episode_seconds=10, warm start model_001850, seed 50, runs/walker_kit_launches,
  41.4 M steps in 65 min): model_000850 falls in 0.1% of the same 1000 eps (0 / 0 / 1), 99.8% centre,
  6.73 s, official 19.94 / worst 18; seed 3: 0.2% (1 / 0 / 1). Shipped in model_001850''s place.'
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
phases: []
