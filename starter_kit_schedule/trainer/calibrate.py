"""MuJoCo settings against the judges' engine: the same states and actions in each, side by side.

Every candidate is a `sim` override of the stage-1 env, run in one process beside MotrixSim (the
reference, with the judges' timing). A row holds:
- stand height: zero actions from the home pose, mean base height over the last of 3 s;
- step response: joint angles after a crouching action step held for 1 s, RMS error against
  MotrixSim's from the same start (rad);
- walk divergence: a policy walking from the same spawns, base position gap to MotrixSim averaged
  over the first 10 s (worlds that fell in either are left out of it);
- falls: of those walking worlds, falls within the 20 s (the shipped walker reaches the centre in
  ~7 s, so this includes standing there);
- steps/s: env control steps per second at 256 worlds, random actions.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from starter_kit import make_env

REFERENCE = {"backend": "motrixsim"}
CANDIDATES: dict[str, dict] = {
    "current: elliptic, impratio 100, Newton 100 it, 2 × 5 ms": {},
    "pyramidal, 100 it, 2 × 5 ms": {"cone": "pyramidal", "impratio": 1.0},
    "pyramidal, 100 it, 1 × 10 ms": {"cone": "pyramidal", "impratio": 1.0, "substeps": 1},
    "pyramidal, 10 it, 1 × 10 ms": {"cone": "pyramidal", "impratio": 1.0, "substeps": 1, "iterations": 10,
                                    "tolerance": 1e-6},
    "pyramidal, 4 it, 1 × 10 ms": {"cone": "pyramidal", "impratio": 1.0, "substeps": 1, "iterations": 4,
                                   "tolerance": 1e-6},
    "pyramidal, 4 it, 2 × 5 ms": {"cone": "pyramidal", "impratio": 1.0, "iterations": 4, "tolerance": 1e-6},
    "elliptic, impratio 1, 1 × 10 ms": {"impratio": 1.0, "substeps": 1},
}


@dataclass(frozen=True)
class SimRow:
    name: str
    sim: dict
    stand_height: float
    step_response_rmse: float | None  # rad; None for the reference
    walk_divergence_m: float | None
    falls: int
    walkers: int
    steps_per_s: float


def _env(checkpoint_meta, sim: dict, num_envs: int, seed: int, seconds: float):
    from starter_kit_schedule.trainer.evaluate import eval_env_config

    cfg = eval_env_config(checkpoint_meta, None, {"sim": sim, "termination": {"episode_seconds": seconds}})
    return make_env(cfg.env_id, num_envs=num_envs, seed=seed, config=cfg, auto_reset=False)


def _stand(meta, sim: dict) -> float:
    env = _env(meta, sim, 4, 0, 5.0)
    heights = [env.step(np.zeros((4, 12))).state.base_height.mean() for _ in range(300)]
    return float(np.mean(heights[-100:]))


def _step_response(meta, sim: dict) -> np.ndarray:
    env = _env(meta, sim, 2, 0, 5.0)
    for _ in range(100):  # settle standing
        env.step(np.zeros((2, 12)))
    crouch = np.tile([0.0, 0.6, -0.6], 4)[None].repeat(2, axis=0)
    return np.array([env.step(crouch).state.joint_pos.copy() for _ in range(100)])


def _walk(meta, policy, sim: dict, worlds: int, seed: int):
    env = _env(meta, sim, worlds, seed, 20.0)
    obs = env.observe()
    fell = np.zeros(worlds, bool)
    path = []
    for k in range(2000):
        r = env.step(policy(obs))
        obs = r.obs
        fell |= r.state.fell
        if k < 1000:
            path.append(r.state.base_pos[:, :2].copy())
    return np.array(path), fell


def _speed(sim: dict, meta) -> float:
    env = _env(meta, sim, 256, 0, 40.0)
    rng = np.random.default_rng(0)
    acts = rng.uniform(-0.5, 0.5, (60, 256, 12))
    for a in acts[:10]:
        env.step(a)
    start = time.perf_counter()
    for a in acts[10:]:
        env.step(a)
    return 50 * 256 / (time.perf_counter() - start)


def calibration_study(checkpoint: Path, worlds: int = 32, seed: int = 11,
                      candidates: dict[str, dict] | None = None) -> list[SimRow]:
    """The reference row (MotrixSim) first, then each candidate MuJoCo setting."""
    from starter_kit_schedule.trainer.trainer import load_policy

    meta, policy = load_policy(Path(checkpoint))
    ref_joints = _step_response(meta, REFERENCE)
    ref_xy, ref_fell = _walk(meta, policy, REFERENCE, worlds, seed)
    rows = [SimRow("MotrixSim (the judges': 1 × 10 ms, PGS float32)", REFERENCE, _stand(meta, REFERENCE), None, None,
                   int(ref_fell.sum()), worlds, _speed(REFERENCE, meta))]
    for name, sim in (candidates or CANDIDATES).items():
        joints = _step_response(meta, sim)
        xy, fell = _walk(meta, policy, sim, worlds, seed)
        both_up = ~(fell | ref_fell)
        gap = float(np.linalg.norm(xy - ref_xy, axis=2)[:, both_up].mean()) if both_up.any() else float("nan")
        rows.append(SimRow(name, sim, _stand(meta, sim), float(np.sqrt(np.mean((joints - ref_joints) ** 2))), gap,
                           int(fell.sum()), worlds, _speed(sim, meta)))
    return rows
