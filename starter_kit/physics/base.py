"""The interface every physics backend implements, and the factory that picks one."""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import mujoco
import numpy as np

BACKENDS = ("mujoco", "motrixsim")


class PhysicsError(ValueError):
    """A backend that cannot be used: unknown name, package missing, a scene it cannot load."""


@dataclass
class ContactReadout:
    """What the env reads of the contacts after a step (every array has the worlds first)."""

    foot_force: np.ndarray  # (N, 4, 3) net contact force on each foot, world frame, the ground's push
    body: np.ndarray  # (N,) bool: a fall box (spec: head or middle box) touches the world
    legs: np.ndarray  # (N, 8) bool: thigh / calf touches the world (FR thigh, FR calf, FL thigh, ...)
    balls: np.ndarray  # (N, K) bool: ball k touches the robot's base


class Physics(ABC):
    """N worlds. `qpos`, `qvel`, `ctrl` are (N, nq) / (N, nv) / (N, nu) arrays in MuJoCo's layout
    that the env reads and writes; a write takes effect at the next `forward` or `step`."""

    num_envs: int
    qpos: np.ndarray
    qvel: np.ndarray
    ctrl: np.ndarray

    @abstractmethod
    def reset(self, ids: np.ndarray) -> None:
        """Worlds ids back to the model's "home" keyframe, at rest, no control; parameters nominal
        unless randomised afterwards."""

    @abstractmethod
    def forward(self, ids: np.ndarray | None = None) -> None:
        """Recompute what depends on qpos / qvel (positions of geoms) after the env wrote them."""

    @abstractmethod
    def step(self, nstep: int) -> np.ndarray:
        """Advance every world by nstep physics steps with ctrl held; (N,) bool of worlds whose
        simulation failed or warned (unstable) during it."""

    @abstractmethod
    def foot_pos(self) -> np.ndarray:
        """(N, 4, 3) world positions of the foot spheres' centres."""

    @abstractmethod
    def contacts(self) -> ContactReadout:
        """The contact readout of the current state."""

    @abstractmethod
    def scale_world_friction(self, ids: np.ndarray, scale: np.ndarray) -> None:
        """Per world, the sliding friction of everything that is not the robot × scale (nominal × scale)."""

    @abstractmethod
    def set_body_mass(self, ids: np.ndarray, body: int, mass: np.ndarray) -> None:
        """Per world, a body's mass (the base's added-mass randomisation)."""

    @abstractmethod
    def world(self, i: int) -> tuple[mujoco.MjModel, mujoco.MjData]:
        """World i as a forwarded MuJoCo model and data, to render or inspect."""

    def use_models(self, ids: np.ndarray, models: list[mujoco.MjModel]) -> None:
        """Worlds ids step on models (one per id, laid out as the scene's model: the same course at
        another difficulty), nominal until randomised again. Before `reset` of those worlds."""
        raise PhysicsError(f"{type(self).__name__} steps one model for every world")


def motrix_world_count(share: float, num_envs: int) -> int:
    """How many of num_envs worlds a MotrixSim share gets: at least one and never all (one world: none)."""
    if share <= 0 or num_envs < 2:
        return 0
    return min(max(round(share * num_envs), 1), num_envs - 1)


def make_physics(backend: str, spec: mujoco.MjSpec, model: mujoco.MjModel, num_envs: int, nthread: int,
                 motrix_share: float = 0.0) -> Physics:
    """The backend by name, over the scene (its spec, compiled to `model`); with a MotrixSim share,
    MuJoCo's worlds first and that share of them (the last ones, at least one) in MotrixSim."""
    motrix_worlds = motrix_world_count(motrix_share, num_envs)
    if backend == "mujoco" and motrix_worlds:
        from starter_kit.physics.split import SplitPhysics

        return SplitPhysics([make_physics("mujoco", spec, model, num_envs - motrix_worlds, nthread),
                             make_physics("motrixsim", spec, model, motrix_worlds, nthread)])
    if backend == "mujoco":
        from starter_kit.physics.mujoco_batch import MujocoPhysics

        return MujocoPhysics(model, num_envs, nthread)
    if backend == "motrixsim":
        from starter_kit.physics.motrix import MotrixPhysics

        return MotrixPhysics(spec, model, num_envs, nthread)
    raise PhysicsError(f"unknown physics backend {backend!r}; known: {', '.join(BACKENDS)}")
