"""Scoring zones of the course as data (spec §5), derived from the built course's geometry.

A zone is entered when the base position (or, for platforms, any body point) is inside its
footprint and inside its height band. Inside means strictly inside (a point on the line is out),
the one convention of every scorer. Heights come from the arena, so zones follow difficulty.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from starter_kit.validation import Frozen


class Zone(Frozen):
    name: str
    section: int
    shape: Literal["circle", "rect"]
    x: tuple[float, float]  # circle: (centre, radius); rect: (x0, x1)
    y: tuple[float, float]  # circle: (centre, unused 0); rect: (y0, y1)
    z_min: float = -np.inf  # base height band (absolute z)
    z_max: float = np.inf
    body: bool = False  # any body point counts (platforms: "any part of the body enters")
    celebrate: bool = False  # a celebration platform

    def contains(self, xy: np.ndarray) -> np.ndarray:
        """Footprint test for points (..., 2)."""
        if self.shape == "circle":
            return np.hypot(xy[..., 0] - self.x[0], xy[..., 1] - self.y[0]) < self.x[1]
        return (xy[..., 0] > self.x[0]) & (xy[..., 0] < self.x[1]) & (xy[..., 1] > self.y[0]) & (xy[..., 1] < self.y[1])

    def entered(self, base: np.ndarray, body_xy: np.ndarray, band: tuple | None = None) -> np.ndarray:
        """(N,) for base positions (N, 3) and body points (N, K, 2); band: per-world (z_min, z_max)
        arrays instead of the zone's own (worlds on other terrain levels)."""
        z_min, z_max = band if band is not None else (self.z_min, self.z_max)
        band = (base[:, 2] >= z_min) & (base[:, 2] <= z_max)
        if self.body:
            return self.contains(body_xy).any(axis=1) & band
        return self.contains(base[:, :2]) & band


def circle(name, section, x, y, r, **kw) -> Zone:
    return Zone(name=name, section=section, shape="circle", x=(x, r), y=(y, 0.0), **kw)


def rect(name, section, x0, x1, y0, y1, **kw) -> Zone:
    return Zone(name=name, section=section, shape="rect", x=(x0, x1), y=(y0, y1), **kw)


def course_zones(arena) -> tuple[Zone, ...]:
    """Every scoring zone of the sections the arena was built with."""
    g, sections = arena.g, set(arena.cfg.sections)
    w = g.half_width
    zones: list[Zone] = []
    if 1 in sections:
        zones += [circle(f"smiley_{i + 1}", 1, x, 0.0, 1.0) for i, x in enumerate((-3.0, 0.0, 3.0))]
        zones += [circle(f"packet_{i + 1}", 1, x, 4.35, 0.5) for i, x in enumerate((-3.0, 0.0, 3.0))]
        zones.append(rect("platform_2026", 1, -w, w, g.platform_2026[0], g.platform_2026[1], body=True,
                          celebrate=True))
    if 2 in sections and not arena.cfg.stairs_only:
        base = g.platform_2026[2]
        left_top = arena.lift(base + g.steps * g.left_rise)
        right_top = arena.lift(base + g.steps * g.right_rise)
        deck_mid = float(arena.bridge_deck_z((g.bridge_y[0] + g.bridge_y[1]) / 2,
                                             arena.lift(g.bridge_end_z)))
        zones += [
            rect("stairs", 2, -w, w, *g.stairs_y),
            rect("left_stairs", 2, *g.left_x, *g.stairs_y),
            rect("right_stairs", 2, *g.right_x, *g.stairs_y),
            rect("bridge", 2, *g.bridge_x, g.left_landing_y[1], g.far_left_landing_y[0], z_min=deck_mid + 0.05),
            rect("far_left_landing", 2, *g.left_x, g.bridge_y[1], g.far_left_landing_y[1], z_min=left_top - 0.1),
            rect("riverbed", 2, -w, w, g.riverbed_y[0] + 0.12, g.riverbed_y[1] - 0.12, z_max=right_top + 0.1),
            rect("far_right_landing", 2, *g.right_x, *g.far_right_landing_y, z_min=right_top - 0.1),
        ]
        for k, (x, y, z) in enumerate(g.stones):
            top = arena.lift(z) - (1 - arena.scale) * g.stone_radius + g.stone_radius
            zones.append(circle(f"stone_{k + 1}", 2, x, y, 0.4, z_min=top + 0.1))
        for k, (x, y) in enumerate(g.under_bridge_packets):
            deck = float(arena.bridge_deck_z(y, arena.lift(g.bridge_end_z)))
            zones.append(circle(f"under_bridge_{k + 1}", 2, x, y, 0.6, z_max=deck - 0.3))
    if 2 in sections and arena.cfg.stairs_only:
        zones += [rect("stairs", 2, -w, w, *g.stairs_y)]
    if sections & {2, 3}:
        zones.append(rect("platform_bingwu", 2, -g.bingwu_wall_x, g.bingwu_wall_x, g.platform_bingwu[0],
                          g.platform_bingwu[1], body=True, celebrate=True))
    if 3 in sections:
        zones += [
            rect("ball_zone", 3, -w, w, *g.ball_zone_y),
            rect("random_terrain", 3, -w, w, g.rough.y0, g.rough.y1),
            rect("platform_zhongguojie", 3, -g.zhongguojie_wall_x, g.zhongguojie_wall_x,
                 g.platform_zhongguojie[0], g.platform_zhongguojie[1], body=True, celebrate=True),
        ]
    return tuple(zones)
