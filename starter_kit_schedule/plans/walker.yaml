# The shipped stage-1 walker's recipe (`pretrained/flat_walker_kit_fast.pt`), as a plan: its last three
# hand-run legs (docs/experiments/walker_journal.md, legs L, N and 13) from the earliest checkpoint of its
# line that survives (`candidates/walker_kit_square.pt`: leg B of the journal, seed 63, iteration 666,
# kept from git 0ca25de; what came before it is the lineage gap `automl lineage` names).
#   the trial:  the launch drill: flat_nav_v22, every spawn facing away from the centre (2.5-pi rad), 14 s
#               episodes from the official ring, pushes, LR 1e-4 adaptive, the normaliser frozen, 300
#               iterations of 1024 worlds; the best checkpoint by held-out evaluation goes on
#   leg 0:      its exact left-right symmetric copy (twice as wide), fine-tuned with the symmetry
#               augmentation and half the spawns facing away, 300 iterations
#   leg 1:      distilled into the kit's 256-128-64 networks (DAgger, LR 1e-3), 489 iterations
# Each leg runs only while the champion misses the bar. Evaluated in MuJoCo, the engine it was made in;
# the judges' engine is plan judge_flat's. About 3 h on 2 cores: the trial 27 min, leg 0 74 min (wide
# networks, mirrored minibatches: ~1.7k steps/s), leg 1 30 min, ~10 min of re-evaluations after each round.
# walker-1 ran it all: the drill 19.84 / 20 (champion), leg 0 19.66, leg 1 19.80 on the same 1000 MuJoCo
# episodes, as the shipped walker's 19.84 (docs/experiments/flat_walkers.md).
name: walker
seed: 131
trial_timeout_s: 900
ppo: {min_noise_std: 0.05}
stages:
  - name: flat
    env_id: vbot_navigation_section001
    reward: flat_nav_v22
    env_overrides:
      control: {action_clip: null}
      observation: {height_scan: true}
    train_overrides:
      task: {spawn_radius: [10.0, 11.5]}
      curriculum: {facing_away_share: 1.0, facing_away_min_error: 2.5}
      termination: {episode_seconds: 14.0}
      randomization: {push_interval_s: 4.0, push_velocity: 0.4}
    initial_checkpoint: starter_kit_schedule/pretrained/candidates/walker_kit_square.pt
    search:
      learning_rate: {kind: fixed, value: 1.0e-4}
    warm_start: {lr_multiplier: 1.0, schedule: adaptive, freeze_normalizer: true}
    steps_per_trial: 7372800
    num_envs: 1024
    trials: 1
    legs:
      - symmetrize: true
        ppo: {symmetry_augmentation: true}
        train_overrides: {curriculum: {facing_away_share: 0.5}}
        steps: 7372800
      - distill: true
        ppo: {learning_rate: 1.0e-3}
        train_overrides: {curriculum: {facing_away_share: 0.5}}
        steps: 12017664
    promotion: {metric: official_mean, threshold: 19.9, max_fall_rate: 0.0, patience: 2, sim: mujoco}
    budget_share: 1.0
    eval_episodes: 100
    eval_every: 100
    top_k: 1
    reeval_episodes: 1000
    reeval_peak: true
