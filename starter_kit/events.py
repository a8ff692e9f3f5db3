"""Event terms: what happens to the worlds besides the policy's actions — domain randomisation at
reset, pushes, the course's rolling balls.

Each is a small named term with two hooks, `reset` (new episodes in some worlds, after the spawn
pose is drawn and before the robot is placed) and `interval` (every control step, just before its
physics). The env calls the manager at those two points
and knows nothing of what the terms do; a term sees the worlds only through `Worlds`. A new event
is a term class and a line in `build_terms` (or an arena's `event_terms`), configured by its
`EnvConfig` section. Terms run in list order, which is also the order they draw random numbers.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol

import numpy as np

if TYPE_CHECKING:  # the config imports the terrain, whose balls are an event term
    from starter_kit.config import EnvConfig


@dataclass
class Worlds:
    """What an event term may read and write. Arrays are the env's own (writes land in the worlds)."""

    qpos: np.ndarray  # (N, nq)
    qvel: np.ndarray  # (N, nv)
    episode_step: np.ndarray  # (N,) steps taken this episode
    rngs: list  # world i's generator: what a world draws depends only on (seed, i)
    batch_rng: np.random.Generator  # for draws over many worlds at once
    dt: float  # control period, s
    physics: object  # starter_kit.physics.Physics: model changes (friction, masses)
    motor_strength: np.ndarray  # (N, 1) the control law's torque scale per world
    action_delay: np.ndarray  # (N,) control steps the PD target lags per world
    base_body: int
    base_mass0: float


class EventTerm(Protocol):
    name: str

    def reset(self, w: Worlds, ids: np.ndarray) -> None: ...

    def interval(self, w: Worlds) -> None: ...


class _Term:
    """A term with nothing to do at one of the two hooks."""

    name = ""

    def reset(self, w: Worlds, ids: np.ndarray) -> None:
        pass

    def interval(self, w: Worlds) -> None:
        pass


class TerrainFriction(_Term):
    """The terrain's friction scaled per world (the robot's 0.4 is below it: MuJoCo takes the max)."""

    name = "terrain_friction"

    def __init__(self, low: float, high: float):
        self.low, self.high = low, high

    def reset(self, w: Worlds, ids: np.ndarray) -> None:
        w.physics.scale_world_friction(ids, np.array([w.rngs[i].uniform(self.low, self.high) for i in ids]))


class AddedBaseMass(_Term):
    name = "added_base_mass"

    def __init__(self, low: float, high: float):
        self.low, self.high = low, high

    def reset(self, w: Worlds, ids: np.ndarray) -> None:
        dm = np.array([w.rngs[i].uniform(self.low, self.high) for i in ids])
        w.physics.set_body_mass(ids, w.base_body, w.base_mass0 + dm)


class MotorStrength(_Term):
    name = "motor_strength"

    def __init__(self, low: float, high: float):
        self.low, self.high = low, high

    def reset(self, w: Worlds, ids: np.ndarray) -> None:
        w.motor_strength[ids, 0] = [w.rngs[i].uniform(self.low, self.high) for i in ids]


class ActionDelay(_Term):
    name = "action_delay"

    def __init__(self, low: float, high: float):
        self.low, self.high = low, high

    def reset(self, w: Worlds, ids: np.ndarray) -> None:
        w.action_delay[ids] = [round(w.rngs[i].uniform(self.low, self.high)) for i in ids]


class Push(_Term):
    """A horizontal velocity kick of up to ±velocity per axis every `every` control steps."""

    name = "push"

    def __init__(self, every: int, velocity: float):
        self.every, self.velocity = every, velocity

    def interval(self, w: Worlds) -> None:
        due = np.flatnonzero(w.episode_step % self.every == self.every - 1)
        if due.size:
            w.qvel[due, 0:2] += w.batch_rng.uniform(-self.velocity, self.velocity, (due.size, 2))


def build_terms(cfg: EnvConfig, arena) -> list[EventTerm]:
    """The env's event terms from its config (each randomisation off unless configured), then the
    arena's own (its moving obstacles)."""
    rz, terms = cfg.randomization, []
    for cls, rng in ((TerrainFriction, rz.terrain_friction_scale), (AddedBaseMass, rz.added_base_mass),
                     (MotorStrength, rz.motor_strength_scale), (ActionDelay, rz.action_delay_steps)):
        if rng is not None:
            terms.append(cls(rng.low, rng.high))
    if rz.push_interval_s is not None:
        terms.append(Push(max(1, round(rz.push_interval_s / cfg.sim.control_dt)), rz.push_velocity))
    return terms + list(arena.event_terms())


class EventManager:
    """The env's event terms, run in order at the two hooks."""

    def __init__(self, terms: list[EventTerm]):
        self.terms = list(terms)

    def reset(self, w: Worlds, ids: np.ndarray) -> None:
        for term in self.terms:
            term.reset(w, ids)

    def interval(self, w: Worlds) -> None:
        for term in self.terms:
            term.interval(w)

    def names(self) -> list[str]:
        return [t.name for t in self.terms]
