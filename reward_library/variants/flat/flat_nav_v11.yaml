name: flat_nav_v11
based_on: flat_nav_v10
content_hash: 37ba70747c6aee03
status: candidate
hypothesis: 'Under the kit''s unclipped actions the v10 walker (runs/walker_kit_actions, model_000650)
  cruises at 2.0 m/s and reaches the centre in 5.6 s, but 13 of ~100 held-out dogs fell: 9 on arrival
  (0.1-0.8 m out, 0.5-0.9 m/s, 20-25 deg of roll 0.3 s before) and 4 in the start-up turn. Ask for a gentler
  arrival (desired speed 1.5 m/s per metre of distance instead of 3: full speed until 1.33 m, 0.45 m/s
  at the centre) and make a fall cost twice as much.'
notes: 'gain 3 -> 1.5, termination -20 -> -40. Result (configs/flat_walker_kit_actions.yaml, leg warm-started
  from runs/walker_kit_actions/checkpoints/model_000650.pt, runs/walker_kit_gentle, 36.4 M steps in 70 min):
  falls in 100 held-out episodes 13 -> 3-6; automl rank (200 eps, seed 3) best model_001481 98.0% centre
  / 2.0% falls / 5.39 s; on 1000 eps (seed 0) 98.3% / 3.6% / 5.37 s, official 19.26 / worst 14. Shipped as
  pretrained/flat_walker_kit_fast.pt (not the default walker: it still falls).'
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
      gain: 1.5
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
    weight: -40.0
  action_excess:
    weight: -0.1
phases: []
