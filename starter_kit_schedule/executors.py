"""Where a trial's worker runs: a local subprocess (the embedded default) or a Ray task on a cluster
(`cluster.py`, the module that owns Ray). Both give the scheduler the same handle: poll for the
exit code, signal it, wait for it. The worker itself (`worker.py`) is the same program either way,
and writes its progress to the campaign database, which every node reaches by its URL."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

from starter_kit.threads import CPUS_ENV, owned_cpus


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


def worker_argv(db_url: str, trial_id: int, python: str = sys.executable) -> list[str]:
    """The worker's command line (on a remote node, with that node's Python)."""
    return [python, "-m", "starter_kit_schedule.worker", "--db", db_url, "--trial", str(trial_id)]


class _LocalProcess:
    def __init__(self, launch: Launch):
        launch.run_dir.mkdir(parents=True, exist_ok=True)
        self._log = open(launch.run_dir / "worker.log", "ab")
        env = {**os.environ, CPUS_ENV: str(launch.cpus)}  # its share of the box (starter_kit.threads)
        self._proc = subprocess.Popen(worker_argv(launch.db_url, launch.trial_id), stdout=self._log,
                                      stderr=subprocess.STDOUT,
                                      start_new_session=True, env=env)
        self.pid = self._proc.pid

    def poll(self) -> int | None:
        code = self._proc.poll()
        if code is not None:
            self._log.close()
        return code

    def signal(self, sig: int) -> None:
        kill_group(self.pid, sig)

    def wait(self) -> int:
        code = self._proc.wait()
        self._log.close()
        return code


class LocalExecutor:
    """Workers as subprocesses of the orchestrator, `parallel` at a time, sharing this box's cores."""

    name = "local"

    def __init__(self, parallel: int = 1, cpus_per_trial: int | None = None):
        self.parallel = parallel
        self.cpus_per_trial = cpus_per_trial or max(1, owned_cpus() // parallel)  # this process's share, split

    def launch(self, launch: Launch) -> TrialProcess:
        return _LocalProcess(launch)

    def close(self) -> None:
        pass


def kill_group(pid: int | None, sig: int = signal.SIGKILL) -> None:
    """Signal a local worker's whole process group (it runs in its own session)."""
    if not pid:
        return
    try:
        os.killpg(os.getpgid(pid), sig)
    except (ProcessLookupError, PermissionError):
        pass
