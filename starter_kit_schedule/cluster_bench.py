"""`automl bench cluster`: orchestration overhead and the one-node / two-node speed-up, in one run.

Each case runs the same hp-search campaign (plan `bench_cluster`, four trials of one CPU) from a
fresh database and folder, as a user would (`automl --mode hp-search ...` in a subprocess). The work
is what the trials and re-evaluations record (their wall times); the overhead is the campaign's wall
time not explained by that work run K at a time.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from starter_kit_schedule.db import repo
from starter_kit_schedule.db.store import Store
from starter_kit_schedule.states import TrialKind

PLAN = Path(__file__).parent / "plans" / "bench_cluster.yaml"


@dataclass(frozen=True)
class BenchCase:
    name: str
    parallel: int
    executor_args: tuple[str, ...]


@dataclass(frozen=True)
class BenchRow:
    case: str
    parallel: int
    wall_s: float
    trial_s: float  # Σ trials' time from the worker's start to its end (training and every evaluation)
    reeval_s: float  # Σ re-evaluations' wall time
    trials: int
    start_s: float = 0.0  # the command's launch to its first trial's start: every slot idle
    finish_s: float = 0.0  # its last trial's end to the command's exit, re-evaluations included
    tail_s: float = 0.0  # per slot, idle at the end while another slot finished its last trial

    @property
    def ideal_s(self) -> float:
        """The work run K at a time with nothing in between (re-evaluations run on the head, serially)."""
        return self.trial_s / self.parallel + self.reeval_s

    @property
    def overhead(self) -> float:
        return (self.wall_s - self.ideal_s) / self.wall_s

    @property
    def unexplained_s(self) -> float:
        return self.wall_s - self.ideal_s

    @property
    def between_s(self) -> float:
        """The unexplained time that is neither the start, the tail nor the finish: the launches and
        bookkeeping between one trial and the next in the same slot."""
        return self.unexplained_s - self.start_s - self.tail_s - self.wind_down_s

    @property
    def wind_down_s(self) -> float:
        """The finish less the re-evaluations in it: naming the champion, closing the campaign, exiting."""
        return max(0.0, self.finish_s - self.reeval_s)

    @property
    def orchestration(self) -> float:
        """The overhead less the tail: what the orchestrator costs, not the trials' uneven lengths."""
        return (self.unexplained_s - self.tail_s) / self.wall_s


CASE_KEYS = ("serial", "ray-one", "ray-two")


def cases(ray_address: str | None, only: tuple[str, ...] = CASE_KEYS) -> list[BenchCase]:
    """The cases by key (serial: local; ray-one, ray-two: on the cluster, one and two at a time)."""
    every = {"serial": BenchCase("one node, serial (local)", 1, ("--executor", "local", "--cpus-per-trial", "1"))}
    if ray_address:
        every["ray-one"] = BenchCase("one trial at a time (ray)", 1, ("--executor", "ray", "--ray-address", ray_address))
        every["ray-two"] = BenchCase("two nodes, two at a time (ray)", 2,
                                     ("--executor", "ray", "--ray-address", ray_address, "--parallel", "2"))
    return [every[key] for key in only if key in every]


def run_case(case: BenchCase, db_url: str | None, steps: int | None = None, trials: int | None = None,
             budget_hours: float = 2.0) -> BenchRow:
    """One case's campaign, `trials` whole trials (None: the plan's four) of `steps` each."""
    work = Path(tempfile.mkdtemp(prefix="bench_cluster_"))
    db = db_url or f"sqlite:///{work / 'bench.db'}"
    name = f"bench-{int(time.time() * 1000) % 10**9}"
    plan = PLAN
    if steps is not None:  # a plan file with the trials' length changed
        text = PLAN.read_text().replace("steps_per_trial: 40960", f"steps_per_trial: {steps}")
        plan = work / "bench_cluster.yaml"
        plan.write_text(text)
    cmd = [sys.executable, "-m", "starter_kit_schedule.automl", "--mode", "hp-search", "--plan", str(plan),
           "--budget-hours", str(budget_hours), "--db", db, "--campaign", name, *case.executor_args,
           *(("--hp-trials", str(trials)) if trials is not None else ())]
    launched, started = time.time(), time.monotonic()
    proc = subprocess.run(cmd, cwd=work, capture_output=True, text=True)
    wall = time.monotonic() - started
    if proc.returncode != 0:
        raise RuntimeError(f"{case.name}: the campaign failed ({proc.returncode}): "
                           f"{(proc.stderr or proc.stdout).strip().splitlines()[-1:]}")
    store = Store(db, readonly=True)
    try:
        return _row(store, name, case, launched, wall)
    finally:
        store.dispose()
        shutil.rmtree(work, ignore_errors=True)  # the bench's own scratch campaign


def _row(store: Store, name: str, case: BenchCase, launched: float, wall: float) -> BenchRow:
    with store.session() as s:
        trials = [t for st in repo.campaign(s, name).stages for t in st.trials if t.kind == TrialKind.SEARCH]
        reeval = [e.metrics.get("wall_s", 0.0) for t in trials for c in t.checkpoints for e in c.evaluations
                  if e.kind == "reeval"]
        starts = [repo.as_utc(t.started_at).timestamp() for t in trials]
        ends = [repo.as_utc(t.finished_at).timestamp() for t in trials]
        worked = sum(e - b for b, e in zip(starts, ends))
        return BenchRow(case.name, case.parallel, wall, worked, sum(reeval), len(trials),
                        start_s=min(starts) - launched, finish_s=launched + wall - max(ends),
                        tail_s=tail_seconds(ends, case.parallel))


def tail_seconds(ends: list[float], parallel: int) -> float:
    """Per slot, the time it stood idle at the end: the last `parallel` trials to end ran one in each
    slot (a slot takes the next trial as soon as it is free), and each slot waited from its own last
    end to the campaign's last."""
    last = sorted(ends)[-parallel:]
    return sum(last[-1] - end for end in last) / parallel
