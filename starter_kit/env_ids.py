"""The registered env ids: each is one EnvConfig over the same env core (spec §4, §5).

Routes are *(ours)*: one sensible line through each section's bonus zones, straight up and down
each flight of stairs (the two flights differ in height where they meet); competitors change
them through config (`task.waypoints`).
"""

from __future__ import annotations

from starter_kit.config import (
    CentreTask, CourseArena, EnvConfig, ObservationConfig, RouteTask, SpawnArea, TerminationConfig, Waypoint,
)
from starter_kit.registry import register

W = Waypoint
SECTION1_ROUTE = (
    W(name="smiley_1", x=-3.0, y=0.0, radius=0.8), W(name="smiley_2", x=0.0, y=0.0, radius=0.8),
    W(name="smiley_3", x=3.0, y=0.0, radius=0.8), W(name="packet_3", x=3.0, y=4.35, radius=0.4),
    W(name="packet_2", x=0.0, y=4.35, radius=0.4), W(name="packet_1", x=-3.0, y=4.35, radius=0.4),
    W(name="finish_2026", x=0.0, y=7.83, radius=0.5),
)
SECTION2_ROUTE = (  # the bridge route
    W(name="waves", x=-3.0, y=10.3), W(name="left_stairs", x=-3.0, y=12.2), W(name="left_landing", x=-3.0, y=14.9),
    W(name="bridge_middle", x=-3.0, y=17.82), W(name="far_left_landing", x=-3.0, y=20.9),
    W(name="stairs_bottom", x=-3.0, y=23.7), W(name="finish_bingwu", x=0.0, y=24.33),
)
STAIRS_ROUTE = (
    W(name="left_stairs", x=-3.0, y=12.2), W(name="left_landing", x=-3.0, y=14.9), W(name="deck", x=-3.0, y=18.0),
    W(name="far_left_landing", x=-3.0, y=21.0), W(name="stairs_bottom", x=-3.0, y=23.7),
    W(name="finish_bingwu", x=0.0, y=24.33),
)
SECTION3_ROUTE = (
    W(name="ball_zone", x=0.0, y=26.33), W(name="ramp_top", x=0.0, y=27.95), W(name="rough_middle", x=0.0, y=29.3),
    W(name="finish_zhongguojie", x=1.5, y=32.5),
)
START = SpawnArea(x=(-4.5, 4.5), y=(-3.2, -1.8))
ON_2026 = SpawnArea(x=(-4.5, 4.5), y=(7.1, 8.6))
ON_BINGWU = SpawnArea(x=(-4.5, 4.5), y=(23.6, 25.0))
COURSE_OBS = ObservationConfig(height_scan=True)


def _course(env_id: str, sections, spawn, route, seconds: float = 40.0, **arena) -> EnvConfig:
    return EnvConfig(
        env_id=env_id, observation=COURSE_OBS, terrain=CourseArena(sections=sections, **arena),
        task=RouteTask(sections=sections, spawn=spawn, waypoints=route),
        termination=TerminationConfig(episode_seconds=seconds),
    )


register("vbot_navigation_section001", lambda: EnvConfig(env_id="vbot_navigation_section001", task=CentreTask()))
register("vbot_navigation_section01", lambda: _course("vbot_navigation_section01", (1,), START, SECTION1_ROUTE))
register("vbot_navigation_section02", lambda: _course("vbot_navigation_section02", (2,), ON_2026, SECTION2_ROUTE))
register("vbot_navigation_section03", lambda: _course("vbot_navigation_section03", (3,), ON_BINGWU, SECTION3_ROUTE))
register("vbot_navigation_stairs",
         lambda: _course("vbot_navigation_stairs", (2,), ON_2026, STAIRS_ROUTE, stairs_only=True))
register("vbot_navigation_long_course", lambda: _course(
    "vbot_navigation_long_course", (1, 2, 3), START, SECTION1_ROUTE + SECTION2_ROUTE + SECTION3_ROUTE, seconds=120.0))
