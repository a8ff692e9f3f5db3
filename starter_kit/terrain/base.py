"""The interface every terrain implements."""

from __future__ import annotations

from abc import ABC, abstractmethod

import mujoco
import numpy as np

# Collision bits: terrain collides with the robot (contype 1) but not with itself.
TERRAIN_CONTYPE, TERRAIN_CONAFFINITY = 0, 1


class Arena(ABC):
    """Static geometry plus the queries the env needs about it."""

    @abstractmethod
    def build(self, spec: mujoco.MjSpec) -> None:
        """Add the terrain's geoms, materials and lights to the world body of spec."""

    @abstractmethod
    def surface_height(self, xy: np.ndarray, z: np.ndarray | None = None,
                       worlds: np.ndarray | None = None) -> np.ndarray:
        """Height of the surface under each xy point, (N, 2) → (N,). With z (the points' own
        heights), the highest surface below each point (e.g. the riverbed under a bridge). worlds:
        the world each point is in, for arenas whose worlds differ (terrain levels)."""

    @abstractmethod
    def out_of_bounds(self, pos: np.ndarray, worlds: np.ndarray | None = None) -> np.ndarray:
        """Whether each base position (N, 3) is outside the playable area (worlds: as above)."""

    @abstractmethod
    def extent(self) -> tuple[float, float, float, float]:
        """(xmin, xmax, ymin, ymax) of the playable area, for top-down views."""

    def after_compile(self, model: mujoco.MjModel) -> None:
        """Work that needs the compiled model (e.g. ray-cast height maps)."""

    balls = None  # a RollingBalls term where the arena has them (its ball bodies' state for observations)

    def event_terms(self) -> list:
        """Event terms that move the arena's dynamic obstacles (`starter_kit.events`)."""
        return []


def add_skybox_and_light(spec: mujoco.MjSpec) -> None:
    """A neutral sky and a directional light; shared by every terrain."""
    spec.add_texture(
        name="sky", type=mujoco.mjtTexture.mjTEXTURE_SKYBOX, builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT,
        rgb1=[0.55, 0.7, 0.9], rgb2=[0.1, 0.15, 0.25], width=256, height=256,
    )
    spec.worldbody.add_light(
        name="sun", pos=[0, 0, 30], dir=[0.2, 0.3, -1], type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL,
        diffuse=[0.6, 0.6, 0.6], specular=[0.1, 0.1, 0.1], castshadow=True,
    )
    spec.visual.headlight.ambient = [0.25, 0.25, 0.25]
    spec.visual.headlight.diffuse = [0.3, 0.3, 0.3]
    spec.visual.headlight.specular = [0.0, 0.0, 0.0]
