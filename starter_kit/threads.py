"""The cores this process owns, and thread pools sized to them.

Two busy processes on one box each get their share only if neither one's idle threads spin:
torch's OpenMP threads spin-wait by default, and a training beside one other busy process fell from
8.0k to 2.5k steps/s (4.5k with `OMP_WAIT_POLICY=PASSIVE`; `automl bench share` measures it). So
every process waits passively, and sizes each pool (torch, OpenMP/BLAS, mujoco.batch) to the cores
it owns: `MOTRIX_CPUS` when set (the orchestrator gives a trial its share that way), else its CPU
affinity (`taskset`, a cgroup cpuset).
"""

from __future__ import annotations

import os

CPUS_ENV = "MOTRIX_CPUS"
_POOL_VARS = ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS")


class CpuConfigError(ValueError):
    """A bad MOTRIX_CPUS value."""


def owned_cpus() -> int:
    """How many cores this process may keep busy."""
    available = len(os.sched_getaffinity(0))
    raw = os.environ.get(CPUS_ENV, "").strip()
    if not raw:
        return available
    try:
        n = int(raw)
    except ValueError:
        n = 0
    if n < 1:
        raise CpuConfigError(f"{CPUS_ENV}={raw!r}: expected a whole number of cores ≥ 1 (this process may use "
                             f"{available})")
    return min(n, available)


def configure_process() -> None:
    """Set the thread-pool environment before torch or numpy's BLAS load (they read it once at load).

    The pools get the owned cores, always: a child inherits its parent's values, which were sized
    for the parent (say how many cores with MOTRIX_CPUS or taskset). A wait policy the user chose
    is kept; the default is passive."""
    os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
    try:
        n = str(owned_cpus())
    except CpuConfigError:  # reported, as one line, where a command asks for its cores
        return
    for var in _POOL_VARS:
        os.environ[var] = n
