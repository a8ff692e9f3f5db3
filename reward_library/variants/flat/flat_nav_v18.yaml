name: flat_nav_v18
based_on: flat_nav_v14
content_hash: 1eea5e15a8e73bee
status: candidate
hypothesis: 'The shipped v14 walker falls in 0.6% of launches that start facing away (36 of 6000, eval
  seeds 8-9): it turns round at a median peak of 3.9 rad/s while sliding sideways toward the centre at
  0.5-1.2 m/s. progress pays that slide in any heading; gated like approach_velocity (cos^2 of the heading
  error, off within 1 m) it asks for the turn first and the run after, which should take the sideways
  slide, and the tilt it brings, out of the launch. Making yaw turns slower by penalty (v17) made them
  less stable; this removes the pay for sliding instead.'
notes: 'v14 + progress gated by alignment (align_exponent 2, align_min_distance 1.0, as approach_velocity).
  First leg, 24 min (configs/flat_walker_kit_actions.yaml --reward flat_nav_v18, spawns [10, 11.5] m,
  facing_away_share 0.5, 10 s episodes, warm start pretrained/flat_walker_kit_fast.pt, --lr 1e-4 --schedule
  adaptive (sat at the 1e-5 floor) --freeze-normalizer, seed 57, runs/walker_kit_turnfirst, 542 it / 13.3 M
  steps): face-away launch (4000 first episodes, eval seed 9) peak sideways speed 0.76 m/s (shipped 0.75),
  peak yaw rate 3.84 rad/s (3.89), falls 18/4000 (25/4000), training falls 1.5-2.5%: no change yet, within
  the noise. Needs a leg of hours, judged by the face-away probe, then 1000 held-out eps on seeds 0 and 3.'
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
    params:
      align_exponent: 2.0
      align_min_distance: 1.0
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
