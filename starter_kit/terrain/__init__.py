"""Terrains: the static world a VBot walks on. One class per terrain kind, chosen by config."""

from __future__ import annotations

from starter_kit.terrain.base import Arena
from starter_kit.terrain.course import CourseGround
from starter_kit.terrain.disc import DiscGround


def make_arena(env_cfg) -> Arena:
    """The arena for an env config (dispatch on its terrain `kind`)."""
    builders = {"disc": DiscGround, "course": CourseGround}
    kind = env_cfg.terrain.kind
    if kind not in builders:
        raise ValueError(f"unknown terrain kind {kind!r}; known: {sorted(builders)}")
    return builders[kind](env_cfg)


__all__ = ["Arena", "CourseGround", "DiscGround", "make_arena"]
