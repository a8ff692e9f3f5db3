"""Tasks: where a dog spawns, where its target is, and which task events it can score.

A task keeps per-world episode flags so that each event fires once per episode (the
competition scores the first entry only).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from starter_kit.config import CentreTask as CentreTaskConfig
from starter_kit.config import CurriculumConfig
from starter_kit.config import EnvConfigError
from starter_kit.config import RouteTask as RouteTaskConfig
from starter_kit.curricula import FacingAwaySpawns, MovingTargets


@dataclass
class TaskInputs:
    """What a task looks at after a step."""

    base_pos: np.ndarray  # (N, 3)
    body_xy: np.ndarray  # (N, K, 2) points on the body boxes ("any part of the body")
    yaw: np.ndarray  # (N,)
    upright: np.ndarray  # (N,) bool
    ball_touch: np.ndarray  # (N,) bool


class _OnceFlags:
    """Per-world "already happened this episode" flags for named events."""

    def __init__(self, names, num_envs: int):
        self.done = {name: np.zeros(num_envs, bool) for name in names}

    def fire(self, name: str, now: np.ndarray) -> np.ndarray:
        first = now & ~self.done[name]
        self.done[name] |= first
        return first

    def reset(self, ids: np.ndarray) -> None:
        for flags in self.done.values():
            flags[ids] = False


class CentreTask:
    """Stage 1: spawn in the outer ring at a random bearing and yaw; target the centre."""

    event_names = ("inner_fence", "centre")

    def __init__(self, cfg: CentreTaskConfig, num_envs: int, arena=None, dt: float = 0.01,
                 curriculum: CurriculumConfig | None = None):
        """curriculum: the training curricula to play (facing-away spawns, moving targets); none by default."""
        self.cfg = cfg
        self.num_envs = num_envs
        self.dt = dt
        self._home = np.asarray(cfg.target, dtype=float)
        self._target = np.tile(self._home, (num_envs, 1))
        self._radii = {"inner_fence": cfg.inner_fence_radius, "centre": cfg.centre_radius}
        self.flags = _OnceFlags(self.event_names, num_envs)
        self.practising = np.zeros(num_envs, bool)  # every episode starts at the spawn (no finish spawns here)
        cur = curriculum or CurriculumConfig()
        self.facing_away = FacingAwaySpawns(cur) if cur.facing_away_share > 0 else None
        self.moves = (MovingTargets(cur.target_moves, num_envs, dt, self._home, cfg.centre_radius)
                      if cur.target_moves is not None else None)

    def spawn(self, rng: np.random.Generator, world: int | None = None) -> tuple[float, float, float]:
        """One spawn pose (x, y, yaw), uniform over the ring's area."""
        lo, hi = self.cfg.spawn_radius
        r = np.sqrt(rng.uniform(lo * lo, hi * hi))
        bearing = rng.uniform(-np.pi, np.pi)
        yaw = rng.uniform(-np.pi, np.pi) if self.cfg.random_yaw else bearing + np.pi
        if self.facing_away is not None:  # drawn only when on, so the official spawn sequence stays
            yaw = self.facing_away.yaw(yaw, bearing, rng)
        tx, ty = self.cfg.target
        return tx + r * np.cos(bearing), ty + r * np.sin(bearing), yaw

    def reset(self, ids: np.ndarray, rngs=None) -> None:
        """New episodes in worlds ids; rngs (one per id) draw the target moves, when there are any."""
        self.flags.reset(ids)
        self._target[ids] = self._home
        if self.moves is not None:
            self.moves.reset(ids, rngs)

    def target(self) -> np.ndarray:
        return self._target

    def update(self, inputs: TaskInputs) -> tuple[dict[str, np.ndarray], np.ndarray]:
        """First-time events of this step, and which worlds' targets moved (only with moving targets)."""
        dist = np.hypot(*(inputs.base_pos[:, :2] - self._target).T)
        events = {name: self.flags.fire(name, dist < r) for name, r in self._radii.items()}
        if self.moves is None:
            return events, np.zeros(self.num_envs, bool)
        return events, self.moves.update(self._target, inputs.base_pos[:, :2], dist)


class CelebrationTracker:
    """The celebration rule *(ours)*: on the platform and upright, turn at least one full turn
    (2π of yaw) within `window_steps`, without drifting more than `max_drift` from where the
    turning began. The single place that decides what a celebration is (swap this class to change it).
    """

    def __init__(self, num_envs: int, window_steps: int, max_drift: float):
        self.window = window_steps
        self.max_drift = max_drift
        self.dyaw = np.zeros((num_envs, window_steps))  # ring buffer of yaw increments
        self.sum = np.zeros(num_envs)  # their sum: the turn over the last window
        self.active = np.zeros(num_envs, bool)  # a valid streak is running
        self.anchor = np.zeros((num_envs, 2))
        self.prev_yaw = np.zeros(num_envs)
        self.k = 0

    def reset(self, ids: np.ndarray) -> None:
        self.dyaw[ids] = 0.0
        self.sum[ids] = 0.0
        self.active[ids] = False

    def update(self, yaw: np.ndarray, xy: np.ndarray, valid: np.ndarray) -> np.ndarray:
        """Feed one step (valid = inside the platform and upright); returns who celebrates now."""
        d = (yaw - self.prev_yaw + np.pi) % (2 * np.pi) - np.pi
        self.prev_yaw = yaw.copy()
        drifted = np.hypot(*(xy - self.anchor).T) > self.max_drift
        restart = ~valid | ~self.active | drifted
        self.dyaw[restart] = 0.0
        self.sum[restart] = 0.0
        self.anchor[restart] = xy[restart]
        d = np.where(restart, 0.0, d)  # a streak's first step has no increment yet
        self.active = valid
        slot = self.k % self.window
        self.k += 1
        self.sum += d - self.dyaw[:, slot]
        self.dyaw[:, slot] = d
        return valid & (np.abs(self.sum) >= 2 * np.pi - 1e-9)


class RouteTask:
    """Stage 2: spawn on the section's start platform; the target is the current waypoint of a
    route, which advances once the base is within the waypoint's radius. Zone entries, ball
    touches and celebrations are the scoring events."""

    def __init__(self, cfg: RouteTaskConfig, num_envs: int, arena, dt: float = 0.01,
                 curriculum: CurriculumConfig | None = None):
        """curriculum: its finish spawns (the celebration practised on the last platform); none by default."""
        from starter_kit.scoring.zones import course_zones

        self.cfg = cfg
        cur = curriculum or CurriculumConfig()
        self.finish_share, self.finish_radius = cur.finish_spawn_share, cur.finish_spawn_radius
        self._finish_next = np.zeros(num_envs, bool)  # drawn at spawn, applied at reset
        self.practising = np.zeros(num_envs, bool)  # this episode started on the last waypoint, route done
        self.num_envs = num_envs
        self.arena = arena
        self.zones = tuple(z for z in course_zones(arena) if z.section in cfg.sections or z.name == "platform_bingwu")
        self.celebration_zones = tuple(z for z in self.zones if z.celebrate)
        self._bands = self._level_bands(course_zones)
        self.waypoints = np.array([[w.x, w.y] for w in cfg.waypoints])
        self.radii = np.array([w.radius for w in cfg.waypoints])
        self.index = np.zeros(num_envs, int)
        self.event_names = (tuple(z.name for z in self.zones) + tuple(f"celebrate_{z.name}" for z in self.celebration_zones)
                            + ("ball_touch", "route_done", "route_done_now", "waypoint", "celebrated_at_finish"))
        # the celebration platform under the route's last waypoint: where a celebration ends the route
        self._finish_celebration = next((f"celebrate_{z.name}" for z in self.celebration_zones
                                         if z.contains(self.waypoints[-1])), None)
        self.flags = _OnceFlags(self.event_names, num_envs)
        self._check_on_course()
        window = int(round(cfg.celebration_window_s / dt))
        self.trackers = {z.name: CelebrationTracker(num_envs, window, cfg.celebration_max_drift)
                         for z in self.celebration_zones}

    def _check_on_course(self) -> None:
        """Every waypoint and the spawn area's corners must lie on the built course."""
        sections = self.arena.cfg.sections
        bad = [sec for sec in self.cfg.sections if sec not in sections]
        if bad:
            raise EnvConfigError(f"task.sections {bad} are not built (terrain.sections = {sections})")
        s = self.cfg.spawn
        points = [(f"waypoint {w.name!r}", w.x, w.y) for w in self.cfg.waypoints]
        points += [("a corner of the spawn area", x, y) for x in s.x for y in s.y]
        for what, x, y in points:
            h = self.arena.surface_height(np.array([[x, y]]))[0]
            if abs(x) > self.arena.g.side_limit or not np.isfinite(h):
                raise EnvConfigError(f"{what} at ({x}, {y}) does not lie on the course (sections {sections})")

    def _level_bands(self, course_zones) -> dict[str, tuple[np.ndarray, np.ndarray]] | None:
        """With terrain levels: each zone's height band on every level, (levels,) z_min and z_max."""
        arenas = getattr(self.arena, "arenas", None)
        if arenas is None:
            return None
        per_level = [{z.name: z for z in course_zones(a)} for a in arenas]
        return {z.name: (np.array([lv[z.name].z_min for lv in per_level]), np.array([lv[z.name].z_max for lv in per_level]))
                for z in self.zones}

    def _entered(self, zone, base: np.ndarray, body: np.ndarray) -> np.ndarray:
        if self._bands is None:
            return zone.entered(base, body)
        z_min, z_max = self._bands[zone.name]
        level = self.arena.world_level
        return zone.entered(base, body, band=(z_min[level], z_max[level]))

    def progress(self, ids: np.ndarray, xy: np.ndarray, spawn_xy: np.ndarray) -> np.ndarray:
        """(len(ids),) share of the route's length covered, 0..1: the legs from the spawn point to
        each waypoint, those passed whole and the current one as far as the dog came along it."""
        legs = np.diff(self.waypoints, axis=0, prepend=np.zeros((1, 2)))
        lengths = np.hypot(*legs.T)  # leg 0 (spawn → first waypoint) is replaced per world
        first = np.hypot(*(self.waypoints[0] - spawn_xy).T)
        index = self.index[ids]
        done_before = np.cumsum(np.r_[0.0, 0.0, lengths[1:]])[index] + np.where(index > 0, first, 0.0)
        current = np.where(index > 0, lengths[index], first)
        along = np.clip(current - np.hypot(*(self.waypoints[index] - xy).T), 0.0, current)
        total = first + lengths[1:].sum()
        covered = np.where(self.flags.done["route_done"][ids], total, done_before + along)
        return np.clip(covered / np.maximum(total, 1e-9), 0.0, 1.0)

    def spawn(self, rng: np.random.Generator, world: int | None = None) -> tuple[float, float, float]:
        """One spawn pose (x, y, yaw) on the start area; with finish spawns on, some on the last waypoint
        (drawn only then, so the official spawn sequence stays)."""
        if self.finish_share > 0 and world is not None:
            self._finish_next[world] = rng.uniform() < self.finish_share
            if self._finish_next[world]:
                r, bearing = self.finish_radius * np.sqrt(rng.uniform()), rng.uniform(-np.pi, np.pi)
                x, y = self.waypoints[-1]
                return x + r * np.cos(bearing), y + r * np.sin(bearing), rng.uniform(-np.pi, np.pi)
        s = self.cfg.spawn
        return (rng.uniform(*s.x), rng.uniform(*s.y), s.yaw + rng.uniform(-s.yaw_spread, s.yaw_spread))

    def reset(self, ids: np.ndarray, rngs=None) -> None:
        self.index[ids] = 0
        self.flags.reset(ids)
        for t in self.trackers.values():
            t.reset(ids)
        practise = ids[self._finish_next[ids]]
        self.practising[ids] = False
        self.practising[practise] = True
        self._finish_next[ids] = False
        self.index[practise] = len(self.waypoints) - 1
        for name, done in self.flags.done.items():  # the route's zones and bonuses are not paid again
            if not name.startswith("celebrate_"):
                done[practise] = True

    def target(self) -> np.ndarray:
        return self.waypoints[self.index]

    def update(self, inputs: TaskInputs) -> tuple[dict[str, np.ndarray], np.ndarray]:
        base, body = inputs.base_pos, inputs.body_xy
        events = {}
        for z in self.zones:
            events[z.name] = self.flags.fire(z.name, self._entered(z, base, body))
        for z in self.celebration_zones:
            inside = self._entered(z, base, body) & inputs.upright
            done = self.trackers[z.name].update(inputs.yaw, base[:, :2], inside)
            events[f"celebrate_{z.name}"] = self.flags.fire(f"celebrate_{z.name}", done)
        events["ball_touch"] = self.flags.fire("ball_touch", inputs.ball_touch)
        dist = np.hypot(*(base[:, :2] - self.target()).T)
        last = len(self.waypoints) - 1
        advanced = (dist < self.radii[self.index]) & (self.index < last)
        self.index[advanced] += 1
        # a world that just advanced is measured to its new target, not to the one it reached
        dist[advanced] = np.hypot(*(base[advanced, :2] - self.waypoints[self.index[advanced]]).T)
        at_end = (self.index == last) & (dist < self.radii[last])
        events["route_done"] = self.flags.fire("route_done", at_end)
        events["route_done_now"] = at_end  # not once-only: "is on the final waypoint now"
        events["waypoint"] = advanced  # not once-only: every waypoint reached
        # not once-only: "has celebrated on the last platform this episode" (its turn is done; stand now)
        events["celebrated_at_finish"] = (self.flags.done[self._finish_celebration].copy() if self._finish_celebration
                                          else np.zeros(self.num_envs, bool))
        return events, advanced


def make_task(cfg, num_envs: int, arena, dt: float = 0.01, curriculum: CurriculumConfig | None = None):
    if cfg.kind == "centre":
        return CentreTask(cfg, num_envs, arena, dt, curriculum)
    if cfg.kind == "route":
        if getattr(arena.cfg, "kind", None) != "course":
            raise ValueError("a route task needs the course terrain (terrain.kind = 'course')")
        return RouteTask(cfg, num_envs, arena, dt, curriculum)
    raise ValueError(f"unknown task kind {cfg.kind!r}; known: centre, route")
