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
    env_steps_per_s: float  # the full env step alone (random actions)
    physics_steps_per_s: float  # raw Batch.step on the same states
    env_share: float  # share of training wall time spent collecting rollouts
    update_share: float


def training_throughput(num_envs: int, iterations: int = 5, env_id: str = "vbot_navigation_section001",
                        seed: int = 0) -> TrainThroughputRow:
    env_row = env_throughput(env_id, num_envs, steps=100)
    with tempfile.TemporaryDirectory() as tmp:
        cfg = TrainConfig(env_id=env_id, num_envs=num_envs, seed=seed, run_dir=Path(tmp) / "bench",
                          total_steps=num_envs * 24 * iterations, save_every=10**6)
        result = train(cfg)
    wall = result.collect_s + result.update_s
    return TrainThroughputRow(num_envs, result.env_steps / wall, env_row.env_steps_per_s,
                              env_row.physics_steps_per_s, result.collect_s / wall, result.update_s / wall)
