"""The campaign's decisions are pure functions: same recorded data, same decision."""

import pytest

from starter_kit_schedule.decisions import (
    checkpoint_rank_key, decide_promotion, engine_screen_failure, metric_value, pick_checkpoints, screen_failure, stage_budget, steps_at_deadline, trial_deadline,
    trained_steps, trial_score,
)


def test_stage_budget_passes_unused_time_to_later_stages():
    assert stage_budget(100.0, 0.0, [1, 1, 2], 0) == pytest.approx(25.0)
    # stage 0 used only 10 s: the 90 s left are split over stages 1 and 2 by their shares
    assert stage_budget(100.0, 10.0, [1, 1, 2], 1) == pytest.approx(30.0)
    assert stage_budget(100.0, 150.0, [1, 1], 1) == 0.0
    assert trial_deadline(100.0, 4) == pytest.approx(25.0 * 0.85)


def test_a_running_trials_steps_at_its_deadline_follow_its_rate_in_this_run():
    assert steps_at_deadline(4_000_000, 1_000_000, 600.0, 1800.0) == 10_000_000  # 5k steps/s for 20 min more
    assert steps_at_deadline(4_000_000, 1_000_000, 1900.0, 1800.0) == 4_000_000  # past it: where it is
    assert steps_at_deadline(50_000, 0, 30.0, 1800.0) is None  # the first seconds say nothing yet
    assert steps_at_deadline(1_000_000, 1_000_000, 600.0, 1800.0) is None


def test_trial_score_uses_the_final_window_and_flags_peak_then_decline():
    s = trial_score([1.0, 10.0, 4.0, 4.0])
    assert s.score == 4.0 and s.peak == 10.0 and s.peak_then_decline
    assert not trial_score([1.0, 2.0, 3.0]).peak_then_decline
    with pytest.raises(ValueError):
        trial_score([])


def test_promotion_needs_score_fall_rate_and_steps():
    args = dict(threshold=19.0, max_fall_rate=0.01, min_steps=1000, rounds_used=0, patience=2,
                budget_left_s=60.0, retrain_allowed=True)
    assert decide_promotion(19.5, 0.0, 5000, **args).action == "promote"
    falls = decide_promotion(19.5, 0.05, 5000, **args)
    assert falls.action == "continue" and "fall rate" in falls.reason
    assert decide_promotion(19.5, 0.05, 5000, **{**args, "rounds_used": 2}).action == "stop"
    assert decide_promotion(None, None, 0, **args).action == "stop"


def test_a_stage_that_may_advance_hands_its_best_on_below_the_bar_only_once_patience_is_used_up():
    args = dict(threshold=0.5, max_fall_rate=0.1, min_steps=0, patience=2, budget_left_s=60.0, retrain_allowed=True,
                on_miss="advance")
    assert decide_promotion(0.525, 0.5, 5000, rounds_used=1, **args).action == "continue"
    ended = decide_promotion(0.525, 0.5, 5000, rounds_used=2, **args)
    assert ended.action == "advance" and "fall rate 0.50 > 0.1" in ended.reason and "next stage" in ended.reason
    assert decide_promotion(0.525, 0.05, 5000, rounds_used=2, **args).action == "promote"
    assert decide_promotion(None, None, 0, rounds_used=2, **args).action == "stop"  # nothing to hand on


def test_a_failed_screen_keeps_a_champion_that_meets_the_bar_from_promotion():
    args = dict(threshold=19.0, max_fall_rate=0.01, min_steps=1000, rounds_used=0, patience=2,
                budget_left_s=60.0, retrain_allowed=True)
    why = screen_failure([("face_away", 0, 100, 0.0), ("face_away", 3, 100, 0.02)])
    assert why == "screen face_away: 3 of 100 failed > 0.02"
    assert screen_failure([("face_away", 2, 100, 0.02)]) is None  # at the limit passes
    held = decide_promotion(19.5, 0.0, 5000, **args, screened=why)
    assert held.action == "continue" and held.reason.startswith(why)
    assert decide_promotion(19.5, 0.0, 5000, **args, screened=None).action == "promote"


def test_an_engine_screen_holds_the_champion_to_the_same_bar_in_the_other_engine():
    assert engine_screen_failure("mujoco", "course_mean", 14.8, 0.175, 12.0, 0.1) == \
        "screen engine mujoco: fall rate 0.17 > 0.1"
    assert engine_screen_failure("mujoco", "course_mean", 11.0, 0.05, 12.0, 0.1) == \
        "screen engine mujoco: course_mean 11 < 12"
    assert engine_screen_failure("mujoco", "course_mean", 12.0, 0.1, 12.0, 0.1) is None  # at the bar passes


def test_metric_value_reads_official_and_course_metrics():
    m = {"official": {"mean": 19.5, "worst": 18}, "course": None, "reach_centre_rate": 0.9}
    assert metric_value(m, "official_worst") == 18.0 and metric_value(m, "reach_rate") == 0.9
    with pytest.raises(ValueError, match="known"):
        metric_value(m, "speed")


def test_checkpoints_rank_by_falls_then_reach_then_time():
    fast_but_falls = checkpoint_rank_key(0.05, 1.0, 8.0)
    safe_slow = checkpoint_rank_key(0.0, 0.97, 12.0)
    safe_faster = checkpoint_rank_key(0.0, 0.97, 11.0)
    safe_more_reach = checkpoint_rank_key(0.0, 0.99, 13.0)
    never_arrives = checkpoint_rank_key(0.0, 0.0, None)
    assert sorted([fast_but_falls, safe_slow, never_arrives, safe_faster, safe_more_reach]) == [
        safe_more_reach, safe_faster, safe_slow, never_arrives, fast_but_falls]


def test_pick_checkpoints_counts_back_from_the_newest():
    saved = [50, 100, 150, 200, 250]
    assert pick_checkpoints(saved, last=2, every=1) == [200, 250]
    assert pick_checkpoints(saved, last=10, every=2) == [50, 150, 250]
    with pytest.raises(ValueError):
        pick_checkpoints(saved, last=0, every=1)


def test_reeval_candidates_add_the_peak_only_when_asked_and_when_it_is_another_checkpoint():
    from starter_kit_schedule.decisions import reeval_candidates

    seen = [(11, 12.0), (12, 20.0), (13, 20.0), (14, 13.0)]  # (checkpoint id, intermediate score)
    assert reeval_candidates(15, seen, peak=False) == [15]
    assert reeval_candidates(15, seen, peak=True) == [15, 13]  # the latest of the tied best
    assert reeval_candidates(13, seen, peak=True) == [13]  # the final is the peak: once
    assert reeval_candidates(None, seen, peak=True) == [13]
    assert reeval_candidates(15, [], peak=True) == [15]


def test_a_distillation_into_the_teachers_own_sizes_is_a_copy():
    from starter_kit_schedule.decisions import distillation_copies_teacher

    kit = {"actor_hidden_dims": [256, 128, 64], "critic_hidden_dims": [256, 128, 64]}
    assert "already has the student's network" in distillation_copies_teacher(kit, {k: tuple(v) for k, v in kit.items()})
    wide = {"actor_hidden_dims": [512, 256, 128], "critic_hidden_dims": [512, 256, 128]}
    assert distillation_copies_teacher(kit, wide) is None  # a symmetric copy distilled back: a real leg
    assert distillation_copies_teacher(kit, {}) is None  # sizes unknown: run it


def test_plateaued_reads_the_running_mean_against_its_best():
    from starter_kit_schedule.decisions import plateaued

    rising = [0.0, 1.0, 2.0, 3.0, 4.0]
    assert not plateaued(rising, 2) and not plateaued(rising, 0)
    peaked = [1.0, 5.6, 1.7, 3.9, 4.0, 2.7]  # running means 3.3, 3.7, 2.8, 3.9, 3.3: best (3.9) one ago
    assert plateaued(peaked, 1) and not plateaued(peaked, 2)
    assert plateaued([0.27, 0.0, 0.8, 4.4, 5.6, 1.73, 3.87, 4.0, 2.67], 4)  # course-6's MotrixSim evaluations
    assert not plateaued([0.27, 0.0, 0.8, 4.4, 5.6, 1.73, 3.87, 4.0, 2.67], 5)
    assert plateaued([0.0, 0.0, 0.0], 1) and not plateaued([0.0, 0.0], 1)  # a flat line: its first is its best
    assert not plateaued([1.0, 9.0, 9.0], 1)  # the newest mean is the best


def test_a_tie_on_the_metric_goes_to_clearly_fewer_falls_then_to_more_training():
    """course-9's stairs legs all finished 0 % at the official difficulty: the leg that fell clearly least
    (85.5 % against the trial's 92 %, 200 episodes each) is the champion, not the first candidate
    evaluated; but 84.5 against 85.5 % is noise, and there the longer-trained leg goes on."""
    from starter_kit_schedule.decisions import Candidate, champion_index

    def pick(*cands):
        return champion_index([Candidate(*c) for c in cands])

    trial, leg0, leg1 = (0.0, 0.92, 200, 20_000_000), (0.0, 0.94, 200, 40_000_000), (0.0, 0.855, 200, 40_000_000)
    assert pick(trial, leg0, leg1) == 2
    leg2, leg3 = (0.0, 0.845, 200, 60_000_000), (0.0, 0.855, 200, 94_000_000)
    assert pick(trial, leg2, leg3) == 2  # within noise of the fewest falls: the most trained
    assert pick(leg3, (0.0, 0.70, 200, 1)) == 1  # 15 points fewer falls: clearly fewer
    assert pick(leg1, (0.1, 0.99, 200, 1)) == 1  # the metric first
    assert pick((0.0, 0.5, 200, 1), (0.0, 0.5, 200, 2)) == 1  # then the longer trained
    assert pick((0.0, None, 200, 5), (0.0, 0.2, 200, 1)) == 1  # no fall figure: counted as all fell
    assert pick((0.0, 0.0, 200, 1), (0.0, 0.0, 200, 1)) == 0  # a full tie: the first


def test_a_leg_lost_while_it_ran_starts_where_it_started_not_from_a_new_champion():
    """course-9's leg 4 ran 36 min from checkpoint 124; a changed champion rule then named 134, and the
    resumed leg started over from there. A lost round goes on from the start of its most-trained trial."""
    from starter_kit_schedule.decisions import round_start

    assert round_start(134, []) == 134  # a round not run yet: the champion
    assert round_start(134, [(58, 124, 17_700_000), (59, 134, 900_000)]) == 124  # the one that trained most
    assert round_start(134, [(60, 124, 0)]) == 134  # queued and lost before it ran: decided afresh


def test_a_checkpoints_training_counts_the_legs_its_lineage_records():
    assert trained_steps(1024, {"lineage": [{"env_steps": 2048}, {"env_steps": 512}]}) == 3584
    assert trained_steps(1024, {}) == trained_steps(1024, {"lineage": []}) == 1024
