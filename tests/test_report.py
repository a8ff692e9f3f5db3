"""The HTML campaign report, rendered from a small recorded campaign and loaded in headless Chromium."""

import os
import shutil
import subprocess
from datetime import datetime, timezone

import pytest

from starter_kit_schedule import search
from starter_kit_schedule.db import repo
from starter_kit_schedule.db.models import Trial
from starter_kit_schedule.db.store import Store
from starter_kit_schedule.plan import load_plan
from starter_kit_schedule.report import build
from starter_kit_schedule.scheduler import create_campaign
from starter_kit_schedule.states import StageStatus, TrialStatus

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


def recorded_campaign(tmp_path):
    """Two stages: 'flat' with three completed trials and a champion, 'bumps' whose trials all failed."""
    store = Store(f"sqlite:///{tmp_path / 'db.sqlite'}")
    plan = load_plan("smoke")
    create_campaign(store, plan, "full", 0.5, "rec", tmp_path / "runs")
    study = search.open_study(tmp_path / "runs", "rec.flat", 0, 3, 1)
    with store.session() as s:
        flat, bumps = repo.campaign(s, "rec").stages
        for k, (lr, scores) in enumerate(((3e-4, [0.1, 0.4, 0.5]), (1e-3, [0.2, 0.6, 0.3]), (1e-4, [0.0, 0.1, 0.2]))):
            number, _ = search.ask(study, plan.stages[0].search)
            t = Trial(stage_id=flat.id, optuna_number=number, params={"learning_rate": lr, "reward.progress": 2.0 + k},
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
            search.finish(study, number, TrialStatus.COMPLETED, t.score)
            if k == 0:
                flat.champion_checkpoint_id = ck.id
                repo.add_evaluation(s, ck.id, "reeval", "vbot_navigation_section001", 1, 8, "reach_rate", 0.45,
                                    {"fall_rate": 0.0, "reach_centre_rate": 0.45,
                                     "official": {"mean": 9.0, "max_points": 20, "worst": 6}})
        flat.status, flat.decision, flat.spent_s = StageStatus.PROMOTED, "score 0.45 ≥ 0.4", 200.0
        bumps.status = StageStatus.RUNNING  # a stage stops only once it ran
        bumps.status, bumps.decision, bumps.spent_s = StageStatus.STOPPED, "3 trials failed in a row", 30.0
        for k in range(2):
            s.add(Trial(stage_id=bumps.id, params={"learning_rate": 1e-4}, reward_variant="course_s1_v1", seed=9 + k,
                        steps=3000, status=TrialStatus.FAILED, error="RuntimeError: boom", wall_s=5.0))
    return store


def test_report_sections_and_missing_parts(tmp_path):
    store = recorded_campaign(tmp_path)
    page = build(store, "rec", png_dir=tmp_path / "png")
    for section in ('id="timeline"', 'id="budget"', 'id="stage-flat"', 'id="stage-bumps"', 'data-section="curves"',
                    'data-section="optuna"', "Every trial of this stage failed", "peaked at 0.6 then declined"):
        assert section in page, section
    assert "http://" not in page and "https://" not in page  # offline: no CDN
    assert "course_s1_v1@" in page and "flat_nav_v3" in page  # champion reward and the next stage's diff
    pngs = sorted(p.name for p in (tmp_path / "png").iterdir())
    assert "curves_flat.png" in pngs and "timeline.png" in pngs and any(p.startswith("optuna_flat") for p in pngs)
    create_campaign(store, load_plan("smoke"), "full", 0.5, "empty", tmp_path / "runs2")
    empty = build(store, "empty")
    assert empty.count("No trials yet.") == 2 and "No champion." in empty


@pytest.mark.skipif(not CHROMIUM and not os.environ.get("MOTRIX_REQUIRE_CHROMIUM"),
                    reason="headless Chromium not installed (CI installs it)")
def test_report_loads_in_headless_chromium(tmp_path):
    assert CHROMIUM, "chromium is required (MOTRIX_REQUIRE_CHROMIUM is set)"
    store = recorded_campaign(tmp_path)
    page = tmp_path / "report.html"
    page.write_text(build(store, "rec"))
    flags = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
             "--disable-background-networking", "--disable-component-update", "--disable-sync",
             f"--user-data-dir={tmp_path / 'chrome'}"]
    dom = subprocess.run([CHROMIUM, *flags, "--dump-dom", page.as_uri()], capture_output=True, text=True,
                         timeout=120).stdout
    assert dom.count("<img") >= 5 and 'id="stage-bumps"' in dom and "data:image/png;base64," in dom
    shot = tmp_path / "shot.png"
    subprocess.run([CHROMIUM, *flags, f"--screenshot={shot}", "--window-size=1200,2400", page.as_uri()],
                   capture_output=True, timeout=120)
    assert shot.stat().st_size > 20_000  # a real page, not a blank one
