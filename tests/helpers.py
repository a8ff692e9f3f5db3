"""Small helpers tests share (conftest.py holds only fixtures: pytest imports it, tests do not)."""

import json
import sys
from datetime import datetime, timezone
from pathlib import Path

import numpy as np
import pytest

from starter_kit_schedule.db import repo
from starter_kit_schedule.db.models import Trial
from starter_kit_schedule.db.store import Store
from starter_kit_schedule.plan import load_plan
from starter_kit_schedule.campaign_setup import create_campaign
from starter_kit_schedule.states import StageStatus, TrialStatus

FLAT = "vbot_navigation_section001"
ROOT = Path(__file__).resolve().parents[1]


def zeros(env):
    return np.zeros((env.num_envs, 12))


def recorded_campaign(tmp_path):
    """Two stages: 'flat' with three completed trials and a champion, 'bumps' whose trials all failed."""
    store = Store(f"sqlite:///{tmp_path / 'db.sqlite'}")
    plan = load_plan("smoke")
    create_campaign(store, plan, "full", 0.5, "rec", tmp_path / "runs")
    with store.session() as s:
        flat, bumps = repo.campaign(s, "rec").stages
        for k, (lr, scores) in enumerate(((3e-4, [0.1, 0.4, 0.5]), (1e-3, [0.2, 0.6, 0.3]), (1e-4, [0.0, 0.1, 0.2]))):
            t = Trial(stage_id=flat.id, optuna_number=k, params={"learning_rate": lr, "reward.progress": 2.0 + 0.5 * k},
                      reward_variant="flat_nav_v3", seed=k, steps=3000, status=TrialStatus.COMPLETED,
                      score=sum(scores[-2:]) / 2,
                      peak_score=max(scores), peak_then_decline=k == 1, wall_s=60.0 + k, env_steps=3000,
                      finished_at=datetime.now(timezone.utc), effective_lr=lr)
            s.add(t)
            s.flush()
            for i, sc in enumerate(scores):
                ck = repo.add_checkpoint(s, t.id, str(tmp_path / f"t{t.id}_{i}.pt"), i, 1000 * (i + 1),
                                         "final" if i == 2 else "periodic", {})
                repo.add_evaluation(s, ck.id, "final" if i == 2 else "intermediate", "vbot_navigation_section001", 0,
                                    8, "reach_rate", sc, {"fall_rate": 0.0, "reach_centre_rate": sc})
            if k == 0:
                flat.champion_checkpoint_id = ck.id
                repo.add_evaluation(s, ck.id, "reeval", "vbot_navigation_section001", 1, 8, "reach_rate", 0.45,
                                    {"fall_rate": 0.0, "reach_centre_rate": 0.45,
                                     "official": {"mean": 9.0, "max_points": 20, "worst": 6}})
        flat.status, flat.decision, flat.spent_s = StageStatus.PROMOTED, "score 0.45 ≥ 0.4", 200.0
        bumps.status = StageStatus.RUNNING  # a stage stops only once it ran
        bumps.status, bumps.decision, bumps.spent_s = StageStatus.STOPPED, "3 trials failed in a row", 30.0
        for k in range(2):
            t = Trial(stage_id=bumps.id, params={"learning_rate": 1e-4}, reward_variant="course_s1_v1", seed=9 + k,
                      steps=3000, status=TrialStatus.FAILED, error="RuntimeError: boom", wall_s=5.0)
            s.add(t)
            s.flush()
            for i, levels in enumerate(([16, 0, 0], [9, 5, 2]) if k == 0 else ()):  # on terrain levels
                repo.add_checkpoint(s, t.id, str(tmp_path / f"t{t.id}_{i}.pt"), i, 1000 * (i + 1), "periodic",
                                    {"terrain_levels": levels})
    return store


def campaign_cmd(db, name, *extra, plan="smoke"):
    return [sys.executable, str(ROOT / "starter_kit_schedule" / "automl.py"), "--mode", "full", "--plan", str(plan),
            "--budget-hours", "0.25", "--db", db, "--campaign", name, *extra]


def long_smoke(tmp_path: Path) -> Path:
    """The smoke plan with 4× longer first-stage trials: a worker forked warm starts in about a
    second, and a fault must land while both trials train, not after they ended."""
    text = (ROOT / "starter_kit_schedule" / "plans" / "smoke.yaml").read_text()
    path = tmp_path / "smoke_long.yaml"
    path.write_text(text.replace("steps_per_trial: 1024", "steps_per_trial: 4096", 1))
    return path


def check_finished_campaign(store, name, trials_per_stage=2):
    with store.session() as s:
        camp = repo.campaign(s, name)
        assert camp.status == "completed" and 0 < camp.spent_s < camp.budget_s
        flat, bumps = camp.stages
        assert flat.status == bumps.status == "promoted"
        for st in (flat, bumps):
            search = [t for t in st.trials if t.kind == "search"]
            seen = [(t.id, t.kind, str(t.status), t.error) for t in st.trials]
            assert len(search) == trials_per_stage and all(t.status == TrialStatus.COMPLETED for t in search), seen
            assert all(t.score is not None and t.env_steps >= t.steps for t in search)
            champion = repo.checkpoint(s, st.champion_checkpoint_id)
            assert Path(champion.path).is_file() and champion.kind == "final"
            assert any(e.kind == "reeval" for e in champion.evaluations)
            levels = [c.meta.get("terrain_levels") for t in search for c in t.checkpoints]
            if st is bumps:  # trained on terrain levels: every checkpoint says where its worlds were
                assert levels and all(lv and len(lv) == 3 and sum(lv) == 16 for lv in levels), levels
            else:
                assert not any(levels)
            reevals = [e for t in st.trials for c in t.checkpoints for e in c.evaluations if e.kind == "reeval"]
            assert len(reevals) >= (2 if st is flat else 1)  # flat re-evaluates its top 2
            assert len({e.seed for e in reevals}) == 1, [(e.checkpoint_id, e.seed) for e in reevals]  # the same episodes
            for t in search:
                assert (Path(t.run_dir) / "resolved_config.json").is_file()
                kinds = [e.kind for e in repo.trial_evaluations(s, t.id)]
                assert kinds[-1] == "final" and "intermediate" in kinds
        # the second stage warm-started from the first stage's champion at half its LR, read back
        for t in [t for t in bumps.trials if t.kind == "search"]:
            assert t.warm_start_checkpoint_id == flat.champion_checkpoint_id
            assert t.effective_lr == pytest.approx(t.params["learning_rate"] * 0.5)
            resolved = json.loads((Path(t.run_dir) / "resolved_config.json").read_text())
            assert resolved["warm_start_effective_lr"] == pytest.approx(t.effective_lr)
        assert not (Path(camp.run_root) / "optuna.db").exists()  # one record: the search is rebuilt from ours
        return camp
