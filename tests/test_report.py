"""The HTML campaign report, rendered from a small recorded campaign and loaded in headless Chromium."""

import os
import shutil
import subprocess

import pytest

from starter_kit_schedule.plan import load_plan
from starter_kit_schedule.report import build
from starter_kit_schedule.campaign_setup import create_campaign

from helpers import recorded_campaign

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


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
    assert 'data-section="levels"' in page and "levels_bumps.png" in pngs and "levels_flat.png" not in pngs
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


def test_status_shows_each_trials_terrain_levels(tmp_path):
    from starter_kit_schedule.cli.common import fmt_levels
    from starter_kit_schedule.status import report

    trials = report(recorded_campaign(tmp_path), "rec")["trials"]
    leveled = [t for t in trials if t["levels"]]
    assert [(t["stage"], t["levels"]) for t in leveled] == [("bumps", [(1000, [16, 0, 0]), (2000, [9, 5, 2])])]
    assert fmt_levels(leveled[0]["levels"]) == "0.6 / 2 [9 5 2]" and fmt_levels([]) == "—"


def test_a_course_champion_shows_where_its_points_are_won_and_lost(tmp_path):
    from starter_kit_schedule.db import repo

    store = recorded_campaign(tmp_path)
    course = {"mean": 5.2, "max_points": 20, "finish_rate": 0.1, "item_rates": {"smiley_1": 0.8, "packet_3": 0.0},
              "falls_by_element": {"bump_field": 7, "ramp_1": 2}}
    with store.session() as s:
        flat = repo.campaign(s, "rec").stages[0]
        repo.add_evaluation(s, flat.champion_checkpoint_id, "reeval", "vbot_navigation_section01", 2, 8, "course_mean",
                            5.2, {"fall_rate": 0.3, "course": course})
    page = build(store, "rec")
    assert "smiley 1 80%, packet 3 0%" in page and "bump field 7, ramp 1 2" in page


def test_status_warns_when_a_running_trials_deadline_comes_before_its_planned_steps(tmp_path):
    """course-10's stairs trial: 150 M steps planned, a deadline its rate reaches near 60 M. The rate
    counts this run's steps only (a trial that went on from a lost run's checkpoint started there)."""
    from datetime import datetime, timedelta, timezone

    from starter_kit_schedule.db import repo
    from starter_kit_schedule.db.models import Trial
    from starter_kit_schedule.states import TrialStatus
    from starter_kit_schedule.status import report

    store = recorded_campaign(tmp_path)
    now = datetime.now(timezone.utc)
    with store.session() as s:
        bumps = repo.campaign(s, "rec").stages[1]
        for k, (steps, deadline_s) in enumerate(((150_000_000, 3 * 3600.0), (1_300_000, 3 * 3600.0))):
            t = Trial(stage_id=bumps.id, params={"learning_rate": 1e-4}, reward_variant="course_s1_v1", seed=20 + k,
                      steps=steps, status=TrialStatus.RUNNING, deadline_s=deadline_s, started_at=now - timedelta(hours=1),
                      heartbeat_at=now, env_steps=1_000_000 + 3_600_000)
            s.add(t)
            s.flush()
            ck = repo.add_checkpoint(s, t.id, str(tmp_path / f"lost_{k}.pt"), 40, 1_000_000, "periodic", {})
            ck.created_at = now - timedelta(hours=2)  # the lost run's, before this one started: 1 M not counted
    warned = [w for w in report(store, "rec")["warnings"] if "deadline" in w]
    assert len(warned) == 1 and "near 11.8 M of its 150.0 M steps (1,000 steps/s)" in warned[0], warned
    assert "automl resume rec --budget-hours H" in warned[0]
