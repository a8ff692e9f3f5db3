"""Held-out evaluation of a checkpoint: deterministic actions, every episode counted, metrics
captured before auto-reset, and the official score."""

from __future__ import annotations

import dataclasses
import time
from collections import Counter
from pathlib import Path
from typing import Callable, Literal, get_args

import numpy as np
from pydantic import BaseModel, ConfigDict

from reward_library.config import CompositeReward
from reward_library.library import load_variant
from starter_kit import make_env
from starter_kit.config import EnvConfig
from starter_kit.registry import env_config, merge_overrides
from starter_kit.symmetry import mirrored_policy
from starter_kit.core import FALL_CAUSES, EpisodeRecords
from starter_kit.scoring import runs_from_episodes, score_rounds
from starter_kit.terrain.course_geometry import ELEMENTS, CourseGeometry, element_at
from starter_kit_schedule.trainer.checkpoint import CheckpointMeta, check_compatible, policy_overrides
from starter_kit_schedule.trainer.config import MAX_TRAIN_SEED
from starter_kit_schedule.trainer.trainer import load_policy

EVAL_SEED_BASE = MAX_TRAIN_SEED + 1  # evaluation env seeds: never used by a training run


def eval_env_seed(seed: int) -> int:
    return EVAL_SEED_BASE + int(seed)


class OfficialScore(BaseModel):
    model_config = ConfigDict(frozen=True)

    rounds: int
    dogs_per_round: int
    max_points: int
    mean: float
    worst: int
    best: int
    totals: list[int]


class CourseResult(BaseModel):
    """Stage-2 points per episode (spec §5 rules, `starter_kit.scoring.stage2`)."""

    model_config = ConfigDict(frozen=True)

    sections: list[int]
    max_points: int
    mean: float
    worst: int
    best: int
    finish_rate: float  # episodes that reached the route's final waypoint
    voided_rate: float
    section_means: dict[str, float]
    # share of scored episodes that earned each scoring item, before voiding: where points are won and lost
    item_rates: dict[str, float] = {}
    # falls and out-of-bounds by the course part under the base when the episode ended (course order)
    falls_by_element: dict[str, int] = {}


LYING_BASE_HEIGHT = 0.20  # m; the walkers stand at ~0.27 and dip to ~0.23 at worst when they launch


FallPhase = Literal["start_up", "en_route", "after_centre"]  # in the order of an episode
FALL_PHASES: tuple[str, ...] = get_args(FallPhase)  # fall_phases' keys


class Failure(BaseModel):
    """One scored episode that ended in a fall or out of bounds, or timed out short of the centre: where
    it started and when it ended, so a competitor can tell a start-up stumble from an arrival wobble or a
    stall without rerunning anything."""

    model_config = ConfigDict(frozen=True)

    episode: int  # index in the evaluation's (world-major) episode order
    world: int
    kind: Literal["fell", "out_of_bounds", "timed_out"]
    phase: FallPhase
    at_s: float  # episode time when it ended
    spawn_x: float
    spawn_y: float
    spawn_yaw: float
    spawn_heading_error: float | None = None  # bearing to the target − yaw at spawn (+ = target to the left); None before it was kept
    min_distance: float
    final_distance: float
    final_base_height: float | None = None  # above the terrain; None before it was kept
    arrival_speed: float | None = None  # m/s on first reaching the target; None if it never did (or before it was kept)
    cause: str | None = None  # a fall's FALL_CAUSES, joined by "+" ("body_contact+tilt"); None if it did not fall (or before it was kept)


def lying_down(miss: Failure) -> bool:
    """A dog that timed out with its base this low is down: no fall by the rules, the same lost points."""
    return miss.final_base_height is not None and miss.final_base_height < LYING_BASE_HEIGHT


class EvalResult(BaseModel):
    """Plain data, so that the orchestrator can store it."""

    model_config = ConfigDict(frozen=True)

    checkpoint: str
    env_id: str
    trained_on: str
    reward_id: str
    seed: int
    episodes: int
    diverged_episodes: int
    reach_inner_fence_rate: float
    reach_centre_rate: float
    fall_rate: float
    out_of_bounds_rate: float
    time_out_rate: float
    time_to_centre_mean: float | None
    time_to_centre_p50: float | None
    time_to_centre_p90: float | None
    time_to_centre_max: float | None
    arrival_speed_p50: float | None = None  # m/s on first reaching the target; None: nobody arrived, or stored before it
    arrival_speed_p90: float | None = None
    # m from the target at the time limit, over dogs that reached it and stood until then: a stand that
    # creeps (one walker crept 0.22 m in 30 s, to the edge of the circle, and fell there) shows here
    stand_end_distance_p50: float | None = None
    stand_end_distance_p90: float | None = None
    stand_end_distance_max: float | None = None
    mean_return: float
    term_sums: dict[str, float]
    official: OfficialScore | None
    falls_by_phase: dict[str, int] = {}  # fall_phases(); empty in evaluations stored before it
    failures: list[Failure] = []  # failures(); empty in evaluations stored before it
    missed_centre: list[Failure] = []  # missed_centre(); empty in evaluations stored before it
    falls_by_turn_side: dict[str, int] = {}  # fall_turn_sides(); empty in evaluations stored before it
    falls_by_cause: dict[str, int] = {}  # fall_causes(); empty in evaluations stored before it
    env_overrides: dict = {}  # what the evaluation changed in the env (e.g. shorter episodes); {} = as trained
    simulator: str = "mujoco"  # the engine and its timing (SimConfig.describe); evaluations stored before it: MuJoCo
    mirrored: bool = False  # the policy was played in the left-right mirror (symmetry.mirrored_policy)
    course: CourseResult | None = None
    env_steps: int  # of this evaluation
    wall_s: float
    trained_env_steps: int | None = None  # of the checkpoint's training (None in evaluations stored before it)


def _merge(records: list[EpisodeRecords]) -> EpisodeRecords:
    return _map_fields(np.concatenate, *records)


def collect_episodes(env, policy: Callable, episodes: int, progress: Callable[[int], None] | None = None) -> EpisodeRecords:
    """Run until every world has finished its share; keep each world's first episodes only
    (so fast-failing worlds cannot crowd out the others)."""
    n = env.num_envs
    per_world = -(-episodes // n)
    done_count = np.zeros(n, int)
    kept: list[EpisodeRecords] = []
    obs = env.reset()
    total = 0
    while done_count.min() < per_world:
        result = env.step(policy(obs))
        obs = result.obs
        ep = result.episodes
        if ep is None:
            continue
        take = done_count[ep.env_ids] < per_world
        done_count[ep.env_ids] += 1
        if take.any():
            idx = np.flatnonzero(take)
            kept.append(_select(ep, idx))
            total += len(idx)
            if progress:
                progress(min(total, episodes))
    merged = _merge(kept)
    order = np.lexsort((np.arange(len(merged)), merged.env_ids))  # world-major, in time order
    return _select(merged, order[:episodes] if len(order) >= episodes else order)


def _select(ep: EpisodeRecords, idx: np.ndarray) -> EpisodeRecords:
    return _map_fields(lambda parts: parts[0][idx], ep)


def _map_fields(fn: Callable[[list[np.ndarray]], np.ndarray], *records: EpisodeRecords) -> EpisodeRecords:
    """A new EpisodeRecords with fn applied to every per-episode array (the dict fields per key), so a
    field added to EpisodeRecords is carried through selection and merging without touching them."""
    out = {}
    for f in dataclasses.fields(EpisodeRecords):
        first = getattr(records[0], f.name)
        if isinstance(first, dict):
            out[f.name] = {k: fn([getattr(r, f.name)[k] for r in records]) for k in first}
        else:
            out[f.name] = fn([getattr(r, f.name) for r in records])
    return EpisodeRecords(**out)


def course_summary(ep: EpisodeRecords, dt: float, sections: tuple[int, ...],
                   geometry: CourseGeometry) -> CourseResult | None:
    from starter_kit.scoring import episode_events, score_course
    from starter_kit.scoring.stage2 import SECTION_MAX, section_items

    ok = np.flatnonzero(~ep.diverged)
    if not len(ok):
        return None
    scores = [score_course(episode_events(ep, k, dt), sections) for k in ok]
    totals = [c.total for c in scores]
    done = ep.event_steps.get("route_done", np.full(len(ep), -1))[ok] >= 0
    return CourseResult(
        sections=list(sections), max_points=sum(SECTION_MAX[s] for s in sections), mean=float(np.mean(totals)),
        worst=min(totals), best=max(totals), finish_rate=float(done.mean()),
        voided_rate=float(np.mean([any(sc.voided for sc in c.sections) for c in scores])),
        section_means={str(s): float(np.mean([c.sections[i].points for c in scores])) for i, s in enumerate(sections)},
        item_rates={k: float(np.mean([c.sections[i].items.get(k, 0) > 0 for c in scores]))
                    for i, s in enumerate(sections) for k in section_items(s, {})},
        falls_by_element=falls_by_element(ep, ok, geometry),
    )


def falls_by_element(ep: EpisodeRecords, scored: np.ndarray, geometry: CourseGeometry) -> dict[str, int]:
    """Scored episodes that ended in a fall or out of bounds, by the course part under the base then."""
    ended = scored[(ep.fell | ep.out_of_bounds)[scored]]
    counts = Counter(element_at(geometry, *ep.final_pos[k]) for k in ended)
    return {name: counts[name] for name in ELEMENTS if counts[name]}


START_UP_SECONDS = 2.0  # the turn toward the target and the first strides


def _phase_masks(ep: EpisodeRecords, dt: float, ended: np.ndarray) -> tuple[np.ndarray, ...]:
    """Split scored episodes in `ended` by FALL_PHASES: start-up (first START_UP_SECONDS, before the
    centre), en route, after reaching the centre (arriving and standing)."""
    ended = ended & ~ep.diverged
    after = ended & (ep.event_steps.get("centre", np.full(len(ep), -1)) >= 0)
    start = ended & ~after & (ep.length * dt < START_UP_SECONDS)
    return start, ended & ~after & ~start, after


def fall_phases(ep: EpisodeRecords, dt: float) -> dict[str, int]:
    """Where scored dogs fell, by phase. Tells which part of a policy to fix."""
    return {phase: int(mask.sum()) for phase, mask in zip(FALL_PHASES, _phase_masks(ep, dt, ep.fell))}


def fall_turn_sides(ep: EpisodeRecords) -> dict[str, int]:
    """Scored falls by where the target lay at spawn: "left" (heading error > 0) or "right". The two
    sides are mirror images of one task, so a lopsided count is the policy's, not the draw's."""
    fell = ep.fell & ~ep.diverged
    return {"left": int((fell & (ep.spawn_heading_error > 0)).sum()),
            "right": int((fell & (ep.spawn_heading_error <= 0)).sum())}


def cause_names(bits: int) -> str:
    """A fall's cause bit mask as its FALL_CAUSES names, joined by "+"."""
    return "+".join(name for i, name in enumerate(FALL_CAUSES) if bits >> i & 1)


def fall_causes(ep: EpisodeRecords) -> dict[str, int]:
    """Scored falls by what made them falls (one fall may count under several): a dog whose fall box met a
    step edge while it stood upright needs another fix than one that tipped over."""
    fell = ep.fell & ~ep.diverged
    return {name: int((fell & (ep.fall_cause >> i & 1).astype(bool)).sum()) for i, name in enumerate(FALL_CAUSES)}


def failures(ep: EpisodeRecords, dt: float) -> list[Failure]:
    """Every scored fall or out-of-bounds episode, in episode order."""
    return _failure_rows(ep, dt, ep.fell | ep.out_of_bounds)


def missed_centre(ep: EpisodeRecords, dt: float) -> list[Failure]:
    """Every scored stage-1 episode that timed out without reaching the centre: a stall costs points as a fall does."""
    if "centre" not in ep.event_steps:
        return []
    return _failure_rows(ep, dt, ep.timed_out & (ep.event_steps["centre"] < 0))


def _failure_rows(ep: EpisodeRecords, dt: float, ended: np.ndarray) -> list[Failure]:
    masks = _phase_masks(ep, dt, ended)
    kinds = np.where(ep.fell, "fell", np.where(ep.out_of_bounds, "out_of_bounds", "timed_out"))
    out = []
    for k in np.flatnonzero(np.logical_or.reduce(masks)):
        phase = next(p for p, m in zip(FALL_PHASES, masks) if m[k])
        x, y, yaw = (float(v) for v in ep.spawn[k])
        out.append(Failure(episode=int(k), world=int(ep.env_ids[k]), kind=str(kinds[k]),
                           phase=phase, at_s=float(ep.length[k] * dt), spawn_x=x, spawn_y=y, spawn_yaw=yaw,
                           spawn_heading_error=float(ep.spawn_heading_error[k]),
                           min_distance=float(ep.min_distance[k]), final_distance=float(ep.final_distance[k]),
                           final_base_height=float(ep.final_base_height[k]),
                           arrival_speed=float(ep.arrival_speed[k]) if np.isfinite(ep.arrival_speed[k]) else None,
                           cause=cause_names(int(ep.fall_cause[k])) if ep.fell[k] else None))
    return out


_STATS: dict[str, Callable[[np.ndarray], float]] = {
    "mean": np.mean, "p50": np.median, "p90": lambda x: np.percentile(x, 90), "max": np.max}


def _named_stats(prefix: str, values: np.ndarray, names: tuple[str, ...]) -> dict[str, float | None]:
    """{prefix_name: statistic}, each None when there are no values (nobody arrived)."""
    return {f"{prefix}_{name}": float(_STATS[name](values)) if len(values) else None for name in names}


def summarize(ep: EpisodeRecords, dt: float) -> dict:
    """Rates and times over scored (non-diverged) episodes, plus the official stage-1 score."""
    ok = ~ep.diverged
    n = int(ok.sum())
    rate = lambda mask: float((mask & ok).sum() / max(n, 1))  # noqa: E731
    centre = ep.event_steps.get("centre", np.full(len(ep), -1))
    fence = ep.event_steps.get("inner_fence", np.full(len(ep), -1))
    t_centre = centre[(centre >= 0) & ok] * dt
    arrived = ep.arrival_speed[ok & np.isfinite(ep.arrival_speed)]
    stood = ep.final_distance[ok & (centre >= 0) & ep.timed_out]
    stats = {**_named_stats("time_to_centre", t_centre, ("mean", "p50", "p90", "max")),
             **_named_stats("arrival_speed", arrived, ("p50", "p90")),
             **_named_stats("stand_end_distance", stood, ("p50", "p90", "max"))}
    official = None
    if "centre" in ep.event_steps:
        rounds = score_rounds(runs_from_episodes(ep, dt))
        if rounds:
            totals = [r.total for r in rounds]
            official = OfficialScore(rounds=len(rounds), dogs_per_round=len(rounds[0].dogs),
                                     max_points=rounds[0].max_points, mean=float(np.mean(totals)), worst=min(totals),
                                     best=max(totals), totals=totals)
    return dict(
        episodes=len(ep), diverged_episodes=int((~ok).sum()),
        reach_inner_fence_rate=rate(fence >= 0), reach_centre_rate=rate(centre >= 0),
        fall_rate=rate(ep.fell), out_of_bounds_rate=rate(ep.out_of_bounds), time_out_rate=rate(ep.timed_out),
        mean_return=float(ep.returns[ok].mean()) if n else 0.0,
        term_sums={k: float(v[ok].mean()) if n else 0.0 for k, v in ep.term_sums.items()},
        official=official, falls_by_phase=fall_phases(ep, dt),
        falls_by_turn_side=fall_turn_sides(ep), falls_by_cause=fall_causes(ep), failures=failures(ep, dt),
        missed_centre=missed_centre(ep, dt), **stats,
    )


def eval_env_config(meta: CheckpointMeta, env_id: str | None = None, env_overrides: dict | None = None) -> EnvConfig:
    """The env a checkpoint is evaluated in: env_id (default: the one it was trained on), the
    overrides its policy needs, on its own env the route it was trained to follow, then the
    evaluation's own (e.g. shorter episodes). Raises EnvConfigError on a bad override key or value,
    before anything is built."""
    env_id = env_id or meta.env_id
    own = merge_overrides(policy_overrides(meta), trained_route(meta) if env_id == meta.env_id else {})
    return env_config(env_id, **merge_overrides(own, env_overrides or {}))


def trained_route(meta: CheckpointMeta) -> dict:
    """The waypoints a checkpoint was trained on, as an env override (none: the env's own). The route
    is the competitor's, not the judges' (the velocity command steers at its next waypoint): a stage
    that sets one (the stairs' right-hand flights) is evaluated on it, not on the env's default."""
    waypoints = meta.train_config().get("env_overrides", {}).get("task", {}).get("waypoints")
    return {"task": {"waypoints": waypoints}} if waypoints else {}


def evaluate(checkpoint: Path, env_id: str | None = None, episodes: int = 1000, seed: int = 0,
             num_envs: int = 250, env_overrides: dict | None = None,
             progress: Callable[[int], None] | None = None, mirror: bool = False) -> EvalResult:
    """Evaluate a checkpoint on held-out seeds (env seed = EVAL_SEED_BASE + seed); mirror=True plays
    the policy in the left-right mirror (same episodes, each seen as its mirror image)."""
    if episodes < 1:
        raise ValueError(f"episodes must be >= 1, got {episodes}")
    meta, policy = load_policy(Path(checkpoint))
    cfg = eval_env_config(meta, env_id, env_overrides)
    env_id = cfg.env_id
    reward_name = meta.reward_id.split("@")[0]
    env = make_env(env_id, num_envs=min(num_envs, episodes), seed=eval_env_seed(seed),
                   reward_fn=CompositeReward(load_variant(reward_name)), config=cfg)
    check_compatible(meta, env.observation_dims(), 12, env_id, checkpoint)
    if mirror:
        policy = mirrored_policy(policy, env.mirror_maps())
    start = time.monotonic()
    ep = collect_episodes(env, policy, episodes, progress)
    course = (course_summary(ep, env.dt, env.cfg.task.sections, env.cfg.terrain.geometry)
              if env.cfg.task.kind == "route" else None)
    return EvalResult(
        checkpoint=str(checkpoint), env_id=env_id, trained_on=meta.env_id, reward_id=meta.reward_id, seed=seed,
        env_steps=int(ep.length.sum()), wall_s=time.monotonic() - start, trained_env_steps=meta.env_steps,
        course=course, env_overrides=env_overrides or {}, mirrored=mirror, simulator=cfg.sim.describe(),
        **summarize(ep, env.dt),
    )
