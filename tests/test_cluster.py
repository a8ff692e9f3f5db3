"""Several machines (issue 36): the smoke plan's trials two at a time as Ray tasks on a two-node
cluster, the campaign database on PostgreSQL — end to end, through a PostgreSQL restart, a
`kill -9` of the orchestrator, the loss of a worker node, and four writers at once.

They need a PostgreSQL server (MOTRIX_TEST_PG: a URL whose role may create databases) and a Ray
cluster of two nodes (MOTRIX_TEST_RAY: its address), which `.ci/run` starts; without them they skip,
unless MOTRIX_REQUIRE_CLUSTER=1 (CI), where a missing service fails them."""

from __future__ import annotations

import os
import signal
import subprocess
import threading
import time
import uuid
from pathlib import Path

import pytest
from typer.testing import CliRunner

from helpers import ROOT, campaign_cmd, check_finished_campaign, long_smoke
from starter_kit_schedule.cli import app
from starter_kit_schedule.db import repo
from starter_kit_schedule.db.store import Store
from starter_kit_schedule.reliability import concurrent_writers
from starter_kit_schedule.states import TrialStatus

PG, RAY = os.environ.get("MOTRIX_TEST_PG"), os.environ.get("MOTRIX_TEST_RAY")
pytestmark = pytest.mark.cluster


@pytest.fixture
def pg(request):
    """A fresh database on the test server, dropped afterwards."""
    if not PG:
        _missing("MOTRIX_TEST_PG (a PostgreSQL URL)")
    import psycopg
    from sqlalchemy.engine import make_url

    server = make_url(PG)
    name = f"motrix_{uuid.uuid4().hex[:10]}"
    admin = dict(host=server.host, port=server.port or 5432, user=server.username, password=server.password,
                 dbname=server.database or "postgres", autocommit=True)
    with psycopg.connect(**admin) as conn:
        conn.execute(f"CREATE DATABASE {name}")
    yield server.set(database=name).render_as_string(hide_password=False)
    with psycopg.connect(**admin) as conn:
        conn.execute(f"DROP DATABASE IF EXISTS {name} WITH (FORCE)")


@pytest.fixture
def cluster():
    if not RAY:
        _missing("MOTRIX_TEST_RAY (a Ray cluster address)")
    return RAY


def _missing(what: str) -> None:
    if os.environ.get("MOTRIX_REQUIRE_CLUSTER") == "1":
        pytest.fail(f"{what} is not set; .ci/run starts the services")
    pytest.skip(f"{what} is not set")


def ray_args(address: str) -> list[str]:
    return ["--executor", "ray", "--ray-address", address, "--parallel", "2"]


def _running(store, name: str, n: int, timeout: float = 240.0, after: int = 0) -> list[int]:
    deadline = time.time() + timeout
    while time.time() < deadline:
        with store.session() as s:
            camp = repo.campaign(s, name)
            if camp is not None:
                ids = [t.id for st in camp.stages for t in st.trials if t.status == TrialStatus.RUNNING
                       and (t.iteration or 0) > 0 and t.id > after]
                if len(ids) >= n:
                    return ids
        time.sleep(0.5)
    pytest.fail(f"campaign {name} never had {n} trials training at once")


def test_two_trials_at_once_on_ray_with_postgres_through_a_database_restart(pg, cluster, tmp_path):
    store = Store(pg)
    before = set(Path("/tmp").glob("motrix_trial_*"))
    proc = subprocess.Popen(campaign_cmd(pg, "c1", *ray_args(cluster), plan=long_smoke(tmp_path)), cwd=tmp_path, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    _running(store, "c1", 2)  # both trials of the first stage train at once
    subprocess.run(["pg_ctlcluster", os.environ.get("MOTRIX_TEST_PG_VERSION", "15"), "main", "restart"],
                   check=True, timeout=120)
    out, _ = proc.communicate(timeout=600)
    assert proc.returncode == 0, out
    with store.session() as s:  # the head's run folder has every trial's files, unpacked at its own paths
        trials = [t for st in repo.campaign(s, "c1").stages for t in st.trials if t.kind == "search"]
        for t in trials:
            assert (tmp_path / t.run_dir / "worker.log").is_file()
            assert all((tmp_path / c.path).is_file() for c in t.checkpoints if not c.deleted)
        starts = sorted((t.started_at, t.finished_at) for t in trials if t.stage.name == "flat")
        assert starts[1][0] < starts[0][1]  # the two overlapped
    os.chdir(tmp_path)
    try:
        check_finished_campaign(store, "c1")
    finally:
        os.chdir(Path(__file__).resolve().parents[1])
    assert not set(Path("/tmp").glob("motrix_trial_*")) - before  # the nodes' scratch folders are gone


def _worker_raylet() -> int:
    """The pid of the raylet of the cluster's non-head node (the head's lists the __internal_head__ resource)."""
    pids = [int(p) for p in subprocess.run(["pgrep", "-f", "raylet/raylet"], capture_output=True,
                                           text=True).stdout.split()]
    workers = [p for p in pids if b"__internal_head__" not in Path(f"/proc/{p}/cmdline").read_bytes()]
    if not workers:
        pytest.fail(f"no worker node's raylet among the raylets {pids}")
    return workers[-1]


def test_killed_orchestrator_and_a_lost_node_lose_no_completed_trial(pg, cluster, tmp_path):
    store = Store(pg)
    proc = subprocess.Popen(campaign_cmd(pg, "c2", *ray_args(cluster), plan=long_smoke(tmp_path)), cwd=tmp_path, start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    killed = _running(store, "c2", 2)
    os.killpg(proc.pid, signal.SIGKILL)  # the orchestrator dies; Ray ends the tasks it owned
    proc.wait()
    lost_node = threading.Thread(target=_kill_a_node_once_trials_run, args=(store, max(killed)))
    lost_node.start()
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        res = CliRunner().invoke(app, ["resume", "c2", "--db", pg])
    finally:
        os.chdir(cwd)
        lost_node.join()
        _restart_worker_node(cluster)
    assert res.exit_code == 0, res.output
    os.chdir(tmp_path)
    try:
        check_finished_campaign(store, "c2")
    finally:
        os.chdir(cwd)
    with store.session() as s:
        lost = [t for st in repo.campaign(s, "c2").stages for t in st.trials if t.kind == "lost"]
        assert len(lost) >= 3  # two killed with the orchestrator, at least one with the node
        assert any("signal" in (t.error or "") for t in lost)


def _kill_a_node_once_trials_run(store, after: int) -> None:
    _running(store, "c2", 2, after=after)  # the resumed campaign's own trials, on both nodes
    os.kill(_worker_raylet(), signal.SIGKILL)


def _restart_worker_node(address: str) -> None:
    """Bring the cluster back to two nodes for the tests after this one."""
    ray = str(Path(os.environ.get("VIRTUAL_ENV", ".venv")) / "bin" / "ray")
    subprocess.run([ray if Path(ray).exists() else "ray", "start", "--address", address, "--num-cpus", "1"],
                   capture_output=True, timeout=120)


def test_four_writers_on_postgres_lose_nothing(pg, tmp_path):
    run = concurrent_writers(pg, tmp_path, writers=4, seconds=8.0)
    assert run.commits > 100 and run.lock_errors == 0 and run.lost_rows == 0, run.problems


def test_a_campaign_archived_from_sqlite_restores_onto_postgres_and_takes_new_rows(pg, tmp_path, monkeypatch):
    from helpers import recorded_campaign
    from starter_kit_schedule.db.models import Trial

    monkeypatch.chdir(tmp_path)
    recorded_campaign(tmp_path)
    (tmp_path / "runs").mkdir()  # its run folder (the recorded checkpoints have no files there: rows alone)
    res = CliRunner().invoke(app, ["archive", "rec", "--to", "arch", "--db", f"sqlite:///{tmp_path / 'db.sqlite'}"])
    assert res.exit_code == 0, res.output
    res = CliRunner().invoke(app, ["restore", "arch", "--db", pg])
    assert res.exit_code == 0, res.output
    store = Store(pg)
    with store.session() as s:
        flat = repo.stage(s, "rec", "flat")
        kept = [t.id for t in flat.trials]
        t = Trial(stage_id=flat.id, params={}, reward_variant="flat_nav_v3", seed=0, steps=1)
        s.add(t)
        s.flush()  # the server's id sequence was moved past the restored ids
        assert t.id > max(kept) and repo.add_checkpoint(s, t.id, "x.pt", 0, 0, "periodic", {}).id > 11
