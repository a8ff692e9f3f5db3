"""Stage 1 (flat ground, `vbot_navigation_section001`), max 20 points (spec §4).

Ten dogs. Each earns +1 on first reaching the inner fence and +1 on first reaching the centre.
A fall, going out of bounds (leaving the 12.5 m disc) or a non-random start voids that dog's points
only, whenever it happens in the episode. A dog reaches a circle when strictly inside it (the
project's one radius convention, see `starter_kit.scoring`).
"""

from __future__ import annotations

from typing import Iterable, Sequence

import numpy as np

from starter_kit.scoring.events import VOIDING, Event, EventLogError, as_events, first_times
from starter_kit.validation import Frozen

SCORED = frozenset({"inner_fence", "centre", *VOIDING})


class Stage1Rules(Frozen):
    dogs: int = 10
    inner_fence_radius: float = 1.0  # *(ours)*
    centre_radius: float = 0.3  # *(ours)*
    disc_radius: float = 12.5  # the ground; beyond it is out of bounds
    inner_fence_points: int = 1
    centre_points: int = 1

    @property
    def max_points(self) -> int:
        return self.dogs * (self.inner_fence_points + self.centre_points)


class DogRun(Frozen):
    """One dog's log: its events (any order, repeats allowed; Events or (t, kind) pairs) and whether
    its start was random. Unknown kinds and non-finite times are refused."""

    events: tuple[Event, ...] = ()
    random_start: bool = True

    def __init__(self, events: Iterable = (), random_start: bool = True):
        super().__init__(events=as_events(events, SCORED), random_start=random_start)  # EventLogError, unwrapped


class DogScore(Frozen):
    points: int
    inner_fence: bool
    centre: bool
    voided: bool
    void_reason: str | None
    time_to_centre: float | None  # first centre entry, s; kept even when voided (diagnostic)


class RoundScore(Frozen):
    dogs: tuple[DogScore, ...]
    total: int
    max_points: int


def score_dog(run: DogRun, rules: Stage1Rules = Stage1Rules()) -> DogScore:
    first = first_times(run.events)
    fence, centre = "inner_fence" in first, "centre" in first
    reasons = [k for k in VOIDING if k in first]
    if not run.random_start:
        reasons.insert(0, "non_random_start")
    voided = bool(reasons)
    points = 0 if voided else rules.inner_fence_points * fence + rules.centre_points * centre
    return DogScore(points=points, inner_fence=fence, centre=centre, voided=voided,
                    void_reason=reasons[0] if reasons else None, time_to_centre=first.get("centre"))


def score_round(runs: Sequence[DogRun], rules: Stage1Rules = Stage1Rules()) -> RoundScore:
    """One official round: exactly `rules.dogs` dogs."""
    if len(runs) != rules.dogs:
        raise ValueError(f"a stage-1 round has {rules.dogs} dogs, got {len(runs)}")
    dogs = tuple(score_dog(r, rules) for r in runs)
    return RoundScore(dogs=dogs, total=sum(d.points for d in dogs), max_points=rules.max_points)


def score_rounds(runs: Sequence[DogRun], rules: Stage1Rules = Stage1Rules()) -> list[RoundScore]:
    """Consecutive rounds of `rules.dogs` dogs; a trailing partial round is dropped."""
    n = len(runs) // rules.dogs
    return [score_round(runs[i * rules.dogs:(i + 1) * rules.dogs], rules) for i in range(n)]


def events_from_trajectory(
    t: np.ndarray, xy: np.ndarray, fell: np.ndarray | None = None, out_of_bounds: np.ndarray | None = None,
    target: tuple[float, float] = (0.0, 0.0), rules: Stage1Rules = Stage1Rules(),
) -> tuple[Event, ...]:
    """Events of a base trajectory: times (T,), positions (T, 2) on the disc centred at the origin,
    optional per-sample fall and out-of-bounds flags (T,). Leaving the disc is derived from the
    positions; the flag adds what positions cannot show (e.g. falling off its edge)."""
    t, xy = np.asarray(t, float), np.asarray(xy, float)
    if t.ndim != 1 or xy.shape != (len(t), 2):
        raise EventLogError(f"a trajectory needs times (T,) and positions (T, 2), got {t.shape} and {xy.shape}")
    if not (np.isfinite(t).all() and np.isfinite(xy).all()):
        raise EventLogError("a trajectory's times and positions must be finite (found NaN or inf)")
    flags = {}
    for name, flag in (("fell", fell), ("out_of_bounds", out_of_bounds)):
        if flag is not None:
            flags[name] = np.asarray(flag, bool)
            if flags[name].shape != t.shape:
                raise EventLogError(f"{name} flags have shape {flags[name].shape}, the times {t.shape}")
    dist = np.hypot(xy[:, 0] - target[0], xy[:, 1] - target[1])
    off_disc = ~(np.hypot(xy[:, 0], xy[:, 1]) < rules.disc_radius)
    events = []
    for kind, mask in (("inner_fence", dist < rules.inner_fence_radius), ("centre", dist < rules.centre_radius),
                       ("fell", flags.get("fell")), ("out_of_bounds", off_disc | flags.get("out_of_bounds", False))):
        if mask is not None and np.any(mask):
            events.append(Event(t=float(t[np.argmax(mask)]), kind=kind))
    return tuple(events)


def episode_events(episodes, k: int, dt: float) -> tuple[Event, ...]:
    """The event log of episode k of an env's EpisodeRecords: task events at their first step, a
    fall or out-of-bounds at the episode's last step (the step it happened: either ends the episode)."""
    events = [Event(t=float(steps[k]) * dt, kind=name) for name, steps in episodes.event_steps.items() if steps[k] >= 0]
    end = float(episodes.length[k]) * dt
    if episodes.fell[k]:
        events.append(Event(t=end, kind="fell"))
    if episodes.out_of_bounds[k]:
        events.append(Event(t=end, kind="out_of_bounds"))
    return tuple(sorted(events, key=lambda e: e.t))


def runs_from_episodes(episodes, dt: float) -> list[DogRun]:
    """DogRuns from an env's EpisodeRecords (all env spawns are random starts).

    Episodes whose physics diverged are not a dog's doing and are left out, not scored as 0.
    """
    return [DogRun(events=episode_events(episodes, k, dt)) for k in range(len(episodes)) if not episodes.diverged[k]]
