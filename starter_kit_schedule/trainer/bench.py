"""End-to-end training throughput beside raw physics of the same model, in one run."""

from __future__ import annotations

import tempfile
from dataclasses import dataclass
from pathlib import Path

from starter_kit.bench import env_throughput
from starter_kit_schedule.trainer.config import TrainConfig
from starter_kit_schedule.trainer.trainer import train


@dataclass
class TrainThroughputRow:
    num_envs: int
    train_steps_per_s: float  # env steps/s including PPO updates
    env_steps_per_s: float | None  # the full env step alone (random actions); MuJoCo rows only
    physics_steps_per_s: float | None  # raw Batch.step on the same states; MuJoCo rows only
    env_share: float  # share of training wall time spent collecting rollouts
    update_share: float


def training_throughput(num_envs: int, iterations: int = 5, env_id: str = "vbot_navigation_section001",
                        seed: int = 0, backend: str = "mujoco", levels: int = 0, symmetry: bool = False,
                        rsl_mirror_log: bool = False, env_only: bool = True) -> TrainThroughputRow:
    """backend: the engine the training steps (its own default timing); levels: terrain levels (a
    course env, MuJoCo); symmetry: with the symmetry augmentation (rsl_mirror_log: its mirror loss logged
    by rsl-rl's second actor forward). The env-only and raw-physics columns replay MuJoCo states, so
    they are measured for MuJoCo only (and not at all without env_only)."""
    overrides = {"sim": {"backend": backend}}
    if levels:
        overrides["terrain"] = {"levels": {"count": levels, "start_max_level": levels - 1}}
    measured = backend == "mujoco" and env_only
    env_row = env_throughput(env_id, num_envs, steps=100, overrides=overrides) if measured else None
    with tempfile.TemporaryDirectory() as tmp:
        cfg = TrainConfig(env_id=env_id, num_envs=num_envs, seed=seed, run_dir=Path(tmp) / "bench",
                          total_steps=num_envs * 24 * iterations, save_every=10**6, env_overrides=overrides,
                          ppo={"symmetry_augmentation": symmetry})
        result = train(cfg, rsl_mirror_log=rsl_mirror_log)
    wall = result.collect_s + result.update_s
    return TrainThroughputRow(num_envs, result.env_steps / wall, env_row and env_row.env_steps_per_s,
                              env_row and env_row.physics_steps_per_s, result.collect_s / wall, result.update_s / wall)
