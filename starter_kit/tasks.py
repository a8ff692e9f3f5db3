"""Tasks: where a dog spawns, where its target is, and which task events it can score.

A task keeps per-world episode flags so that each event fires once per episode (the
competition scores the first entry only).
"""

from __future__ import annotations

import numpy as np

from starter_kit.config import CentreTask as CentreTaskConfig


class CentreTask:
    """Stage 1: spawn in the outer ring at a random bearing and yaw; target the centre."""

    event_names = ("inner_fence", "centre")

    def __init__(self, cfg: CentreTaskConfig, num_envs: int):
        self.cfg = cfg
        self.num_envs = num_envs
        self._target = np.tile(np.asarray(cfg.target, dtype=float), (num_envs, 1))
        self._radii = {"inner_fence": cfg.inner_fence_radius, "centre": cfg.centre_radius}
        self.done = {name: np.zeros(num_envs, bool) for name in self.event_names}

    def spawn(self, rng: np.random.Generator) -> tuple[float, float, float]:
        """One spawn pose (x, y, yaw), uniform over the ring's area."""
        lo, hi = self.cfg.spawn_radius
        r = np.sqrt(rng.uniform(lo * lo, hi * hi))
        bearing = rng.uniform(-np.pi, np.pi)
        yaw = rng.uniform(-np.pi, np.pi) if self.cfg.random_yaw else bearing + np.pi
        tx, ty = self.cfg.target
        return tx + r * np.cos(bearing), ty + r * np.sin(bearing), yaw

    def reset(self, ids: np.ndarray) -> None:
        for flags in self.done.values():
            flags[ids] = False

    def target(self) -> np.ndarray:
        return self._target

    def update(self, base_xy: np.ndarray) -> dict[str, np.ndarray]:
        """First-time events of this step, from the base position (N, 2)."""
        dist = np.hypot(*(base_xy - self._target).T)
        events = {}
        for name, radius in self._radii.items():
            first = (dist < radius) & ~self.done[name]
            self.done[name] |= first
            events[name] = first
        return events


def make_task(cfg, num_envs: int):
    tasks = {"centre": CentreTask}
    if cfg.kind not in tasks:
        raise ValueError(f"unknown task kind {cfg.kind!r}; known: {sorted(tasks)}")
    return tasks[cfg.kind](cfg, num_envs)
