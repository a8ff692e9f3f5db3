"""Crash-recovery and concurrency figures for the campaign loop.

SIGKILL the orchestrator (then `automl resume`) or a trial's worker at random moments of a
campaign, and check what the database says afterwards; run several writers on one SQLite file at
once and count lock errors and rows. tests/test_reliability.py runs it small, `automl bench
reliability` at full size.
"""

from __future__ import annotations

import json
import os
import random
import signal
import sqlite3
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

from starter_kit_schedule.db import repo
from starter_kit_schedule.db.models import Trial, utcnow
from starter_kit_schedule.db.store import BusyError, Store
from starter_kit_schedule.states import CampaignStatus, StageStatus, TrialKind, TrialStatus

AUTOML = Path(__file__).resolve().parent / "automl.py"
LOCKED = "database is locked"
POLL_S = 0.2


def orchestrator_cmd(db: str, name: str, plan: str | Path = "smoke", budget_hours: float = 0.25) -> list[str]:
    return [sys.executable, str(AUTOML), "--mode", "full", "--plan", str(plan), "--budget-hours", str(budget_hours),
            "--db", db, "--campaign", name]


def resume_cmd(db: str, name: str) -> list[str]:
    return [sys.executable, str(AUTOML), "resume", name, "--db", db]


def smoke_plan(path: Path, **updates) -> Path:
    """The smoke plan with `updates`, as a plan file."""
    import yaml

    from starter_kit_schedule.plan import load_plan

    plan = load_plan("smoke").model_copy(update=updates)
    path.write_text(yaml.safe_dump(plan.model_dump(mode="json"), sort_keys=False))
    return path


def kill_moments(rng: random.Random, n: int, span_s: float, first_s: float = 1.0) -> list[float]:
    """n moments, seconds after a campaign starts, uniform over its run."""
    return sorted(rng.uniform(first_s, span_s) for _ in range(n))


@dataclass
class CampaignRun:
    """One campaign run to the end through the kills it was given, and what its database says."""

    name: str
    target: str | None  # "orchestrator", "worker" or None (no kills)
    kills: int = 0  # SIGKILLs that hit a live process
    segments: list[tuple[float, float]] = field(default_factory=list)  # each orchestrator's (start, end), epoch s
    kill_times: list[float] = field(default_factory=list)  # epoch s
    clock_starts: list[float] = field(default_factory=list)  # "stage_started" events, epoch s
    finished_at: float | None = None  # when the database says the campaign ended, epoch s
    clock_s: float = 0.0
    status: str = "?"
    completed_trials: int = 0
    lost_trials: int = 0  # seen complete during the run, not complete (or not counted) at the end
    double_trials: int = 0  # one trial's work counted twice (a given-up trial that completed too, Optuna)
    lock_errors: int = 0
    problems: list[str] = field(default_factory=list)

    @property
    def wall_s(self) -> float:
        """The orchestrators' lifetimes, summed."""
        return sum(end - start for start, end in self.segments)

    @property
    def running_s(self) -> float:
        """Wall time while a stage's clock ran: each orchestrator from its first stage (re)start to
        its end (the process start-up before it is no campaign time)."""
        total = 0.0
        for start, end in self.segments:
            first = min((c for c in self.clock_starts if start <= c <= end), default=None)
            if self.finished_at is not None and start <= self.finished_at <= end:
                end = self.finished_at  # not the interpreter's exit after it
            total += 0.0 if first is None else end - first
        return total

    @property
    def clock_error_s(self) -> float:
        return self.clock_s - self.running_s

    @property
    def orphan_s(self) -> float:
        """The most a resume may charge beyond `running_s`: from each kill to the next clock start
        (the orphaned worker trains, and beats, until the resume kills it)."""
        return sum(min((c for c in self.clock_starts if c >= k), default=k) - k for k in self.kill_times
                   if self.target == "orchestrator")


def _spawn(cmd: list[str], cwd: Path, log) -> subprocess.Popen:
    return subprocess.Popen(cmd, cwd=cwd, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)


def _running_worker(store: Store, name: str, training: bool) -> int | None:
    with store.session() as s:
        camp = repo.campaign(s, name)
        for t in repo.running_trials(s, name) if camp else []:
            if t.status == TrialStatus.RUNNING and t.pid and (t.iteration >= 1 or not training):
                return t.pid
    return None


def _complete_ids(store: Store, name: str) -> set[int]:
    with store.session() as s:
        if repo.campaign(s, name) is None:
            return set()
        return {t.id for st in repo.campaign(s, name).stages for t in st.trials
                if t.status == TrialStatus.COMPLETED and t.kind == TrialKind.SEARCH}


def run_campaign(store: Store, name: str, workdir: Path, plan: str | Path = "smoke", target: str | None = None,
                 moments: list[float] = (), training: bool = False, timeout_s: float = 900.0) -> CampaignRun:
    """Run a campaign as `automl` processes (cwd `workdir`) on the store's database, SIGKILLing its
    orchestrator or its running worker at each moment (seconds after the start); a killed
    orchestrator is resumed at once. training=True holds each kill until a worker is past its first
    iteration."""
    db = store.url
    run = CampaignRun(name, target)
    pending = list(moments)
    seen: set[int] = set()
    killed: set[int] = set()
    log = open(workdir / f"{name}.log", "ab")
    t0 = time.monotonic()
    proc, start = _spawn(orchestrator_cmd(db, name, plan), workdir, log), time.time()
    try:
        while True:
            seen |= _complete_ids(store, name)
            if proc.poll() is not None:
                run.segments.append((start, time.time()))
                if proc.returncode != 0:
                    run.problems.append(f"orchestrator exited with code {proc.returncode}")
                break
            if time.monotonic() - t0 > timeout_s:
                run.problems.append(f"not finished after {timeout_s:.0f} s")
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()
                run.segments.append((start, time.time()))
                break
            if pending and time.monotonic() - t0 >= pending[0]:
                if target == "orchestrator" and (not training or _running_worker(store, name, True)):
                    os.killpg(proc.pid, signal.SIGKILL)  # its worker, in a session of its own, lives on
                    proc.wait()
                    run.kill_times.append(time.time())
                    run.segments.append((start, run.kill_times[-1]))
                    run.kills += 1
                    pending.pop(0)
                    with store.session() as s:  # killed before it wrote the campaign: start it again
                        cmd = resume_cmd(db, name) if repo.campaign(s, name) else orchestrator_cmd(db, name, plan)
                    proc, start = _spawn(cmd, workdir, log), time.time()
                elif target == "worker" and (pid := _running_worker(store, name, training)) and pid not in killed:
                    try:
                        os.kill(pid, signal.SIGKILL)
                        killed.add(pid)
                        run.kill_times.append(time.time())
                        run.kills += 1
                        pending.pop(0)
                    except ProcessLookupError:  # it ended meanwhile: the next one
                        pass
            time.sleep(POLL_S)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
        log.close()
    _check(store, run, seen, workdir)
    return run


def _check(store: Store, run: CampaignRun, seen: set[int], workdir: Path) -> None:
    """What the database says after the run: completion, lost or doubled trials, the clock."""
    from starter_kit_schedule.plan import plan_from_json

    with store.session() as s:
        camp = repo.campaign(s, run.name)
        if camp is None:
            run.problems.append("no campaign row")
            return
        run.status, run.clock_s = str(camp.status), camp.spent_s
        if camp.status != CampaignStatus.RUNNING:
            run.finished_at = repo.as_utc(camp.updated_at).timestamp()
        if camp.status != CampaignStatus.COMPLETED:
            run.problems.append(f"campaign {camp.status}: {camp.message or ''}")
        plan = plan_from_json(camp.plan)
        root = workdir / camp.run_root  # relative to the orchestrator's working folder
        for st in camp.stages:
            search_trials = [t for t in st.trials if t.kind == TrialKind.SEARCH]
            complete = [t for t in search_trials if t.status == TrialStatus.COMPLETED]
            run.completed_trials += len(complete)
            want = plan.stage(st.name).trials
            if st.status != StageStatus.PROMOTED or len(complete) != want or len(search_trials) != want:
                run.problems.append(f"stage {st.name}: {st.status}, {len(complete)} of {len(search_trials)} "
                                    f"search trials completed, {want} planned")
            run.double_trials += sum(t.kind == TrialKind.LOST and t.status == TrialStatus.COMPLETED for t in st.trials)
            run.lock_errors += sum(LOCKED in (t.error or "") for t in st.trials)
        now_complete = {t.id for st in camp.stages for t in st.trials
                        if t.status == TrialStatus.COMPLETED and t.kind == TrialKind.SEARCH}
        run.lost_trials = len(seen - now_complete)
        run.clock_starts = [repo.as_utc(e.at).timestamp() for e in repo.events(s, run.name)
                            if e.kind == "stage_started"]
    logs = [workdir / f"{run.name}.log", *root.rglob("worker.log")]
    run.lock_errors += sum(p.read_text(errors="replace").count(LOCKED) for p in logs if p.is_file())


def run_pair(db: str, workdir: Path, jobs: list[dict]) -> list[CampaignRun]:
    """Several campaigns at once on one database (keyword arguments of run_campaign each), watched
    through one store (its engine serves the threads)."""
    store = Store(db)
    try:
        with ThreadPoolExecutor(len(jobs)) as pool:
            return list(pool.map(lambda job: run_campaign(store, workdir=workdir, **job), jobs))
    finally:
        store.dispose()


def integrity(path: Path) -> str:
    """SQLite's own check of a database file: "ok" or what it found."""
    con = sqlite3.connect(path)
    try:
        return "; ".join(row[0] for row in con.execute("PRAGMA integrity_check"))
    finally:
        con.close()


# ---------------------------------------------------------------- concurrent writers

@dataclass
class WriterRun:
    writers: int
    seconds: float
    commits: int = 0  # transactions committed, all writers
    lock_errors: int = 0
    lost_rows: int = 0  # rows a writer committed that the database does not hold
    problems: list[str] = field(default_factory=list)


def write_hard(db: str, name: str, seconds: float, ready=lambda: None) -> dict:
    """One writer: a campaign of its own, then trials written as the scheduler and a worker write
    them (insert, heartbeats, checkpoint + evaluation, clock charge + event, finish), one short
    transaction each, for `seconds` after ready() returns. Returns what it committed and how many
    lock errors it met."""
    from starter_kit_schedule.plan import load_plan
    from starter_kit_schedule.campaign_setup import create_campaign

    store = Store(db, migrate=False)
    create_campaign(store, load_plan("smoke"), "full", 1.0, name, Path("runs") / name)
    with store.session() as s:
        stage_id = repo.campaign(s, name).stages[0].id
    done = {"trials": 0, "beats": 0, "checkpoints": 0, "evaluations": 0, "events": 1, "charges": 0, "finished": 0}
    commits = locks = 0
    ready()
    end = time.monotonic() + seconds

    def tx(fn) -> bool:
        nonlocal commits, locks
        try:
            with store.session() as s:
                fn(s)
        except BusyError as err:
            if LOCKED not in str(err):
                raise
            locks += 1
            return False
        commits += 1
        return True

    while time.monotonic() < end:
        trial = Trial(stage_id=stage_id, kind=TrialKind.SEARCH, params={"learning_rate": 1e-3},
                      reward_variant="flat_nav_v3", seed=done["trials"], steps=1024, status=TrialStatus.RUNNING,
                      run_dir="-")
        if not tx(lambda s: s.add(trial)):
            continue
        done["trials"] += 1
        last = 0  # a trial's iteration is its last committed beat's
        for i in range(1, 6):
            last = i if tx(lambda s: repo.heartbeat(s, trial.id, i, 128 * i)) else last
        done["beats"] += last

        def evaluation(s):
            ck = repo.add_checkpoint(s, trial.id, "-", 5, 640, "final", {})
            repo.add_evaluation(s, ck.id, "final", "vbot_navigation_section001", 0, 8, "reach_rate", 0.5, {})

        if tx(evaluation):
            done["checkpoints"] += 1
            done["evaluations"] += 1

        def charge(s):
            repo.charge(s, name, stage_id, 0.01, utcnow())
            repo.add_event(s, name, "note", f"trial {trial.id} done")

        if tx(charge):
            done["charges"] += 1
            done["events"] += 1

        def finish(s):
            t = repo.trial(s, trial.id)
            t.status, t.score, t.finished_at = TrialStatus.COMPLETED, 0.5, utcnow()

        done["finished"] += tx(finish)
    store.dispose()
    return {"name": name, "done": done, "commits": commits, "locks": locks}


def concurrent_writers(db: str, workdir: Path, writers: int, seconds: float) -> WriterRun:
    """`writers` processes writing one database at once (write_hard each); then every row each
    says it committed is looked for."""
    Store(db).dispose()  # the schema first (migrations are no part of the race); closed before the next
    procs = [subprocess.Popen([sys.executable, "-m", "starter_kit_schedule.reliability", "writer", db,
                               f"writer-{i}", str(seconds)], cwd=workdir, stdin=subprocess.PIPE,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for i in range(writers)]
    for p in procs:  # all past their imports and campaign rows before any starts: they write at once
        p.stdout.readline()
    for p in procs:
        p.stdin.write("go\n")
        p.stdin.flush()
    run = WriterRun(writers, seconds)
    results = []
    for p in procs:
        out, err = p.communicate(timeout=seconds + 300)
        if p.returncode != 0:
            run.problems.append(f"writer exited {p.returncode}: {err.strip().splitlines()[-1:]}")
            run.lock_errors += err.count(LOCKED)
            continue
        results.append(json.loads(out.strip().splitlines()[-1]))
    store = Store(db, migrate=False)
    with store.session() as s:
        for r in results:
            run.commits += r["commits"]
            run.lock_errors += r["locks"]
            camp = repo.campaign(s, r["name"])
            trials = repo.stage_trials(s, camp.stages[0].id)
            found = {"trials": len(trials), "beats": sum(t.iteration for t in trials),
                     "checkpoints": sum(len(t.checkpoints) for t in trials),
                     "evaluations": sum(len(c.evaluations) for t in trials for c in t.checkpoints),
                     "events": len(repo.events(s, r["name"])), "charges": round(camp.spent_s / 0.01),
                     "finished": sum(t.status == TrialStatus.COMPLETED for t in trials)}
            for key, n in r["done"].items():
                if found[key] != n:
                    run.lost_rows += abs(n - found[key])
                    run.problems.append(f"{r['name']}: {key} committed {n}, found {found[key]}")
    store.dispose()
    return run


def main(argv: list[str]) -> int:
    if argv[:1] == ["writer"]:

        def ready() -> None:  # tell the parent, wait for its go
            print("ready", flush=True)
            sys.stdin.readline()

        print(json.dumps(write_hard(argv[1], argv[2], float(argv[3]), ready)))
        return 0
    print("usage: python -m starter_kit_schedule.reliability writer DB NAME SECONDS", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
