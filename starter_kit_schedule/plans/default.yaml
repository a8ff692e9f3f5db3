# The curriculum: flat → waves (bumps and the ramp) → stairs → balls → the full course. Each stage
# warm-starts from the previous champion at a reduced learning rate; every stage sees the same
# observation groups (the official 54 numbers, the privileged critic group and the height scan),
# so that a champion's networks fit the next stage. Budget shares split --budget-hours.
name: default
seed: 0
trial_timeout_s: 900
stages:
  - name: flat
    env_id: vbot_navigation_section001
    reward: flat_nav_v3
    env_overrides: {observation: {height_scan: true}}
    train_overrides:
      task: {spawn_radius: [1.0, 11.5]}
      termination: {episode_seconds: 20.0}
    steps_per_trial: 20000000
    num_envs: 512
    trials: 4
    search:
      learning_rate: {kind: float, low: 1.0e-4, high: 1.0e-3, log: true}
      entropy_coef: {kind: float, low: 0.0, high: 0.005}
      reward.approach_velocity: {kind: float, low: 2.0, high: 4.0}
    warm_start: null
    promotion: {metric: official_mean, threshold: 19.0, max_fall_rate: 0.01, patience: 1}
    budget_share: 0.3
    eval_episodes: 100
    reeval_episodes: 200
  - name: waves
    env_id: vbot_navigation_section01
    difficulty: 0.6
    reward: course_s1_v1
    steps_per_trial: 10000000
    num_envs: 512
    trials: 3
    search:
      learning_rate: {kind: float, low: 1.0e-4, high: 6.0e-4, log: true}
      reward.foot_clearance: {kind: float, low: -1.5, high: -0.2}
    warm_start: {lr_multiplier: 0.5}
    promotion: {metric: finish_rate, threshold: 0.8, max_fall_rate: 0.1, patience: 1}
    budget_share: 0.2
    eval_episodes: 50
    reeval_episodes: 100
  - name: stairs
    env_id: vbot_navigation_stairs
    difficulty: 0.8
    reward: course_s2_v1
    steps_per_trial: 10000000
    num_envs: 512
    trials: 3
    search:
      learning_rate: {kind: float, low: 1.0e-4, high: 6.0e-4, log: true}
      reward.leg_collision: {kind: float, low: -4.0, high: -0.5}
    warm_start: {lr_multiplier: 0.3}
    promotion: {metric: finish_rate, threshold: 0.7, max_fall_rate: 0.15, patience: 1}
    budget_share: 0.2
    eval_episodes: 50
    reeval_episodes: 100
  - name: balls
    env_id: vbot_navigation_section03
    reward: course_s3_v1
    steps_per_trial: 8000000
    num_envs: 512
    trials: 2
    search:
      learning_rate: {kind: float, low: 1.0e-4, high: 6.0e-4, log: true}
    warm_start: {lr_multiplier: 0.3}
    promotion: {metric: course_mean, threshold: 15.0, max_fall_rate: 0.2, patience: 1}
    budget_share: 0.15
    eval_episodes: 50
    reeval_episodes: 100
  - name: full
    env_id: vbot_navigation_long_course
    reward: course_long_v1
    steps_per_trial: 10000000
    num_envs: 512
    trials: 2
    search:
      learning_rate: {kind: float, low: 1.0e-4, high: 6.0e-4, log: true}
    warm_start: {lr_multiplier: 0.3}
    promotion: {metric: course_mean, threshold: 40.0, max_fall_rate: 0.3, patience: 1}
    budget_share: 0.15
    eval_episodes: 30
    reeval_episodes: 60
