name: flat_nav_v19
based_on: flat_nav_v14
content_hash: 0080f03e3578b8cf
status: candidate
hypothesis: 'v14''s optimum accepts the launch falls: at gamma 0.99 and 100 Hz the horizon is ~1 s, so
  a fall 0.3-1 s after an aggressive turn costs 60 x 0.99^(30..100) = 22-44, times the 2.5% fall chance
  of a near-pi left launch ~0.5-1 per launch, about what a 0.1 s quicker turn earns in approach_velocity
  (8/s). Every v14 fine-tuning leg that sampled those launches more left the falls as they were or worse
  (walker_kit_leftlaunch: 37 vs 25 of 4000). Five times the fall penalty makes a fall cost more than any
  turn''s gain.'
notes: 'v14 + termination -60 -> -300 (nothing else). Leg (runs/walker_kit_fallcost, warm start from the shipped
  walker, official ring, 10 s episodes, facing_away_share 0.5 with min_error 2.7, pushes on, adaptive LR at its
  1e-5 floor, seed 61, 861 it / 21.2 M steps in 45 min): face-away launch falls 25 -> 9 of 4000 (seed 9) and
  11 -> 3 of 2000 (seed 8), but on 1000 official episodes of seed 0 it fell 6 times (shipped 1): 2 start-up,
  4 while stopping on the centre (8.3-8.7 s, 0.4-0.5 m off it); seed 3 likewise 6 (shipped 2), 5 after the centre.
  Not shipped; the stop needs training beside it. A second leg with 14 s episodes
  (runs/walker_kit_fallstop, from that leg''s model_000861, seed 62, 1147 it / 28.2 M steps in 50 min): model_000900
  fell 0 of 4000 face-away launches, 2 of 2000 twelve-second episodes (seed 7; shipped 8) and 1 of 1000 official
  episodes on seeds 0 and 3 each, both after the centre, tipping over from a leaning stand (flat_nav_v20 is the
  fix).'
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
    weight: -300.0
  action_excess:
    weight: -0.1
  yaw_rate_excess:
    weight: -1.0
    params:
      max_rate: 1.5
phases: []
