"""TensorBoard tags, defined once (the episode tags in `starter_kit/vecenv.py`, which writes them),
and the one reader that reads them back."""

from __future__ import annotations

from pathlib import Path

from starter_kit.vecenv import EPISODE_PREFIX, FALL_RATE, SUCCESS_RATE, TERM_PREFIX  # noqa: F401  (the env's own)

# rsl-rl's own scalar names, so its users find what they expect
LOSS_PREFIX = "Loss/"  # + value, surrogate, entropy; ours: kl_mean, kl_over_bound (adaptive schedule, trainer/kl.py)
LEARNING_RATE = "Loss/learning_rate"  # the optimizer's effective LR, read back from it
ACTION_STD = "Policy/mean_std"
FPS = "Perf/total_fps"
COLLECTION_TIME = "Perf/collection_time"
LEARNING_TIME = "Perf/learning_time"
MEAN_REWARD = "Train/mean_reward"
MEAN_EPISODE_LENGTH = "Train/mean_episode_length"
# ours
ENV_STEPS = "Train/env_steps"
MEAN_LEVEL = "Terrain/mean_level"  # terrain levels: the worlds' mean level (0 = easiest)
TOP_LEVEL_SHARE = "Terrain/top_level_share"  # share of worlds on the top (official) level


def read_scalars(run_dir: Path) -> dict[str, list[tuple[int, float]]]:
    """All scalars of a run folder: tag → [(iteration, value), ...] by iteration.

    A resumed run writes a second event file that may repeat iterations logged after the last
    checkpoint; for each iteration the most recently written value wins.
    """
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    latest: dict[str, dict[int, tuple[float, float]]] = {}
    for path in sorted(Path(run_dir).glob("events.out.tfevents.*")):
        acc = EventAccumulator(str(path), size_guidance={"scalars": 0}, purge_orphaned_data=False)
        acc.Reload()
        for tag in acc.Tags().get("scalars", []):
            per_step = latest.setdefault(tag, {})
            for e in acc.Scalars(tag):
                if e.step not in per_step or e.wall_time >= per_step[e.step][0]:
                    per_step[e.step] = (e.wall_time, e.value)
    return {tag: [(step, v) for step, (_, v) in sorted(steps.items())] for tag, steps in latest.items()}


def write_hparams(run_dir: Path, params: dict, results: dict[str, float]) -> None:
    """Record a trial's hyperparameters and final metrics (TensorBoard's HParams tab), so that
    `tensorboard --logdir runs/campaigns/<campaign>` compares all trials."""
    from torch.utils.tensorboard import SummaryWriter

    clean = {k: (v if isinstance(v, (int, float, str, bool)) else str(v)) for k, v in params.items()}
    with SummaryWriter(log_dir=str(run_dir), filename_suffix=".hparams") as w:
        w.add_hparams(clean, {f"hparam/{k}": float(v) for k, v in results.items()}, run_name=".")
