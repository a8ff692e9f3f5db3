"""Sharing one machine: training throughput of a process alone and beside others, in one run.

Each measurement is a child process (`python -m starter_kit_schedule.trainer.share`) that builds
its trainer, waits for a common start signal so that the processes of a case really overlap,
trains a few PPO iterations and prints its env steps/s (rollouts and updates together). A case is
a set of processes started together: a ratio of 0.5 beside one equal neighbour on a 2-core box is
the fair share. "unmanaged" children import torch before `starter_kit` and get no thread environment (the pools as
they were before `starter_kit.threads`: OpenMP's default spin-wait, every pool on every core), so
the same run shows what the thread settings buy.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

# torch first for an unmanaged child: OpenMP then loads before starter_kit sets the thread environment
CHILD = "{first}\nimport sys\nfrom starter_kit_schedule.trainer.share import _child\nsys.exit(_child())"
HOG = "import time\nend = time.time() + {seconds}\nwhile time.time() < end:\n    pass\n"


@dataclass(frozen=True)
class Proc:
    """One process of a case: a training (managed or not, with its MOTRIX_CPUS) or a 1-core busy loop."""

    kind: str  # "train" | "hog"
    managed: bool = True
    cpus: int | None = None


@dataclass(frozen=True)
class ShareRow:
    case: str
    steps_per_s: tuple[float, ...]  # each training of the case
    solo: float  # the same training alone, measured in this run

    @property
    def ratios(self) -> tuple[float, ...]:
        return tuple(s / self.solo for s in self.steps_per_s)


def _child_env(p: Proc) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items()
           if k not in ("OMP_WAIT_POLICY", "OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MOTRIX_CPUS")}
    if p.cpus is not None:
        env["MOTRIX_CPUS"] = str(p.cpus)
    return env


def run_case(procs: list[Proc], num_envs: int, iterations: int, hog_seconds: float = 120.0) -> list[float]:
    """Start the processes together; the trainings' steps/s (hogs are stopped once they finish)."""
    with tempfile.TemporaryDirectory() as tmp:
        go = Path(tmp) / "go"
        children, hogs = [], []
        for i, p in enumerate(procs):
            if p.kind == "hog":
                hogs.append(subprocess.Popen([sys.executable, "-c", HOG.format(seconds=hog_seconds)]))
                continue
            out = Path(tmp) / f"result_{i}.json"
            args = ["--num-envs", str(num_envs), "--iterations", str(iterations), "--go", str(go), "--out", str(out),
                    "--run-dir", str(Path(tmp) / f"run_{i}")]
            cmd = [sys.executable, "-c", CHILD.format(first="import torch" if not p.managed else "pass"), *args]
            children.append((subprocess.Popen(cmd, env=_child_env(p)), out))
        try:
            ready = [Path(str(out) + ".ready") for _, out in children]
            while not all(r.exists() for r in ready):
                if any(c.poll() not in (None, 0) for c, _ in children):
                    raise RuntimeError("a benchmark child failed before it was ready")
                time.sleep(0.1)
            go.touch()
            for c, _ in children:
                if c.wait() != 0:
                    raise RuntimeError(f"a benchmark child exited with code {c.returncode}")
        finally:
            for h in hogs:
                h.kill()
                h.wait()
        return [json.loads(out.read_text())["steps_per_s"] for _, out in children]


CASES: dict[str, list[Proc]] = {
    "beside a 1-core busy loop, unmanaged": [Proc("train", managed=False), Proc("hog")],
    "beside a 1-core busy loop": [Proc("train"), Proc("hog")],
    "two trainings, unmanaged": [Proc("train", managed=False), Proc("train", managed=False)],
    "two trainings": [Proc("train"), Proc("train")],
    "two trainings, MOTRIX_CPUS=1 each": [Proc("train", cpus=1), Proc("train", cpus=1)],
}


def sharing_study(num_envs: int = 256, iterations: int = 12, cases: tuple[str, ...] = tuple(CASES)) -> list[ShareRow]:
    """Each case beside the solo figure of the same kind of training, measured in the same run."""
    solo = {m: run_case([Proc("train", managed=m)], num_envs, iterations)[0] for m in (True, False)}
    rows = []
    for name in cases:
        procs = CASES[name]
        rate = run_case(procs, num_envs, iterations)
        managed = next(p.managed for p in procs if p.kind == "train")
        rows.append(ShareRow(name, tuple(rate), solo[managed]))
    return [ShareRow("alone, unmanaged", (solo[False],), solo[False]), ShareRow("alone", (solo[True],), solo[True]),
            *rows]


def _child(argv: list[str] | None = None) -> int:
    """The measurement in a child process (see CHILD)."""
    ap = argparse.ArgumentParser(description="one measurement of the sharing benchmark")
    ap.add_argument("--num-envs", type=int, required=True)
    ap.add_argument("--iterations", type=int, required=True)
    ap.add_argument("--go", type=Path, required=True)
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--run-dir", type=Path, required=True)
    args = ap.parse_args(argv)
    from starter_kit_schedule.trainer.config import TrainConfig
    from starter_kit_schedule.trainer.trainer import Trainer

    cfg = TrainConfig(num_envs=args.num_envs, seed=0, run_dir=args.run_dir, save_every=10**6,
                      total_steps=args.num_envs * 24 * args.iterations)
    trainer = Trainer(cfg)
    Path(str(args.out) + ".ready").touch()
    while not args.go.exists():
        time.sleep(0.02)
    result = trainer.learn(lambda progress: False)
    args.out.write_text(json.dumps({"steps_per_s": result.env_steps / (result.collect_s + result.update_s)}))
    return 0


