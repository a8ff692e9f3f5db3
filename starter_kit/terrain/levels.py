"""Terrain levels: every world walks the course at its own difficulty, moved by its own results.

The course is built once per level (same bodies and geoms, other heights), and `mujoco.batch`
steps each world on its level's model. `LeveledCourse` is the arena the env sees: geometry queries
name the world each point belongs to (`worlds=`) and are answered from that world's level; without
`worlds` they answer for the top level, the stage's official difficulty. The level rule is the pure
function `next_levels`.
"""

from __future__ import annotations

from typing import Callable

import mujoco
import numpy as np

from starter_kit.terrain.base import Arena
from starter_kit.terrain.course import CourseGround


def level_difficulties(top: float, levels) -> np.ndarray:
    """The difficulty of each level, evenly spaced from `levels.min_difficulty` up to `top`."""
    return np.linspace(levels.min_difficulty, top, levels.count)


def next_levels(level: np.ndarray, progress: np.ndarray, levels, rng: np.random.Generator,
                failed: np.ndarray | None = None) -> np.ndarray:
    """Each world's level after an episode that covered `progress` (0..1) of its route: up one at
    `promote_progress` or more unless it `failed` (fell or left the course: a run the judges void) and
    `levels.promote_after_fall` is off, down one below `demote_progress`; past the top, a random level."""
    up = progress >= levels.promote_progress
    if failed is not None and not levels.promote_after_fall:
        up &= ~failed
    down = progress < levels.demote_progress
    new = level + up.astype(int) - down.astype(int)
    over = new >= levels.count
    new[over] = rng.integers(0, levels.count, int(over.sum()))
    return np.clip(new, 0, levels.count - 1)


class LeveledCourse(Arena):
    """The course at `levels.count` difficulties; `world_level[i]` is the level world i walks."""

    def __init__(self, env_cfg):
        terrain = env_cfg.terrain
        self.levels = terrain.levels
        self.difficulties = level_difficulties(terrain.difficulty, self.levels)
        one_level = lambda d: env_cfg.model_copy(update={"terrain": terrain.model_copy(  # noqa: E731
            update={"difficulty": float(d), "levels": None})})
        self.arenas = [CourseGround(one_level(d)) for d in self.difficulties]
        self.top = self.arenas[-1]
        self.cfg, self.g, self.scale = self.top.cfg, self.top.g, self.top.scale
        self.balls, self.ball_count = self.top.balls, self.top.ball_count  # balls roll at the official speed
        self.world_level = np.zeros(0, np.int64)

    # the spec and model the env builds are the top level's; the others come from `level_models`
    def build(self, spec: mujoco.MjSpec) -> None:
        self.top.build(spec)

    def after_compile(self, model: mujoco.MjModel) -> None:
        self.top.after_compile(model)

    def level_models(self, top_model: mujoco.MjModel,
                     compile_with: Callable[[Arena], mujoco.MjModel]) -> list[mujoco.MjModel]:
        """Every level's compiled model (the top's is `top_model`), their height maps cast."""
        models = []
        for arena in self.arenas[:-1]:
            model = compile_with(arena)
            arena.after_compile(model)
            models.append(model)
        return models + [top_model]

    def event_terms(self) -> list:
        return self.top.event_terms()

    def lift(self, z: float) -> float:
        return self.top.lift(z)

    def bridge_deck_z(self, y, end_z):
        return self.top.bridge_deck_z(y, end_z)

    def extent(self) -> tuple[float, float, float, float]:
        return self.top.extent()

    # ---------------------------------------------------------------- per-world queries

    def _by_level(self, worlds: np.ndarray | None, query: Callable[[Arena, np.ndarray], np.ndarray],
                  n: int) -> np.ndarray:
        """query(arena, rows) over the rows of each level; the top level's when worlds is None."""
        if worlds is None:
            return query(self.top, np.arange(n))
        level = self.world_level[np.asarray(worlds)]
        out = None
        for lvl in np.unique(level):
            rows = np.flatnonzero(level == lvl)
            part = query(self.arenas[lvl], rows)
            if out is None:
                out = np.empty(n, dtype=part.dtype)
            out[rows] = part
        return out if out is not None else np.empty(0)

    def surface_height(self, xy: np.ndarray, z: np.ndarray | None = None,
                       worlds: np.ndarray | None = None) -> np.ndarray:
        xy = np.asarray(xy)
        zz = None if z is None else np.broadcast_to(np.asarray(z, dtype=float), (len(xy),))
        return self._by_level(worlds, lambda a, r: a.surface_height(xy[r], None if zz is None else zz[r]), len(xy))

    def out_of_bounds(self, pos: np.ndarray, worlds: np.ndarray | None = None) -> np.ndarray:
        pos = np.asarray(pos)
        return self._by_level(worlds, lambda a, r: a.out_of_bounds(pos[r]), len(pos))


class LevelCurriculum:
    """Moves each world between the levels as its episodes end (`next_levels`) and hands the
    physics the world's level model. Levels are drawn from their own generator, so turning levels
    on changes no other draw."""

    def __init__(self, arena: LeveledCourse, models: list[mujoco.MjModel], physics, num_envs: int, seed: int = 0):
        self.arena, self.models, self.physics, self.cfg = arena, models, physics, arena.levels
        self.rng = np.random.default_rng([int(seed), 0x1E7E1])
        arena.world_level = self.rng.integers(0, self.cfg.start_max_level + 1, num_envs)
        self.moves = np.zeros(3, np.int64)  # level changes so far: down, none, up (past the top: by where it lands)
        physics.use_models(np.arange(num_envs), [models[k] for k in arena.world_level])

    def episodes_end(self, ids: np.ndarray, progress: np.ndarray, ran: np.ndarray,
                     failed: np.ndarray | None = None) -> None:
        """Worlds ids start new episodes; those that ran one (`ran`: it took a step) move by the
        progress it made and whether it `failed` (a reset before any step moves nothing)."""
        if not ran.any():
            return
        done = ids[ran]
        old = self.arena.world_level[done]
        new = next_levels(old, progress[ran], self.cfg, self.rng, None if failed is None else failed[ran])
        self.moves += np.bincount(np.sign(new - old) + 1, minlength=3)
        self.arena.world_level[done] = new
        self.physics.use_models(done, [self.models[k] for k in new])

    def state(self) -> dict:
        """What a resumed run needs to go on where this one was: each world's level and the generator."""
        return {"world_level": self.arena.world_level.tolist(), "rng": self.rng.bit_generator.state}

    def start_on(self, saved_levels: np.ndarray) -> None:
        """Put the worlds on the levels another run's worlds ended on (`state()["world_level"]`): the same
        worlds if their count matches, else draws from that run's level distribution."""
        saved = np.asarray(saved_levels, dtype=np.int64)
        if saved.size == 0 or saved.min() < 0 or saved.max() >= self.cfg.count:
            raise ValueError(f"saved terrain levels span {saved.min() if saved.size else '-'}.."
                             f"{saved.max() if saved.size else '-'}; this env has levels 0..{self.cfg.count - 1}")
        n = len(self.arena.world_level)
        self.arena.world_level[:] = saved if len(saved) == n else self.rng.choice(saved, n)
        self.physics.use_models(np.arange(n), [self.models[k] for k in self.arena.world_level])

    def restore(self, state: dict) -> None:
        self.arena.world_level[:] = state["world_level"]
        self.rng.bit_generator.state = state["rng"]
        self.physics.use_models(np.arange(len(self.arena.world_level)), [self.models[k] for k in self.arena.world_level])

    def distribution(self) -> np.ndarray:
        """(count,) worlds on each level now."""
        return np.bincount(self.arena.world_level, minlength=self.cfg.count)
