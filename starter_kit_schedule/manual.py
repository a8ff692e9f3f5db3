"""Hand-driven campaign actions: pin a champion, list checkpoints, collect checkpoint garbage."""

from __future__ import annotations

from pathlib import Path

from starter_kit_schedule.db import repo
from starter_kit_schedule.db.store import Store
from starter_kit_schedule.decisions import metric_value
from starter_kit_schedule.plan import plan_from_json
from starter_kit_schedule.campaign_setup import CampaignError, record_external
from starter_kit_schedule.scheduler import reeval_seed
from starter_kit_schedule.states import StageStatus, TrialKind


def pin_champion(store: Store, campaign_id: str, stage_name: str, trial_id: int | None,
                 checkpoint_path: Path | None) -> str:
    """Evaluate the chosen checkpoint on the stage's env (fresh seeds), then make it the champion.
    Nothing is written until the evaluation has succeeded: a file that does not fit the stage leaves
    the campaign as it was."""
    from starter_kit_schedule.trainer.checkpoint import load_checkpoint
    from starter_kit_schedule.trainer.evaluate import evaluate

    with store.session() as s:
        camp = repo.campaign(s, campaign_id)
        if camp is None:
            raise CampaignError(f"unknown campaign {campaign_id!r}")
        plan = plan_from_json(camp.plan)
        cfg = plan.stage(stage_name)
        st = repo.stage(s, campaign_id, stage_name)
        if trial_id is not None:
            t = repo.trial(s, trial_id)
            if t is None or t.stage_id != st.id:
                raise CampaignError(f"trial {trial_id} is not a trial of stage {stage_name!r}")
            ck = repo.final_checkpoint(s, trial_id)
            if ck is None:
                raise CampaignError(f"trial {trial_id} has no final checkpoint (status {t.status})")
            ck_id, path = ck.id, Path(ck.path)
        else:
            path = Path(checkpoint_path)
            load_checkpoint(path)  # a broken file is refused before anything runs
            ck_id = None
        stage_id = st.id
    result = evaluate(path, cfg.env_id, episodes=cfg.reeval_episodes, seed=reeval_seed(stage_id),
                      env_overrides=plan.eval_env_overrides(cfg))
    data = result.model_dump(mode="json")
    value = metric_value(data, cfg.promotion.metric)
    with store.session() as s:
        st = repo.stage(s, campaign_id, stage_name)
        if ck_id is None:
            ck_id = record_external(s, st.id, path).id
        repo.add_evaluation(s, ck_id, "manual", cfg.env_id, result.seed, result.episodes, cfg.promotion.metric, value,
                            data)
        st.champion_checkpoint_id = ck_id
        st.status, st.decision = StageStatus.PROMOTED, f"pinned by hand: {cfg.promotion.metric} {value:.3g}"
        repo.add_event(s, campaign_id, "pinned", f"stage {stage_name}: champion pinned by hand ({path}), "
                       f"{cfg.promotion.metric} {value:.3g}")
    return f"stage {stage_name}: champion {path} ({cfg.promotion.metric} {value:.3g} on {result.episodes} episodes)"


def list_checkpoints(store: Store, campaign_id: str) -> list[dict]:
    with store.session() as s:
        if repo.campaign(s, campaign_id) is None:
            raise CampaignError(f"unknown campaign {campaign_id!r}")
        champions = {st.champion_checkpoint_id for st in repo.campaign(s, campaign_id).stages}
        rows = []
        for ck in repo.campaign_checkpoints(s, campaign_id):
            scores = [e.score for e in ck.evaluations]
            rows.append({"id": ck.id, "stage": ck.trial.stage.name, "trial": ck.trial_id, "kind": ck.kind,
                         "iteration": ck.iteration, "env_steps": ck.env_steps, "path": ck.path, "deleted": ck.deleted,
                         "score": max(scores) if scores else None,
                         "role": "champion" if ck.id in champions else ""})
        return rows


def collect_garbage(store: Store, campaign_id: str) -> tuple[int, int]:
    """Delete checkpoint files that are neither a champion, a trial's final, nor a trial's peak."""
    keep: set[int] = set()
    with store.session() as s:
        camp = repo.campaign(s, campaign_id)
        keep |= {st.champion_checkpoint_id for st in camp.stages if st.champion_checkpoint_id}
        by_trial: dict[int, list] = {}
        for ck in repo.campaign_checkpoints(s, campaign_id):
            by_trial.setdefault(ck.trial_id, []).append(ck)
        for cks in by_trial.values():
            keep |= {ck.id for ck in cks if ck.kind == "final"}
            scored = [(max(e.score for e in ck.evaluations), ck.id) for ck in cks if ck.evaluations]
            if scored:
                keep.add(max(scored)[1])
        freed = 0
        for cks in by_trial.values():
            for ck in cks:
                if ck.id in keep or ck.deleted or ck.trial.kind == TrialKind.EXTERNAL:
                    continue
                Path(ck.path).unlink(missing_ok=True)
                ck.deleted = True
                freed += 1
        repo.add_event(s, campaign_id, "gc", f"deleted {freed} checkpoint files, kept {len(keep)}")
    return freed, len(keep)
