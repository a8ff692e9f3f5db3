"""Stage-2 scorer on hand-written event logs: every bonus, every void, the double-entry rule."""

import pytest

from starter_kit.scoring import Event, EventLogError, score_course

SEC1 = (1,)


def log(*pairs):
    return [Event(t=t, kind=k) for t, k in pairs]


def test_section1_bonuses_and_double_entry():
    s = score_course(log((1, "smiley_1"), (2, "smiley_2"), (3, "smiley_1"), (4, "packet_2"), (6, "platform_2026"),
                         (9, "celebrate_platform_2026")), SEC1).sections[0]
    # 4 + 4 (smiley_1 entered twice scores once) + 2 + celebration 2
    assert s.points == 12 and s.items["smiley_1"] == 4 and s.items["smiley_3"] == 0
    assert s.finished and s.time == 6


def test_a_fall_voids_the_whole_section():
    s = score_course(log((1, "smiley_1"), (2, "smiley_2"), (3, "fell")), SEC1).sections[0]
    assert s.points == 0 and s.voided and s.void_reason == "fell" and s.items["smiley_2"] == 4
    s = score_course(log((1, "smiley_1"), (5, "out_of_bounds")), SEC1).sections[0]
    assert s.void_reason == "out_of_bounds"


def test_section2_bridge_route():
    events = log((3, "stairs"), (3, "left_stairs"), (6, "bridge"), (12, "far_left_landing"), (16, "platform_bingwu"),
                 (20, "celebrate_platform_bingwu"))
    s = score_course(events, (2,)).sections[0]
    assert s.points == 10 + 5 + 10 + 5 + 5
    assert s.items["stairs_to_route"] == 5 and s.items["riverbed_crossed"] == 0


def test_section2_riverbed_route_with_packets():
    events = log((3, "stairs"), (3, "right_stairs"), (5, "riverbed"), (6, "stone_1"), (8, "stone_3"),
                 (9, "under_bridge_1"), (12, "far_right_landing"), (15, "platform_bingwu"))
    s = score_course(events, (2,)).sections[0]
    assert s.points == 10 + 5 + 5 + 3 + 3 + 5 + 5


def test_section2_route_order_and_cap():
    # teleported straight onto the bridge, then to the left stairs: not "left stairs → bridge"
    s = score_course(log((1, "bridge"), (2, "left_stairs"), (3, "stairs")), (2,)).sections[0]
    assert s.items["stairs_to_route"] == 0 and s.points == 10
    everything = ["stairs", "left_stairs", "bridge", "far_left_landing", "right_stairs", "riverbed",
                  "far_right_landing", "stone_1", "stone_2", "stone_3", "stone_4", "stone_5", "under_bridge_1",
                  "under_bridge_2", "platform_bingwu", "celebrate_platform_bingwu"]
    s = score_course([Event(t=i, kind=k) for i, k in enumerate(everything)], (2,)).sections[0]
    # "left stairs → bridge, or right stairs → riverbed" is one item: 65 before the cap
    assert sum(s.items.values()) == 10 + 5 + 10 + 5 + 15 + 10 + 5 + 5 == 65
    assert s.points == 60
    # both routes below the cap: the item still counts once (10 + 5, not 10 + 5 + 5)
    both = log((1, "stairs"), (1, "left_stairs"), (2, "bridge"), (3, "right_stairs"), (4, "riverbed"))
    assert score_course(both, (2,)).sections[0].points == 15


def test_section3_ball_rule():
    base = [(2, "ball_zone"), (5, "random_terrain"), (9, "platform_zhongguojie"), (12, "celebrate_platform_zhongguojie")]
    untouched = score_course(log(*base), (3,)).sections[0]
    assert untouched.items["ball_zone_passed"] == 10 and untouched.points == 20
    touched = score_course(log(*base, (3, "ball_touch")), (3,)).sections[0]
    assert touched.items["ball_zone_passed"] == 15 and touched.points == 25
    fell = score_course(log(*base[:2], (3, "ball_touch"), (4, "fell")), (3,)).sections[0]
    assert fell.points == 0 and fell.voided


def test_long_course_sections_times_and_ranking():
    run = log((1, "smiley_1"), (5, "platform_2026"), (7, "celebrate_platform_2026"), (9, "stairs"),
              (10, "left_stairs"), (12, "bridge"), (17, "far_left_landing"), (21, "platform_bingwu"),
              (24, "ball_zone"), (26, "random_terrain"), (30, "platform_zhongguojie"))
    c = score_course(run)
    assert [s.points for s in c.sections] == [6, 30, 15] and c.total == 51
    assert [s.time for s in c.sections] == [5, 16, 9] and c.time == 30 and c.clean_full_run
    # a fall in section 2 voids section 2 only; section 3 is never reached
    fallen = score_course(log((1, "smiley_1"), (5, "platform_2026"), (9, "stairs"), (11, "fell")))
    assert [s.points for s in fallen.sections] == [4, 0, 0] and fallen.sections[1].voided
    assert not fallen.sections[2].finished and not fallen.clean_full_run
    # a fall after arriving on 2026 belongs to section 2, not to the finished section 1
    late = score_course(log((1, "smiley_1"), (5, "platform_2026"), (6, "fell")))
    assert late.sections[0].points == 4 and late.sections[1].voided
    # same score: the clean full run ranks first; between clean runs, the faster one
    slow_clean = score_course(log(*[(t * 2, k.kind) for t, k in [(e.t, e) for e in run]]))
    assert slow_clean.total == c.total and c.ranking_key < slow_clean.ranking_key
    unclean = c.model_copy(update={"clean_full_run": False, "time": 10.0})
    assert sorted([unclean, c], key=lambda s: s.ranking_key)[0] is c


def test_a_fall_after_arriving_on_the_last_platform_voids_its_section():
    everything = log((1, "smiley_1"), (2, "smiley_2"), (3, "smiley_3"), (4, "packet_1"), (4.5, "packet_2"),
                     (4.8, "packet_3"), (6, "platform_2026"), (9, "celebrate_platform_2026"))
    assert score_course(everything, SEC1).sections[0].points == 20
    # the section-1 env: the section lasts until the episode ends
    s = score_course(everything + log((15, "fell")), SEC1).sections[0]
    assert s.points == 0 and s.voided and s.void_reason == "fell"
    s = score_course(everything + log((15, "out_of_bounds")), SEC1).sections[0]
    assert s.points == 0 and s.void_reason == "out_of_bounds"


def test_long_course_fall_on_the_final_platform_voids_section_3_and_the_clean_run():
    run = log((1, "smiley_1"), (5, "platform_2026"), (9, "stairs"), (10, "left_stairs"), (12, "bridge"),
              (17, "far_left_landing"), (21, "platform_bingwu"), (26, "random_terrain"), (30, "platform_zhongguojie"),
              (33, "celebrate_platform_zhongguojie"))
    clean = score_course(run)
    assert clean.clean_full_run and [s.points for s in clean.sections] == [4, 30, 20]
    fell = score_course(run + log((35, "fell")))
    assert [s.points for s in fell.sections] == [4, 30, 0] and fell.sections[2].voided
    assert not fell.clean_full_run and fell.total == 34
    # out of bounds after 2026 belongs to section 2 and spoils the clean run too
    oob = score_course(run + log((6, "out_of_bounds")))
    assert [s.points for s in oob.sections] == [4, 0, 20] and not oob.clean_full_run


def test_pairs_generators_and_logged_kinds_score_like_events():
    pairs = [(1, "smiley_1"), (6, "platform_2026"), (7, "route_done"), (7, "waypoint"), (8, "ball_zone")]
    want = score_course(log((1, "smiley_1"), (6, "platform_2026")), SEC1)
    assert score_course(pairs, SEC1) == want
    assert score_course(iter(pairs), SEC1) == want  # read once, not consumed by the first pass
    assert score_course((Event(t=t, kind=k) for t, k in pairs), SEC1) == want


@pytest.mark.parametrize("events, match", [
    ([(float("inf"), "smiley_1")], "finite"),
    ([(float("nan"), "smiley_1")], "finite"),
    ([(-1.0, "smiley_1")], "greater than or equal"),
    ([(1.0, "Centre")], "unknown kind 'Centre'"),
    ([(1.0, "smily_1")], "unknown kind 'smily_1'"),
    ([(1.0, "stone_9")], "unknown kind 'stone_9'"),
    ([(1.0, "smiley_1", "extra")], "pair"),
    ([{"t": 1.0, "kind": "smiley_1"}], "pair"),
    ("smiley_1", "sequence"),
])
def test_bad_event_logs_are_refused(events, match):
    with pytest.raises(EventLogError, match=match):
        score_course(events, SEC1)


def test_bad_sections():
    with pytest.raises(ValueError, match="consecutive"):
        score_course([], (1, 3))
    with pytest.raises(ValueError, match="consecutive"):
        score_course([], (4,))
