# The README's main job: a small real campaign that fits half an hour on a 2-core machine.
# Stage flat fine-tunes the shipped pretrained walker with its own reward and finishing-leg settings
# (40 s episodes from the official ring); the walker itself is re-evaluated beside the trial, so a
# fine-tune that made it worse does not replace it;
# stage waves warm-starts from its champion on section 1 (bumps and the 15° ramp) at difficulty 0.4.
name: quick
seed: 1
trial_timeout_s: 600
stages:
  - name: flat
    env_id: vbot_navigation_section001
    reward: flat_nav_v4
    env_overrides: {observation: {height_scan: true}}
    train_overrides:
      task: {spawn_radius: [6.0, 11.5]}
      termination: {episode_seconds: 40.0}
    initial_checkpoint: starter_kit_schedule/pretrained/flat_walker.pt
    # 0.5 x 3e-4: the walker's saved LR is the adaptive schedule's 1e-5 floor
    search:
      learning_rate: {kind: fixed, value: 3.0e-4}
    warm_start: {lr_multiplier: 0.5}
    steps_per_trial: 1500000
    num_envs: 256
    trials: 1
    promotion: {metric: official_mean, threshold: 17.0, max_fall_rate: 0.05, patience: 0}
    budget_share: 0.3
    eval_episodes: 30
    eval_every: 80
    top_k: 1
    reeval_episodes: 60
  - name: waves
    env_id: vbot_navigation_section01
    difficulty: 0.4
    reward: course_s1_v1
    steps_per_trial: 2000000
    num_envs: 256
    trials: 2
    search:
      learning_rate: {kind: float, low: 1.0e-4, high: 5.0e-4, log: true}
    warm_start: {lr_multiplier: 0.5}
    promotion: {metric: course_mean, threshold: 6.0, max_fall_rate: 0.5, patience: 1}
    budget_share: 0.7
    eval_episodes: 20
    eval_every: 110
    top_k: 2
    reeval_episodes: 30
