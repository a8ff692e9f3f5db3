"""Stage-1 training curricula, configured by `EnvConfig.curriculum` and off in the official task:
facing-away spawns (the launch that fails most, over-sampled) and moving targets (several arrivals
and stops per episode). The centre task composes them; each draws from the world's own generator
only when it is on, so the official spawn sequence of a seed never changes."""

from __future__ import annotations

import numpy as np

from starter_kit.rotations import wrap_angle


class FacingAwaySpawns:
    """A share of spawns turned to face away from the target, their heading error in [min, π]."""

    def __init__(self, cfg):
        self.share, self.min_error, self.side = cfg.facing_away_share, cfg.facing_away_min_error, cfg.facing_away_side

    def yaw(self, yaw: float, bearing: float, rng: np.random.Generator) -> float:
        """The spawn's yaw: `yaw` as drawn, or (with probability `share`) one facing away. The target
        lies at bearing + π, so the heading error is π − offset (> 0: target to the left)."""
        if not rng.uniform() < self.share:
            return yaw
        spread = np.pi - self.min_error
        lo, hi = {"both": (-spread, spread), "left": (0.0, spread), "right": (-spread, 0.0)}[self.side]
        return float(wrap_angle(bearing + rng.uniform(lo, hi)))


class MovingTargets:
    """Once a dog has stood on its target for a while, the target jumps to a new spot nearby."""

    def __init__(self, cfg, num_envs: int, dt: float, home: np.ndarray, centre_radius: float):
        self.cfg, self.dt, self.home, self.centre_radius = cfg, dt, home, centre_radius
        # per world and move: steps on the target before it moves, distance, direction
        self._plan = np.zeros((num_envs, cfg.max_moves, 3))
        self._moves_done = np.zeros(num_envs, np.int64)
        self._steps_on = np.zeros(num_envs, np.int64)
        self._worlds = np.arange(num_envs)  # indexes the plan every step: built once

    def reset(self, ids: np.ndarray, rngs) -> None:
        if rngs is None:
            raise ValueError("target_moves needs each world's random generator at reset")
        k = self.cfg.max_moves
        for world, rng in zip(ids, rngs):
            self._plan[world] = np.stack([np.round(rng.uniform(*self.cfg.after_s, k) / self.dt),
                                          rng.uniform(*self.cfg.distance, k), rng.uniform(-np.pi, np.pi, k)], axis=1)
        self._moves_done[ids] = 0
        self._steps_on[ids] = 0

    def update(self, target: np.ndarray, xy: np.ndarray, dist: np.ndarray) -> np.ndarray:
        """Move (in `target`) the target of every world whose dog has stood on it long enough; returns those worlds."""
        moves = self.cfg
        self._steps_on += dist < self.centre_radius
        plan = self._plan[self._worlds, np.minimum(self._moves_done, moves.max_moves - 1)]
        due = (self._moves_done < moves.max_moves) & (self._steps_on >= plan[:, 0])
        if due.any():
            step = plan[due, 1:2] * np.stack([np.cos(plan[due, 2]), np.sin(plan[due, 2])], axis=1)
            offset = xy[due] + step - self.home
            far = np.hypot(*offset.T)  # pulled back inside max_radius, so no target lies near the edge
            offset *= np.minimum(1.0, moves.max_radius / np.maximum(far, 1e-9))[:, None]
            target[due] = self.home + offset
            self._moves_done[due] += 1
            self._steps_on[due] = 0
        return due
