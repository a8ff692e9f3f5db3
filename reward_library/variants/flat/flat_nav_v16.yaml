name: flat_nav_v16
based_on: flat_nav_v14
content_hash: a637f480534bddf2
status: rejected
hypothesis: 'v14''s shipped walker (model_001850) falls in 0.5% of 1000 held-out eps, 4 of 5 in the launch
  from standing: 1.4-1.8 s in, 1.0-1.8 m/s, nose-diving from pitch ~0.2 to 0.5-0.77 within 0.3 s; survivors
  are at a median 1.62 m/s after 1 s. v14 asks for 1.6 m/s from the first step, so the launch is a sprint.
  A desired speed that ramps over 2 s halves the asked acceleration (0.8 m/s^2); the cost is ~0.5-1 s
  more to the centre (6.67 s now, target 8 s).'
notes: 'v14 + approach_velocity ramp_time 2.0 s: the desired speed rises linearly from 0 to 1.6 m/s over
  the episode''s first 2 s.

  rejected: the ramp did not change the launch. Probe (scratch: 2000 official spawns x 2.5 s, eval seed
  7, deterministic): v14 model_001850 8/2000 fell, median 1.22 m/s at 0.5 s. Leg A (configs/flat_walker_kit_actions.yaml
  --reward flat_nav_v16, warm start model_001850, lr 1e-4 adaptive, seed 48, runs/walker_kit_launch, stopped
  after 630 it / 15.5 M steps / 26 min): it 300 13/2000, it 600 19/2000, still 1.21-1.23 m/s at 0.5 s
  (the ramp asks 0.4); training falls 4.5% -> 6.4%. The action noise sat at its 0.05 floor (entropy -18.92
  = 12 x ln(0.05 sqrt(2 pi e))), so leg B added --set ppo.min_noise_std=0.2 (seed 49, runs/walker_kit_explore,
  stopped at 340 it / 8.4 M): it 300 7/2000, launch faster, not slower (1.31 m/s at 0.5 s, 1.84 at 1 s;
  pitch p99 0.35 vs 0.26). Only 1.5 m of the config''s 10.5 m spawn range is official (10-11.5 m), with
  one launch per 20 s episode: too few official launches to learn a 0.4% failure from;
  runs/walker_kit_launches samples launches instead.'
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
      ramp_time: 2.0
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
