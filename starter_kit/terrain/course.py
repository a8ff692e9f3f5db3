"""The stage-2 obstacle course (spec §5), built in code with MjSpec from `CourseGeometry`.

Collision groups: 0 ground (everything a dog stands on but the bridge), 2 the bridge deck, 4 the
rolling balls, 5 rails. Surface queries use a two-layer height map ray-cast from the compiled
model (ground, bridge), so a dog in the riverbed under the bridge sees the riverbed.
"""

from __future__ import annotations

import mujoco
import numpy as np

from starter_kit.terrain.balls import RollingBalls
from starter_kit.terrain.base import TERRAIN_CONAFFINITY, TERRAIN_CONTYPE, Arena, add_skybox_and_light
from starter_kit.terrain.course_geometry import CourseGeometry, HeightFieldSpec
from starter_kit.terrain.heightfields import GENERATORS

GROUND, BRIDGE, BALLS, RAILS = 0, 2, 4, 5
_BOX, _SPHERE, _CYL, _HFIELD = (mujoco.mjtGeom.mjGEOM_BOX, mujoco.mjtGeom.mjGEOM_SPHERE,
                               mujoco.mjtGeom.mjGEOM_CYLINDER, mujoco.mjtGeom.mjGEOM_HFIELD)
MAP_CELL = 0.02  # height-map resolution, m
MAP_X = (-5.6, 5.6)
MAP_Y = (-4.2, 35.0)
PALETTE = {
    "platform": [0.55, 0.57, 0.6, 1], "ramp": [0.6, 0.55, 0.45, 1], "field": [0.45, 0.55, 0.45, 1],
    "stairs": [0.62, 0.6, 0.55, 1], "wall": [0.7, 0.7, 0.72, 1], "wood": [0.55, 0.38, 0.2, 1],
    "rail": [0.3, 0.2, 0.1, 1], "stone": [0.5, 0.5, 0.52, 1], "water": [0.35, 0.5, 0.6, 1],
    "red": [0.85, 0.1, 0.08, 1], "gold": [0.95, 0.8, 0.2, 0.55], "ball": [0.2, 0.25, 0.7, 1],
    "finish": [0.75, 0.25, 0.2, 1],
}


class CourseGround(Arena):
    """The course (or the sections an env uses) with its height fields, balls and queries."""

    def __init__(self, env_cfg):
        self.cfg = env_cfg.terrain
        self.g: CourseGeometry = self.cfg.geometry
        self.scale = self.cfg.difficulty
        rng = np.random.default_rng(self.cfg.terrain_seed)
        self.fields = {name: self._field(name, spec, rng) for name, spec in self._field_specs().items()}
        self.ball_count = self.cfg.balls.count if (self.cfg.balls and 3 in self.cfg.sections) else 0
        self.balls = RollingBalls(self.cfg.balls, self.g, self.ball_count, self.scale) if self.ball_count else None
        self.layers: np.ndarray | None = None  # (2, ny, nx) after `after_compile`

    # ---------------------------------------------------------------- heights

    def lift(self, z: float) -> float:
        """A section-2 height above the "2026" level, scaled with the stair rise (difficulty)."""
        base = self.g.platform_2026[2]
        return base + self.scale * (z - base)

    def _field_specs(self) -> dict[str, HeightFieldSpec]:
        g = self.g
        return {"bumps": g.bumps, "waves": g.waves, "rough": g.rough}

    def _field(self, name: str, spec: HeightFieldSpec, rng: np.random.Generator) -> np.ndarray:
        width = 2 * self.g.half_width
        amplitude = 0.0 if (self.cfg.stairs_only and name == "waves") else spec.max_height * self.scale
        return GENERATORS[name](width, spec.y1 - spec.y0, amplitude, rng, spec.cell, spec.edge_ramp)

    # ---------------------------------------------------------------- building

    def build(self, spec: mujoco.MjSpec) -> None:
        add_skybox_and_light(spec)
        self._spec = spec
        g = self.g
        w = g.half_width
        sections = set(self.cfg.sections)
        if 1 in sections:
            self._box("back_wall", -w, w, g.back_wall[0], g.back_wall[1], g.back_wall[2], g.back_wall[2], "wall")
            self._box("start", -w, w, *g.start, 0.0, g.slab, "platform")
            self._hfield("bumps", g.bumps)
            self._box("strip1", -w, w, *g.strip1, 0.0, g.slab, "platform")
            self._ramp("ramp1", *g.ramp1)
            self._decor_section1()
        if sections & {1, 2}:
            y0, y1, z = g.platform_2026
            self._box("platform_2026", -w, w, y0, y1, z, z + g.slab, "finish" if sections == {1} else "platform")
        if 2 in sections:
            self._section2()
        if sections & {2, 3}:
            y0, y1, z = g.platform_bingwu
            self._box("platform_bingwu", -g.bingwu_wall_x, g.bingwu_wall_x, y0, y1, z, g.slab, "platform")
            for side in (-1, 1):
                x = side * g.bingwu_wall_x
                self._box(f"bingwu_wall_{side:+d}", x - 0.05, x + 0.05, y0, y1, z + g.bingwu_wall_height,
                          g.bingwu_wall_height, "wall")
        if 3 in sections:
            self._section3()

    def _geom(self, name: str, group: int = GROUND, friction: float | None = None, rgba=None, **kw) -> None:
        self._spec.worldbody.add_geom(
            name=name, group=group, contype=TERRAIN_CONTYPE, conaffinity=TERRAIN_CONAFFINITY,
            friction=[self.g.friction_box if friction is None else friction, 0.005, 0.0001],
            rgba=rgba if rgba is not None else [0.5, 0.5, 0.5, 1], **kw)

    def _visual(self, name: str, **kw) -> None:
        self._spec.worldbody.add_geom(name=name, contype=0, conaffinity=0, group=1, **kw)

    def _box(self, name, x0, x1, y0, y1, z_top, depth, colour, group=GROUND):
        """An axis-aligned box whose top is at z_top, reaching `depth` below it."""
        self._geom(name, group=group, type=_BOX, size=[(x1 - x0) / 2, (y1 - y0) / 2, depth / 2],
                   pos=[(x0 + x1) / 2, (y0 + y1) / 2, z_top - depth / 2], rgba=PALETTE[colour])

    def _slab(self, name, x0, x1, y0, y1, z0, z1, colour, thickness=0.2, group=GROUND, friction=None):
        """A plane slab rising from (y0, z0) to (y1, z1) across x0..x1 (ramps, riverbed slopes, planks)."""
        dy, dz = y1 - y0, z1 - z0
        length, angle = float(np.hypot(dy, dz)), float(np.arctan2(dz, dy))
        normal = np.array([0.0, -np.sin(angle), np.cos(angle)])
        centre = np.array([(x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2]) - normal * thickness / 2
        self._geom(name, group=group, friction=friction, type=_BOX,
                   size=[(x1 - x0) / 2, length / 2, thickness / 2], pos=centre.tolist(),
                   quat=[np.cos(angle / 2), np.sin(angle / 2), 0.0, 0.0], rgba=PALETTE[colour])

    def _ramp(self, name, y0, y1, z0, z1):
        w = self.g.half_width
        self._slab(name, -w, w, y0, y1, z0, z1, "ramp")

    def _hfield(self, name: str, spec: HeightFieldSpec) -> None:
        heights = self.fields[name]
        top = float(heights.max())
        rows, cols = heights.shape
        hf = self._spec.add_hfield(name=name, nrow=rows, ncol=cols,
                                   size=[self.g.half_width, (spec.y1 - spec.y0) / 2, max(top, 1e-4), 0.2])
        hf.userdata = (heights / top if top > 0 else heights).ravel().tolist()
        self._geom(name, type=_HFIELD, hfieldname=name, pos=[0.0, (spec.y0 + spec.y1) / 2, spec.base_z],
                   friction=self.g.friction_hfield, rgba=PALETTE["field"])

    # ---------------------------------------------------------------- sections

    def _decor_section1(self) -> None:
        for i, x in enumerate((-3.0, 0.0, 3.0)):
            self._visual(f"smiley_{i + 1}", type=_CYL, size=[1.0, 0.005, 0], pos=[x, 0.0, 0.29],
                         rgba=PALETTE["gold"])
            z = np.interp(4.35, self.g.ramp1[:2], self.g.ramp1[2:]) + 0.45
            self._visual(f"packet_{i + 1}", type=_BOX, size=[0.12, 0.08, 0.05], pos=[x, 4.35, z], rgba=PALETTE["red"])

    def _section2(self) -> None:
        g, w = self.g, self.g.half_width
        base = g.platform_2026[2]
        self._hfield("waves", g.waves)
        self._box("strip2", -w, w, *g.strip2, base, g.slab, "platform")
        tread = (g.stairs_y[1] - g.stairs_y[0]) / g.steps
        for side, (x0, x1), rise in (("left", g.left_x, g.left_rise), ("right", g.right_x, g.right_rise)):
            for i in range(1, g.steps + 1):
                up_y = g.stairs_y[0] + (i - 1) * tread
                down_y = g.down_stairs_y[0] + (i - 1) * tread
                self._box(f"{side}_step_{i}", x0, x1, up_y, up_y + tread, base + self.scale * i * rise,
                          self.scale * i * rise + 0.05, "stairs")
                top = base + self.scale * (g.steps + 1 - i) * rise
                self._box(f"{side}_down_step_{i}", x0, x1, down_y, down_y + tread, top, top - base + 0.05, "stairs")
        left_top, right_top = self.lift(base + g.steps * g.left_rise), self.lift(base + g.steps * g.right_rise)
        for name, (y0, y1), (x0, x1), top in (
                ("left_landing", g.left_landing_y, g.left_x, left_top),
                ("right_landing", g.right_landing_y, g.right_x, right_top),
                ("far_left_landing", g.far_left_landing_y, g.left_x, left_top),
                ("far_right_landing", g.far_right_landing_y, g.right_x, right_top)):
            self._box(name, x0, x1, y0, y1, top, top - base + 0.05, "platform")
        for k, y in enumerate((g.near_post_y, g.far_post_y)):
            for j, x in enumerate(g.post_x):
                self._geom(f"post_{k}_{j}", type=_CYL, size=[g.post_radius, g.post_height / 2, 0],
                           pos=[x, y, left_top + g.post_height / 2], rgba=PALETTE["red"])
        if self.cfg.stairs_only:  # platforms at the landing heights instead of bridge and riverbed
            self._box("left_deck", *g.left_x, g.left_landing_y[1], g.far_left_landing_y[0], left_top,
                      left_top - base + 0.05, "platform")
            self._box("right_deck", *g.right_x, g.right_landing_y[1], g.far_right_landing_y[0], right_top,
                      right_top - base + 0.05, "platform")
            return
        self._riverbed(right_top)
        self._bridge(left_top)

    def _riverbed_profile(self, top: float) -> list[tuple[float, float]]:
        """(y, z) corners of the V-valley, from its near edge to its far edge."""
        g = self.g
        y, z = g.riverbed_y[0], top
        drops = np.array([L * np.tan(np.deg2rad(a)) for a, L in zip(g.riverbed_slopes_deg, g.riverbed_slope_lengths)])
        drops *= (top - g.riverbed_bottom[2]) / drops.sum()
        pts = [(y, z)]
        for L, dz in zip(g.riverbed_slope_lengths, drops):
            y, z = y + L, z - dz
            pts.append((y, z))
        far = [(g.riverbed_y[1] - (py - g.riverbed_y[0]), pz) for py, pz in reversed(pts)]
        return pts + far

    def _riverbed(self, top: float) -> None:
        w, g = self.g.half_width, self.g
        pts = self._riverbed_profile(top)
        for k, ((ya, za), (yb, zb)) in enumerate(zip(pts[:-1], pts[1:])):
            colour = "water" if abs(za - g.riverbed_bottom[2]) < 1e-6 and abs(zb - za) < 1e-6 else "stone"
            self._slab(f"riverbed_{k}", -w, w, ya, yb, za, zb, colour, thickness=0.3)
        for k, (x, y, z) in enumerate(g.stones):
            cz = self.lift(z) - (1 - self.scale) * g.stone_radius
            self._geom(f"stone_{k + 1}", type=_SPHERE, size=[g.stone_radius, 0, 0], pos=[x, y, cz],
                       rgba=PALETTE["stone"])
            self._visual(f"stone_packet_{k + 1}", type=_BOX, size=[0.1, 0.07, 0.04],
                         pos=[x, y, cz + g.stone_radius + 0.35], rgba=PALETTE["red"])
        for k, (x, y) in enumerate(g.under_bridge_packets):
            self._visual(f"under_bridge_packet_{k + 1}", type=_BOX, size=[0.1, 0.07, 0.04],
                         pos=[x, y, g.riverbed_bottom[2] + 0.6], rgba=PALETTE["red"])

    def bridge_deck_z(self, y: np.ndarray, end_z: float) -> np.ndarray:
        g = self.g
        mid, half = (g.bridge_y[0] + g.bridge_y[1]) / 2, (g.bridge_y[1] - g.bridge_y[0]) / 2
        sag = self.scale * (g.bridge_end_z - g.bridge_mid_z)
        return end_z - sag * (1 - ((np.asarray(y) - mid) / half) ** 2)

    def _bridge(self, landing_top: float) -> None:
        g = self.g
        end_z = landing_top + self.scale * (g.bridge_end_z - (g.platform_2026[2] + g.steps * g.left_rise))
        pitch = (g.bridge_y[1] - g.bridge_y[0]) / g.bridge_planks
        x0, x1 = g.bridge_x
        for i in range(g.bridge_planks):
            ya = g.bridge_y[0] + i * pitch + (pitch - g.plank_length) / 2
            yb = ya + g.plank_length
            za, zb = self.bridge_deck_z(ya, end_z), self.bridge_deck_z(yb, end_z)
            self._slab(f"plank_{i + 1}", x0, x1, ya, yb, float(za), float(zb), "wood",
                       thickness=g.plank_thickness, group=BRIDGE)
            rail_h = g.rail_top_at_ends - g.bridge_end_z
            for side, xr in (("l", x0), ("r", x1 - g.rail_thickness)):
                self._slab(f"rail_{side}_{i + 1}", xr, xr + g.rail_thickness, ya - (pitch - g.plank_length) / 2,
                           yb + (pitch - g.plank_length) / 2, float(za) + rail_h, float(zb) + rail_h, "rail",
                           thickness=rail_h + g.plank_thickness, group=RAILS)

    def _section3(self) -> None:
        g, w = self.g, self.g.half_width
        y0, y1 = g.ball_zone_y
        base = g.platform_bingwu[2]
        self._box("ball_zone", -w, w, y0, y1, base, g.slab, "platform")
        for side in (-1, 1):
            x = side * (g.ball_wall_x + 0.04)
            self._box(f"ball_wall_{side:+d}", x - 0.04, x + 0.04, y0, g.ball_wall_y1,
                      base + 0.2 + g.ball_wall_height, g.ball_wall_height + 0.4, "wall")
        self._ramp("ramp3", *g.ramp3)
        self._hfield("rough", g.rough)
        fy0, fy1, fz = g.platform_zhongguojie
        self._box("platform_zhongguojie", -w, w, fy0, fy1, fz, g.slab, "finish")
        for side in (-1, 1):
            x = side * (g.zhongguojie_wall_x + 0.05)
            self._box(f"zhongguojie_wall_{side:+d}", x - 0.05, x + 0.05, fy0, fy1, fz + g.zhongguojie_wall_height,
                      g.zhongguojie_wall_height, "wall")
        for k, (x, y) in enumerate(g.domes):
            self._geom(f"dome_{k + 1}", type=_SPHERE, size=[g.dome_radius, 0, 0],
                       pos=[x, y, fz + g.dome_proud - g.dome_radius], rgba=PALETTE["gold"][:3] + [1])
        ey0, ey1, eh = g.end_wall
        self._box("end_wall", -w, w, ey0, ey1, fz + eh, eh, "wall")
        if self.ball_count:
            self._balls()

    def _balls(self) -> None:
        b = self.cfg.balls
        for k in range(self.ball_count):
            body = self._spec.worldbody.add_body(name=f"ball_{k}", pos=[0.0, b.lanes_y[k % len(b.lanes_y)], 5.0])
            body.add_freejoint(name=f"ball_{k}_joint")
            body.add_geom(name=f"ball_{k}", type=_SPHERE, size=[b.radius, 0, 0], density=b.density, group=BALLS,
                          contype=1, conaffinity=1, friction=[0.8, 0.005, 0.0001], rgba=PALETTE["ball"])
            sensor = self._spec.add_sensor(name=f"ball_{k}_touch", type=mujoco.mjtSensor.mjSENS_CONTACT,
                                           objtype=mujoco.mjtObj.mjOBJ_XBODY, objname="base",
                                           reftype=mujoco.mjtObj.mjOBJ_BODY, refname=f"ball_{k}")
            sensor.intprm[:3] = [1, 1, 1]  # data "found", reduce "mindist", one slot

    def event_terms(self) -> list:
        return [self.balls] if self.balls is not None else []

    # ---------------------------------------------------------------- queries

    def after_compile(self, model: mujoco.MjModel) -> None:
        """Ray-cast the ground and bridge layers of the height map from the compiled model."""
        import mujoco.batch as mjb

        if self.balls is not None:
            self.balls.bind(model)

        xs = np.arange(MAP_X[0], MAP_X[1] + 1e-9, MAP_CELL)
        ys = np.arange(MAP_Y[0], MAP_Y[1] + 1e-9, MAP_CELL)
        gx, gy = np.meshgrid(xs, ys)
        top = 20.0
        pnt = np.stack([gx.ravel(), gy.ravel(), np.full(gx.size, top)], axis=1)[None]
        batch = mjb.Batch(model, 1, 0)
        layers = []
        for group in (GROUND, BRIDGE):
            mask = np.zeros(6, np.uint8)
            mask[group] = 1
            dist, _ = batch.ray(pnt, np.array([0.0, 0.0, -1.0]), geomgroup=mask)
            z = np.where(dist[0] >= 0, top - dist[0], -np.inf).reshape(gy.shape)
            if group == BRIDGE:  # bridge the 8 mm gaps between planks: a foot does not fall through them
                z = np.max([np.roll(z, s, axis=0) for s in range(-2, 3)], axis=0)
            layers.append(z)
        self.layers = np.stack(layers).astype(np.float32)
        self._map_origin = np.array([MAP_X[0], MAP_Y[0]])

    def _cells(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        ij = np.rint((xy - self._map_origin) / MAP_CELL).astype(int)
        ny, nx = self.layers.shape[1:]
        return np.clip(ij[:, 1], 0, ny - 1), np.clip(ij[:, 0], 0, nx - 1)

    def layer_heights(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        r, c = self._cells(xy)
        return self.layers[0][r, c].astype(float), self.layers[1][r, c].astype(float)

    def surface_height(self, xy: np.ndarray, z: np.ndarray | None = None, worlds=None) -> np.ndarray:
        """The surface under each point: the bridge deck if the point is above it, else the ground."""
        ground, deck = self.layer_heights(xy)
        if z is None:
            return np.maximum(ground, deck)
        on_deck = np.isfinite(deck) & (np.asarray(z) >= deck - 0.05)
        return np.where(on_deck, deck, ground)

    def out_of_bounds(self, pos: np.ndarray, worlds=None) -> np.ndarray:
        """Beyond the side limit (the walls, where "丙午大吉" is wider), off the course, or fallen below it."""
        g = self.g
        surface = self.surface_height(pos[:, :2], pos[:, 2])
        wide = (pos[:, 1] >= g.platform_bingwu[0]) & (pos[:, 1] <= g.platform_bingwu[1])
        limit = np.where(wide, g.bingwu_wall_x, g.side_limit)
        return (np.abs(pos[:, 0]) > limit) | ~np.isfinite(surface) | (pos[:, 2] < surface - 0.3)

    def extent(self) -> tuple[float, float, float, float]:
        ys = [self.g.section_y[s] for s in self.cfg.sections]
        return (-self.g.half_width - 0.5, self.g.half_width + 0.5, min(y[0] for y in ys) - 0.5,
                max(y[1] for y in ys) + 0.5)

