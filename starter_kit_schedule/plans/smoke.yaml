# A tiny campaign that exercises every part of the orchestrator in a few minutes on 2 cores:
# two stages (flat → bumps), two trials each, a few PPO iterations, short evaluations.
name: smoke
seed: 7
trial_timeout_s: 180
ppo: {num_steps_per_env: 8, num_learning_epochs: 1, num_mini_batches: 2, actor_hidden_dims: [32, 32],
      critic_hidden_dims: [32, 32]}
stages:
  - name: flat
    env_id: vbot_navigation_section001
    reward: flat_nav_v3
    env_overrides:
      observation: {height_scan: true}
      termination: {episode_seconds: 1.0}
    train_overrides:
      task: {spawn_radius: [1.0, 11.5]}
    steps_per_trial: 1024
    num_envs: 16
    trials: 2
    search:
      learning_rate: {kind: float, low: 1.0e-4, high: 1.0e-3, log: true}
      reward.progress: {kind: float, low: 1.0, high: 3.0}
    warm_start: null
    promotion: {metric: reach_rate, threshold: 0.0, patience: 0}
    budget_share: 0.5
    eval_episodes: 8
    eval_every: 2
    top_k: 2
    reeval_episodes: 8
  - name: bumps
    env_id: vbot_navigation_section01
    difficulty: 0.3
    reward: course_s1_v1
    env_overrides:
      termination: {episode_seconds: 1.0}
    train_overrides:  # trains on three terrain levels up to 0.3; evaluated at 0.3 alone
      terrain: {levels: {count: 3, start_max_level: 2}}
    steps_per_trial: 1024
    num_envs: 16
    trials: 2
    search:
      learning_rate: {kind: float, low: 1.0e-4, high: 1.0e-3, log: true}
    warm_start: {lr_multiplier: 0.5, freeze_normalizer: false}
    promotion: {metric: course_mean, threshold: 0.0, patience: 0}
    budget_share: 0.5
    eval_episodes: 8
    eval_every: 2
    top_k: 1
    reeval_episodes: 8
