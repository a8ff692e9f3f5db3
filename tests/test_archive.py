"""`automl archive` / `automl restore`: a campaign killed on one machine goes on on another."""

import json
import os
import shutil
import signal
import subprocess
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from helpers import campaign_cmd, check_finished_campaign, long_smoke, recorded_campaign
from starter_kit_schedule.archive import carried_checkpoints
from starter_kit_schedule.cli import app
from starter_kit_schedule.db import repo
from starter_kit_schedule.db.store import Store
from starter_kit_schedule.warm_workers import kill_group


def _kill_once_archived(store, proc, name: str, archive: Path) -> int:
    """Kill the orchestrator and its worker (a machine gone) once the campaign's archive holds the resume
    point of a running trial that has saved two checkpoints; returns that trial's id."""
    deadline = time.time() + 120
    while time.time() < deadline:
        with store.session() as s:
            camp = repo.campaign(s, name)
            running = [t for st in camp.stages for t in st.trials if t.status == "running" and len(t.checkpoints) >= 2
                       ] if camp else []
        try:
            packed = [f["path"] for f in json.loads((archive / "manifest.json").read_text())["files"]]
        except (OSError, ValueError):
            packed = []
        for t in running:
            if f"{t.run_dir}/checkpoints/latest.pt" in packed:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()
                kill_group(t.pid)
                return t.id
        time.sleep(0.1)
    proc.kill()
    pytest.fail("the archive never held a running trial's resume point")


def test_a_campaign_killed_on_one_machine_is_restored_from_its_archive_on_another_and_goes_on(tmp_path, monkeypatch):
    first, second, archive = tmp_path / "machine_a", tmp_path / "machine_b", tmp_path / "archive"
    first.mkdir(), second.mkdir()
    monkeypatch.chdir(first)
    db = "sqlite:///runs/automl.db"  # relative, as the default is: the paths recorded are the run folder's
    Path("runs").mkdir()
    store = Store(db)
    plan = long_smoke(tmp_path)
    plan.write_text(plan.read_text() + "execution: {archive_every_s: 0}\n")  # renewed at each new checkpoint
    proc = subprocess.Popen(campaign_cmd(db, "c1", "--archive-to", str(archive), plan=plan), start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    killed = _kill_once_archived(store, proc, "c1", archive)
    res = CliRunner().invoke(app, ["archive", "c1", "--to", str(archive), "--db", db])
    assert res.exit_code == 0, res.output  # by hand too: an archive of the same campaign is replaced
    store.dispose()
    shutil.rmtree(first)  # the machine and its runs/ are gone
    monkeypatch.chdir(second)
    res = CliRunner().invoke(app, ["restore", str(archive)])
    assert res.exit_code == 0, res.output
    res = CliRunner().invoke(app, ["resume", "c1"])
    assert res.exit_code == 0, res.output
    store = Store(db)
    check_finished_campaign(store, "c1")
    with store.session() as s:
        lost = repo.trial(s, killed)
        assert lost.kind == "lost" and lost.pid is None
        taken = [e for e in repo.events(s, "c1") if e.kind == "trial_resumed"]
        assert taken and f"lost trial {killed}'s last checkpoint" in taken[0].message
        heir = [t for t in lost.stage.trials if t.run_dir == lost.run_dir and t.id != killed]
        assert heir and heir[0].status == "completed"
        iterations = [c.iteration for c in heir[0].checkpoints]  # the lost run's, then its own: none saved twice
        assert len(iterations) > 2 and iterations == sorted(set(iterations))
    assert json.loads((archive / "manifest.json").read_text())["campaign"] == "c1"  # kept there on this machine too
    with Store(f"sqlite:///{archive / 'campaign.db'}", readonly=True).session() as s:
        assert repo.campaign(s, "c1").status == "completed"


def _rows(checkpoints, evaluations=(), champion=None, warm=None):
    return {"stages": [{"champion_checkpoint_id": champion}], "trials": [{"warm_start_checkpoint_id": warm}],
            "checkpoints": [dict(zip(("id", "trial_id", "iteration", "kind", "deleted"), c)) for c in checkpoints],
            "evaluations": [{"checkpoint_id": ck, "score": sc} for ck, sc in evaluations]}


def test_an_archive_carries_champions_starts_finals_best_and_latest_and_nothing_deleted():
    cks = [(1, 1, 10, "periodic", False), (2, 1, 20, "periodic", False), (3, 1, 30, "periodic", False),
           (4, 1, 40, "final", False), (5, 2, 10, "periodic", False), (6, 2, 20, "periodic", False),
           (7, 2, 30, "periodic", True), (8, 3, 5, "periodic", False)]
    rows = _rows(cks, evaluations=[(2, 0.9), (3, 0.1), (5, 0.8), (6, 0.2), (7, 5.0)], champion=1, warm=8)
    # trial 1: champion 1, best 2, final 4 (its latest too); trial 2: best 5, latest 6 (7 deleted); trial 3: its start
    assert carried_checkpoints(rows) == {1, 2, 4, 5, 6, 8}
    assert carried_checkpoints(_rows(cks, champion=7)) == {4, 6, 8}  # a deleted file is not carried, even a champion's


def _archived(tmp_path, monkeypatch):
    """The recorded two-stage campaign with real files under its run folder, archived."""
    monkeypatch.chdir(tmp_path)
    store = recorded_campaign(tmp_path)
    with store.session() as s:
        for ck in repo.campaign_checkpoints(s, "rec"):
            ck.path = str(Path("runs") / f"t{ck.trial_id}" / f"model_{ck.iteration}.pt")
            Path(ck.path).parent.mkdir(parents=True, exist_ok=True)
            Path(ck.path).write_bytes(os.urandom(64))
    res = CliRunner().invoke(app, ["archive", "rec", "--to", "arch", "--db", f"sqlite:///{tmp_path / 'db.sqlite'}"])
    assert res.exit_code == 0, res.output
    return store, tmp_path / "arch"


def test_restore_refuses_a_database_that_holds_its_ids_and_a_different_file_and_writes_nothing(tmp_path, monkeypatch):
    store, arch = _archived(tmp_path, monkeypatch)
    manifest = json.loads((arch / "manifest.json").read_text())
    assert manifest["checkpoints"] == {"carried": 5, "recorded": 11} and len(manifest["files"]) == 5
    res = CliRunner().invoke(app, ["restore", str(arch), "--db", f"sqlite:///{tmp_path / 'db.sqlite'}"])
    assert res.exit_code == 2 and "already holds campaign 'rec'" in res.stderr and "--db sqlite:///runs/rec.db" in res.stderr
    fresh = f"sqlite:///{tmp_path / 'fresh.db'}"
    shutil.rmtree("runs")
    target = Path(manifest["files"][0]["path"])
    target.parent.mkdir(parents=True)
    target.write_bytes(b"the user's own file")
    res = CliRunner().invoke(app, ["restore", str(arch), "--db", fresh])
    assert res.exit_code == 2 and str(target) in res.stderr and "different file" in res.stderr
    assert target.read_bytes() == b"the user's own file" and sorted(Path("runs").rglob("*.pt")) == [target]
    with Store(fresh).session() as s:
        assert repo.campaigns(s) == []
    target.unlink()
    res = CliRunner().invoke(app, ["restore", str(arch), "--db", fresh])
    assert res.exit_code == 0, res.output
    with Store(fresh).session() as s:
        kept = [ck for ck in repo.campaign_checkpoints(s, "rec") if not ck.deleted]
        assert len(kept) == 5 and all(Path(ck.path).is_file() for ck in kept)
        assert repo.stage(s, "rec", "flat").champion_checkpoint_id in {ck.id for ck in kept}
        assert len(repo.events(s, "rec")) == len(json.loads(CliRunner().invoke(
            app, ["status", "rec", "--db", fresh, "--json"]).stdout)["events"])


def test_a_tampered_archive_and_a_foreign_folder_are_refused(tmp_path, monkeypatch):
    store, arch = _archived(tmp_path, monkeypatch)
    packed = next((arch / "files").rglob("*.pt"))
    packed.write_bytes(b"changed")
    shutil.rmtree("runs")
    res = CliRunner().invoke(app, ["restore", str(arch), "--db", f"sqlite:///{tmp_path / 'fresh.db'}"])
    assert res.exit_code == 2 and str(packed) in res.stderr and "changed since it was archived" in res.stderr
    assert not Path("runs").exists()
    other = tmp_path / "notes"
    other.mkdir()
    (other / "plan.txt").write_text("mine")
    res = CliRunner().invoke(app, ["archive", "rec", "--to", str(other), "--db", f"sqlite:///{tmp_path / 'db.sqlite'}"])
    assert res.exit_code == 2 and "holds something other than a campaign archive" in res.stderr
    assert [p.name for p in other.iterdir()] == ["plan.txt"]
    res = CliRunner().invoke(app, ["archive", "nope", "--to", "x", "--db", f"sqlite:///{tmp_path / 'db.sqlite'}"])
    assert res.exit_code == 2 and "unknown campaign 'nope'" in res.stderr and not Path("x").exists()
    monkeypatch.chdir(other)  # its run folder gone from here: refused, not archived empty
    res = CliRunner().invoke(app, ["archive", "rec", "--to", "y", "--db", f"sqlite:///{tmp_path / 'db.sqlite'}"])
    assert res.exit_code == 2 and "is not here" in res.stderr and not Path("y").exists()
