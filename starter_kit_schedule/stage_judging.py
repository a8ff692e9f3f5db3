"""How a campaign's stage judges a checkpoint, for `automl eval --stage CAMPAIGN/STAGE`: its env, its
overrides (difficulty, route, control law), its judged engine and its re-evaluation episodes (the same
seed every candidate of the stage was judged on), so a checkpoint from anywhere is compared with the
stage's candidates pair by pair. A pure read of the campaign record."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from starter_kit_schedule.campaign_setup import CampaignError


@dataclass(frozen=True)
class StageJudging:
    env_id: str
    env_overrides: dict[str, Any]
    episodes: int
    seed: int
    sim: str  # the engine of these overrides: the stage's judged one, or the one asked for


def stage_judging(store, ref: str, sim: str | None = None) -> StageJudging:
    """`ref` is CAMPAIGN/STAGE. sim None: the stage's judged engine (its promotion rule's); another
    engine: as the stage's engine screen runs it (that engine at its own timing)."""
    from starter_kit_schedule.db import repo
    from starter_kit_schedule.plan import plan_from_json
    from starter_kit_schedule.scheduler import reeval_seed

    campaign, sep, name = ref.partition("/")
    if not sep or not campaign or not name:
        raise CampaignError(f"--stage {ref!r}: give it as CAMPAIGN/STAGE (e.g. course-10/section2)")
    with store.session() as s:
        camp = repo.campaign(s, campaign)
        if camp is None:
            known = ", ".join(c.id for c in repo.campaigns(s)) or "(none)"
            raise CampaignError(f"--stage {ref!r}: unknown campaign {campaign!r}; known: {known}")
        stages = {st.name: st.id for st in camp.stages}
        if name not in stages:
            raise CampaignError(f"--stage {ref!r}: campaign {campaign} has no stage {name!r}; its stages: "
                                f"{', '.join(stages)}")
        plan = plan_from_json(camp.plan, f"campaign {campaign!r}: its stored plan")
    stage = plan.stage(name)
    judged = stage.promotion.sim or "mujoco"
    if sim is None or sim == judged:
        overrides, sim = plan.eval_env_overrides(stage), judged
    else:
        overrides = plan.engine_env_overrides(stage, sim)
    return StageJudging(stage.env_id, overrides, stage.reeval_episodes, reeval_seed(stages[name]), sim)
