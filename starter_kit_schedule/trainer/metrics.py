"""TensorBoard tags, defined once, and the one reader that reads them back."""

from __future__ import annotations

from pathlib import Path

# rsl-rl's own scalar names, so its users find what they expect
LOSS_PREFIX = "Loss/"  # + value, surrogate, entropy
LEARNING_RATE = "Loss/learning_rate"  # the optimizer's effective LR, read back from it
ACTION_STD = "Policy/mean_std"
FPS = "Perf/total_fps"
COLLECTION_TIME = "Perf/collection_time"
LEARNING_TIME = "Perf/learning_time"
MEAN_REWARD = "Train/mean_reward"
MEAN_EPISODE_LENGTH = "Train/mean_episode_length"
# ours
TERM_PREFIX = "Episode_Reward/"  # + reward term: mean episode sum
EPISODE_PREFIX = "Episode/"  # + reached_<event>, fell, out_of_bounds, timed_out, diverged, final_distance
SUCCESS_RATE = "Episode/reached_centre"
FALL_RATE = "Episode/fell"
ENV_STEPS = "Train/env_steps"
EVAL_PREFIX = "Eval/"  # + evaluation metric, written by callbacks (orchestrator)


def read_scalars(run_dir: Path) -> dict[str, list[tuple[int, float]]]:
    """All scalars of a run folder: tag → [(iteration, value), ...] in order."""
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    acc = EventAccumulator(str(run_dir), size_guidance={"scalars": 0})
    acc.Reload()
    return {tag: [(e.step, e.value) for e in acc.Scalars(tag)] for tag in acc.Tags().get("scalars", [])}
