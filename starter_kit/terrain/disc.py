"""Stage 1 ground: a flat disc with the inner fence and the lantern at the centre."""

from __future__ import annotations

import mujoco
import numpy as np

from starter_kit.terrain.base import TERRAIN_CONAFFINITY, TERRAIN_CONTYPE, Arena, add_skybox_and_light


class DiscGround(Arena):
    """Flat ground of radius cfg.radius, top at z = 0.

    Collision uses an infinite plane (MuJoCo's cheapest contact); the disc edge is enforced by
    out_of_bounds, which ends the episode the moment the base leaves it.
    """

    def __init__(self, env_cfg):
        self.cfg = env_cfg.terrain
        self.fence_radius = env_cfg.task.inner_fence_radius
        self.centre_radius = env_cfg.task.centre_radius

    def build(self, spec: mujoco.MjSpec) -> None:
        add_skybox_and_light(spec)
        spec.add_texture(
            name="grid", type=mujoco.mjtTexture.mjTEXTURE_2D, builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
            rgb1=[0.32, 0.36, 0.32], rgb2=[0.26, 0.3, 0.26], width=512, height=512,
        )
        grid = spec.add_material(name="ground", texrepeat=[25, 25], reflectance=0.05)
        grid.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "grid"
        r = self.cfg.radius
        spec.worldbody.add_geom(
            name="ground", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[r + 2, r + 2, 0.1],
            contype=TERRAIN_CONTYPE, conaffinity=TERRAIN_CONAFFINITY,
            friction=[self.cfg.friction, 0.005, 0.0001], rgba=[0, 0, 0, 0], group=3,
        )
        visual = dict(contype=0, conaffinity=0, group=1)
        spec.worldbody.add_geom(
            name="disc", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[r, 0.005, 0], pos=[0, 0, -0.004],
            material="ground", **visual,
        )
        spec.worldbody.add_geom(  # the drop beyond the edge, so the disc reads as a disc
            name="void", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[r + 2, 0.005, 0], pos=[0, 0, -0.08],
            rgba=[0.1, 0.1, 0.12, 1], **visual,
        )
        for name, radius, rgba in (
            ("inner_fence", self.fence_radius, [0.9, 0.8, 0.2, 1]),
            ("centre_mark", self.centre_radius, [0.9, 0.2, 0.15, 1]),
        ):
            spec.worldbody.add_geom(
                name=name, type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[radius, 0.002, 0], pos=[0, 0, 0.0],
                rgba=rgba, **visual,
            )
        spec.worldbody.add_geom(  # the lantern above the target
            name="lantern", type=mujoco.mjtGeom.mjGEOM_ELLIPSOID, size=[0.18, 0.18, 0.24], pos=[0, 0, 1.6],
            rgba=[0.85, 0.1, 0.08, 1], **visual,
        )

    def surface_height(self, xy: np.ndarray, z: np.ndarray | None = None, worlds=None) -> np.ndarray:
        return np.zeros(xy.shape[0])

    def out_of_bounds(self, pos: np.ndarray, worlds=None) -> np.ndarray:
        return ~(np.hypot(pos[:, 0], pos[:, 1]) < self.cfg.radius)  # inside is strictly inside (scoring convention)

    def extent(self) -> tuple[float, float, float, float]:
        r = self.cfg.radius
        return (-r, r, -r, r)
