"""The face-away probe: held-out stage-1 episodes that all start with the target behind the dog, one
side at a time. A walker's last failures are launches toward a target behind it; official spawns hold
about one in five of those, so the probe finds them about four times as often as an official seed, and
counts each side apart so that a lopsided policy shows."""

from __future__ import annotations

from pathlib import Path
from typing import Callable, Literal

from pydantic import BaseModel, ConfigDict, computed_field

from starter_kit_schedule.trainer.evaluate import EvalResult, evaluate, lying_down

Side = Literal["left", "right"]
PROBE_SIDES: tuple[Side, ...] = ("left", "right")
PROBE_MIN_ERROR = 2.5  # rad: the shipped walkers' failures all started beyond it (+2.52 … +3.14)
PROBE_EPISODE_SECONDS = 12.0  # the walkers arrive by ~9 s even from behind; a fall after the stop shows by 12


def probe_overrides(side: Side, min_error: float = PROBE_MIN_ERROR,
                    episode_seconds: float = PROBE_EPISODE_SECONDS) -> dict:
    """Env overrides that make every spawn face away, with the target on `side`."""
    return {"termination": {"episode_seconds": episode_seconds},
            "curriculum": {"facing_away_share": 1.0, "facing_away_min_error": min_error, "facing_away_side": side}}


class ProbeCell(BaseModel):
    """One checkpoint's episodes on one side under one seed: what failed, and how."""

    model_config = ConfigDict(frozen=True)

    checkpoint: str
    seed: int
    side: Side
    episodes: int
    falls: int  # fell or left the arena
    lying: int  # timed out short of the centre lying down: no fall by the rules, the same lost points
    reach_centre_rate: float
    time_to_centre_mean: float | None

    @computed_field  # in model_dump too: the number a screen ranks walkers by
    @property
    def failures(self) -> int:
        return self.falls + self.lying


def probe_cell(result: EvalResult, side: Side) -> ProbeCell:
    """The probe's counts from one evaluation."""
    return ProbeCell(checkpoint=result.checkpoint, seed=result.seed, side=side, episodes=result.episodes,
                     falls=len(result.failures), lying=sum(lying_down(m) for m in result.missed_centre),
                     reach_centre_rate=result.reach_centre_rate, time_to_centre_mean=result.time_to_centre_mean)


def run_probe(checkpoint: Path, env_id: str | None, seeds: list[int], episodes: int,
              min_error: float = PROBE_MIN_ERROR, episode_seconds: float = PROBE_EPISODE_SECONDS,
              progress: Callable[[int], None] | None = None, base_overrides: dict | None = None) -> list[ProbeCell]:
    """Both sides under each seed, seed-major; progress gets the episodes done so far. base_overrides:
    the env the probe's spawns are set in (e.g. a stage's judged engine)."""
    from starter_kit.registry import merge_overrides

    cells = []
    for seed in seeds:
        for side in PROBE_SIDES:
            done = len(cells) * episodes
            show = None if progress is None else (lambda n, d=done: progress(d + n))
            result = evaluate(checkpoint, env_id, episodes=episodes, seed=seed, progress=show,
                              env_overrides=merge_overrides(base_overrides or {},
                                                            probe_overrides(side, min_error, episode_seconds)))
            cells.append(probe_cell(result, side))
    return cells
