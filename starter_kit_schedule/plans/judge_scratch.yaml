# The stage-1 walker learnt from nothing in the judges' simulator (issue 32, section 5): MotrixSim with
# the organisers' robot and the judges' timing (one 10 ms step per action, torque held), the spec's
# action clip (±1), the symmetry augmentation from the first update (the lever that fixed the face-away
# launch in MuJoCo), reward flat_nav_v26 (v25's stand, progress and falls set for a start from nothing).
# Why: six MotrixSim fine-tunes of wip4 (plan judge_flat) all lowered it; its MotrixSim falls are a
# MuJoCo gait that rocks where MotrixSim's solver tips it. One long trial that spans sessions: stop it
# with SIGTERM, `automl resume CAMPAIGN` goes on from its last checkpoint. Every evaluation, promotion
# included, runs in MotrixSim. docs/experiments/judge_flat.md.
name: judge_scratch
seed: 17
trial_timeout_s: 900
ppo: {actor_hidden_dims: [256, 128, 64], critic_hidden_dims: [256, 128, 64], num_learning_epochs: 5,
      num_mini_batches: 4, entropy_coef: 0.0, desired_kl: 0.01, min_noise_std: 0.05, symmetry_augmentation: true}
stages:
  - name: flat
    env_id: vbot_navigation_section001
    reward: flat_nav_v26
    env_overrides:
      sim: {backend: motrixsim, substeps: 1}
      observation: {height_scan: true}
    train_overrides:
      task: {spawn_radius: [6.0, 11.5]}
      curriculum: {facing_away_share: 0.5, facing_away_min_error: 1.5}
      termination: {episode_seconds: 40.0}
      randomization: {push_interval_s: 4.0, push_velocity: 0.4}
    search:
      learning_rate: {kind: fixed, value: 1.0e-3}
    steps_per_trial: 60000000
    # judge-scratch-1 reached 16-18.5 / 20 by 6 M steps and stayed there to 16 M: the trial ends once four
    # evaluations have not beaten its best running mean, and the leg below goes on
    plateau_patience: 4
    # its misses were dogs spawned facing the centre that never took a step (7 of 50 at 16 M steps, MotrixSim):
    # half its training spawns face away, so a straight-ahead launch was a tenth of what it trained on. The leg
    # trains on the official uniform spawns
    legs:
      - train_overrides: {curriculum: {facing_away_share: 0.0}}
        steps: 20000000
    num_envs: 256
    trials: 1
    promotion: {metric: official_mean, threshold: 19.9, max_fall_rate: 0.0, patience: 1, sim: motrixsim,
                screens: [{kind: face_away, episodes: 100, max_failure_rate: 0.0},
                          {kind: engine, sim: mujoco, episodes: 1000}]}  # the issue's bar holds in MuJoCo too
    budget_share: 1.0
    eval_episodes: 50
    eval_every: 200
    prune: false
    top_k: 1
    reeval_episodes: 1000
    reeval_peak: true
