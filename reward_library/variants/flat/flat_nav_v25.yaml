name: flat_nav_v25
based_on: flat_nav_v24
content_hash: f23094f7e418de02
status: candidate
hypothesis: 'Zero actions (the default pose held) stand still in both engines (scratch probe: 20 worlds
  x 10 s, roll/pitch rate 8e-5 rad/s, 0 falls in MotrixSim and MuJoCo), so the stand the walkers lack
  is reachable: made the clear optimum once reached, and explored for with a reset action std (0.2, from
  the 0.05 floor that froze judge-flat-2..4) after a critic warm-up, the rocking stand should give way
  to a held pose.'
notes: v24 + pose_at_target -0.5 -> -2 (per rad of sum |q - default| once reached) + ang_vel_xy -0.02
  -> -0.05 (rocking costs while walking too)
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
    weight: -2.0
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
    weight: -0.05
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
  feet_off_ground_after_arrival:
    weight: -1.0
  body_rates_after_arrival:
    weight: -0.3
phases: []
