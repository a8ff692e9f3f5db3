"""Where a trial's worker runs: a local process (the embedded default) or a Ray task on a cluster
(`cluster.py`, the module that owns Ray). Both give the scheduler the same handle: poll for the
exit code, signal it, wait for it. The worker itself (`worker.py`) is the same program either way,
and writes its progress to the campaign database, which every node reaches by its URL."""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

from starter_kit.threads import CPUS_ENV, owned_cpus
from starter_kit_schedule.warm_workers import WarmWorker, warm_up


class ClusterError(Exception):
    """A cluster that cannot be joined or cannot run the trial (bad input); the message says why."""


class TrialProcess(Protocol):
    pid: int | None  # a local process group to kill after a crash; None when it lives elsewhere

    def poll(self) -> int | None: ...  # the exit code once it ended (negative: killed by that signal)

    def signal(self, sig: int) -> None: ...

    def wait(self) -> int: ...


@dataclass(frozen=True)
class Launch:
    """One trial to run: the worker's arguments and what it may use."""

    trial_id: int
    db_url: str
    run_dir: Path
    cpus: int
    inputs: tuple[Path, ...] = ()  # files the trial reads (its warm start): a remote node gets copies


def worker_args(db_url: str, trial_id: int) -> list[str]:
    """The worker's arguments (`python -m starter_kit_schedule.worker ARGS` runs one by hand)."""
    return ["--db", db_url, "--trial", str(trial_id)]


class LocalExecutor:
    """Workers as processes of this box (forked warm: `warm_workers`), `parallel` at a time, sharing this box's cores."""

    name = "local"

    def __init__(self, parallel: int = 1, cpus_per_trial: int | None = None):
        self.parallel = parallel
        self.cpus_per_trial = cpus_per_trial or max(1, owned_cpus() // parallel)  # this process's share, split
        warm_up()

    def launch(self, launch: Launch) -> TrialProcess:
        launch.run_dir.mkdir(parents=True, exist_ok=True)
        env = {**os.environ, CPUS_ENV: str(launch.cpus)}  # its share of the box (starter_kit.threads)
        return WarmWorker(worker_args(launch.db_url, launch.trial_id), launch.run_dir / "worker.log", env)

    def close(self) -> None:
        pass
