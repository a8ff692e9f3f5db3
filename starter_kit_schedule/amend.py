"""`automl resume CAMPAIGN --plan FILE`: a campaign goes on under an amended plan (what its trials
have taught, such as ending a stage's trial when its evaluations plateau), recorded as an event.

A stage not yet started may change in any way; one that has started only in how its trials are
judged, ended and continued (AMENDABLE, legs it has not run, and when a leg that runs ends); and no trial that goes on from its
checkpoint (queued, running, or lost with its folder to be taken over) may change its training: its
config hash under the new plan must be its hash under the old one, so that no hours of work start over.
"""

from __future__ import annotations

from typing import Any

from starter_kit_schedule.db import repo
from starter_kit_schedule.db.store import Store
from starter_kit_schedule.plan import LEG_KEY, Plan, plan_from_json
from starter_kit_schedule.campaign_setup import CampaignError
from starter_kit_schedule.states import STAGE_ENDED, TERMINAL, StageStatus, TrialKind


# what a stage that has started may change: how its trials are judged, ended and continued, never how
# one trains (its legs too, those it has not run yet)
AMENDABLE = frozenset({"plateau_patience", "trial_stop_steps", "promotion", "eval_episodes", "eval_every", "top_k", "reeval_episodes",
                       "reeval_peak", "reeval_average", "budget_share", "prune", "legs"})


def plan_changes(old: Any, new: Any, at: str = "") -> list[str]:
    """The dotted keys whose values differ between two plan dicts (list items by index)."""
    def key(k) -> str:
        return f"{at}.{k}" if at else str(k)

    if isinstance(old, dict) and isinstance(new, dict):
        return [c for k in sorted(old.keys() | new.keys(), key=str) for c in plan_changes(old.get(k), new.get(k), key(k))]
    if isinstance(old, list) and isinstance(new, list) and (old or new) and isinstance((old or new)[0], dict):
        return [c for k in range(max(len(old), len(new)))
                for c in plan_changes(old[k] if k < len(old) else None, new[k] if k < len(new) else None, key(k))]
    return [] if old == new else [at]


def has_started(t) -> bool:
    """Whether a trial's worker ever ran: one queued when a stop came (course-9's leg 1) did nothing
    that an amendment could make start over; the resume re-plans its round (`Scheduler.recover`)."""
    return t.started_at is not None or bool(t.iteration) or bool(t.checkpoints)


def started_stage_problem(change: str, index: int, name: str, legs_run: set[int]) -> str | None:
    """Why `change` (a dotted key) may not touch started stage `index`, else None."""
    parts = change.split(".")
    if parts[:2] != ["stages", str(index)]:
        return None
    field = parts[2] if len(parts) > 2 else ""
    if field not in AMENDABLE:
        return (f"{change} changes how stage {name!r} trains, and it has started; a started stage may change "
                f"only {', '.join(sorted(AMENDABLE))} (the legs it has not run)")
    if field == "legs" and (len(parts) < 4 or int(parts[3]) in legs_run) and parts[4:] != ["stop_steps"]:
        return (f"{change}: stage {name!r} has run that leg (leg {parts[3] if len(parts) > 3 else '?'}); of a leg "
                f"that has run only stop_steps may change")
    return None


def amend_plan(store: Store, campaign_id: str, plan: Plan, source: str, *, write: bool = True) -> list[str]:
    """Check, then store `plan` as the campaign's; returns the changed keys (none: nothing written).
    write=False: the checks alone (`automl resume --check`), safe beside the running campaign."""
    from starter_kit_schedule.worker import trial_train_config

    with store.session() as s:
        camp = repo.campaign(s, campaign_id)
        old = plan_from_json(camp.plan)
        before, after = [st.name for st in old.stages], [st.name for st in plan.stages]
        if before != after:
            raise CampaignError(f"--plan {source}: its stages are {', '.join(after)}; campaign {campaign_id!r}'s are "
                                f"{', '.join(before)} (an amendment changes stages, it does not add, drop or reorder them)")
        if plan.execution.archive_to is None and old.execution.archive_to is not None:  # set by --archive-to, not a file
            plan = plan.model_copy(update={"execution": plan.execution.model_copy(
                update={"archive_to": old.execution.archive_to})})
        changes = plan_changes(old.model_dump(mode="json"), plan.model_dump(mode="json"))  # keys added since: defaults
        if not changes:
            return []
        for st in camp.stages:
            if st.status in STAGE_ENDED or st.status == StageStatus.SKIPPED:
                continue
            if st.trials:
                legs_run = {t.params[LEG_KEY] for t in st.trials if LEG_KEY in t.params and has_started(t)}
                for change in changes:
                    if (why := started_stage_problem(change, st.index, st.name, legs_run)) is not None:
                        raise CampaignError(f"--plan {source}: {why}")
            for t in st.trials:
                if t.status in TERMINAL and t.kind != TrialKind.LOST or not has_started(t):
                    continue
                if trial_train_config(s, t, plan).config_hash() != trial_train_config(s, t, old).config_hash():
                    raise CampaignError(f"--plan {source}: it changes the training of trial {t.id} (stage {st.name}, "
                                        f"iteration {t.iteration or 0}), which would start over instead of going on "
                                        f"from its checkpoint; keep that stage's training keys as they are")
        if not write:
            return changes
        camp.plan = plan.model_dump(mode="json")
        repo.add_event(s, campaign_id, "plan_amended", f"plan amended from {source}: {', '.join(changes)}",
                       changes=changes)
    return changes
