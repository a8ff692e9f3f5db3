"""Terrains: the static world a VBot walks on. One class per terrain kind, chosen by config."""

from __future__ import annotations

from starter_kit.terrain.base import Arena
from starter_kit.terrain.course import CourseGround
from starter_kit.terrain.disc import DiscGround
from starter_kit.terrain.levels import LeveledCourse


def make_arena(env_cfg) -> Arena:
    """The arena for an env config (dispatch on its terrain `kind`)."""
    builders = {"disc": DiscGround, "course": CourseGround}
    kind = env_cfg.terrain.kind
    if getattr(env_cfg.terrain, "levels", None) is not None:
        return LeveledCourse(env_cfg)
    if kind not in builders:
        raise ValueError(f"unknown terrain kind {kind!r}; known: {sorted(builders)}")
    return builders[kind](env_cfg)


__all__ = ["Arena", "CourseGround", "DiscGround", "LeveledCourse", "make_arena"]
