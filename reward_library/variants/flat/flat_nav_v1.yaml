name: flat_nav_v1
based_on: null
content_hash: b0346d60d8ba8e9a
status: candidate
hypothesis: >
  Walk to the centre at up to 1.8 m/s roughly facing it, then stand still on it. Progress is
  paid as distance gained (bounded per episode); fine position and standing still are gated
  behind "reached", so hovering outside the target earns nothing; no time-decay term.
  A small alive bonus keeps living worth more than dying while effort penalties dominate.
notes: First flat-ground variant; terms and weights after legged_gym-style locomotion rewards.
tags: [flat, navigation]
envs: [vbot_navigation_section001]
scale_by_dt: true
clip_negative: false
terms:
  progress: {weight: 2.0}
  approach_velocity: {weight: 2.0, params: {max_speed: 1.8, gain: 5.0, sigma: 2.0}}
  heading: {weight: 0.3, params: {sigma: 0.5, min_distance: 0.5}}
  fine_position: {weight: 1.0, params: {sigma: 0.05}}
  stand_still: {weight: 1.0, params: {sigma: 0.1}}
  pose_at_target: {weight: -0.2}
  centre_bonus: {term: task_event, weight: 10.0, params: {event: centre}}
  fence_bonus: {term: task_event, weight: 2.0, params: {event: inner_fence}}
  orientation: {weight: -1.0}
  lin_vel_z: {weight: -1.0}
  ang_vel_xy: {weight: -0.05}
  base_height: {weight: -20.0, params: {target: 0.26}}
  torques: {weight: -5.0e-5}
  joint_acc: {weight: -1.0e-7}
  action_rate: {weight: -0.25}
  feet_air_time: {weight: 0.5, params: {target: 0.2, max_time: 0.5, min_speed: 0.3}}
  foot_slip: {weight: -0.05}
  leg_collision: {weight: -1.0}
  joint_limits: {weight: -2.0, params: {soft_fraction: 0.9}}
  alive: {weight: 1.0}
  termination: {weight: -10.0}
