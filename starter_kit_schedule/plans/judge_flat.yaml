# The stage-1 walker for the judges' simulator: the shipped walker fine-tuned in MotrixSim with the
# organisers' robot and the judges' timing (one 10 ms step per action, torque held), with its own
# reward and control law. Every evaluation of the stage, promotion included, runs in MotrixSim.
# judge-flat-1/2 started from the shipped walker with flat_nav_v22 and 30 s episodes; judge-flat-3 from
# judge-flat-2's candidate with flat_nav_v23 (a four-footed stand) and the official 40 s episodes, and
# retrains its best trial (patience) until the budget is spent; judge-flat-4 from judge-flat-3's
# iteration 700 with flat_nav_v24 (a stand that does not rock); judge-flat-5 from the same with flat_nav_v25
# (the default pose held once reached), its action std reset from the 0.05 floor that froze 2-4 to 0.2
# after 50 critic-only iterations, the LR left to the KL-bounded schedule (18.8 / 20 in MotrixSim, 1.5 %
# falls: candidates/judge_flat_wip3.pt); judge-flat-6 from wip3, where the reset std hurt again and the
# retrains helped (promoted: 19.48 / 20 on 1000 MotrixSim episodes, 0.9 % falls: candidates/judge_flat_wip4.pt);
# judge-flat-7 goes on from wip4 with its own std and no critic-only warm-up, its candidates re-evaluated
# on 500 shared episodes (200 let a lucky pick through). judge-flat-7 and -8 ran at 3e-4 and 9e-5: an
# external checkpoint's warm start went on from its configured LR, not the 1e-5 it was saved at (fixed);
# judge-flat-9 goes on from wip4 at a fixed 0.3 x its saved LR (3e-6), and also re-evaluates the average
# of each top trial's last five checkpoints (MotrixSim: 18.5-19.0 against wip4's 19.6 on the same 500 episodes).
# wip4's MotrixSim losses are launches with the target behind it that sink to the ground while turning
# round (MotrixSim: 14 of 1000 dogs never leave their spawn): judge-flat-10 drills that launch (every spawn facing
# away, 1.5-pi rad) at wip4's saved 1e-5 with its normaliser frozen (a face-away-only mix would move the
# heading inputs' statistics, and with them the policy, whatever the LR), and its champion must pass the
# face-away screen in MotrixSim: final 19.28, wip4 19.66 on the same 500 MotrixSim episodes, more start-up falls
# (1 -> 4): wip4 stays.
# judge-flat-11 fine-tuned wip4's exact left-right symmetric copy in MotrixSim with the symmetry
# augmentation: 20 -> 11 / 20 over 5 M steps (wip4 stays). Every fine-tune so far trained 256 worlds
# in MotrixSim alone (~2.6k steps/s here, 6k samples per update); the course's section-1 legs, which
# improved in both engines leg after leg, train 1024 worlds with half of them in each engine (~12k steps/s).
# judge-flat-12 did that from wip4 (`--hp-trials 0`): its one leg's candidates scored 17.2-19.0 against wip4's
# 19.54 on the same 500 MotrixSim episodes (falls 4-12 % against 0.2 %): wip4 stays.
# docs/experiments/judge_flat.md.
name: judge_flat
seed: 3
trial_timeout_s: 900
ppo: {actor_hidden_dims: [256, 128, 64], critic_hidden_dims: [256, 128, 64], num_learning_epochs: 8,
      num_mini_batches: 4, value_loss_coef: 2.0, entropy_coef: 0.0, desired_kl: 0.008, min_noise_std: 0.05}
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
      curriculum: {facing_away_share: 1.0, facing_away_min_error: 1.5}
      termination: {episode_seconds: 40.0}
      randomization: {push_interval_s: 4.0, push_velocity: 0.4}
    initial_checkpoint: starter_kit_schedule/pretrained/candidates/judge_flat_wip4.pt
    warm_start: {lr_multiplier: 1.0, schedule: adaptive, freeze_normalizer: true}
    steps_per_trial: 10000000
    num_envs: 1024
    trials: 0
    legs:
      - train_overrides: {sim: {backend: mujoco, substeps: 1, motrix_share: 0.5}, curriculum: {facing_away_share: 0.5}}
        steps: 10000000
      - train_overrides: {sim: {backend: mujoco, substeps: 1, motrix_share: 0.5}, curriculum: {facing_away_share: 0.5}}
        steps: 10000000
      - train_overrides: {sim: {backend: mujoco, substeps: 1, motrix_share: 0.5}, curriculum: {facing_away_share: 0.5}}
        steps: 10000000
    promotion: {metric: official_mean, threshold: 19.9, max_fall_rate: 0.0, patience: 3, sim: motrixsim,
                screens: [{kind: face_away, episodes: 100, max_failure_rate: 0.0}]}
    budget_share: 1.0
    eval_episodes: 50
    eval_every: 100
    top_k: 1
    reeval_episodes: 500
    reeval_peak: true
    reeval_average: 5
