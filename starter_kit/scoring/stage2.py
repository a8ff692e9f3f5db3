"""Stage 2 (the obstacle course, sections 1–3, 105 points) as pure functions over event logs.

An event log is a sequence of Events or (t, kind) pairs: zone entries named as in
`scoring/zones.py`, `celebrate_<platform>`, `ball_touch`, `fell`, `out_of_bounds`; the envs' route
bookkeeping (`route_done`, `waypoint`, ...) is ignored and any other kind refused. Entering a zone
twice scores once. A fall or out-of-bounds at any moment voids the section the dog is in: in a
single-section env that section, until the episode ends; in one long-course episode a section ends
when the dog arrives on its end platform, what happens after belongs to the next section *(ours)*,
and on the last platform to the last section. Section 2 scores every listed item ("left stairs →
bridge, or right stairs → riverbed" is one item) and is capped at 60 *(ours, spec §5)*.
"""

from __future__ import annotations

from typing import Iterable

from starter_kit.scoring.events import VOIDING, as_events, first_times
from starter_kit.validation import Frozen

END_PLATFORM = {1: "platform_2026", 2: "platform_bingwu", 3: "platform_zhongguojie"}
SECTION_MAX = {1: 20, 2: 60, 3: 25}
SECTION2_CAP = 60


class SectionScore(Frozen):
    section: int
    points: int  # after voiding and the cap
    items: dict[str, int]  # what was earned, before voiding
    voided: bool
    void_reason: str | None
    time: float | None  # section time, s (start to arrival on the end platform); None if not arrived
    finished: bool


class CourseScore(Frozen):
    sections: tuple[SectionScore, ...]
    total: int
    time: float | None  # total stage-2 time when every scored section was finished
    clean_full_run: bool  # the whole course to 中国结 without a fall or out of bounds anywhere in the episode

    @property
    def ranking_key(self) -> tuple:
        """Sort ascending: more points first; within a score, a clean full run first; then less time."""
        return (-self.total, not self.clean_full_run, self.time if self.time is not None else float("inf"))


def _after(first: dict[str, float], a: str, b: str) -> bool:
    """b happened, and at or after a."""
    return a in first and b in first and first[b] >= first[a]


def section_items(section: int, first: dict[str, float]) -> dict[str, int]:
    """Points earned in one section from first-entry times (before voiding and capping)."""
    has = lambda k: k in first  # noqa: E731
    items: dict[str, int] = {}
    if section == 1:
        for k in range(1, 4):
            items[f"smiley_{k}"] = 4 * has(f"smiley_{k}")
        for k in range(1, 4):
            items[f"packet_{k}"] = 2 * has(f"packet_{k}")
        items["celebrate_2026"] = 2 * has("celebrate_platform_2026")
    elif section == 2:
        items["waves_to_stairs"] = 10 * has("stairs")
        # one item with two routes: doing both still earns it once
        items["stairs_to_route"] = 5 * (_after(first, "left_stairs", "bridge")
                                        or _after(first, "right_stairs", "riverbed"))
        items["bridge_crossed"] = 10 * _after(first, "bridge", "far_left_landing")
        items["riverbed_crossed"] = 5 * _after(first, "riverbed", "far_right_landing")
        for k in range(1, 6):
            items[f"stone_{k}"] = 3 * has(f"stone_{k}")
        for k in range(1, 3):
            items[f"under_bridge_{k}"] = 5 * has(f"under_bridge_{k}")
        items["descend_bingwu"] = 5 * has("platform_bingwu")
        items["celebrate_bingwu"] = 5 * has("celebrate_platform_bingwu")
    elif section == 3:
        passed = has("random_terrain")
        touched = "ball_touch" in first and (not passed or first["ball_touch"] <= first["random_terrain"])
        items["ball_zone_passed"] = (15 if touched else 10) * passed
        items["to_zhongguojie"] = 5 * has("platform_zhongguojie")
        items["celebrate_zhongguojie"] = 5 * has("celebrate_platform_zhongguojie")
    else:
        raise ValueError(f"unknown course section {section}; known: 1, 2, 3")
    return items


def score_course(events: Iterable, sections: Iterable[int] = (1, 2, 3)) -> CourseScore:
    """Score a section env's run (one section) or a long-course run (consecutive sections).

    Section k runs from its start (0, or the arrival on section k−1's end platform) to the arrival
    on its own end platform, the last section to the episode's end; a fall or out-of-bounds in that
    span voids it. Zone events count for the section their zone belongs to.
    """
    sections = tuple(sorted(sections))
    if not sections or any(b != a + 1 for a, b in zip(sections, sections[1:])) or not set(sections) <= {1, 2, 3}:
        raise ValueError(f"sections must be consecutive course sections (1, 2, 3), got {sections}")
    events = as_events(events, SCORED, LOGGED)
    first = first_times(events)
    starts, arrivals = [], []
    start: float | None = 0.0
    for s in sections:  # a section whose predecessor never finished is never reached (start None)
        arrive = None if start is None else first.get(END_PLATFORM[s])
        starts.append(start)
        arrivals.append(arrive)
        start = arrive
    voids: list[dict[str, float]] = [{} for _ in sections]
    for e in events:
        if e.kind in VOIDING:
            i = next((i for i, a in enumerate(arrivals) if a is None or e.t <= a), len(sections) - 1)
            voids[i].setdefault(e.kind, e.t)
    scores: list[SectionScore] = []
    for s, start, arrive, void in zip(sections, starts, arrivals, voids):
        if start is None:
            scores.append(SectionScore(section=s, points=0, items={}, voided=False, void_reason=None, time=None,
                                       finished=False))
            continue
        items = section_items(s, first_times(e for e in events if _belongs(e.kind, s)))
        reason = min(void, key=void.get) if void else None
        points = min(sum(items.values()), SECTION2_CAP) if s == 2 else sum(items.values())
        scores.append(SectionScore(section=s, points=0 if reason else points, items=items, voided=reason is not None,
                                   void_reason=reason, time=None if arrive is None else arrive - start,
                                   finished=arrive is not None))
    finished = all(sc.finished for sc in scores)
    clean = sections == (1, 2, 3) and finished and not any(e.kind in VOIDING for e in events)
    return CourseScore(sections=tuple(scores), total=sum(sc.points for sc in scores),
                       time=sum(sc.time for sc in scores) if finished else None, clean_full_run=clean)


_SECTION_OF = {"smiley": 1, "packet": 1, "platform_2026": 1, "celebrate_platform_2026": 1,
               "stairs": 2, "left_stairs": 2, "right_stairs": 2, "bridge": 2, "far_left_landing": 2, "riverbed": 2,
               "far_right_landing": 2, "stone": 2, "under_bridge": 2, "platform_bingwu": 2,
               "celebrate_platform_bingwu": 2, "random_terrain": 3, "platform_zhongguojie": 3,
               "celebrate_platform_zhongguojie": 3, "ball_touch": 3}


# What the scorer reads, and what the envs log beside it that scores nothing.
SCORED = frozenset({"smiley_1", "smiley_2", "smiley_3", "packet_1", "packet_2", "packet_3", "platform_2026",
                    "stairs", "left_stairs", "right_stairs", "bridge", "far_left_landing", "riverbed",
                    "far_right_landing", *(f"stone_{k}" for k in range(1, 6)), "under_bridge_1", "under_bridge_2",
                    "platform_bingwu", "random_terrain", "platform_zhongguojie", "ball_touch",
                    *(f"celebrate_{p}" for p in END_PLATFORM.values()), *VOIDING})
LOGGED = frozenset({"ball_zone", "route_done", "route_done_now", "waypoint", "celebrated_at_finish"})


def _belongs(kind: str, section: int) -> bool:
    """Whether a zone event scores in this section."""
    key = kind if kind in _SECTION_OF else kind.rsplit("_", 1)[0]
    return _SECTION_OF.get(key) == section
