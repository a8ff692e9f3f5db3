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
    def surface_height(self, xy: np.ndarray) -> np.ndarray:
        """Top-surface height under each xy point, (N, 2) → (N,)."""

    @abstractmethod
    def out_of_bounds(self, pos: np.ndarray) -> np.ndarray:
        """Whether each base position (N, 3) is outside the playable area."""

    @abstractmethod
    def extent(self) -> tuple[float, float, float, float]:
        """(xmin, xmax, ymin, ymax) of the playable area, for top-down views."""


def add_skybox_and_light(spec: mujoco.MjSpec) -> None:
    """A neutral sky and a directional light; shared by every terrain."""
    spec.add_texture(
        name="sky", type=mujoco.mjtTexture.mjTEXTURE_SKYBOX, builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT,
        rgb1=[0.55, 0.7, 0.9], rgb2=[0.1, 0.15, 0.25], width=256, height=256,
    )
    spec.worldbody.add_light(
        name="sun", pos=[0, 0, 30], dir=[0.2, 0.3, -1], type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL,
        diffuse=[0.8, 0.8, 0.8], specular=[0.2, 0.2, 0.2], castshadow=True,
    )
    spec.visual.headlight.ambient = [0.35, 0.35, 0.35]
    spec.visual.headlight.diffuse = [0.4, 0.4, 0.4]
