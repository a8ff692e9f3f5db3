"""The 30 m obstacle course in numbers (spec §5), as one frozen config.

World frame: x across (−5 … 5), y along the course, z up; heights are top surfaces.
Values the spec does not give are marked *(ours)*. `difficulty` in the arena config scales the
height-field amplitudes, the stair rises (and with them every height of section 2 above the
"2026" level, so the course stays connected) and the ball speeds.
"""

from __future__ import annotations

from pydantic import Field

from starter_kit.validation import Frozen


class HeightFieldSpec(Frozen):
    y0: float
    y1: float
    base_z: float  # height of the field's zero level
    max_height: float  # highest bump above base_z at difficulty 1
    cell: float = Field(0.05, gt=0, description="grid spacing, m *(ours)*")
    edge_ramp: float = Field(0.75, ge=0, description="length over which the field eases into its neighbours, m *(ours)*")


class CourseGeometry(Frozen):
    half_width: float = 5.0  # the course spans x ∈ [−5, 5] unless noted
    side_limit: float = 5.0  # |x| beyond this is out of bounds outside walled parts *(ours)*
    slab: float = 0.3  # thickness of platform boxes below their top *(ours)*

    # section 1
    back_wall: tuple[float, float, float] = (-4.0, -3.5, 2.45)  # y0, y1, height
    start: tuple[float, float] = (-3.5, -1.5)
    bumps: HeightFieldSpec = HeightFieldSpec(y0=-1.5, y1=1.5, base_z=0.0, max_height=0.277)
    strip1: tuple[float, float] = (1.5, 2.0)
    ramp1: tuple[float, float, float, float] = (2.0, 6.83, 0.0, 1.294)  # y0, y1, z0, z1 (15°)
    platform_2026: tuple[float, float, float] = (6.83, 8.83, 1.294)

    # section 2
    waves: HeightFieldSpec = HeightFieldSpec(y0=8.83, y1=11.83, base_z=1.294, max_height=0.10)
    strip2: tuple[float, float] = (11.83, 12.33)
    stairs_y: tuple[float, float] = (12.33, 14.33)
    steps: int = 10
    left_x: tuple[float, float] = (-5.0, -1.0)
    right_x: tuple[float, float] = (-1.0, 5.0)
    left_rise: float = 0.15
    right_rise: float = 0.10
    left_landing_y: tuple[float, float] = (14.33, 15.33)
    right_landing_y: tuple[float, float] = (14.33, 14.58)
    post_radius: float = 0.4
    post_x: tuple[float, float] = (-1.4, -4.6)
    post_height: float = 1.0  # *(ours)*
    near_post_y: float = 14.83  # *(ours)*: the middle of the left landing
    far_post_y: float = 20.73
    bridge_x: tuple[float, float] = (-4.32, -1.68)
    bridge_y: tuple[float, float] = (15.20, 20.44)
    bridge_planks: int = 23
    plank_length: float = 0.22
    plank_thickness: float = 0.05  # *(ours)*
    bridge_end_z: float = 2.80
    bridge_mid_z: float = 2.595
    rail_thickness: float = 0.06
    rail_top_at_ends: float = 3.15
    riverbed_y: tuple[float, float] = (14.58, 21.08)
    riverbed_bottom: tuple[float, float, float] = (17.54, 18.12, 1.294)  # y0, y1, z
    # slope segments from the top down (degrees at difficulty 1, horizontal lengths): the spec gives
    # the angles; lengths are *(ours)*, chosen so the four slopes drop 1.0 m over 2.96 m.
    riverbed_slopes_deg: tuple[float, ...] = (23.0, 18.0, 11.0, 4.5)
    riverbed_slope_lengths: tuple[float, ...] = (1.7306, 0.4647, 0.4647, 0.30)
    stones: tuple[tuple[float, float, float], ...] = (
        (0.36, 15.84, 1.20), (3.50, 15.84, 1.20), (2.00, 17.83, 0.80), (0.36, 19.72, 1.20), (3.50, 19.72, 1.20))
    stone_radius: float = 0.75
    under_bridge_packets: tuple[tuple[float, float], ...] = ((-3.0, 16.6), (-3.0, 19.0))  # *(ours)*
    far_left_landing_y: tuple[float, float] = (20.33, 21.33)
    far_right_landing_y: tuple[float, float] = (21.08, 21.33)  # *(ours)*: the spec's 20.33 would cut a step into the slope
    down_stairs_y: tuple[float, float] = (21.33, 23.33)
    platform_bingwu: tuple[float, float, float] = (23.33, 25.33, 1.294)
    bingwu_wall_x: float = 5.25
    bingwu_wall_height: float = 1.2

    # section 3
    ball_zone_y: tuple[float, float] = (25.33, 27.33)
    ball_wall_x: float = 4.96
    ball_wall_y1: float = 30.36
    ball_wall_height: float = 1.0  # *(ours)*
    ramp3: tuple[float, float, float, float] = (27.33, 27.83, 1.294, 1.494)  # 21.8°
    rough: HeightFieldSpec = HeightFieldSpec(y0=27.83, y1=30.83, base_z=1.343, max_height=0.149, edge_ramp=0.0)
    platform_zhongguojie: tuple[float, float, float] = (30.83, 33.83, 1.494)
    zhongguojie_wall_x: float = 4.52
    zhongguojie_wall_height: float = 1.0  # *(ours)*
    domes: tuple[tuple[float, float], ...] = ((-3.0, 31.23), (0.0, 31.23), (3.0, 31.23))
    dome_radius: float = 0.75
    dome_proud: float = 0.10
    end_wall: tuple[float, float, float] = (33.83, 34.83, 2.45)  # height *(ours)*

    # sections as y ranges, for spawning, bounds and scoring
    section_y: dict[int, tuple[float, float]] = {1: (-3.5, 8.83), 2: (6.83, 25.33), 3: (23.33, 33.83)}
    friction_box: float = 1.0
    friction_hfield: float = 0.8


# the course's parts in the order a dog meets them (element_at's names), for tables of where dogs fell
ELEMENTS = ("behind_start", "start", "bump_field", "strip_1", "ramp_1", "platform_2026", "waves",
            "strip_before_stairs", "left_stairs", "right_stairs", "left_landing", "right_landing", "bridge",
            "riverbed", "far_left_landing", "far_right_landing", "left_down_stairs", "right_down_stairs",
            "platform_bingwu", "ball_zone", "ramp_3", "random_terrain", "platform_zhongguojie", "end", "off_side")


def element_at(g: CourseGeometry, x: float, y: float, z: float) -> str:
    """The course part under a base position (one of ELEMENTS): by y along the course, by x where the left
    and right routes part, and on the bridge's footprint by height at the official difficulty (on the
    deck, or below it in the riverbed)."""
    if abs(x) > g.half_width:
        return "off_side"
    left = x < g.left_x[1]
    if name := _band(y, ((g.start[0], "behind_start"), (g.start[1], "start"), (g.bumps.y1, "bump_field"),
                         (g.strip1[1], "strip_1"), (g.ramp1[1], "ramp_1"), (g.platform_2026[1], "platform_2026"),
                         (g.waves.y1, "waves"), (g.strip2[1], "strip_before_stairs"))):
        return name
    if y < g.stairs_y[1]:
        return "left_stairs" if left else "right_stairs"
    if y < g.down_stairs_y[0]:
        return _between_the_stairs(g, x, y, z, left)
    if y < g.down_stairs_y[1]:
        return "left_down_stairs" if left else "right_down_stairs"
    return _band(y, ((g.platform_bingwu[1], "platform_bingwu"), (g.ball_zone_y[1], "ball_zone"),
                     (g.ramp3[1], "ramp_3"), (g.rough.y1, "random_terrain"),
                     (g.platform_zhongguojie[1], "platform_zhongguojie"))) or "end"


def _band(y: float, bands: tuple[tuple[float, str], ...]) -> str | None:
    """The name of the first band (its end along y, its name) that y lies before; None past them all."""
    return next((name for y1, name in bands if y < y1), None)


def _between_the_stairs(g: CourseGeometry, x: float, y: float, z: float, left: bool) -> str:
    if g.bridge_x[0] <= x <= g.bridge_x[1] and g.bridge_y[0] <= y <= g.bridge_y[1]:
        # the deck sags from its ends to mid-span; the riverbed under it lies ≥ 0.7 m lower everywhere
        mid = (g.bridge_y[0] + g.bridge_y[1]) / 2
        sag = 1.0 - ((y - mid) / ((g.bridge_y[1] - g.bridge_y[0]) / 2)) ** 2
        if z > g.bridge_end_z - sag * (g.bridge_end_z - g.bridge_mid_z) - 0.3:
            return "bridge"
    if left and y < g.left_landing_y[1]:
        return "left_landing"
    if left and y >= g.far_left_landing_y[0]:
        return "far_left_landing"
    if not left and y < g.right_landing_y[1]:
        return "right_landing"
    if not left and y >= g.far_right_landing_y[0]:
        return "far_right_landing"
    return "riverbed"
