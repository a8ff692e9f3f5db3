"""The campaign status report as plain data (for the terminal table, `--json` and the HTML page)."""

from __future__ import annotations

from starter_kit_schedule.db import repo
from starter_kit_schedule.decisions import steps_at_deadline
from starter_kit_schedule.db.store import Store
from starter_kit_schedule.states import CampaignStatus, StageStatus, TrialKind, TrialStatus

STALE_HEARTBEAT_S = 120.0


def report(store: Store, campaign_id: str | None = None) -> dict:
    """Everything the status command shows, read from the database alone."""
    with store.session() as s:
        camp = repo.campaign(s, campaign_id) if campaign_id else repo.latest_campaign(s)
        if camp is None:
            known = ", ".join(c.id for c in repo.campaigns(s)) or "(none)"
            raise LookupError(f"unknown campaign {campaign_id!r}; known: {known}" if campaign_id
                              else "no campaigns in this database yet")
        stages, warnings, trials_out = [], [], []
        for st in camp.stages:
            champion = repo.checkpoint(s, st.champion_checkpoint_id) if st.champion_checkpoint_id else None
            champ_eval = None
            ev = repo.judgement(champion.evaluations) if champion is not None else None
            if ev is not None:
                champ_eval = {"metric": ev.metric, "score": ev.score, "episodes": ev.episodes, "kind": ev.kind,
                              "fall_rate": ev.metrics.get("fall_rate"), "reach_rate": ev.metrics.get("reach_centre_rate"),
                              "official": ev.metrics.get("official"), "course": ev.metrics.get("course")}
            stages.append({
                "name": st.name, "env_id": st.env_id, "status": str(st.status), "budget_s": st.budget_s,
                "spent_s": st.spent_s, "rounds": st.rounds, "decision": st.decision,
                "champion": None if champion is None else {"checkpoint": champion.path, "trial": champion.trial_id,
                                                           "env_steps": champion.env_steps, "evaluation": champ_eval},
            })
            taker = went_on_as(st.trials)
            for t in st.trials:
                trials_out.append({
                    "id": t.id, "stage": st.name, "kind": str(t.kind), "optuna": t.optuna_number,
                    "status": str(t.status),
                    "params": t.params, "reward": t.reward_id or t.reward_variant, "seed": t.seed,
                    "score": t.score, "peak": t.peak_score, "peak_then_decline": t.peak_then_decline,
                    "env_steps": t.env_steps, "steps": t.steps, "wall_s": t.wall_s, "effective_lr": t.effective_lr,
                    "run_dir": t.run_dir, "error": t.error, "levels": trial_levels(t), "went_on_as": taker.get(t.id),
                })
                if t.status == TrialStatus.FAILED and t.kind != TrialKind.LOST:
                    warnings.append(f"trial {t.id} ({st.name}) failed: {t.error}")
                if t.peak_then_decline:
                    warnings.append(f"trial {t.id} ({st.name}) peaked at {t.peak_score:.3g} then declined to "
                                    f"{t.score:.3g}")
                if t.status == TrialStatus.RUNNING and repo.seconds_since(t.heartbeat_at) > STALE_HEARTBEAT_S:
                    warnings.append(f"trial {t.id} ({st.name}) is running but its heartbeat is "
                                    f"{repo.seconds_since(t.heartbeat_at):.0f} s old (stale worker?)")
            for t in st.trials:
                if why := _short_of_its_steps(t, camp.id):
                    warnings.append(f"trial {t.id} ({st.name}) {why}")
        done = [t for t in trials_out if t["wall_s"]]
        per_trial = sum(t["wall_s"] for t in done) / len(done) if done else None
        remaining = sum(1 for st in camp.stages if st.status in (StageStatus.PENDING, StageStatus.RUNNING))
        return {
            "campaign": camp.id, "status": str(camp.status), "mode": camp.mode, "created": camp.created_at.isoformat(),
            "budget_s": camp.budget_s, "spent_s": camp.spent_s, "left_s": max(camp.budget_s - camp.spent_s, 0.0),
            "eta_s": None if camp.status != CampaignStatus.RUNNING else max(camp.budget_s - camp.spent_s, 0.0),
            "mean_trial_s": per_trial, "stages_left": remaining, "stages": stages, "trials": trials_out,
            "warnings": warnings, "message": camp.message,
            "events": [{"at": e.at.isoformat(), "level": e.level, "kind": e.kind, "message": e.message}
                       for e in repo.events(s, camp.id)[-20:]],
        }


SHORT_OF_STEPS = 0.95  # a projected end below this share of the planned steps is worth a warning


def _short_of_its_steps(t, campaign_id: str) -> str | None:
    """A running trial that its deadline will stop well before its planned steps, at its rate so far."""
    if t.status != TrialStatus.RUNNING or not t.deadline_s or t.started_at is None or t.heartbeat_at is None:
        return None
    started = repo.as_utc(t.started_at)
    elapsed = (repo.as_utc(t.heartbeat_at) - started).total_seconds()
    resumed_at = max((c.env_steps for c in t.checkpoints if repo.as_utc(c.created_at) <= started), default=0)
    projected = steps_at_deadline(t.env_steps or 0, resumed_at, elapsed, t.deadline_s)
    if projected is None or projected >= SHORT_OF_STEPS * t.steps:
        return None
    rate = ((t.env_steps or 0) - resumed_at) / elapsed
    return (f"will reach its deadline near {projected / 1e6:.1f} M of its {t.steps / 1e6:.1f} M steps "
            f"({rate:,.0f} steps/s); to give it more, stop the campaign and `automl resume {campaign_id} "
            f"--budget-hours H` (it goes on from its last checkpoint under a new deadline)")


def went_on_as(trials) -> dict[int, int]:
    """Lost trial id -> the trial that went on in its run folder (the next one there; a long trial
    stopped at each session's end is a chain of lost trials, one folder, one run)."""
    out = {}
    for t in trials:
        if t.kind == TrialKind.LOST and t.run_dir:
            later = [x.id for x in trials if x.id > t.id and x.run_dir == t.run_dir]
            if later:
                out[t.id] = min(later)
    return out


def shown_status(row: dict) -> str:
    """A report row's trial status as the tables show it: a lost trial names the one that went on."""
    return f"went on as {row['went_on_as']}" if row.get("went_on_as") else row["status"]


def trial_levels(trial) -> list[tuple[int, list[int]]]:
    """A trial's terrain-level distribution over training: (env steps, worlds per level) at each
    checkpoint; empty for a stage without terrain levels."""
    return [(c.env_steps, list(c.meta["terrain_levels"])) for c in trial.checkpoints
            if (c.meta or {}).get("terrain_levels")]


def mean_level(counts: list[int]) -> float:
    return sum(k * c for k, c in enumerate(counts)) / max(sum(counts), 1)

