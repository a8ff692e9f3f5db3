# The course curriculum judged in MotrixSim (issue 35): section 1 from scratch, each later section from
# the previous stage's champion (the stairs from scratch), trained in MuJoCo on terrain levels up to the official difficulty
# (MotrixSim steps one model for all worlds, so levels train in MuJoCo), then legs at the official
# difficulty with half the worlds in MotrixSim at the judges' timing. Every held-out evaluation,
# promotion included, runs in MotrixSim at difficulty 1.0 with the official scorer. The control law is
# the spec's (the ±1 action clip). course-1..3 fine-tuned the flat walker (raw outputs, no clip) and
# lost it: course-1 (noise 0.3, LR 3e-4, entropy 0.002, levels moved at 80 % / 40 % route progress)
# within 3.6 M steps (its std grew, falls rose to 50 %, every world sank to level 0); course-2 more
# gently, levels moved at 50 % / 20 %; course-3 with the walker re-based on section 1's normaliser
# statistics and the field's edges eased. Section 1 now trains from scratch (course-4..6).
# Minimums to resolve the issue: section 1 ≥ 12 / 20, stairs ≥ 50 % finished, section 2 ≥ 20 / 60,
# section 3 ≥ 10 / 25, long course ≥ 35 / 105; falls ≤ 10 %.
name: course
seed: 11
trial_timeout_s: 900
ppo: {actor_hidden_dims: [256, 128, 64], critic_hidden_dims: [256, 128, 64], num_learning_epochs: 5,
      num_mini_batches: 4, entropy_coef: 0.0, desired_kl: 0.01, min_noise_std: 0.05}
stages:
  - name: section1
    env_id: vbot_navigation_section01
    difficulty: 1.0
    reward: course_s1_v2
    # from scratch (course-4): three fine-tunes of the flat walker (course-1..3) lost it, even on the
    # flat level (course-3: 70 % falls at difficulty 0 after 12 M steps, MuJoCo; its adaptive LR sat on
    # its 1e-5 floor, every update past the KL bound); a policy that learns walking on the levels from
    # level 0 up knows the course's height scan (the back wall behind the start reads +1 m) from the
    # start. The spec's control law (action clip), one long trial that spans sessions (`automl resume`
    # goes on from its last checkpoint). course-4's entropy bonus (0.005) grew the action std 0.88 -> 1.35
    # over 20 M steps while the reward sat at ~40 (alive): course-5 has none (the plan's 0.0). course-5
    # learned to stand facing its target (course_s1_v1 paid an early gait less than its penalties cost):
    # course-6 trains with course_s1_v2, the flat walkers' from-scratch strengths.
    train_overrides:
      terrain: {levels: {count: 10, min_difficulty: 0.0, start_max_level: 1, promote_progress: 0.5, demote_progress: 0.2}}
    search:
      learning_rate: {kind: fixed, value: 1.0e-3}
    steps_per_trial: 200000000
    # the judges' score stopped following MuJoCo's training: course-6's MotrixSim evaluations rose to
    # ~4-5 / 20 by 50 M steps and stayed there to 100 M while MuJoCo's went on (13.6 at 80 M): the trial
    # ends once four evaluations in a row have not beaten its best running mean, and the MotrixSim leg goes on
    plateau_patience: 4
    num_envs: 1024
    trials: 1
    # MotrixSim trains 1024 worlds at ~12k steps/s here (course-6's first leg), so the judges' engine
    # gets 110 M steps over six legs; in course-6 the first two (30 M) took the 100-episode MotrixSim score
    # from 4.3 to 8.18 / 20 and its falls from 64 % to 50 %
    legs:
      - train_overrides: {sim: {backend: motrixsim, substeps: 1}, terrain: {levels: null}}
        steps: 10000000
      - train_overrides: {sim: {backend: motrixsim, substeps: 1}, terrain: {levels: null}}
        steps: 20000000
      # its falls are what zero the judges' score (a fall voids the run): course_s1_v3 charges one -50, not -20
      - train_overrides: {sim: {backend: motrixsim, substeps: 1}, terrain: {levels: null}}
        reward: course_s1_v3
        steps: 20000000
      # 30 M MotrixSim steps cost the MuJoCo score (13.56 -> 7.14 / 20, falls 23 -> 59 %, 44 on the ramp):
      # then half the worlds in each engine, so that the policy is judged well in both
      - train_overrides: {sim: {backend: mujoco, substeps: 1, motrix_share: 0.5}, terrain: {levels: null}}
        reward: course_s1_v3
        steps: 20000000
      - train_overrides: {sim: {backend: mujoco, substeps: 1, motrix_share: 0.5}, terrain: {levels: null}}
        reward: course_s1_v3
        steps: 20000000
      - train_overrides: {sim: {backend: mujoco, substeps: 1, motrix_share: 0.5}, terrain: {levels: null}}
        reward: course_s1_v3
        steps: 20000000
      # legs 3-4 (mixed) took MotrixSim 9.58 -> 10.76 / 20 and its falls 41 -> 28 % (MuJoCo 12.12, 29 %):
      # the mixed legs go on (leg 5: 10.1 / 32 %, a plateau). Leg 6 resets the action std (0.12) to 0.2.
      - train_overrides: {sim: {backend: mujoco, substeps: 1, motrix_share: 0.5}, terrain: {levels: null}}
        reward: course_s1_v3
        steps: 20000000
        noise_std: 0.2
      # every leg so far trained at a fixed 1e-5 (the stage's warm-start rule is fixed; the LR its
      # champion was saved at), 1 % of the trial's 1e-3, and their training curves stayed flat (falls
      # ~30 %, route finished ~35 % over leg 4): legs 7-9 restart at 1e-4 on the KL-bounded schedule
      - train_overrides: {sim: {backend: mujoco, substeps: 1, motrix_share: 0.5}, terrain: {levels: null}}
        reward: course_s1_v3
        steps: 20000000
        learning_rate: 1.0e-4
        schedule: adaptive
      # leg 6's std reset took MotrixSim 10.76 -> 13.2 / 20 and falls 28 -> 18 % (100 episodes); leg 7's
      # LR settled at ~5e-5 (adaptive) while its std fell 0.156 -> 0.141: legs 8-11 take both levers
      - train_overrides: {sim: {backend: mujoco, substeps: 1, motrix_share: 0.5}, terrain: {levels: null}}
        reward: course_s1_v3
        steps: 20000000
        learning_rate: 1.0e-4
        schedule: adaptive
        noise_std: 0.2
      - train_overrides: {sim: {backend: mujoco, substeps: 1, motrix_share: 0.5}, terrain: {levels: null}}
        reward: course_s1_v3
        steps: 20000000
        learning_rate: 1.0e-4
        schedule: adaptive
        noise_std: 0.2
      - train_overrides: {sim: {backend: mujoco, substeps: 1, motrix_share: 0.5}, terrain: {levels: null}}
        reward: course_s1_v3
        steps: 20000000
        learning_rate: 1.0e-4
        schedule: adaptive
        noise_std: 0.2
      - train_overrides: {sim: {backend: mujoco, substeps: 1, motrix_share: 0.5}, terrain: {levels: null}}
        reward: course_s1_v3
        steps: 20000000
        learning_rate: 1.0e-4
        schedule: adaptive
        noise_std: 0.2
    promotion: {metric: course_mean, threshold: 12.0, max_fall_rate: 0.1, patience: 12, sim: motrixsim,
                screens: [{kind: engine, sim: mujoco, episodes: 200}]}
    budget_share: 0.2
    eval_episodes: 30
    eval_every: 400
    prune: false
    top_k: 1
    # the issue's minimums count 200 episodes: course-6 promoted on 100 (7 % falls), 200 gave 12 %
    reeval_episodes: 200
    reeval_peak: true
  # course-6's champion (pretrained/course_section1.pt) on 200 episodes: MotrixSim 14.72 / 20, 12 % falls (16
  # of 24 on the bump field); MuJoCo 14.80, 17.5 % falls (26 of 35 rolling down the ramp between the
  # packets); it never celebrates (2 points unsought). The polish goes on from it with legs 8-9's levers
  # (LR restarted at 1e-4 on the KL-bounded schedule, std reset to 0.2), more MuJoCo worlds (60 %: its
  # falls are the higher) and course_s1_v4 (the turn on the platform paid above standing there); promoted
  # only when the bar holds in both engines (the MuJoCo screen, 2 x 5 ms).
  - name: section1_polish
    env_id: vbot_navigation_section01
    difficulty: 1.0
    reward: course_s1_v4
    initial_checkpoint: starter_kit_schedule/pretrained/course_section1.pt
    warm_start: {lr_multiplier: 1.0, schedule: adaptive}
    steps_per_trial: 10000000
    num_envs: 1024
    trials: 0
    legs:
      - train_overrides: {sim: {backend: mujoco, substeps: 1, motrix_share: 0.4}}
        steps: 10000000
        learning_rate: 1.0e-4
        schedule: adaptive
        noise_std: 0.2
      # course-7's leg 0 gained nothing (MotrixSim 14.58 against the champion's 15.08 on the stage's 200
      # episodes; bump-field falls 20 against 19) and no dog turned on the platform: legs 1-2 go back to
      # half the worlds in each engine and start a quarter of their episodes on the platform, route done
      # (curriculum.finish_spawn_share), where the paid turn can be tried often
      - train_overrides: {sim: {backend: mujoco, substeps: 1, motrix_share: 0.5}, curriculum: {finish_spawn_share: 0.25}}
        steps: 10000000
        learning_rate: 1.0e-4
        schedule: adaptive
        noise_std: 0.2
      - train_overrides: {sim: {backend: mujoco, substeps: 1, motrix_share: 0.5}, curriculum: {finish_spawn_share: 0.25}}
        steps: 10000000
        learning_rate: 1.0e-4
        schedule: adaptive
        noise_std: 0.2
    promotion: {metric: course_mean, threshold: 12.0, max_fall_rate: 0.1, patience: 3, sim: motrixsim,
                screens: [{kind: engine, sim: mujoco, episodes: 200}]}
    budget_share: 0.2
    eval_episodes: 30
    eval_every: 100
    top_k: 1
    reeval_episodes: 200
    reeval_peak: true
# The stairs learn from scratch (course-10, below); the stages after them warm-start from the previous
# champion. From the stairs on they clip at ±2 instead of the spec's ±1: under ±1 every joint target stays within
# ±0.25 rad of the default pose, where a foot's height below the base spans only 10.1 cm (MuJoCo forward
# kinematics of the robot; 21.5 cm at ±2), and course-8's stairs plateaued at ~5 cm rises. The organisers'
# kit does not clip at all (README, control law); an export carries the ±2 clip, so the policy means the
# same in the kit. The section-1 champion's raw actions already pass ±1 in 74 % of its outputs on the
# stairs (p95 4.2), so the warm start keeps its pattern at twice the stride and relearns it. Their
# legs train half the worlds in each engine (section 1's legs 3-4 improved in both; its MotrixSim-only
# legs lowered the MuJoCo score), on 1024 worlds (course-10 measured a median 5.7-8.3k training steps/s per stairs leg here, Perf/total_fps; section 2 ~4.3k).
# Their rewards keep section 1's scale (course_stairs_v1..v7, course_s2_river_v1..v2, course_s3_v3..v5, course_long_v3..v4: progress 10, approach 8,
# a fall -50, -150 from course_stairs_v5 on, the celebration paid): the course_*_v1 variants paid a quarter of it, so a warm-started critic
# would start 4x off and a fall would cost little. Each champion must also hold in MuJoCo (the engine screen).
  - name: stairs
    env_id: vbot_navigation_stairs
    difficulty: 1.0
    # the right-hand flights (10 x 0.10 m up and down, against the left's 0.15 m; the route section 2's
    # riverbed takes), straight up the middle of the right half (x in [-1, 5])
    env_overrides:
      control: {action_clip: 2.0}
      task:
        waypoints: [{name: right_stairs, x: 2.0, y: 12.2}, {name: right_landing, x: 2.0, y: 14.9},
                    {name: deck, x: 2.0, y: 18.0}, {name: far_right_landing, x: 2.0, y: 21.0},
                    {name: stairs_bottom, x: 2.0, y: 23.7}, {name: finish_bingwu, x: 0.0, y: 24.33}]
    # From scratch (course-10), as section 1 learned (course-6). course-8 and course-9 warm-started section 1's
    # champion (trained at the ±1 clip) under the stairs' ±2: its raw actions lay past the clip on 8 of 12
    # joints (noise there explores nothing), the dogs sagged at the first riser (the belly on the 10 cm step in
    # 28 of 40 falls at difficulty 1.0), and 130 M steps over six legs took the worlds to level 6.3 of 9 with 0 %
    # finished at 1.0. A policy that learns at the ±2 clip with the excess charged (course_stairs_v4) from the
    # flat level up has nothing to unlearn. 20 s episodes (a world moves one level an episode), demoted below
    # the middle of the flight (0.33; course-9's legs 2-5).
    reward: course_stairs_v4
    warm_start: null
    train_overrides:
      termination: {episode_seconds: 20.0}
      terrain: {levels: {count: 10, min_difficulty: 0.0, start_max_level: 1, promote_progress: 0.5, demote_progress: 0.33}}
    search:
      learning_rate: {kind: fixed, value: 1.0e-3}
    # one long trial that spans sessions (`automl resume`; `automl archive` after each so that no machine
    # change loses it): course-6's section 1 needed ~80 M steps to reach level 7.7 of 9 from scratch
    steps_per_trial: 150000000
    num_envs: 1024
    trials: 1
    # course-10's evaluations at iteration 1050 and 1200 (15 MotrixSim episodes each, 40 s as the judges run
    # them) finished 5 and 7 of 15; 4 of the 12 falls at 1200 came on the platform at the finish, where a dog
    # trained on 20 s episodes had never stood for long: the legs train the judges' 40 s
    # Leg 0's first 6 M steps sent the top level's worlds away as fast as they came (top-level share 0.19 -> 0.12):
    # a world that fell past half the route (the far flight, the finish platform) counted as promoted, and past the
    # top that means a random level. Since 8a0dc34 a fallen run moves no world up (`promote_after_fall`, off).
    legs:
      # on the levels from where the trial ended, then both engines at the official difficulty
      - train_overrides: {termination: {episode_seconds: 40.0}}
        steps: 40000000
        keep_levels: true
        # its 30-episode MotrixSim evaluations at 150, 300, 450: finished 40 %, 23 %, 6.7 %, falls 77-93 %: the
        # finish-platform falls went (8 -> 1) but the flights' came (up 15, down 10 at 450): 40 s episodes
        # filled half the batch with noisy standing. Ended at 12 M steps (~iteration 490)
        stop_steps: 12000000
      # the judges' 40 s, but an episode ends 8 s after its route is done: the stop and settle on the finish
      # platform train without the standing crowding out the flights; and a fall costs 150, not 50 (the trial
      # fell in 73.5 % of its MotrixSim episodes, half its training episodes: a fall cost under a fifth of
      # what a finished route pays)
      - reward: course_stairs_v5
        train_overrides: {termination: {episode_seconds: 40.0, finish_hold_seconds: 8.0}}
        steps: 24000000
        keep_levels: true
      # leg 1 took the worlds from mean level 5.4 to 7.0 of 9 (top-level share 0.12 -> 0.26) in its first 14.5 M
      # steps, the fastest climb of the stage. Re-evaluated on 200 MotrixSim episodes its iteration 750 finished
      # 64.5 % (the stage's best; its final, 977, 47.5 %), and 64 of its 66 % falls came on the finish platform
      # after the route was done (leg 0's 40 s had taken those to 1 of 30): the stand past 8 s is not trained.
      # The next leg goes on from the stage's best (not from_previous_leg: leg 1's end is worse) on its levels,
      # holding 20 s after the finish (a dog that finishes at ~15 s stands ~25 s in the judges' 40 s)
      - reward: course_stairs_v5
        train_overrides: {termination: {episode_seconds: 40.0, finish_hold_seconds: 20.0}}
        steps: 40000000
        keep_levels: true
        # its 30-episode MotrixSim evaluations at 150, 300, 450: finished 63 %, 47 %, 43 %; the finish platform's
        # falls went (6 -> 2 of 30) and the near flight's came (5 -> 13, 10), the mean level fell 6.9 -> 6.4: as in
        # leg 0, long stands in the batch cost the climb. Ended at 12 M steps
        stop_steps: 12000000
      - reward: course_stairs_v5
        train_overrides: {sim: {backend: mujoco, substeps: 1, motrix_share: 0.5}, terrain: {levels: null},
                          termination: {episode_seconds: 40.0, finish_hold_seconds: 20.0}}
        steps: 10000000
      # A MotrixSim probe of leg 2's iteration 150 (40 worlds, eval seed 0): its dogs stand on the finish platform by
      # trotting in place, crouched (base 0.19-0.21 m, 1-3 feet down, roll rate +-3-4 rad/s), and MotrixSim tips that
      # over 5-15 s after arrival; and until the route fix (the route was done on reaching the bottom of the down flight)
      # the finish bonus and the hold's clock started 2.1 m early. course_stairs_v6 charges the trot-stand (the
      # walker's stand terms); a quarter of the worlds start on the finish platform with the route done, so the stand
      # trains in both engines beside the climb
      - reward: course_stairs_v6
        train_overrides: {sim: {backend: mujoco, substeps: 1, motrix_share: 0.5}, terrain: {levels: null},
                          termination: {episode_seconds: 40.0, finish_hold_seconds: 20.0},
                          curriculum: {finish_spawn_share: 0.25}}
        steps: 15000000
        # its 30-episode MotrixSim evaluations at 150 and 300: finished 53 % and 50 %, falls 43 % and 57 % (the finish
        # platform 3 and 7 of 30, the down flight 7 and 7): no better than the mixed leg 3 (final 39 % / 58 % on 200).
        # Ended at its iteration 450 (11.1 M steps)
        stop_steps: 11100000
      # MotrixSim traces of the stage's best (eval seed 0): the commonest fall, up the near flight, is a stall on the
      # first riser with the hips at the action clip, on one hind foot, rolling over; the down flight's are nose-dives
      # at 1.6-2.1 m/s. course_stairs_v7 asks 1.0 m/s of the approach and charges the hips' splay; back on the levels
      # (leg 1, the fastest climb of the stage, trained there), with leg 4's finish spawns and finish hold
      - reward: course_stairs_v7
        train_overrides: {termination: {episode_seconds: 40.0, finish_hold_seconds: 20.0},
                          curriculum: {finish_spawn_share: 0.25}}
        steps: 24000000
        keep_levels: true
        # its 30-episode MotrixSim evaluations at 150 and 300: finished 40 % and 37 %, falls 60 % and 67 %, and the worlds'
        # mean level fell 6.86 -> 6.58: the slower approach and the hips' charge cost the climb. Ended at 7.4 M steps
        stop_steps: 7400000
      # leg 4's recipe (course_stairs_v6, finish spawns, the 20 s hold), which halved the platform's falls, on the levels
      - reward: course_stairs_v6
        train_overrides: {termination: {episode_seconds: 40.0, finish_hold_seconds: 20.0},
                          curriculum: {finish_spawn_share: 0.25}}
        steps: 24000000
        keep_levels: true
        # its 30-episode MotrixSim evaluation at 150: finished 43 %, falls 53 %. Every leg since leg 1 ended at 47-51 %
        # finished and 47-50 % falls on 200 episodes (the changes moved the falls along the course): ended at 4.3 M
        # steps, and the stage hands its best on below its falls bar (on_miss: advance), so that section 2, 3 and
        # the long course (85 of the 125 points) train from it instead of waiting on the stairs' falls
        stop_steps: 4300000
    promotion: {metric: finish_rate, threshold: 0.5, max_fall_rate: 0.1, patience: 7, sim: motrixsim,
                screens: [{kind: engine, sim: mujoco, episodes: 200}], on_miss: advance}
    budget_share: 0.4
    # no plateau rule at the start: a policy learning from nothing finishes 0 % at difficulty 1.0 for tens of
    # millions of steps (course-6's section 1 scored 0-0.8 / 20 in MotrixSim over its first 30 M), and "not
    # better than 0" would end it there. Amended once course-10's finishes began (iteration 1050): 30
    # intermediate episodes (from 15) to tell checkpoints apart, and the trial ends once eight evaluations in
    # a row (~30 M steps) have not beaten its best running mean
    eval_episodes: 60
    eval_every: 150
    plateau_patience: 8
    # course-10's iteration 1500 in MuJoCo (30 episodes on its own route): 47 % finished, 80 % fell, 8 of the 24
    # falls on the platform within a second of finishing (braking from a run into the stand, which 20 s
    # episodes at the top levels leave no time to learn): the trial ends at 40 M steps and its first leg
    # goes on on the levels with the judges' 40 s
    trial_stop_steps: 40000000
    top_k: 1
    reeval_episodes: 200
    reeval_peak: true
  - name: section2
    env_id: vbot_navigation_section02
    difficulty: 1.0
    # the stairs champion's route: the right-hand flights, then across the riverbed between its stones
    # (the gaps at y 15.84 and 19.72 lie at x 0.86-3.0; stone 3 at (2.0, 17.83) is passed on its right):
    # waves and stairs 10, right stairs then riverbed 5, riverbed crossed 5, descent 5, celebration 5
    # course_stairs_v6's terms (a fall -150, the stand on the finish platform charged) with this route's zones:
    # the stairs' best trained under v5-v7, and v1's -50 would pay the trot-stand MotrixSim tips over
    reward: course_s2_river_v2
    env_overrides:
      control: {action_clip: 2.0}  # the stairs champion's control law
      task:
        waypoints: [{name: waves, x: 2.0, y: 10.3}, {name: right_stairs, x: 2.0, y: 12.2},
                    {name: right_landing, x: 2.0, y: 14.45}, {name: near_stone_gap, x: 1.93, y: 15.84},
                    {name: riverbed_bottom, x: 3.3, y: 17.83}, {name: far_stone_gap, x: 1.93, y: 19.72},
                    {name: far_right_landing, x: 2.0, y: 21.2}, {name: stairs_bottom, x: 2.0, y: 23.7},
                    {name: finish_bingwu, x: 0.0, y: 24.33}]
    # the stairs' recipe from its legs 4-6: an episode ends 20 s after the route is done, and a quarter of the
    # worlds start on the finish platform with the route done (the stand trains beside the course)
    train_overrides:
      terrain: {levels: {count: 10, min_difficulty: 0.0, start_max_level: 4, promote_progress: 0.5, demote_progress: 0.2}}
      termination: {episode_seconds: 40.0, finish_hold_seconds: 20.0}
      curriculum: {finish_spawn_share: 0.25}
    warm_start: {lr_multiplier: 1.0, schedule: adaptive, noise_std: 0.15, critic_warmup_iterations: 30}
    search:
      learning_rate: {kind: fixed, value: 1.0e-4}
    steps_per_trial: 20000000
    num_envs: 1024
    trials: 1
    # course-10's trial: a world moves one level an episode, and its episodes ran ~29 s (the route, then the 20 s
    # hold; the finish spawns' 20 s), so by 4.4 M steps its worlds' mean level had moved 2.04 -> 2.27 (of 9) and 20 M
    # steps give each world ~7 moves. The trial ends at 5 M steps and leg 0 goes on on the levels with the stairs'
    # fastest climb's setting (its leg 1: an episode ends 8 s after the route is done, no finish spawns); then both
    # engines at the official difficulty
    trial_stop_steps: 5000000
    legs:
      - train_overrides: {termination: {episode_seconds: 40.0, finish_hold_seconds: 8.0},
                          curriculum: {finish_spawn_share: 0.0}}
        steps: 20000000
        keep_levels: true
        # leg 0 took the worlds' mean level 2.33 -> 7.37 of 9 by 16.8 M steps (top-level share 0.14, still rising;
        # the trial's setting had moved it 2.04 -> 2.27 in 4.4 M): leg 1 goes on on the levels as leg 0 did
      - train_overrides: {termination: {episode_seconds: 40.0, finish_hold_seconds: 8.0},
                          curriculum: {finish_spawn_share: 0.0}}
        steps: 20000000
        keep_levels: true
        # over its first 8 M steps the mean level sat at 7.6-7.9 (top-level share 0.31 -> 0.49), the action std at
        # 0.11 and the KL-bounded LR at 1-5e-5 (its floor 1e-5 half the time): the 15-episode MotrixSim evaluations
        # at 150 and 300 scored 3.67 and 4.0 / 60. Ended at its iteration 450 (11.1 M steps)
        stop_steps: 11100000
      # section 1's levers (its legs 6-11: MotrixSim 10.76 -> 13.2 / 20, falls 28 -> 18 %): the std reset to 0.2 and the
      # LR restarted at 1e-4 on the KL-bounded schedule, so that the updates are not held at the floor by a 0.11 std
      - train_overrides: {sim: {backend: mujoco, substeps: 1, motrix_share: 0.5}, terrain: {levels: null},
                          termination: {episode_seconds: 40.0, finish_hold_seconds: 20.0},
                          curriculum: {finish_spawn_share: 0.25}}
        steps: 10000000
        learning_rate: 1.0e-4
        schedule: adaptive
        noise_std: 0.2
        # its 15-episode MotrixSim evaluations at 150 and 300: 3.67 and 10.33 / 60 (falls 73 %, 47 %), the stage's
        # best intermediate score (leg 1's 6.2 / 60 on 200 episodes had been the best): a second such leg follows.
        # Re-evaluated (200 MotrixSim episodes): its final (407) 9.73 / 60, 51.5 % falls, its 300 7.35 / 58 %, against
        # leg 1's 6.2 / 62 %; the start-platform falls 12 -> 1. The lever works: legs 3-5 go on with it. Leg 3 (from leg 2's
        # final): its 15-episode MotrixSim evaluations 7.67 and 11.67 / 60, but re-evaluated 7.25 (300) and 6.9 (final, 59 % falls)
      - train_overrides: {sim: {backend: mujoco, substeps: 1, motrix_share: 0.5}, terrain: {levels: null},
                          termination: {episode_seconds: 40.0, finish_hold_seconds: 20.0},
                          curriculum: {finish_spawn_share: 0.25}}
        steps: 10000000
        learning_rate: 1.0e-4
        schedule: adaptive
        noise_std: 0.2
      - train_overrides: {sim: {backend: mujoco, substeps: 1, motrix_share: 0.5}, terrain: {levels: null},
                          termination: {episode_seconds: 40.0, finish_hold_seconds: 20.0},
                          curriculum: {finish_spawn_share: 0.25}}
        steps: 10000000
        learning_rate: 1.0e-4
        schedule: adaptive
        noise_std: 0.2
      - train_overrides: {sim: {backend: mujoco, substeps: 1, motrix_share: 0.5}, terrain: {levels: null},
                          termination: {episode_seconds: 40.0, finish_hold_seconds: 20.0},
                          curriculum: {finish_spawn_share: 0.25}}
        steps: 10000000
        learning_rate: 1.0e-4
        schedule: adaptive
        noise_std: 0.2
    promotion: {metric: course_mean, threshold: 20.0, max_fall_rate: 0.1, patience: 6, sim: motrixsim,
                screens: [{kind: engine, sim: mujoco, episodes: 200}], on_miss: advance}
    budget_share: 0.2
    eval_episodes: 30
    eval_every: 150
    top_k: 1
    reeval_episodes: 200
    reeval_peak: true
    # the 15-episode intermediate scores pick the peak poorly (leg 3: 11.67 at 300, 7.25 on 200, all MotrixSim) and one
    # recipe's checkpoints land 6.9-9.7 apart: each leg's average of its last three checkpoints is a candidate too
    # (judge-flat-12's average of five scored 19.02 / 20 against its final's 17.16, MotrixSim, 500 episodes)
    reeval_average: 3
  - name: section3
    env_id: vbot_navigation_section03
    difficulty: 1.0
    # course_s2_river_v2's terms (what its starting checkpoint trained under) with section 3's zones, and no celebration
    # terms (course_s3_v4 paid the turn): under the ±2 clip a turn in place on the finish platform tipped 24 of 35
    # finishers (course-9's stairs), and the 10 / 25 minimum needs the ball zone and the terrain without a fall
    reward: course_s3_v5
    env_overrides: {control: {action_clip: 2.0}}  # the stairs champion's control law
    # section 2's fastest climb (its leg 0: mean level 2.33 -> 7.37 of 9 in 16.8 M steps, where its trial's 20 s hold
    # and finish spawns moved it 2.04 -> 2.27 in 4.4 M): an episode ends 8 s after the route is done (time for the
    # 6 s celebration turn), no finish spawns, on the levels; then the levels again; then both engines at the official
    # difficulty with the judges' stand (20 s hold, a quarter of the worlds on the finish platform) and section 1's
    # levers (std 0.2, LR 1e-4 KL-bounded)
    train_overrides:
      terrain: {levels: {count: 10, min_difficulty: 0.0, start_max_level: 4, promote_progress: 0.5, demote_progress: 0.2}}
      termination: {episode_seconds: 40.0, finish_hold_seconds: 8.0}
    warm_start: {lr_multiplier: 1.0, schedule: adaptive, noise_std: 0.15, critic_warmup_iterations: 30}
    search:
      learning_rate: {kind: fixed, value: 1.0e-4}
    steps_per_trial: 20000000
    num_envs: 1024
    trials: 1
    legs:
      - train_overrides: {termination: {episode_seconds: 40.0, finish_hold_seconds: 8.0}}
        steps: 15000000
        keep_levels: true
      - train_overrides: {sim: {backend: mujoco, substeps: 1, motrix_share: 0.5}, terrain: {levels: null},
                          termination: {episode_seconds: 40.0, finish_hold_seconds: 20.0},
                          curriculum: {finish_spawn_share: 0.25}}
        steps: 10000000
        learning_rate: 1.0e-4
        schedule: adaptive
        noise_std: 0.2
      - train_overrides: {sim: {backend: mujoco, substeps: 1, motrix_share: 0.5}, terrain: {levels: null},
                          termination: {episode_seconds: 40.0, finish_hold_seconds: 20.0},
                          curriculum: {finish_spawn_share: 0.25}}
        steps: 10000000
        learning_rate: 1.0e-4
        schedule: adaptive
        noise_std: 0.2
    promotion: {metric: course_mean, threshold: 10.0, max_fall_rate: 0.1, patience: 3, sim: motrixsim,
                screens: [{kind: engine, sim: mujoco, episodes: 200}], on_miss: advance}
    budget_share: 0.2
    eval_episodes: 30
    eval_every: 150
    top_k: 1
    reeval_episodes: 200
    reeval_peak: true
  - name: long
    env_id: vbot_navigation_long_course
    difficulty: 1.0
    reward: course_long_v4  # v3 with section 2's fall cost (-150) and the clip's excess charged
    env_overrides:
      control: {action_clip: 2.0}  # the stairs champion's control law
      task:  # section 1's route, section 2's stage's (right-hand stairs, riverbed), section 3's
        waypoints: [{name: smiley_1, x: -3.0, y: 0.0, radius: 0.8}, {name: smiley_2, x: 0.0, y: 0.0, radius: 0.8},
                    {name: smiley_3, x: 3.0, y: 0.0, radius: 0.8}, {name: packet_3, x: 3.0, y: 4.35, radius: 0.4},
                    {name: packet_2, x: 0.0, y: 4.35, radius: 0.4}, {name: packet_1, x: -3.0, y: 4.35, radius: 0.4},
                    {name: finish_2026, x: 0.0, y: 7.83},
                    {name: waves, x: 2.0, y: 10.3}, {name: right_stairs, x: 2.0, y: 12.2},
                    {name: right_landing, x: 2.0, y: 14.45}, {name: near_stone_gap, x: 1.93, y: 15.84},
                    {name: riverbed_bottom, x: 3.3, y: 17.83}, {name: far_stone_gap, x: 1.93, y: 19.72},
                    {name: far_right_landing, x: 2.0, y: 21.2}, {name: stairs_bottom, x: 2.0, y: 23.7},
                    {name: finish_bingwu, x: 0.0, y: 24.33},
                    {name: ball_zone, x: 0.0, y: 26.33}, {name: ramp_top, x: 0.0, y: 27.95},
                    {name: rough_middle, x: 0.0, y: 29.3}, {name: finish_zhongguojie, x: 1.5, y: 32.5}]
    train_overrides:
      terrain: {levels: {count: 10, min_difficulty: 0.0, start_max_level: 4, promote_progress: 0.5, demote_progress: 0.2}}
    warm_start: {lr_multiplier: 1.0, schedule: adaptive, noise_std: 0.15, critic_warmup_iterations: 30}
    search:
      learning_rate: {kind: fixed, value: 1.0e-4}
    steps_per_trial: 20000000
    num_envs: 1024
    trials: 1
    legs:
      - train_overrides: {sim: {backend: mujoco, substeps: 1, motrix_share: 0.5}, terrain: {levels: null}}
        steps: 10000000
      - train_overrides: {sim: {backend: mujoco, substeps: 1, motrix_share: 0.5}, terrain: {levels: null}}
        steps: 10000000
    promotion: {metric: course_mean, threshold: 35.0, max_fall_rate: 0.1, patience: 2, sim: motrixsim,
                screens: [{kind: engine, sim: mujoco, episodes: 200}]}
    budget_share: 0.2
    eval_episodes: 30
    eval_every: 150
    top_k: 1
    reeval_episodes: 200
    reeval_peak: true
