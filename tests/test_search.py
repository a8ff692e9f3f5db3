"""The search is rebuilt from the campaign database alone: what is still queued, and a pruner and
sampler that know the finished trials (issue 34: one record of trials, Optuna's public API only)."""

from types import SimpleNamespace as NS

import pytest

from starter_kit_schedule import search
from starter_kit_schedule.history import Past, queued_params
from starter_kit_schedule.plan import Param
from starter_kit_schedule.states import TrialKind, TrialStatus

SPACE = {"learning_rate": Param(kind="float", low=1e-4, high=1e-3, log=True),
         "num_mini_batches": Param(kind="fixed", value=4)}


def stage_with(*trials, seeds=()):
    plan_stage = NS(search=SPACE, seed_params=tuple(seeds))
    stage = NS(index=0, campaign=NS(stages=[]), trials=[
        NS(id=i + 1, kind=kind, params=params, optuna_number=i) for i, (kind, params) in enumerate(trials)])
    return stage, plan_stage


def test_the_queue_is_the_seeds_and_the_lost_trials_less_what_ran_since():
    a, b, c = ({"learning_rate": v} for v in (1e-4, 2e-4, 3e-4))
    stage, cfg = stage_with(seeds=[a, b])
    assert queued_params(None, stage, cfg) == [a, b]
    stage, cfg = stage_with((TrialKind.SEARCH, a), seeds=[a, b])
    assert queued_params(None, stage, cfg) == [b]
    # the seed a ran and was lost: queued once again, not twice
    stage, cfg = stage_with((TrialKind.LOST, a), (TrialKind.SEARCH, b), seeds=[a, b])
    assert queued_params(None, stage, cfg) == [a]
    stage, cfg = stage_with((TrialKind.LOST, a), (TrialKind.SEARCH, b), (TrialKind.SEARCH, a), seeds=[a, b])
    assert queued_params(None, stage, cfg) == []
    # a sampled trial lost twice: queued once, after the second loss
    stage, cfg = stage_with((TrialKind.LOST, c), (TrialKind.LOST, c))
    assert queued_params(None, stage, cfg) == [c]
    # retrains (no Optuna number) never queue anything
    stage, cfg = stage_with((TrialKind.LOST, c))
    stage.trials[0].optuna_number = None
    assert queued_params(None, stage, cfg) == []


def test_a_rebuilt_search_prunes_against_the_recorded_curves_and_asks_the_queue_first():
    history = [Past({"learning_rate": 10 ** (-4 + k / 3), "num_mini_batches": 4}, TrialStatus.COMPLETED, 1.0,
                    {10: 1.0, 20: 1.0, 30: 1.0}) for k in range(3)]
    history.append(Past({"learning_rate": 5e-4, "num_mini_batches": 4}, TrialStatus.FAILED, None))
    s = search.StageSearch(SPACE, seed=0, trials=8, warmup_steps=5, history=history,
                           queued=[{"learning_rate": 4.2e-4}])
    assert len(s.study.trials) == 5  # four recorded + the one queued (waiting)
    number, params = s.ask()
    assert params == {"learning_rate": 4.2e-4, "num_mini_batches": 4}
    pruned = [s.report(number, step, value) for step, value in ((10, 0.3), (20, 0.2), (30, 0.1))]
    assert pruned == [False, False, True]  # declining, below every recorded curve: stopped (patience 1)
    s.tell(number, TrialStatus.PRUNED)
    other, params = s.ask()
    assert other != number and 1e-4 <= params["learning_rate"] <= 1e-3
    assert not s.report(other, 10, 2.0)  # above the median: goes on
    s.tell(other, TrialStatus.COMPLETED, float("nan"))  # a NaN is never a result
    assert s.study.trials[other].state.name == "FAIL"


def test_a_stage_without_pruning_lets_the_same_declining_curve_run_to_its_end():
    history = [Past({"learning_rate": 10 ** (-4 + k / 3), "num_mini_batches": 4}, TrialStatus.COMPLETED, 1.0,
                    {10: 1.0, 20: 1.0, 30: 1.0}) for k in range(3)]
    s = search.StageSearch(SPACE, seed=0, trials=8, warmup_steps=5, history=history, queued=[], prune=False)
    number, _ = s.ask()
    assert [s.report(number, step, value) for step, value in ((10, 0.3), (20, 0.2), (30, 0.1))] == [False] * 3
    assert s.report(number, 40, float("nan"))  # a NaN still stops a trial


def test_importances_and_figures_need_two_complete_trials_of_a_searched_parameter():
    one = [Past({"learning_rate": 2e-4}, TrialStatus.COMPLETED, 0.5)]
    assert search.param_importances(SPACE, one) is None and search.study_figures(SPACE, one) == {}
    three = one + [Past({"learning_rate": v}, TrialStatus.COMPLETED, v * 1e3) for v in (4e-4, 8e-4)]
    assert search.param_importances(SPACE, three) == pytest.approx({"learning_rate": 1.0})
    assert set(search.study_figures(SPACE, three)) >= {"history"}


def test_the_previous_champions_parameters_seed_the_search_inside_its_ranges(monkeypatch):
    """quick's waves stage searched 5e-5 … 3e-4 and its first trial ran at 1e-5, the flat champion's
    saved LR: a seed outside a range is moved to its edge, a choice the stage does not offer dropped."""
    from starter_kit_schedule import history

    champion = NS(trial=NS(params={"learning_rate": 1e-5, "num_learning_epochs": 5, "gamma": 0.99}))
    monkeypatch.setattr(history.repo, "checkpoint", lambda s, i: {7: champion}[i])
    space = {**SPACE, "num_learning_epochs": Param(kind="categorical", choices=(4, 8))}
    stage = NS(index=1, campaign=NS(stages=[NS(index=0, champion_checkpoint_id=7)]))
    cfg = NS(search=space, seed_params=({"learning_rate": 5e-4, "num_learning_epochs": 8},))
    assert history.seed_params(None, stage, cfg) == [{"learning_rate": 1e-4},
                                                     {"learning_rate": 5e-4, "num_learning_epochs": 8}]
    assert Param(kind="float", low=1e-4, high=1e-3).inside(2e-3) == 1e-3
    assert Param(kind="int", low=2, high=6).inside(7.0) == 6
    assert Param(kind="categorical", choices=("a", "b")).inside("c") is None
