"""Trial workers forked from a warm process instead of started cold.

A fresh Python spends about 5 s importing torch, tensordict (which imports torch._dynamo), rsl-rl,
MuJoCo and MotrixSim before a trial's first heartbeat; that was most of the 9-10 s the orchestrator
cost each trial (docs/benchmarks.md, "Orchestration overhead"). A forkserver (one per launching
process) imports them once; each worker is a fork of it and otherwise what a subprocess was: its own
process and session (signalled as a group), its own environment, working folder and log, the same
`worker.main`, and an exit code (negative: killed by that signal).

The server imports modules only: no database connection, no physics, no torch thread pool exists
before the fork (each child sizes its pools to the cores it is given, `starter_kit.threads`).
"""

from __future__ import annotations

import ctypes
import multiprocessing
import multiprocessing.forkserver
import os
import signal
import sys
from pathlib import Path

PRELOAD = ("starter_kit_schedule.worker", "starter_kit_schedule.trainer.trainer",
           "starter_kit_schedule.trainer.evaluate", "starter_kit_schedule.trials")
_context = None


def _forkserver():
    global _context
    if _context is None:
        _context = multiprocessing.get_context("forkserver")
        _context.set_forkserver_preload(list(PRELOAD))
    return _context


def warm_up() -> None:
    """Start the forkserver now: its imports then overlap the launcher's own start-up."""
    _forkserver()
    multiprocessing.forkserver.ensure_running()


def die_with_parent() -> None:
    """This process gets SIGKILL when its parent ends (Linux: PR_SET_PDEATHSIG)."""
    ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGKILL)


def _serve(worker_args: list[str], cwd: str, env: dict[str, str], log: str, tied: bool) -> None:
    """In the fork: become the worker."""
    os.setsid()
    if tied:
        die_with_parent()
    fd = os.open(log, os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o644)
    os.dup2(fd, 1)
    os.dup2(fd, 2)
    os.close(fd)
    os.chdir(cwd)
    os.environ.clear()  # exactly the environment a subprocess would have been given
    os.environ.update(env)
    from starter_kit_schedule import worker

    code = worker.main(worker_args)
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)  # no interpreter teardown: the trial's rows are committed, its files closed


def kill_group(pid: int | None, sig: int = signal.SIGKILL) -> None:
    """Signal a local worker's whole session; a process that leads none (a fork before its setsid)
    alone, never the group it would share with its launcher."""
    if not pid:
        return
    try:
        if os.getpgid(pid) == pid:
            os.killpg(pid, sig)
        else:
            os.kill(pid, sig)
    except (ProcessLookupError, PermissionError):
        pass


class WarmWorker:
    """A running worker; `poll`, `signal` and `wait` behave as `subprocess.Popen`'s do."""

    def __init__(self, worker_args: list[str], log: Path, env: dict[str, str], cwd: Path | None = None,
                 tied_to_parent: bool = False):
        """tied_to_parent: the worker dies when the forkserver does, i.e. when the process that
        launched it ends (a Ray task); otherwise it outlives it, as an orphan a resume finds."""
        # daemon: an orchestrator that exits without ending its trials ends them (SIGTERM), not waits
        self._proc = _forkserver().Process(target=_serve, daemon=True, args=(
            list(worker_args), str(cwd or Path.cwd()), dict(env), str(log), tied_to_parent))
        self._proc.start()
        self.pid = self._proc.pid

    def poll(self) -> int | None:
        return self._proc.exitcode

    def signal(self, sig: int) -> None:
        kill_group(self.pid, sig)

    def wait(self) -> int:
        self._proc.join()
        return self._proc.exitcode
