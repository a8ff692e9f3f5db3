"""The rolling balls of section 3 (spec §5) as an event term: parked at their lanes' ends at reset,
launched across the zone at random speeds, rolling back after a pause. The course arena builds
their bodies; this term moves them (`starter_kit.events`)."""

from __future__ import annotations

import mujoco
import numpy as np

from starter_kit.events import Worlds


class RollingBalls:
    name = "rolling_balls"

    def __init__(self, balls_cfg, geometry, count: int, scale: float):
        self.b, self.g, self.count, self.scale = balls_cfg, geometry, count, scale
        self.qadr = self.vadr = None  # each ball's free-joint slice start in qpos / qvel (`bind`)
        self._side = self._next = None  # (N, count): the side each ball waits on, its next launch step

    def bind(self, model: mujoco.MjModel) -> None:
        joints = [model.joint(f"ball_{k}_joint").id for k in range(self.count)]
        self.qadr = np.array([model.jnt_qposadr[j] for j in joints])
        self.vadr = np.array([model.jnt_dofadr[j] for j in joints])

    def state(self, qpos: np.ndarray, qvel: np.ndarray, ids) -> tuple[np.ndarray, np.ndarray]:
        """Positions and linear velocities of every ball in worlds ids, (K, count, 3) each."""
        pos = np.stack([qpos[ids, a:a + 3] for a in self.qadr], axis=1)
        vel = np.stack([qvel[ids, a:a + 3] for a in self.vadr], axis=1)
        return pos, vel

    def _park_x(self, k: int) -> float:
        """|x| where ball k waits: odd balls stand 0.5 m further in, so lane neighbours never overlap."""
        return self.g.ball_wall_x - self.b.radius - 0.05 - 0.5 * (k % 2)

    def reset(self, w: Worlds, ids: np.ndarray) -> None:
        """Park every ball at its lane's end, on a random side, and draw its first launch time."""
        b = self.b
        if self._side is None:
            self._side = np.ones((len(w.qpos), self.count))
            self._next = np.zeros((len(w.qpos), self.count), int)
        floor = self.g.platform_bingwu[2]
        for i in ids:
            rng = w.rngs[i]
            side = rng.choice([-1.0, 1.0], self.count)
            self._side[i] = side
            self._next[i] = np.rint(rng.uniform(*b.first_launch_s, self.count) / w.dt).astype(int)
            for k in range(self.count):
                q = self.qadr[k]
                w.qpos[i, q:q + 7] = [side[k] * self._park_x(k), b.lanes_y[k % len(b.lanes_y)], floor + b.radius,
                                      1, 0, 0, 0]
                w.qvel[i, self.vadr[k]:self.vadr[k] + 6] = 0.0

    def interval(self, w: Worlds) -> None:
        """Launch the balls whose time has come across the zone, rolling, at a random speed."""
        due = self._next <= w.episode_step[:, None]
        if not due.any():
            return
        b, g = self.b, self.g
        worlds, balls = np.nonzero(due)
        lo, hi = b.speed
        speed = w.batch_rng.uniform(lo, hi, len(worlds)) * max(self.scale, 0.2)
        direction = -self._side[worlds, balls]
        floor = g.platform_bingwu[2] + b.radius
        for i, k, v, d in zip(worlds, balls, speed, direction):
            q, a = self.qadr[k], self.vadr[k]
            lane = b.lanes_y[k % len(b.lanes_y)]
            if abs(w.qpos[i, q + 1] - lane) > 1.0 or w.qpos[i, q + 2] < floor - 0.1:  # knocked out: re-park
                w.qpos[i, q:q + 3] = [-d * self._park_x(k), lane, floor]
            w.qpos[i, q + 3:q + 7] = [1.0, 0.0, 0.0, 0.0]  # a free joint's ω is in the body frame: align it
            w.qvel[i, a:a + 6] = [d * v, 0.0, 0.0, 0.0, d * v / b.radius, 0.0]  # rolling: ω_y = v / r
        travel = 2 * (g.ball_wall_x - b.radius) / speed
        pause = w.batch_rng.uniform(*b.pause_s, len(worlds))
        self._side[worlds, balls] = direction
        self._next[worlds, balls] = w.episode_step[worlds] + np.rint((travel + pause) / w.dt).astype(int)
