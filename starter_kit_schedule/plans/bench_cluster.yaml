# `automl bench cluster`: one flat hp-search stage of four short trials, one CPU each, run serially
# on one node and two at a time on two: how much of a campaign's wall time is orchestration. Nothing
# is pruned, so every case trains the same four whole trials and the speed-up compares the same work.
name: bench_cluster
seed: 11
trial_timeout_s: 300
ppo: {num_steps_per_env: 16, num_learning_epochs: 2, num_mini_batches: 2, actor_hidden_dims: [64, 64],
      critic_hidden_dims: [64, 64]}
stages:
  - name: flat
    env_id: vbot_navigation_section001
    reward: flat_nav_v3
    env_overrides:
      termination: {episode_seconds: 4.0}
    steps_per_trial: 40960
    num_envs: 64
    trials: 4
    search:
      learning_rate: {kind: float, low: 1.0e-4, high: 1.0e-3, log: true}
    warm_start: null
    promotion: {metric: reach_rate, threshold: 0.0, patience: 0}
    budget_share: 1.0
    eval_episodes: 16
    eval_every: 20
    prune: false  # every case does the same work: four whole trials
    top_k: 2
    reeval_episodes: 16
