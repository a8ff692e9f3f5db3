name: course_stairs_v4
based_on: course_stairs_v3
content_hash: 84ff897a4e5fca71
status: candidate
hypothesis: 'course-9''s leg 2 (course_stairs_v3) ended with no world ever on the top level and a mean
  level of 4.6 of 9 after three legs. On the stairs (MuJoCo, 30 dogs at difficulty 0.45, its final checkpoint)
  the raw action''s median magnitude exceeds the ±2 clip on 8 of 12 joints (p50 up to 4.7, p90 up to 7.0):
  where the mean lies past the clip the Gaussian noise changes nothing, so those joints explore nothing
  and their drift still spends the adaptive LR''s KL (it sat at 3-4e-5). At difficulty 1.0, 34 of 40 dogs
  fell, 28 of them by the belly touching the first 10 cm step (base 0.21 m high, pitched ~18 deg nose-down).
  Charging the excess (21 per step at that checkpoint: ~1 / s at 0.05) brings the means back where noise
  acts, so the climb can be learned.'
notes: course_stairs_v3 + the raw actions beyond the stairs' ±2 clip charged (0.05 per unit² per second).
tags:
- flat
- navigation
envs:
- vbot_navigation_stairs
- vbot_navigation_section02
scale_by_dt: true
clip_negative: false
terms:
  progress:
    weight: 10.0
  approach_velocity:
    weight: 8.0
    params:
      max_speed: 1.5
      gain: 3.0
      sigma: 1.0
      align_exponent: 2.0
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
    weight: 2.0
    params:
      sigma: 0.1
      include_yaw: true
  pose_at_target:
    weight: -0.2
  orientation:
    weight: -2.0
  lin_vel_z:
    weight: -1.0
  ang_vel_xy:
    weight: -0.02
  base_height:
    weight: -20.0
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
      target: 0.2
      max_time: 0.5
      min_speed: 0.3
  foot_slip:
    weight: -0.05
  leg_collision:
    weight: -2.0
  joint_limits:
    weight: -2.0
    params:
      soft_fraction: 0.9
  alive:
    weight: 1.0
  termination:
    weight: -50.0
  waypoint_bonus:
    weight: 3.0
    term: task_event
    params:
      event: waypoint
  finish_bonus:
    weight: 10.0
    term: task_event
    params:
      event: route_done
  foot_clearance:
    weight: -1.0
    params:
      target: 0.08
  zones:
    weight: 4.0
    term: zone_entries
    params:
      events:
      - stairs
      - bridge
      - far_left_landing
      - platform_bingwu
  action_excess:
    weight: -0.05
    params:
      limit: 2.0
phases: []
