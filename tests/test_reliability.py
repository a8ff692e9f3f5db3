"""Crash recovery and concurrency, small: the budget clock across SIGKILLs, trials neither lost nor
counted twice, no lock errors with several writers on one SQLite file. `automl bench reliability`
runs the same at full size."""

import random
import shutil
import signal
from datetime import datetime, timedelta, timezone
from pathlib import Path

import pytest

from starter_kit_schedule import reliability as rel
from starter_kit_schedule.db import repo
from starter_kit_schedule.db.models import Event, Trial
from starter_kit_schedule.db.store import Store
from starter_kit_schedule.decisions import unclocked_s
from starter_kit_schedule.plan import load_plan
from starter_kit_schedule.campaign_setup import create_campaign
from starter_kit_schedule.scheduler import CHARGE_S, Scheduler, make_executor

pytestmark = pytest.mark.serial  # kill moments and the budget clock, to the second

KILLS = 3  # of the orchestrator, and as many of a worker
SEED = 33  # of the kill moments: a failure is replayed by the same seed
KILL_SPAN_S = 25.0  # the moments fall within this: the 4× smoke campaign of warm-forked workers runs longer quiet


def test_unclocked_time_is_the_beats_after_the_last_charge():
    t0 = datetime(2026, 1, 1, tzinfo=timezone.utc)
    assert unclocked_s(t0, t0 + timedelta(seconds=42.5)) == 42.5
    assert unclocked_s(t0, t0 - timedelta(seconds=3)) == 0.0  # the clock already ran past the beat
    assert unclocked_s(None, t0) == unclocked_s(t0, None) == 0.0


def test_recover_charges_a_dead_trial_up_to_its_last_heartbeat_once(tmp_path):
    store = Store(f"sqlite:///{tmp_path / 'db.sqlite'}")
    create_campaign(store, load_plan("smoke"), "full", 0.25, "c", tmp_path / "runs")
    t0 = datetime.now(timezone.utc) - timedelta(minutes=5)
    with store.session() as s:
        camp = repo.campaign(s, "c")
        flat = camp.stages[0]
        flat.status, camp.clock_at = "running", t0
        repo.charge(s, "c", flat.id, 60.0, t0)  # what the dead orchestrator had charged
        s.add(Trial(stage_id=flat.id, kind="retrain", params={}, reward_variant="flat_nav_v3", seed=1, steps=1,
                    status="running", heartbeat_at=t0 + timedelta(seconds=42)))
    sched = Scheduler(store, "c")
    assert sched.recover() == 1
    assert sched.recover() == 0  # a second resume finds nothing left to charge
    with store.session() as s:
        camp = repo.campaign(s, "c")
        assert camp.spent_s == pytest.approx(102.0) and camp.stages[0].spent_s == pytest.approx(102.0)
        (t,) = camp.stages[0].trials
        assert t.status == "failed" and t.kind == "lost" and "re-queued" in t.error


@pytest.fixture(scope="module")
def killed(tmp_path_factory):
    """One campaign whose orchestrator is SIGKILLed and resumed, and one whose workers are
    SIGKILLed, at random moments while a worker trains; both at once on one database."""
    work = tmp_path_factory.mktemp("kills")
    db = f"sqlite:///{work / 'automl.db'}"
    rng = random.Random(SEED)
    # 4× longer trials: on an idle machine a smoke campaign of warm workers ended (15 s) before its kills
    stages = tuple(st.model_copy(update={"steps_per_trial": 4 * st.steps_per_trial}) for st in load_plan("smoke").stages)
    plan = rel.smoke_plan(work / "smoke_long.yaml", stages=stages)
    worker_plan = rel.smoke_plan(work / "smoke.yaml", stages=stages, max_consecutive_failures=KILLS + 1)  # kills: no failures
    runs = rel.run_pair(db, work, [
        {"name": "orchestrator", "target": "orchestrator", "moments": rel.kill_moments(rng, KILLS, KILL_SPAN_S),
         "training": True, "plan": plan, "timeout_s": 600.0},
        {"name": "worker", "target": "worker", "moments": rel.kill_moments(rng, KILLS, KILL_SPAN_S),
         "training": True, "plan": worker_plan, "timeout_s": 600.0}])
    return {r.name: r for r in runs}, work


@pytest.mark.parametrize("target", ["orchestrator", "worker"])
def test_killed_campaigns_complete_with_every_trial_once(killed, target):
    run = killed[0][target]
    assert run.kills == KILLS, run
    assert run.problems == [] and run.status == "completed", run
    assert run.completed_trials == 4 and run.lost_trials == 0 and run.double_trials == 0, run
    assert run.lock_errors == 0, run  # two campaigns, their workers and resumes wrote one file at once
    assert rel.integrity(killed[1] / "automl.db") == "ok"


def test_the_clock_holds_across_killed_orchestrators(killed):
    """Charged as time passes, and up to the orphaned worker's last beat on resume: a kill loses at
    most CHARGE_S, and a resume charges no more than the orphan ran after the kill."""
    runs = killed[0]
    o = runs["orchestrator"]
    assert len(o.segments) == KILLS + 1
    assert -CHARGE_S * KILLS - 2.0 <= o.clock_error_s <= o.orphan_s + 2.0, (o.clock_s, o.running_s, o.orphan_s)
    w = runs["worker"]  # its orchestrator never died: the clock is the wall time while a stage ran
    assert abs(w.clock_error_s) <= 3.0, (w.clock_s, w.running_s)


def test_concurrent_writers_lose_no_rows_and_meet_no_lock(tmp_path):
    db = f"sqlite:///{tmp_path / 'automl.db'}"
    run = rel.concurrent_writers(db, tmp_path, writers=3, seconds=5.0)
    assert run.problems == [] and run.commits > 300, run
    assert run.lock_errors == 0 and run.lost_rows == 0, run
    assert rel.integrity(tmp_path / "automl.db") == "ok"


def test_a_transaction_cut_off_by_a_lost_connection_runs_again_and_others_errors_do_not(tmp_path):
    from sqlalchemy.exc import OperationalError

    store = Store(f"sqlite:///{tmp_path / 'a.db'}")
    create_campaign(store, load_plan("smoke"), "full", 1.0, "c", tmp_path / "runs")
    calls = []

    def cut_once(s):
        calls.append(1)
        repo.add_event(s, "c", "probe", f"attempt {len(calls)}")
        if len(calls) == 1:  # the server went away mid-transaction: nothing of this attempt is kept
            raise OperationalError("SELECT 1", {}, Exception("terminating connection"), connection_invalidated=True)
        return len(calls)

    assert store.transact(cut_once) == 2
    with store.session() as s:
        probes = [e.message for e in s.query(Event).filter_by(campaign_id="c", kind="probe")]
    assert probes == ["attempt 2"]

    def broken(s):
        calls.append(1)
        raise OperationalError("SELECT 1", {}, Exception("syntax error"))

    calls.clear()
    with pytest.raises(OperationalError):
        store.transact(broken)
    assert len(calls) == 1


class _FilesLostOnce:
    """The local executor, except that the first trial comes back as from a node lost after its worker
    finished: killed, its run folder's checkpoints never copied back."""

    def __init__(self, inner):
        self.inner, self.parallel, self.cpus_per_trial = inner, inner.parallel, inner.cpus_per_trial
        self.lost: int | None = None

    def launch(self, launch):
        proc = self.inner.launch(launch)
        if self.lost is not None:
            return proc
        self.lost = launch.trial_id
        return _KilledAfterFinishing(proc, Path(launch.run_dir))

    def close(self):
        self.inner.close()


class _KilledAfterFinishing:
    def __init__(self, proc, run_dir: Path):
        self.proc, self.run_dir, self.pid = proc, run_dir, proc.pid

    def poll(self):
        return None if self.proc.poll() is None else self._lost()

    def wait(self):
        self.proc.wait()
        return self._lost()

    def signal(self, sig):
        self.proc.signal(sig)

    def _lost(self) -> int:
        shutil.rmtree(self.run_dir / "checkpoints", ignore_errors=True)
        return -signal.SIGKILL


def test_a_trial_whose_files_never_came_back_is_re_queued_not_counted(tmp_path):
    """CI, 2026-12-24: a node died between its worker's end and the return of its files; the trial
    counted as completed and the stage's re-evaluation failed on its missing checkpoint."""
    plan = load_plan("smoke")
    plan = plan.model_copy(update={"stages": (plan.stages[0].model_copy(update={"trials": 1, "top_k": 1}),)})
    store = Store(f"sqlite:///{tmp_path / 'db.sqlite'}")
    create_campaign(store, plan, "stage", 0.2, "gone", tmp_path / "runs")
    sched = Scheduler(store, "gone")
    sched._executor = _FilesLostOnce(make_executor(plan.execution))
    assert sched.run() == "completed"
    with store.session() as s:
        trials = repo.campaign(s, "gone").stages[0].trials
        (lost,) = [t for t in trials if t.kind == "lost"]
        assert lost.id == sched._executor.lost and "before its files reached" in lost.error
        (done,) = [t for t in trials if t.kind == "search"]
        assert done.status == "completed" and done.checkpoints
        assert all(Path(c.path).is_file() for c in done.checkpoints if not c.deleted)
