# The README's main job: a small real campaign that fits half an hour on a 2-core machine, judged as
# the organisers judge: every held-out evaluation and promotion runs in MotrixSim with the judges'
# timing (one 10 ms step per action, torque held) and the organisers' robot.
# Stage flat fine-tunes the project's best MotrixSim walker (judge-flat-6's wip4: 19.5 / 20 on 1000
# MotrixSim episodes) in MotrixSim, with its own reward, control law (raw outputs) and normaliser; the
# walker itself is re-evaluated beside the trial, so a fine-tune that made it worse does not replace it
# (six MotrixSim fine-tunes of wip4 have: docs/experiments/judge_flat.md). Until 2026-12-24 this stage
# fine-tuned flat_walker.pt in MuJoCo, a walker that scores 0 / 20 in MotrixSim (it falls standing).
# Stage waves warm-starts from its champion on section 1 (bumps and the 15° ramp) at difficulty 0.4,
# half its worlds in each engine (section 1's course legs improved in both that way; MuJoCo alone
# does not carry over), searched by Optuna, the best retrained with the budget left.
name: quick
seed: 1
trial_timeout_s: 600
stages:
  - name: flat
    env_id: vbot_navigation_section001
    reward: flat_nav_v25
    env_overrides:
      sim: {backend: motrixsim, substeps: 1}
      control: {action_clip: null}
      observation: {height_scan: true}
    train_overrides:
      task: {spawn_radius: [6.0, 11.5]}
      termination: {episode_seconds: 40.0}
    initial_checkpoint: starter_kit_schedule/pretrained/candidates/judge_flat_wip4.pt
    # wip4's saved LR (its adaptive schedule's 1e-5) under the KL bound, its normaliser frozen:
    # judge-flat-7/8 lost its gait at 3e-4 and 9e-5
    warm_start: {lr_multiplier: 1.0, schedule: adaptive, freeze_normalizer: true}
    steps_per_trial: 1500000
    num_envs: 256
    trials: 1
    promotion: {metric: official_mean, threshold: 17.0, max_fall_rate: 0.05, patience: 0, sim: motrixsim}
    budget_share: 0.3
    eval_episodes: 30
    eval_every: 80
    top_k: 1
    reeval_episodes: 60
  - name: waves
    env_id: vbot_navigation_section01
    difficulty: 0.4
    reward: course_s1_v3
    env_overrides:
      control: {action_clip: null}  # the flat champion's control law
    train_overrides:
      sim: {backend: mujoco, substeps: 1, motrix_share: 0.5}
    steps_per_trial: 1500000
    num_envs: 256
    trials: 2
    search:
      learning_rate: {kind: float, low: 5.0e-5, high: 3.0e-4, log: true}
    # a new reward's scale: the critic learns it before the policy moves; the KL bound keeps the gait
    warm_start: {lr_multiplier: 1.0, schedule: adaptive, critic_warmup_iterations: 20}
    promotion: {metric: course_mean, threshold: 6.0, max_fall_rate: 0.5, patience: 1, sim: motrixsim}
    budget_share: 0.7
    eval_episodes: 20
    eval_every: 80
    top_k: 2
    reeval_episodes: 30
