"""The per-step state an env hands to its reward function, and the reward seam itself.

Rewards are not part of the simulation: a reward function is passed into the env and turns
this state into a per-world reward plus a per-term breakdown (so every term can be logged).
All arrays are numpy, first axis = world.
"""

from __future__ import annotations

from typing import Any, Callable, Mapping, NamedTuple, Protocol

import numpy as np


class StepState:
    """Everything known about the N worlds right after a control step, before any reset.

    A field is either given when the state is made or computed on its first read by a provider the
    env hands over (`lazy`), so what no reward term reads is never computed. Providers read the
    step's physics: the env calls `seal()` when its step is over, after which a field nobody read
    raises instead of reading the next step's state."""

    dt: float  # control period, s
    episode_step: np.ndarray  # (N,) steps taken in the current episode, this one included
    progress: float  # training progress in [0, 1], set by the trainer (phased rewards)

    # base
    base_pos: np.ndarray  # (N, 3) world
    base_quat: np.ndarray  # (N, 4) w, x, y, z
    base_height: np.ndarray  # (N,) above the terrain surface under it
    yaw: np.ndarray  # (N,)
    lin_vel_world: np.ndarray  # (N, 3)
    lin_vel_body: np.ndarray  # (N, 3)
    ang_vel_body: np.ndarray  # (N, 3)
    yaw_rate: np.ndarray  # (N,) world z angular velocity
    projected_gravity: np.ndarray  # (N, 3) upright = (0, 0, -1)

    # joints and actuation, actuator order FR, FL, RR, RL × (hip, thigh, calf)
    joint_pos: np.ndarray  # (N, 12)
    joint_vel: np.ndarray  # (N, 12)
    joint_acc: np.ndarray  # (N, 12) finite difference over the control step
    default_joint_pos: np.ndarray  # (12,)
    joint_limits: np.ndarray  # (12, 2)
    torques: np.ndarray  # (N, 12) applied (clipped) torques
    torque_limits: np.ndarray  # (12,)
    action: np.ndarray  # (N, 12) raw policy action, before the control law clips it to ±1
    filtered_action: np.ndarray  # (N, 12) after the 0.3/0.7 filter
    prev_filtered_action: np.ndarray  # (N, 12) the filtered action of the previous step

    # contacts
    foot_pos: np.ndarray  # (N, 4, 3) world
    foot_vel: np.ndarray  # (N, 4, 3) world, finite difference
    foot_height: np.ndarray  # (N, 4) foot centre above the terrain surface
    foot_force: np.ndarray  # (N, 4, 3) net contact force on each foot, world frame
    foot_contact: np.ndarray  # (N, 4) bool
    feet_air_time: np.ndarray  # (N, 4) s since lift-off; at a first contact, the finished swing
    feet_first_contact: np.ndarray  # (N, 4) bool, touched down this step
    body_contact: np.ndarray  # (N,) bool, a body box touches the terrain
    leg_contact: np.ndarray  # (N, 8) bool, thigh/calf boxes touch the terrain (FR thigh, FR calf, ...)

    # navigation
    command: np.ndarray  # (N, 3) vx, vy, yaw rate command (unscaled)
    target: np.ndarray  # (N, 2) current target xy
    target_error: np.ndarray  # (N, 2) target − base xy, world
    distance: np.ndarray  # (N,)
    prev_distance: np.ndarray  # (N,) distance before this step
    min_distance: np.ndarray  # (N,) closest approach this episode, before this step
    heading_error: np.ndarray  # (N,) bearing to target − yaw, wrapped
    reached: np.ndarray  # (N,) bool, distance < reached radius
    stop_ready: np.ndarray  # (N,) bool, reached and |yaw rate| small
    steps_since_reached: np.ndarray  # (N,) control steps spent reached in a row (0 if not)
    arrived: np.ndarray  # (N,) bool, reached the current target at some step since it was set, this one included

    # events of this step
    task_events: dict[str, np.ndarray]  # name → (N,) bool, first time this episode (e.g. "centre")
    fell: np.ndarray  # (N,) bool
    out_of_bounds: np.ndarray  # (N,) bool
    diverged: np.ndarray  # (N,) bool, physics blew up (reset, not scored)
    timed_out: np.ndarray  # (N,) bool, time limit (not a terminal state)

    def __init__(self, lazy: Mapping[str, Callable[[], Any]] | None = None, **values: Any):
        lazy = dict(lazy or {})
        given = set(values) | set(lazy)
        unknown, missing, twice = sorted(given - FIELDS), sorted(FIELDS - given), sorted(set(values) & set(lazy))
        if unknown or missing or twice:
            raise TypeError(f"StepState: unknown fields {unknown}, missing {missing}, given and lazy {twice}")
        self.__dict__.update(values)
        self.__dict__["_lazy"] = lazy

    def __getattr__(self, name: str) -> Any:  # called only for a field not yet in __dict__
        provider = self.__dict__.get("_lazy", {}).pop(name, None)
        if provider is not None:
            value = self.__dict__[name] = provider()
            return value
        if name in FIELDS:
            raise AttributeError(f"StepState.{name} was not read during its step (a sealed state computes nothing)")
        raise AttributeError(f"StepState has no field {name!r}")

    def seal(self) -> None:
        """The step is over: drop the providers of fields nobody read."""
        self._lazy.clear()

    @property
    def num_envs(self) -> int:
        return self.base_pos.shape[0]

    @property
    def terminated(self) -> np.ndarray:
        """Terminal states (PPO does not bootstrap through these)."""
        return self.fell | self.out_of_bounds | self.diverged


FIELDS = frozenset(StepState.__annotations__)


class RewardOutput(NamedTuple):
    total: np.ndarray  # (N,)
    terms: dict[str, np.ndarray]  # name → (N,) weighted contribution; sums to total


class RewardFn(Protocol):
    """What an env needs from a reward: a callable over StepState."""

    def __call__(self, state: StepState) -> RewardOutput: ...
