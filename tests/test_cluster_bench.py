"""`automl bench cluster`'s arithmetic (issue 36): a campaign's wall time split into its work run K at
a time, the start, the time between trials, the tail and the finish."""

import pytest

from starter_kit_schedule.cluster_bench import BenchRow, cases, run_case, tail_seconds

pytestmark = pytest.mark.serial  # wall-time accounting


def test_the_unexplained_time_is_the_start_the_time_between_trials_and_the_finish():
    # two slots, four trials of 100 s: slot A runs 5-105 and 107-207, slot B 6-106 and 108-200 (a
    # shorter last trial); the last ends at 207, re-evaluations take 4 s, the command exits at 213
    trials = 100 + 100 + 100 + 92
    tail = tail_seconds([105.0, 106.0, 207.0, 200.0], 2)
    assert tail == pytest.approx(7 / 2)  # slot B idle from 200 to 207, per slot
    row = BenchRow("two at a time", 2, wall_s=213.0, trial_s=trials, reeval_s=4.0, trials=4, start_s=5.0,
                   finish_s=6.0, tail_s=tail)
    assert row.ideal_s == pytest.approx(trials / 2 + 4.0)
    assert row.unexplained_s == pytest.approx(213.0 - 200.0)
    assert row.wind_down_s == pytest.approx(2.0)  # 6 s from the last end to the exit, 4 of them re-evaluating
    assert row.start_s + row.between_s + row.tail_s + row.wind_down_s == pytest.approx(row.unexplained_s)
    # between: slot A's 2 s gap, slot B's 2 s and its 1 s later start, per slot
    assert row.between_s == pytest.approx((2 + 2 + 1) / 2)
    assert row.overhead == pytest.approx(13.0 / 213.0)
    assert row.orchestration == pytest.approx((13.0 - 3.5) / 213.0)
    assert tail_seconds([10.0, 20.0, 30.0], 1) == 0.0  # one slot: never idle at the end


def test_cases_are_chosen_by_key_and_the_ray_ones_need_a_cluster():
    assert [c.parallel for c in cases("127.0.0.1:6390", ("ray-two", "serial"))] == [2, 1]
    assert [c.name for c in cases(None)] == ["one node, serial (local)"]
    assert "--parallel" in cases("h:1", ("ray-two",))[0].executor_args


def test_a_serial_case_runs_the_trials_asked_for_and_accounts_for_its_wall_time():
    serial = cases(None)[0]
    row = run_case(serial, None, steps=2048, trials=2)
    assert row.trials == 2 and row.parallel == 1
    assert 0 < row.trial_s + row.reeval_s <= row.wall_s  # one slot: its work fits inside the wall time
    assert row.start_s > 0 and row.finish_s >= 0 and row.tail_s == 0.0
