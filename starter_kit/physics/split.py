"""One batch of worlds stepped by several backends (MuJoCo's first, then MotrixSim's): the env sees
N worlds in MuJoCo's layout as from any backend; each part holds its slice and steps it.

The state arrays are this class's own; the parts' are synced from them before anything that reads
the state (forward, step) and back after, so the env's writes reach the part that owns a world.
"""

from __future__ import annotations

import mujoco
import numpy as np

from starter_kit.physics.base import ContactReadout, Physics


class SplitPhysics(Physics):
    def __init__(self, parts: list[Physics]):
        self.parts = parts
        lo = np.cumsum([0] + [p.num_envs for p in parts])
        self._parts = [(p, slice(int(a), int(b))) for p, a, b in zip(parts, lo[:-1], lo[1:])]  # each part's worlds
        self.num_envs = int(lo[-1])
        self.qpos = np.concatenate([p.qpos for p in parts]).astype(np.float64)
        self.qvel = np.concatenate([p.qvel for p in parts]).astype(np.float64)
        self.ctrl = np.concatenate([p.ctrl for p in parts]).astype(np.float64)

    def _down(self) -> None:
        for p, s in self._parts:
            p.qpos[:], p.qvel[:], p.ctrl[:] = self.qpos[s], self.qvel[s], self.ctrl[s]

    def _up(self) -> None:
        for p, s in self._parts:
            self.qpos[s], self.qvel[s], self.ctrl[s] = p.qpos, p.qvel, p.ctrl

    def _by_part(self, ids: np.ndarray):
        """(part, its local ids, the positions in ids they came from) for every part with some."""
        ids = np.asarray(ids)
        for p, s in self._parts:
            at = np.flatnonzero((ids >= s.start) & (ids < s.stop))
            if at.size:
                yield p, ids[at] - s.start, at

    def reset(self, ids: np.ndarray) -> None:
        self._down()
        for p, local, _ in self._by_part(ids):
            p.reset(local)
        self._up()

    def forward(self, ids: np.ndarray | None = None) -> None:
        self._down()
        if ids is None:
            for p in self.parts:
                p.forward()
        else:
            for p, local, _ in self._by_part(ids):
                p.forward(local)
        self._up()

    def step(self, nstep: int) -> np.ndarray:
        self._down()
        failed = np.concatenate([p.step(nstep) for p in self.parts])
        self._up()
        return failed

    def foot_pos(self) -> np.ndarray:
        return np.concatenate([p.foot_pos() for p in self.parts])

    def contacts(self) -> ContactReadout:
        parts = [p.contacts() for p in self.parts]
        return ContactReadout(*(np.concatenate([getattr(c, f) for c in parts])
                                for f in ("foot_force", "body", "legs", "balls")))

    def scale_world_friction(self, ids: np.ndarray, scale: np.ndarray) -> None:
        for p, local, at in self._by_part(ids):
            p.scale_world_friction(local, np.asarray(scale)[at])

    def set_body_mass(self, ids: np.ndarray, body: int, mass: np.ndarray) -> None:
        for p, local, at in self._by_part(ids):
            p.set_body_mass(local, body, np.asarray(mass)[at])

    def world(self, i: int) -> tuple[mujoco.MjModel, mujoco.MjData]:
        (p, local, _), = self._by_part(np.array([i]))
        self._down()
        return p.world(int(local[0]))
