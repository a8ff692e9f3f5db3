name: flat_nav_v13
based_on: flat_nav_v12
content_hash: cd9ea28fde9f377b
status: rejected
hypothesis: 'The v12 fast walker (model_001653) still falls in 1.7% of 1000 held-out episodes, 11 of 17
  in the start-up turn when it began facing away: it dives nose-first, tilted beyond 0.3 (17 deg) 0.3
  s before the fall, where 99% of the tilts of dogs that do not fall stay under 0.21. Make every tilt
  beyond 0.25 cost linearly (-10 per unit per second), trained with 30% of the spawns drawn facing away
  on top of the uniform draw (task.facing_away_share 0.3: ~53% face away).'
notes: 'v12 + tilt_excess (-10, free up to 0.25). Result (configs/flat_walker_kit_facing_away.yaml, leg
  warm-started from runs/walker_kit_steady/checkpoints/model_001653.pt, runs/walker_kit_upright, 44.2
  M steps in 90 min): training falls (pushes, 53% facing away) 5.3% -> 3.5-4.7%. On the 1000 held-out
  eps (seed 0) no checkpoint beats v12 model_001653 (1.7%; start-up / en route / after 11/5/1): model_001200
  2.4% (15/7/2), model_001650 2.8% (5/19/4). Late in the leg the start-up falls halved but en-route ones
  rose fourfold. Rejected.

  rejected: no checkpoint of runs/walker_kit_upright beats v12 model_001653 on 1000 held-out eps: 2.4%
  and 2.8% falls against 1.7%'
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
  tilt_excess:
    weight: -10.0
    params:
      max_tilt: 0.25
phases: []
