"""A stage's search history as the sampler reads it, derived from the campaign database alone.

The database is the one record of trials; the search (`search.StageSearch`) is rebuilt from what
this module reads, so nothing is ever re-synced: the finished search trials with their intermediate
evaluations, and the parameters still queued — the seeds (the previous stage's champion, the plan's
seed configs) and the parameters of trials whose process was lost — less those a trial already ran.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from starter_kit_schedule.db import repo
from starter_kit_schedule.states import TERMINAL, TrialKind, TrialStatus


@dataclass(frozen=True)
class Past:
    """A finished search trial: what it tried and what came of it."""

    params: dict[str, Any]
    status: TrialStatus
    score: float | None
    intermediate: dict[int, float] = field(default_factory=dict)  # iteration → held-out score


def finished_trials(s, stage) -> list[Past]:
    """The stage's finished search trials, oldest first (lost ones said nothing about their parameters)."""
    return [Past(dict(t.params), TrialStatus(t.status), t.score,
                 {e.checkpoint.iteration: e.score for e in repo.trial_evaluations(s, t.id, ("intermediate",))})
            for t in sorted(stage.trials, key=lambda t: t.id) if t.kind == TrialKind.SEARCH and t.status in TERMINAL]


def seed_params(s, stage, plan_stage) -> list[dict[str, Any]]:
    """What the stage tries first: the previous stage's champion's parameters, then the plan's seed
    configs, each restricted to the parameters this stage searches and moved inside their ranges."""
    prev = next((x for x in stage.campaign.stages if x.index == stage.index - 1), None)
    first = []
    if prev is not None and prev.champion_checkpoint_id is not None:
        first.append(repo.checkpoint(s, prev.champion_checkpoint_id).trial.params)

    def usable(params: dict[str, Any]) -> dict[str, Any]:  # this stage's searched ones, inside its ranges
        inside = {k: plan_stage.search[k].inside(v) for k, v in params.items()
                  if k in plan_stage.search and plan_stage.search[k].kind != "fixed"}
        return {k: v for k, v in inside.items() if v is not None}

    return [u for u in (usable(p) for p in [*first, *plan_stage.seed_params]) if u]


def queued_params(s, stage, plan_stage) -> list[dict[str, Any]]:
    """Parameters still to try, in the order they were queued: the seeds, then every lost search
    trial's, less the ones a search trial has started since, lost or not (each started one queued set)."""
    queue = seed_params(s, stage, plan_stage)
    for t in sorted(stage.trials, key=lambda t: t.id):
        if not (t.kind == TrialKind.SEARCH or (t.kind == TrialKind.LOST and t.optuna_number is not None)):
            continue
        match = next((i for i, q in enumerate(queue) if all(t.params.get(k) == v for k, v in q.items())), None)
        if match is not None:  # this trial ran a queued set (its own, if lost, is queued only after it)
            queue.pop(match)
        if t.kind == TrialKind.LOST:
            queue.append(dict(t.params))
    return queue
