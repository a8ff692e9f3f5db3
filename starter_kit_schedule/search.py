"""Hyperparameter search — the one module that imports Optuna.

One study per stage, in memory, rebuilt from the campaign database (the one record of trials, see
`history`) each time a scheduler runs the stage: multivariate TPE seeded from the campaign seed, with
the constant liar for trials running at once, and a pruner that tolerates RL noise (Patient around
Median, nothing pruned before a third of the trial). Only Optuna's public API is used.
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import optuna

from starter_kit_schedule.history import Past
from starter_kit_schedule.plan import Param
from starter_kit_schedule.states import TrialStatus

optuna.logging.set_verbosity(optuna.logging.WARNING)


def _sampler(seed: int, trials: int) -> optuna.samplers.TPESampler:
    # constant liar: trials asked but not yet told count as bad, so that trials running at once
    # spread out instead of sampling the same point
    return optuna.samplers.TPESampler(multivariate=True, seed=seed, n_startup_trials=max(2, min(5, trials // 2)),
                                      constant_liar=True)


def _pruner(warmup_steps: int, prune: bool = True) -> optuna.pruners.BasePruner:
    if not prune:
        return optuna.pruners.NopPruner()
    with warnings.catch_warnings():  # PatientPruner is marked experimental
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        return optuna.pruners.PatientPruner(
            optuna.pruners.MedianPruner(n_startup_trials=2, n_warmup_steps=warmup_steps), patience=1)


def distributions(space: dict[str, Param]) -> dict[str, optuna.distributions.BaseDistribution]:
    """The searched parameters' distributions (fixed ones are not searched)."""
    out = {}
    for key, p in space.items():
        if p.kind == "float":
            out[key] = optuna.distributions.FloatDistribution(p.low, p.high, log=p.log)
        elif p.kind == "int":
            out[key] = optuna.distributions.IntDistribution(int(p.low), int(p.high), log=p.log)
        elif p.kind == "categorical":
            out[key] = optuna.distributions.CategoricalDistribution(list(p.choices))
    return out


_OPTUNA_STATES = {TrialStatus.COMPLETED: optuna.trial.TrialState.COMPLETE,
                  TrialStatus.PRUNED: optuna.trial.TrialState.PRUNED, TrialStatus.FAILED: optuna.trial.TrialState.FAIL}


def study_of(space: dict[str, Param], history: list[Past], seed: int = 0, trials: int = 1,
             warmup_steps: int = 1, prune: bool = True) -> optuna.Study:
    """An in-memory study holding the history (through Optuna's public add_trial)."""
    study = optuna.create_study(sampler=_sampler(seed + len(history), trials), pruner=_pruner(warmup_steps, prune),
                                direction="maximize")
    dists = distributions(space)
    for past in history:
        state = _OPTUNA_STATES[past.status]
        value = past.score if state == optuna.trial.TrialState.COMPLETE else None
        if state == optuna.trial.TrialState.COMPLETE and (value is None or not math.isfinite(value)):
            state, value = optuna.trial.TrialState.FAIL, None
        study.add_trial(optuna.trial.create_trial(
            state=state, value=value, params={k: past.params[k] for k in dists if k in past.params},
            distributions={k: d for k, d in dists.items() if k in past.params},
            intermediate_values={step: v for step, v in past.intermediate.items() if math.isfinite(v)}))
    return study


class StageSearch:
    """A stage's sampler and pruner, rebuilt from the database's history whenever a scheduler
    starts the stage (a resumed seed continues past the history's draws instead of replaying them),
    and fed only through Optuna's public ask / report / tell while it runs."""

    def __init__(self, space: dict[str, Param], seed: int, trials: int, warmup_steps: int,
                 history: list[Past], queued: list[dict[str, Any]], prune: bool = True):
        self.space = space
        self.study = study_of(space, history, seed, trials, warmup_steps, prune)
        for params in queued:
            self.study.enqueue_trial(params)
        self._live: dict[int, optuna.Trial] = {}

    def ask(self) -> tuple[int, dict[str, Any]]:
        """A new trial's number and parameters (queued ones first)."""
        trial = self.study.ask()
        self._live[trial.number] = trial
        return trial.number, suggest(trial, self.space)

    def report(self, number: int, step: int, value: float) -> bool:
        """Report an intermediate evaluation; True if the pruner says stop."""
        if not math.isfinite(value):
            return True
        trial = self._live[number]
        trial.report(value, step)
        return trial.should_prune()

    def tell(self, number: int, state: TrialStatus, value: float | None = None) -> None:
        """Close a trial: completed (with its score), pruned or failed. A NaN is never a result."""
        if number not in self._live:
            return
        if state == TrialStatus.COMPLETED and (value is None or not math.isfinite(value)):
            state = TrialStatus.FAILED
        self.study.tell(self._live.pop(number), value if state == TrialStatus.COMPLETED else None,
                        state=_OPTUNA_STATES[TrialStatus(state)])

    def requeue(self, params: dict[str, Any]) -> None:
        """Try these parameters again (a trial whose process died said nothing about them)."""
        self.study.enqueue_trial(params)


def suggest(trial: optuna.Trial, space: dict[str, Param]) -> dict[str, Any]:
    params = {}
    for key, p in space.items():
        if p.kind == "float":
            params[key] = trial.suggest_float(key, p.low, p.high, log=p.log)
        elif p.kind == "int":
            params[key] = trial.suggest_int(key, int(p.low), int(p.high), log=p.log)
        elif p.kind == "categorical":
            params[key] = trial.suggest_categorical(key, list(p.choices))
        else:
            params[key] = p.value
    return params


def _finished_study(space: dict[str, Param], history: list[Past]) -> optuna.Study | None:
    """The stage's study once at least two of its trials are complete (what importances need)."""
    complete = [p for p in history if p.status == TrialStatus.COMPLETED and p.score is not None]
    return study_of(space, history) if len(complete) >= 2 and distributions(space) else None


def param_importances(space: dict[str, Param], history: list[Past]) -> dict[str, float] | None:
    """Optuna's parameter importances (its default evaluator, PED-ANOVA; they sum to 1) of a stage's study; None while fewer
    than two trials are complete or the searched parameters never varied."""
    study = _finished_study(space, history)
    if study is None:
        return None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            return {k: float(v) for k, v in optuna.importance.get_param_importances(study).items()}
        except (ValueError, RuntimeError, ZeroDivisionError):
            return None


def study_figures(space: dict[str, Param], history: list[Past]) -> dict:
    """Optuna's own plots of a stage's study (matplotlib figures): optimisation history, parameter
    importances and parallel coordinates; {} while fewer than two trials are complete."""
    study = _finished_study(space, history)
    if study is None:
        return {}
    from optuna.visualization import matplotlib as ov

    figures = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for key, plot in (("history", ov.plot_optimization_history), ("importances", ov.plot_param_importances),
                          ("parallel", ov.plot_parallel_coordinate)):
            try:
                ax = plot(study)
            except (ValueError, RuntimeError, ZeroDivisionError):  # e.g. importances of constant parameters
                continue
            fig = (ax[0] if hasattr(ax, "__len__") else ax).figure
            figures[key] = fig
    return figures
