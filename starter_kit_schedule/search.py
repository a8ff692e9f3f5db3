"""Hyperparameter search — the one module that imports Optuna.

One study per stage, in Optuna's own SQLite file beside (not inside) the campaign database:
multivariate TPE seeded from the campaign seed, and a pruner that tolerates RL noise (Patient
around Median, nothing pruned before a third of the trial). The scheduler drives it ask/tell.
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path
from typing import Any

import optuna

from starter_kit_schedule.plan import Param
from starter_kit_schedule.states import TrialStatus

optuna.logging.set_verbosity(optuna.logging.WARNING)


def storage_url(run_root: Path) -> str:
    return f"sqlite:///{Path(run_root) / 'optuna.db'}"


def open_study(run_root: Path, name: str, seed: int, trials: int, warmup_steps: int) -> optuna.Study:
    sampler = optuna.samplers.TPESampler(multivariate=True, seed=seed, n_startup_trials=max(2, min(5, trials // 2)))
    with warnings.catch_warnings():  # PatientPruner is marked experimental
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        pruner = optuna.pruners.PatientPruner(
            optuna.pruners.MedianPruner(n_startup_trials=2, n_warmup_steps=warmup_steps), patience=1)
    Path(run_root).mkdir(parents=True, exist_ok=True)
    study = optuna.create_study(storage=storage_url(run_root), study_name=name, sampler=sampler, pruner=pruner,
                                direction="maximize", load_if_exists=True)
    if study.trials:  # a resumed study: continue the seeded sequence instead of replaying its first draws
        study.sampler = optuna.samplers.TPESampler(multivariate=True, seed=seed + len(study.trials),
                                                   n_startup_trials=max(2, min(5, trials // 2)))
    return study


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


def ask(study: optuna.Study, space: dict[str, Param]) -> tuple[int, dict[str, Any]]:
    """A new trial's number and parameters (enqueued ones first)."""
    trial = study.ask()
    return trial.number, suggest(trial, space)


def enqueue(study: optuna.Study, params: dict[str, Any], again: bool = False) -> None:
    """Try these parameters next (the previous stage's best, seed configs; again=True re-queues a
    trial whose process died, though a trial with these parameters exists)."""
    study.enqueue_trial(params, skip_if_exists=not again)


def _trial(study: optuna.Study, number: int) -> optuna.Trial:
    trial_id = study._storage.get_trial_id_from_study_id_trial_number(study._study_id, number)  # noqa: SLF001
    return optuna.Trial(study, trial_id)


def report(study: optuna.Study, number: int, step: int, value: float) -> bool:
    """Report an intermediate evaluation; True if the pruner says stop."""
    if not math.isfinite(value):
        return True
    trial = _trial(study, number)
    trial.report(value, step)
    return trial.should_prune()


_OPTUNA_STATES = {TrialStatus.COMPLETED: optuna.trial.TrialState.COMPLETE,
                  TrialStatus.PRUNED: optuna.trial.TrialState.PRUNED, TrialStatus.FAILED: optuna.trial.TrialState.FAIL}


def finish(study: optuna.Study, number: int, state: TrialStatus, value: float | None = None) -> None:
    """Close a trial: completed (with its score), pruned or failed. A NaN is never a result."""
    if state == TrialStatus.COMPLETED and (value is None or not math.isfinite(value)):
        state = TrialStatus.FAILED
    study.tell(number, value if state == TrialStatus.COMPLETED else None, state=_OPTUNA_STATES[TrialStatus(state)],
               skip_if_finished=True)


def running_numbers(study: optuna.Study) -> list[int]:
    return [t.number for t in study.trials if t.state == optuna.trial.TrialState.RUNNING]


def _finished_study(run_root: Path, name: str) -> optuna.Study | None:
    """The stage's study once at least two of its trials are complete (what importances need)."""
    if not (Path(run_root) / "optuna.db").is_file():
        return None
    try:
        study = optuna.load_study(study_name=name, storage=storage_url(run_root))
    except KeyError:
        return None
    done = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    return study if len(done) >= 2 else None


def param_importances(run_root: Path, name: str) -> dict[str, float] | None:
    """Optuna's parameter importances (its default evaluator, PED-ANOVA; they sum to 1) of a stage's study; None while fewer
    than two trials are complete or the searched parameters never varied."""
    study = _finished_study(run_root, name)
    if study is None:
        return None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            return {k: float(v) for k, v in optuna.importance.get_param_importances(study).items()}
        except (ValueError, RuntimeError, ZeroDivisionError):
            return None


def study_figures(run_root: Path, name: str) -> dict:
    """Optuna's own plots of a stage's study (matplotlib figures): optimisation history, parameter
    importances and parallel coordinates; {} while fewer than two trials are complete."""
    study = _finished_study(run_root, name)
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
