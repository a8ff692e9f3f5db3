"""A small default navigation reward, so that a bare env (e.g. `gymnasium.make`) is usable.

The real, versioned reward terms live in `reward_library`; they plug into the same seam
(`RewardFn`: StepState → RewardOutput). This default follows the lessons of the field:
progress is paid as distance gained (bounded per episode, so hovering earns nothing), the
at-target term is gated behind "reached", and there is no time-decay term to reward dying.
"""

from __future__ import annotations

import numpy as np

from starter_kit.state import RewardOutput, StepState


class DefaultNavigationReward:
    """Weighted terms; per-second weights are scaled by dt, one-shot bonuses are not."""

    weights = {
        "progress": 2.0,  # per metre gained toward the target
        "at_target": 2.0,  # per second standing still within the reached radius
        "centre_bonus": 5.0,  # once, on first reaching the centre
        "upright": -2.0,  # per second, |gravity_xy|²
        "action_rate": -0.1,  # per second, |Δ filtered action|²
        "termination": -10.0,  # once, on a fall or out of bounds
    }

    def __call__(self, s: StepState) -> RewardOutput:
        w, dt = self.weights, s.dt
        speed2 = np.einsum("ni,ni->n", s.lin_vel_world[:, :2], s.lin_vel_world[:, :2]) + s.yaw_rate**2
        terms = {
            "progress": w["progress"] * (s.prev_distance - s.distance),
            "at_target": w["at_target"] * dt * s.reached * np.exp(-speed2 / 0.25),
            "centre_bonus": w["centre_bonus"] * s.task_events.get("centre", np.zeros(s.num_envs, bool)),
            "upright": w["upright"] * dt * np.einsum("ni,ni->n", s.projected_gravity[:, :2], s.projected_gravity[:, :2]),
            "action_rate": w["action_rate"] * dt * np.square(s.filtered_action - s.prev_filtered_action).sum(axis=1),
            "termination": w["termination"] * (s.fell | s.out_of_bounds),
        }
        total = np.sum(list(terms.values()), axis=0)
        return RewardOutput(total, terms)
