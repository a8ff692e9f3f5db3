name: flat_nav_v12
based_on: flat_nav_v11
content_hash: d3ad66d615c573ad
status: candidate
hypothesis: 'The v11 kit walker (model_001481) falls in 3.6% of 1000 held-out episodes: rolls on arrival
  (d<0.8 m, turning at the centre) and in the start-up turn (yaw rates 2.7-3.8 rad/s). Cap the turn (yaw
  rates beyond 1.5 rad/s cost their excess squared), keep the body level (orientation -2 -> -4), arrive
  gentler still (approach gain 1.5 -> 1.0: full speed until 2 m) and make a fall cost -60.'
notes: 'v11 + yaw_rate_excess (-1, max 1.5 rad/s), orientation -4, approach gain 1.0, termination -60.
  Result (configs/flat_walker_kit_actions.yaml, leg warm-started from runs/walker_kit_gentle/checkpoints/model_001481.pt,
  runs/walker_kit_steady, 40.6 M steps in 90 min): on 1000 held-out eps (seed 0) falls 3.6% -> 1.7% (model_001653;
  start-up / en route / after the centre 12/4/20 -> 11/5/1), centre 97.7%, 5.34 s, official 19.52 / worst 16.
  The arrival falls are gone, the start-up ones are not: the turn cap did not fix them. Shipped as
  pretrained/flat_walker_kit_fast.pt until flat_nav_v14''s model_001850 replaced it.'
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
      gain: 1.0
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
