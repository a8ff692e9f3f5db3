"""A new campaign's checks and rows, and the settings `automl resume` changes (budget, archive).

Everything here is checked before anything is written: bad input is one line, nothing half-made.
"""

from __future__ import annotations

from pathlib import Path

from starter_kit_schedule.db import repo
from starter_kit_schedule.db.models import Campaign, Stage, Trial
from starter_kit_schedule.db.store import Store
from starter_kit_schedule.plan import Plan, PlanError, no_search_problem, plan_from_json
from starter_kit_schedule.states import CampaignStatus, StageStatus, TrialKind, TrialStatus


class CampaignError(ValueError):
    """Bad campaign input (unknown campaign, stage, missing champion...): one line, nothing written."""


def stages_to_run(plan: Plan, mode: str, target: str | None) -> list[str]:
    """--mode stage: the one stage (default the first); full: from `target` (default the first) to the end."""
    if mode == "stage":
        return [plan.stage(target).name] if target else [plan.stages[0].name]
    first = plan.stages.index(plan.stage(target)) if target else 0
    return [s.name for s in plan.stages[first:]]


CAMPAIGN_ID = r"[A-Za-z0-9][A-Za-z0-9_.-]{0,63}"  # a folder under runs/campaigns, a 64-character key


def check_campaign_input(plan: Plan, mode: str, budget_hours: float, campaign_id: str,
                         target_stage: str | None = None, warm_from: Path | None = None) -> list[str]:
    """Everything a new campaign is checked for before anything is written (the CLI calls this before
    it opens the database): mode, a finite positive budget, the name, the stages, --warm-from and its
    metadata. Returns the names of the stages to run."""
    import math
    import re

    if not math.isfinite(budget_hours) or budget_hours <= 0:
        raise CampaignError(f"--budget-hours must be a positive number of hours, got {budget_hours}")
    if mode not in ("stage", "full", "hp-search"):
        raise CampaignError(f"unknown mode {mode!r}; known: stage, full, hp-search, eval")
    if not re.fullmatch(CAMPAIGN_ID, campaign_id):
        raise CampaignError(f"campaign name {campaign_id!r}: expected up to 64 letters, digits, '_', '.' or '-', "
                            "starting with a letter or digit (it names a folder under runs/campaigns)")
    try:
        names = stages_to_run(plan, mode, target_stage)
    except PlanError as err:
        raise CampaignError(str(err)) from None
    for why in (no_search_problem(st, mode) for st in plan.stages if st.name in names):
        if why is not None:  # also for a plan changed in code (--hp-trials 0), which no validator saw
            raise CampaignError(why)
    first = next(i for i, s in enumerate(plan.stages) if s.name == names[0])
    if (first > 0 and plan.stages[first].warm_start is not None and warm_from is None
            and plan.stages[first].initial_checkpoint is None):
        raise CampaignError(f"stage {names[0]!r} warm-starts from the previous stage's champion, and a new campaign "
                            f"has none: give --warm-from CHECKPOINT (or run --mode full)")
    if warm_from is not None:
        if first == 0:
            raise CampaignError(f"--warm-from {warm_from}: stage {names[0]!r} is the plan's first; there is no "
                                "previous stage whose champion it could stand in for")
        if not Path(warm_from).is_file():
            raise CampaignError(f"--warm-from {warm_from}: no such checkpoint")
        # torch only here: a campaign without --warm-from starts without it (its workers' forkserver has it)
        from starter_kit_schedule.trainer.checkpoint import CheckpointError, check_references, load_checkpoint

        try:  # its metadata is what the campaign's warm starts will read
            check_references(load_checkpoint(Path(warm_from))[0], warm_from, plan.stages[first].env_id, reward=False)
        except CheckpointError as err:
            raise CampaignError(f"--warm-from: {err}") from None
    return names


def create_campaign(store: Store, plan: Plan, mode: str, budget_hours: float, campaign_id: str, run_root: Path,
                    target_stage: str | None = None, warm_from: Path | None = None) -> str:
    """Validate everything first, then write the campaign, its plan snapshot, its stages and a
    --warm-from champion in one transaction."""
    names = check_campaign_input(plan, mode, budget_hours, campaign_id, target_stage, warm_from)
    first = next(i for i, s in enumerate(plan.stages) if s.name == names[0])
    with store.session() as s:
        if repo.campaign(s, campaign_id) is not None:
            raise CampaignError(f"campaign {campaign_id!r} exists; use `automl resume {campaign_id}`")
        camp = Campaign(id=campaign_id, mode=mode, target_stage=names[0] if mode == "stage" else None,
                        plan=plan.model_dump(mode="json"), seed=plan.seed, budget_s=budget_hours * 3600.0,
                        run_root=str(run_root), status=CampaignStatus.RUNNING)
        s.add(camp)
        stages = [Stage(campaign_id=campaign_id, index=i, name=st.name, env_id=st.env_id,
                        status=StageStatus.PENDING if st.name in names else StageStatus.SKIPPED)
                  for i, st in enumerate(plan.stages)]
        s.add_all(stages)
        repo.add_event(s, campaign_id, "created", f"campaign {campaign_id}: {mode}, {budget_hours:g} h, "
                       f"stages {', '.join(names)}", warm_from=str(warm_from) if warm_from else None)
        if warm_from is not None:  # the stage before the first plays champion, so warm starts and lineage stay here
            s.flush()
            prev = stages[first - 1]
            prev.champion_checkpoint_id = record_external(s, prev.id, Path(warm_from)).id
            prev.decision = f"external champion {warm_from}"
    return campaign_id


def check_new_budget(budget_hours: float, spent_s: float, campaign_id: str) -> float:
    """`automl resume --budget-hours H`: H is the campaign's whole budget from now on, what it spent
    included, so it must be a finite number of hours above that. Returns it in seconds."""
    import math

    if not math.isfinite(budget_hours) or budget_hours * 3600.0 <= spent_s:
        raise CampaignError(f"--budget-hours {budget_hours}: campaign {campaign_id!r} has spent {spent_s / 3600:.2f} h; "
                            "the new budget is its whole budget, so give more than that")
    return budget_hours * 3600.0


def set_budget(store: Store, campaign_id: str, budget_hours: float) -> None:
    """Give a campaign a new whole budget (checked first); its stages' shares follow when they next start."""
    with store.session() as s:
        camp = repo.campaign(s, campaign_id)
        old, camp.budget_s = camp.budget_s, check_new_budget(budget_hours, camp.spent_s, campaign_id)
        repo.add_event(s, campaign_id, "budget_changed", f"budget {old / 3600:g} h → {budget_hours:g} h "
                       f"({camp.spent_s / 3600:.2f} h spent)")


def set_archive(store: Store, campaign_id: str, dest: Path) -> None:
    """Keep the campaign's archive in dest from now on (`automl resume --archive-to`)."""
    with store.session() as s:
        camp = repo.campaign(s, campaign_id)
        plan = plan_from_json(camp.plan)
        camp.plan = plan.model_copy(update={"execution": plan.execution.model_copy(
            update={"archive_to": str(dest)})}).model_dump(mode="json")
        repo.add_event(s, campaign_id, "archive_set", f"the campaign's archive is kept in {dest}")


def record_external(s, stage_id: int, path: Path):
    """A checkpoint from outside the campaign (the shipped walker, a --warm-from or pinned file) as a
    completed "external" trial of the stage with its final checkpoint; its params carry the LR its
    optimizer was at when the checkpoint was saved, which a warm start or retrain from it goes on from,
    as from the campaign's own checkpoints (`trials.lr_at`). Not the LR its run was configured with: a
    fine-tuned walker that lived at the adaptive schedule's 1e-5 floor, continued at its configured
    3e-4 (× a warm start's multiplier), lost its gait within a few hundred iterations (judge-flat-7, -8)."""
    from starter_kit_schedule.trainer.checkpoint import load_checkpoint

    meta, _ = load_checkpoint(path)
    t = Trial(stage_id=stage_id, kind=TrialKind.EXTERNAL, params={"learning_rate": float(meta.learning_rate)},
              reward_variant=meta.reward_id.split("@")[0], reward_id=meta.reward_id, seed=meta.seed,
              steps=meta.env_steps, status=TrialStatus.COMPLETED, run_dir=str(path.parent), env_steps=meta.env_steps)
    s.add(t)
    s.flush()
    return repo.add_checkpoint(s, t.id, str(path), meta.iteration, meta.env_steps, "final", meta.model_dump(mode="json"))
