"""Trials as Ray tasks on a cluster — the one module that imports Ray.

A task asks Ray for the trial's CPUs (and GPUs), runs the ordinary worker (`worker.py`) in a scratch
folder of whichever node Ray picked, and returns the trial's run folder as a tar archive, which the
head unpacks at the same relative path under its working folder: no disk is shared. Files the trial
reads (its warm start) travel the other way, inside the task's arguments. The worker writes its
heartbeats, checkpoints and evaluations to the campaign database by URL (PostgreSQL across
machines; an SQLite file only when every node is this machine). A task whose node dies, or which
Ray cancels, comes back as killed, and the scheduler re-queues the trial.
"""

from __future__ import annotations

import hashlib
import io
import os
import shutil
import signal
import tarfile
import tempfile
from pathlib import Path

import ray

from starter_kit.threads import CPUS_ENV
from starter_kit_schedule.db.store import absolute_sqlite
from starter_kit_schedule.executors import ClusterError, Launch, worker_args
from starter_kit_schedule.warm_workers import WarmWorker

REMOTE_ENV = "MOTRIX_REMOTE_WORKER"  # set in a task: the worker's pid means nothing to the head
KILLED = -signal.SIGKILL
SCRATCH_PREFIX = "motrix_trial_"  # + the task's pid: a folder whose process is gone was abandoned


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _place(root: Path, inputs: dict[str, bytes]) -> None:
    """Put each input where the worker will look for it: relative paths under the scratch folder,
    absolute ones where they are (left alone when a file with the same bytes is already there)."""
    for name, data in inputs.items():
        path = Path(name) if Path(name).is_absolute() else root / name
        if path.is_file() and _sha256(path.read_bytes()) == _sha256(data):
            continue
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(data)


def _pack(folder: Path) -> bytes:
    buf = io.BytesIO()
    with tarfile.open(fileobj=buf, mode="w:gz") as tar:
        if folder.is_dir():
            tar.add(folder, arcname=".")
    return buf.getvalue()


@ray.remote(max_retries=0)  # Ray keeps the task's process for the next task: its forkserver stays warm
def _run_worker(db_url: str, trial_id: int, run_dir: str, cpus: int, inputs: dict[str, bytes]) -> tuple[int, bytes, str]:
    """On some node: run the worker (forked warm in this node's Python) in a scratch folder; return
    its exit code, its run folder and the node."""
    _remove_abandoned_scratch()
    scratch = Path(tempfile.mkdtemp(prefix=f"{SCRATCH_PREFIX}{os.getpid()}_"))
    try:
        _place(scratch, inputs)
        out = scratch / run_dir if not Path(run_dir).is_absolute() else Path(run_dir)
        out.mkdir(parents=True, exist_ok=True)
        env = {**os.environ, CPUS_ENV: str(cpus), REMOTE_ENV: "1"}
        # tied: a cancelled task (its process killed) takes the forkserver and so the worker with it
        worker = WarmWorker(worker_args(db_url, trial_id), out / "worker.log", env, cwd=scratch,
                            tied_to_parent=True)
        try:
            code = worker.wait()
        except BaseException:  # Ray ends a task of a dead driver with SystemExit: this `finally` runs
            worker.signal(signal.SIGKILL)  # before the scratch goes, or the worker fails on its files
            worker.wait()
            raise
        return code, _pack(out), ray.util.get_node_ip_address()
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def _remove_abandoned_scratch() -> None:
    """Scratch folders of tasks killed on this node (their process is gone) are removed."""
    for folder in Path(tempfile.gettempdir()).glob(f"{SCRATCH_PREFIX}*_*"):
        pid = folder.name.removeprefix(SCRATCH_PREFIX).split("_")[0]
        if pid.isdigit() and not Path(f"/proc/{pid}").exists():
            shutil.rmtree(folder, ignore_errors=True)


def _unpack(data: bytes, run_dir: Path) -> None:
    run_dir.mkdir(parents=True, exist_ok=True)
    with tarfile.open(fileobj=io.BytesIO(data), mode="r:gz") as tar:
        tar.extractall(run_dir, filter="data")


class _RayTrial:
    pid = None  # it lives on some node; Ray ends it (and it dies with its task)

    def __init__(self, ref, run_dir: Path):
        self._ref, self._run_dir, self._code = ref, run_dir, None
        self.node = None

    def poll(self) -> int | None:
        if self._code is None:
            ready, _ = ray.wait([self._ref], timeout=0)
            if ready:
                self._collect()
        return self._code

    def _collect(self) -> None:
        try:
            code, files, self.node = ray.get(self._ref)
        except (ray.exceptions.RayError, ray.exceptions.TaskCancelledError):  # node lost, worker died, cancelled
            self._code = KILLED
            return
        if not Path(self._run_dir).is_absolute():  # an absolute run folder on this node is already in place
            _unpack(files, self._run_dir)
        self._code = code

    def signal(self, sig: int) -> None:
        ray.cancel(self._ref, force=True)  # the worker dies with the task (PR_SET_PDEATHSIG)

    def wait(self) -> int:
        if self._code is None:
            ray.wait([self._ref])
            self._collect()
        return self._code


class RayExecutor:
    """Trials as Ray tasks, `parallel` at a time, each asking for `cpus` CPUs and `gpus` GPUs."""

    name = "ray"

    def __init__(self, parallel: int, cpus: int, gpus: float = 0.0, address: str | None = None):
        self.parallel, self.cpus_per_trial, self.gpus = parallel, cpus, gpus
        if not ray.is_initialized():
            try:
                ray.init(address=address or os.environ.get("RAY_ADDRESS") or None, logging_level="WARNING",
                         log_to_driver=False, include_dashboard=False, configure_logging=True)
            except (ConnectionError, RuntimeError, ValueError) as err:
                raise ClusterError(f"cannot join the Ray cluster at {address or os.environ.get('RAY_ADDRESS') or '(local)'}: "
                                   f"{str(err).splitlines()[0]}") from None
        total = ray.cluster_resources().get("CPU", 0)
        if cpus > total:
            raise ClusterError(f"a trial asks for {cpus} CPUs, the cluster has {total:g}")

    def launch(self, launch: Launch) -> _RayTrial:
        inputs = {str(p): Path(p).read_bytes() for p in launch.inputs if Path(p).is_file()}
        ref = _run_worker.options(num_cpus=self.cpus_per_trial, num_gpus=self.gpus).remote(
            absolute_sqlite(launch.db_url), launch.trial_id, str(launch.run_dir), self.cpus_per_trial, inputs)
        return _RayTrial(ref, launch.run_dir)

    def close(self) -> None:
        ray.shutdown()


def node_count() -> int:
    return sum(1 for n in ray.nodes() if n.get("Alive"))


