"""Slow learning checks (`make slow`; kept out of CI): the shipped fast walker still meets the stage-1
targets, and a short training from scratch makes real progress."""

from pathlib import Path

import pytest

from starter_kit_schedule.trainer.config import TrainConfig
from starter_kit_schedule.trainer.evaluate import evaluate
from starter_kit_schedule.trainer.trainer import train

# the walker the README documents at the targets in MuJoCo: 0 falls in 7000 episodes, centre at 7.14 s
# (earlier robot file), 0 in 20 at 7.17 s (the organisers' robot); flat_walker.pt falls in 0.1 %, at 19.2 s
PRETRAINED = Path(__file__).resolve().parents[1] / "starter_kit_schedule" / "pretrained" / "flat_walker_kit_fast.pt"

pytestmark = pytest.mark.slow


def test_the_fast_walker_meets_the_stage1_targets():
    r = evaluate(PRETRAINED, "vbot_navigation_section001", episodes=1000, seed=0)
    assert r.reach_centre_rate >= 0.95 and r.fall_rate == 0.0
    assert r.time_to_centre_mean <= 8.0 and r.official.mean >= 19.0


def test_training_from_scratch_learns_to_approach(tmp_path):
    cfg = TrainConfig(num_envs=512, total_steps=4_000_000, seed=3, run_dir=tmp_path / "run",
                      env_overrides={"task": {"spawn_radius": (1.0, 11.5)}, "termination": {"episode_seconds": 20.0}})
    result = train(cfg)
    assert result.stopped == "completed"
    before = evaluate(result.checkpoints[0], episodes=50, env_overrides=cfg.env_overrides)
    after = evaluate(result.checkpoint, episodes=50, env_overrides=cfg.env_overrides)
    assert after.term_sums["progress"] > before.term_sums["progress"] + 1.0  # it walks toward the target
