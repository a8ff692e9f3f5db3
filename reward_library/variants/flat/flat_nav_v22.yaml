name: flat_nav_v22
based_on: flat_nav_v20
content_hash: 960a257085e9fce1
status: champion
hypothesis: 'Legs G and H (README, ''A longer horizon: the stand creeps'') crept off the spot after arriving
  (median 0.17-0.21 m in 25 s, to the 0.3 m circle''s edge, where stand_still and fine_position stop paying)
  and fell there 25-33 s after arriving. Charging every metre beyond the closest approach once arrived,
  inside the circle or out, makes a creep or a push cost 1 per 0.2 m per second, so it is walked back
  instead of kept; trained with the official 40 s episodes, from the shipped v20 walker, whose median
  stand does not creep.'
notes: 'v20 + drift_after_arrival (-5; nothing else). The term gates on the env''s own arrival latch (StepState.arrived,
  at the reach radius, 0.3 m) instead of a radius parameter of its own (0.3 m in the first version, which
  one 11 min leg, runs/walker_kit_hold, used: the same reward). Leg 11 (runs/walker_kit_launch_long, 14
  s episodes, every spawn facing away, from the v20 walker) handed on model_000300: 3 falls, 0 lying in
  7000 official episodes (seeds 0-6), shipped as pretrained/flat_walker_kit_fast.pt until leg 12 replaced
  it.

  champion: leg 12 (runs/walker_kit_sym_ft, seed 151: leg 11 symmetrised by automl symmetrize, then 49
  min with ppo.symmetry_augmentation and 512-256-128 nets) handed on model_000300: 0 falls, 0 lying in
  7000 official episodes (seeds 0-6), centre 100%, 7.13 s, official 20.00 on every seed; probe 0 of 4000.
  Distilled into 256-128-64 nets (leg 13, runs/walker_kit_distill, automl train --distill-from, 25 min):
  0 falls, 0 lying in 7000, 7.14 s, official 20.00; that student is pretrained/flat_walker_kit_fast.pt.'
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
  drift_after_arrival:
    weight: -5.0
phases: []
