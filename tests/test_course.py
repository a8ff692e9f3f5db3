"""The course: geometry against the spec, height map, envs, teleported runs scored end to end."""

import numpy as np
import pytest

from starter_kit import make_env
from starter_kit.registry import EnvConfigError
from starter_kit.rotations import yaw_quat
from starter_kit.scoring import episode_events, score_course
from starter_kit.terrain.course_geometry import ELEMENTS, CourseGeometry, element_at
from starter_kit_schedule.trainer.evaluate import course_summary

CARRY = 0.27  # base height above the surface while teleporting


@pytest.fixture(scope="module")
def long_course():
    return make_env("vbot_navigation_long_course", num_envs=1, seed=0)


def surface(env, x, y, high=True):
    z = np.array([10.0 if high else -10.0])
    return float(env.arena.surface_height(np.array([[x, y]]), z)[0])


@pytest.mark.parametrize("x,y,z", [
    (0.0, -2.5, 0.0), (0.0, 1.75, 0.0), (0.0, 4.415, 0.647), (0.0, 7.8, 1.294), (0.0, 12.0, 1.294),
    (-3.0, 12.43, 1.444), (-3.0, 14.23, 2.794), (2.0, 12.43, 1.394), (2.0, 14.23, 2.294), (-3.0, 14.8, 2.794),
    (2.0, 14.45, 2.294), (-3.0, 17.82, 2.595), (-3.0, 20.9, 2.794), (-3.0, 21.43, 2.794), (-3.0, 23.23, 1.444),
    (2.0, 23.23, 1.394), (0.0, 24.3, 1.294), (0.0, 26.3, 1.294), (0.0, 27.58, 1.394), (0.0, 32.5, 1.494),
])
def test_top_surfaces_match_the_spec(long_course, x, y, z):
    assert surface(long_course, x, y) == pytest.approx(z, abs=0.03)


def test_riverbed_under_the_bridge_and_stones(long_course):
    assert surface(long_course, -3.0, 17.8, high=False) == pytest.approx(1.294, abs=0.02)  # below the deck
    assert surface(long_course, -3.0, 17.8, high=True) == pytest.approx(2.595, abs=0.03)  # on it
    assert surface(long_course, 3.5, 14.7, high=False) == pytest.approx(2.294 - 0.12 * np.tan(np.deg2rad(23)), abs=0.03)
    assert surface(long_course, 0.36, 15.84) == pytest.approx(1.95, abs=0.02)  # stone tops
    assert surface(long_course, 2.0, 17.83) == pytest.approx(1.55, abs=0.02)
    assert surface(long_course, 0.0, 31.23) == pytest.approx(1.594, abs=0.02)  # domes stand 0.10 proud


def test_height_fields_stay_within_published_heights(long_course):
    xs = np.linspace(-4.9, 4.9, 60)
    for (y0, y1), base, top in (((-1.45, 1.45), 0.0, 0.277), ((8.9, 11.8), 1.294, 0.10), ((27.9, 30.8), 1.343, 0.149)):
        ys = np.linspace(y0, y1, 60)
        h = long_course.arena.surface_height(np.stack(np.meshgrid(xs, ys), -1).reshape(-1, 2))
        assert h.min() >= base - 0.005 and h.max() <= base + top + 0.005 and h.max() > base + 0.7 * top


def test_difficulty_scales_fields_and_rises():
    easy = make_env("vbot_navigation_stairs", num_envs=1, seed=0, terrain={"difficulty": 0.5})
    assert surface(easy, -3.0, 14.23) == pytest.approx(1.294 + 0.5 * 1.5, abs=0.02)
    flat = make_env("vbot_navigation_section01", num_envs=1, seed=0, terrain={"difficulty": 0.0})
    assert flat.arena.fields["bumps"].max() == 0.0
    other = make_env("vbot_navigation_section01", num_envs=1, seed=0, terrain={"terrain_seed": 7})
    ref = make_env("vbot_navigation_section01", num_envs=1, seed=0)
    assert not np.allclose(other.arena.fields["bumps"], ref.arena.fields["bumps"])
    np.testing.assert_array_equal(ref.arena.fields["bumps"],
                                  make_env("vbot_navigation_section01", num_envs=1, seed=5).arena.fields["bumps"])


def test_section_envs_spawn_on_their_start_platform_and_stand():
    for env_id, (y0, y1), z in (("vbot_navigation_section01", (-3.5, -1.5), 0.0),
                                ("vbot_navigation_section02", (6.83, 8.83), 1.294),
                                ("vbot_navigation_section03", (23.33, 25.33), 1.294)):
        env = make_env(env_id, num_envs=8, seed=1)
        assert ((env.qpos[:, 1] > y0) & (env.qpos[:, 1] < y1)).all()
        for _ in range(100):
            r = env.step(np.zeros((8, 12)))
        assert not r.terminated.any(), env_id
        np.testing.assert_allclose(r.state.base_height, 0.26, atol=0.015)
        assert (np.abs(env.qpos[:, 2] - z - 0.26) < 0.02).all()
        assert env.obs["height_scan"].shape == (8, 50)


def teleport_run(env_id, path, seconds, ball=None):
    """Carry the base along path(t) → (x, y, yaw, layer) with the legs at rest; return the events."""
    env = make_env(env_id, num_envs=1, seed=0, auto_reset=False, termination={"episode_seconds": seconds})
    for k in range(env.max_episode_steps):
        x, y, yaw, high = path(k * env.dt)
        ground = surface(env, x, y, high)
        env.qpos[0, 0:3] = [x, y, ground + CARRY if np.isfinite(ground) else env.qpos[0, 2]]
        env.qpos[0, 3:7] = yaw_quat(np.array(yaw))
        env.qvel[0, :6] = 0.0
        if ball is not None:
            ball(env, k)
        r = env.step(np.zeros((1, 12)))
        if r.terminated[0] or r.truncated[0]:
            break
    return r, env


def segments(points, speed=2.0):
    """A piecewise-linear path through (x, y, yaw, high) points at `speed` m/s; then it stays."""
    pts = np.array([p[:2] for p in points], float)
    lengths = np.r_[0, np.cumsum(np.hypot(*np.diff(pts, axis=0).T))]

    def at(t):
        s = min(t * speed, lengths[-1])
        i = min(np.searchsorted(lengths, s, side="right") - 1, len(points) - 2)
        f = (s - lengths[i]) / max(lengths[i + 1] - lengths[i], 1e-9)
        x, y = pts[i] + f * (pts[i + 1] - pts[i])
        return x, y, points[i + 1][2], points[i + 1][3]

    return at, lengths[-1] / speed


def celebrate_after(path, t_end, spin_s=4.0):
    """Follow path until t_end, then turn 2.5 turns in place in spin_s seconds."""
    def at(t):
        x, y, yaw, high = path(min(t, t_end))
        if t > t_end:
            yaw = yaw + 2.5 * 2 * np.pi * min((t - t_end) / spin_s, 1.0)
        return x, y, yaw, high
    return at


def events_of(r, env):
    ep = env._capture_episodes(np.array([0]), r.state)
    return episode_events(ep, 0, env.dt)


def test_section1_teleported_run_scores_by_hand():
    up = np.pi / 2
    path, t = segments([(-3, -2.5, up, True), (-3, 0, up, True), (0, 0.0, 0, True), (0, 4.35, up, True),
                        (0, 7.8, up, True)])
    r, env = teleport_run("vbot_navigation_section01", celebrate_after(path, t), t + 6.0)
    score = score_course(events_of(r, env), (1,)).sections[0]
    # smileys 1 and 2 (8), packet 2 (2), celebration on "2026" (2)
    assert score.items["smiley_1"] == 4 and score.items["smiley_2"] == 4 and score.items["smiley_3"] == 0
    assert score.items["packet_2"] == 2 and score.items["celebrate_2026"] == 2
    assert score.points == 12 and score.finished
    # the evaluation's summary of the same episode: which items were earned, no fall anywhere
    summary = course_summary(env._capture_episodes(np.array([0]), r.state), env.dt, (1,), env.cfg.terrain.geometry)
    assert list(summary.item_rates.items()) == [
        ("smiley_1", 1.0), ("smiley_2", 1.0), ("smiley_3", 0.0), ("packet_1", 0.0), ("packet_2", 1.0), ("packet_3", 0.0),
        ("celebrate_2026", 1.0)]
    assert summary.falls_by_element == {} and summary.mean == 12


def test_section1_no_celebration_without_a_full_turn():
    up = np.pi / 2
    path, t = segments([(0, -2.5, up, True), (0, 7.8, up, True)])
    r, env = teleport_run("vbot_navigation_section01", path, t + 6.0)
    assert score_course(events_of(r, env), (1,)).sections[0].items["celebrate_2026"] == 0


def test_section2_bridge_route_teleported():
    up = np.pi / 2
    path, t = segments([(-3, 8.0, up, True), (-3, 12.4, up, True), (-3, 14.9, up, True), (-3, 17.8, up, True),
                        (-3, 21.0, up, True), (-3, 22.3, up, True), (0, 24.3, up, True)])
    r, env = teleport_run("vbot_navigation_section02", path, t + 1.0)
    s = score_course(events_of(r, env), (2,)).sections[0]
    assert s.items["waves_to_stairs"] == 10 and s.items["stairs_to_route"] == 5
    assert s.items["bridge_crossed"] == 10 and s.items["descend_bingwu"] == 5
    assert s.items["under_bridge_1"] == 0 and s.items["riverbed_crossed"] == 0  # the deck is above the packets
    assert s.points == 30 and not s.voided


def test_section2_riverbed_route_with_an_under_bridge_packet():
    up = np.pi / 2
    path, t = segments([(2, 8.0, up, False), (2, 12.4, up, False), (2, 14.45, up, False), (2, 15.2, up, False),
                        (-3, 16.6, up, False), (1.0, 18.6, up, False), (1.9, 20.5, up, False), (2, 21.2, up, False),
                        (2, 23.0, up, False), (2, 24.3, up, False)], speed=1.5)
    r, env = teleport_run("vbot_navigation_section02", path, t + 1.0)
    s = score_course(events_of(r, env), (2,)).sections[0]
    assert s.items["stairs_to_route"] == 5 and s.items["riverbed_crossed"] == 5
    assert s.items["under_bridge_1"] == 5 and s.items["bridge_crossed"] == 0
    # the line from the right landing passes over stone 1 (x 0.36, y 15.84): its packet counts
    assert s.items["stone_1"] == 3 and s.items["stone_3"] == 0
    assert s.points == 10 + 5 + 5 + 5 + 3 + 5 and not s.voided


def test_section3_ball_touch_then_terrain():
    up = np.pi / 2

    def ball(env, k):  # roll ball 0 into the dog while it crosses the zone
        if k == 150:
            q, v = env.arena.balls.qadr[0], env.arena.balls.vadr[0]
            env.qpos[0, q:q + 3] = [env.qpos[0, 0] + 0.8, env.qpos[0, 1], 1.294 + 0.375]
            env.qvel[0, v:v + 6] = [-1.0, 0, 0, 0, -1.0 / 0.375, 0]

    path, t = segments([(0, 24.0, up, True), (0, 26.3, up, True), (0, 26.3, up, True), (0, 29.3, up, True),
                        (1.5, 32.3, up, True)], speed=1.0)
    r, env = teleport_run("vbot_navigation_section03", path, t + 1.0, ball=ball)
    events = events_of(r, env)
    assert "ball_touch" in {e.kind for e in events}
    s = score_course(events, (3,)).sections[0]
    assert s.items["ball_zone_passed"] == 15 and s.items["to_zhongguojie"] == 5 and s.points == 20


def test_falling_off_the_side_is_out_of_bounds_and_voids():
    path, t = segments([(0, -2.5, np.pi / 2, True), (-3, 0.0, np.pi / 2, True), (-6.0, 0.5, np.pi, True)])
    r, env = teleport_run("vbot_navigation_section01", path, t + 1.0)
    assert r.state.out_of_bounds[0]
    s = score_course(events_of(r, env), (1,)).sections[0]
    assert s.items["smiley_1"] == 4 and s.points == 0 and s.void_reason == "out_of_bounds"
    summary = course_summary(env._capture_episodes(np.array([0]), r.state), env.dt, (1,), env.cfg.terrain.geometry)
    assert summary.falls_by_element == {"off_side": 1} and summary.item_rates["smiley_1"] == 1.0
    assert summary.mean == 0 and summary.voided_rate == 1.0


@pytest.mark.parametrize("x,y,z,name", [
    (0.0, -2.5, 0.27, "start"), (0.0, -1.4, 0.3, "bump_field"), (0.0, 4.0, 1.3, "ramp_1"),
    (0.0, 7.8, 1.56, "platform_2026"), (-3.0, 13.0, 2.0, "left_stairs"), (2.0, 13.0, 1.9, "right_stairs"),
    (-3.0, 17.8, 2.86, "bridge"), (-3.0, 17.8, 1.56, "riverbed"),  # on the deck, and below it
    (-3.0, 15.4, 3.07, "bridge"), (2.0, 18.0, 1.56, "riverbed"), (-3.0, 20.9, 3.06, "far_left_landing"),
    (0.0, 26.3, 1.56, "ball_zone"), (0.0, 29.3, 1.7, "random_terrain"), (1.5, 32.3, 1.76, "platform_zhongguojie"),
    (-5.3, 0.0, 0.3, "off_side"),
])
def test_a_base_position_names_the_course_part_under_it(x, y, z, name):
    assert element_at(CourseGeometry(), x, y, z) == name and name in ELEMENTS


def test_balls_roll_across_the_zone():
    env = make_env("vbot_navigation_section03", num_envs=4, seed=3)
    start = np.stack([env.qpos[:, a] for a in env.arena.balls.qadr], 1)
    for _ in range(900):
        env.step(np.zeros((4, 12)))
    end = np.stack([env.qpos[:, a] for a in env.arena.balls.qadr], 1)
    assert np.abs(end - start).max() > 3.0  # at least one ball crossed most of the zone
    assert env.model.body("ball_0").mass[0] == pytest.approx(221, abs=1)


def test_bad_course_config():
    with pytest.raises(EnvConfigError, match="sections"):
        make_env("vbot_navigation_section01", terrain={"sections": (4,)})
    with pytest.raises(EnvConfigError, match="difficulty"):
        make_env("vbot_navigation_section01", terrain={"difficulty": 1.5})



def test_route_and_spawn_must_lie_on_the_course():
    with pytest.raises(EnvConfigError, match=r"waypoint 'far' at \(0.0, 30.0\) does not lie on the course"):
        make_env("vbot_navigation_section01", task={"waypoints": [{"name": "far", "x": 0.0, "y": 30.0}]})
    with pytest.raises(EnvConfigError, match="spawn area"):
        make_env("vbot_navigation_section01", task={"spawn": {"x": (6.0, 7.0), "y": (-3.0, -2.0)}})
    with pytest.raises(EnvConfigError, match=r"task.sections \[3\] are not built"):
        make_env("vbot_navigation_section01", task={"sections": (3,)})


def test_field_edges_are_no_steeper_than_the_field():
    """A cut-off bump at the entry edge is a wall the dog meets first (62° with a 0.15 m linear taper)."""
    from starter_kit.terrain.heightfields import bumps

    spec = CourseGeometry().bumps
    for seed in range(3):
        h = bumps(10.0, spec.y1 - spec.y0, spec.max_height, np.random.default_rng(seed), spec.cell, spec.edge_ramp)
        slope = np.degrees(np.arctan(np.hypot(*np.gradient(h, spec.cell))))
        edge_rows = int(0.4 / spec.cell)
        edges = np.concatenate([slope[:edge_rows], slope[-edge_rows:]])
        inside = slope[edge_rows:-edge_rows]
        assert h[0].max() == 0.0 and h[-1].max() == 0.0  # meets the platforms without a step
        assert np.percentile(edges, 90) <= np.percentile(inside, 90)
        assert edges.max() <= inside.max() + 5.0


def test_finish_spawns_start_on_the_last_platform_with_the_route_done_and_celebrate_there():
    """curriculum.finish_spawn_share: those episodes begin on the route's last waypoint, its zones and
    bonuses already spent (no event but the celebration can fire), and a turn there celebrates; off,
    the spawns are the official ones, drawn in the same sequence."""
    env = make_env("vbot_navigation_section01", num_envs=6, seed=2, auto_reset=False,
                   curriculum={"finish_spawn_share": 1.0, "finish_spawn_radius": 0.3})
    last = env.cfg.task.waypoints[-1]
    assert (np.hypot(env.qpos[:, 0] - last.x, env.qpos[:, 1] - last.y) <= 0.3).all()
    assert (np.abs(env.qpos[:, 2] - 1.294 - env.cfg.task.spawn_height) < 0.01).all()
    assert env.task.practising.all() and (env.task.index == len(env.cfg.task.waypoints) - 1).all()
    assert (env.obs["policy"][:, 52] == 1).all()  # the reached flag: on the target
    x, y, yaw = env.spawn_pose[0]
    fired = set()
    for k in range(500):  # world 0 carried round 1.5 turns in place in 4 s; the others stand
        env.qpos[0, 0:3] = [x, y, 1.294 + CARRY]
        env.qpos[0, 3:7] = yaw_quat(np.array(yaw + 2 * np.pi * 1.5 * min(k * env.dt / 4.0, 1.0)))
        env.qvel[0, :6] = 0.0
        r = env.step(np.zeros((6, 12)))
        fired |= {name for name, hit in r.state.task_events.items() if hit.any()}
    assert fired == {"celebrate_platform_2026", "route_done_now", "celebrated_at_finish"}
    # the celebration is latched for the rest of the episode, for the world that turned only
    np.testing.assert_array_equal(r.state.task_events["celebrated_at_finish"], [True] + [False] * 5)
    official = make_env("vbot_navigation_section01", num_envs=6, seed=2)
    none = make_env("vbot_navigation_section01", num_envs=6, seed=2, curriculum={"finish_spawn_share": 0.0})
    np.testing.assert_array_equal(official.qpos[:, :3], none.qpos[:, :3])
    assert not none.task.practising.any() and (official.qpos[:, 1] < -1.5).all()
    with pytest.raises(EnvConfigError, match="finish_spawn_share is for course routes"):
        make_env("vbot_navigation_section001", num_envs=1, curriculum={"finish_spawn_share": 0.5})


def test_a_finish_hold_times_an_episode_out_that_long_after_its_route_is_done():
    """termination.finish_hold_seconds: the dog on the last waypoint finishes the route, and its episode
    ends (a time-out, not a terminal) 0.1 s later; the other world's runs on to episode_seconds."""
    env = make_env("vbot_navigation_stairs", num_envs=2, seed=0, termination={"finish_hold_seconds": 0.1})
    env.reset()
    last = len(env.task.waypoints) - 1
    env.task.index[0] = last
    xy = env.task.waypoints[last]
    env.qpos[0, 0:2] = xy
    env.qpos[0, 2] = env.arena.surface_height(np.array([xy]), worlds=np.array([0]))[0] + env.cfg.task.spawn_height
    env.physics.forward()
    ends = []
    for _ in range(20):
        r = env.step(np.zeros((2, 12)))
        ends.append(r.truncated.tolist())
        if r.truncated[0]:
            break
    assert r.episodes is not None and r.episodes.timed_out.tolist() == [True] and not r.terminated.any()
    finished_at = r.episodes.event_steps["route_done"][0]
    assert finished_at >= 1 and r.episodes.length[0] == finished_at + 10  # 0.1 s of 10 ms control steps
    assert not any(e[1] for e in ends)


def test_a_finish_spawn_holds_as_long_as_a_dog_that_finished():
    """A finish spawn starts with its route done: with finish_hold_seconds its episode times out that long
    after its start (its stand is as long as a finisher's), not at episode_seconds."""
    env = make_env("vbot_navigation_stairs", num_envs=2, seed=0, auto_reset=False,
                   curriculum={"finish_spawn_share": 1.0}, termination={"finish_hold_seconds": 0.1})
    env.reset()
    assert env.task.practising.all()
    for step in range(1, 21):
        r = env.step(np.zeros((2, 12)))
        if r.truncated.any():
            break
    assert step == 10 and r.truncated.all() and not r.terminated.any()


def test_a_finish_hold_is_refused_where_there_is_no_route():
    with pytest.raises(EnvConfigError, match="finish_hold_seconds"):
        make_env("vbot_navigation_section001", num_envs=1, termination={"finish_hold_seconds": 5.0})


def test_the_route_is_done_on_its_last_waypoint_not_on_reaching_the_one_before():
    """Reaching the penultimate waypoint moves the target on; the route is done only once the dog is
    within the last waypoint's radius of the last waypoint (the stairs' bottom is 2.1 m from the finish)."""
    from starter_kit.tasks import TaskInputs

    env = make_env("vbot_navigation_stairs", num_envs=1, seed=0)
    env.reset()
    task, last = env.task, len(env.task.waypoints) - 1

    def at(xy):
        base = np.array([[xy[0], xy[1], 2.0]])
        return task.update(TaskInputs(base_pos=base, body_xy=base[:, None, :2], yaw=np.zeros(1),
                                      upright=np.ones(1, bool), ball_touch=np.zeros(1, bool)))[0]

    task.index[0] = last - 1
    events = at(task.waypoints[last - 1])
    assert task.index[0] == last and events["waypoint"][0]
    assert not events["route_done"][0] and not events["route_done_now"][0]
    assert not at(task.waypoints[last - 1])["route_done"][0]  # standing where it was: still short of the finish
    assert at(task.waypoints[last])["route_done"][0]
