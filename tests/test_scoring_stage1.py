"""Stage-1 scorer on scripted logs and teleported trajectories, scores worked out by hand."""

import numpy as np
import pytest

from starter_kit import make_env
from starter_kit.scoring import (
    DogRun, Event, EventLogError, events_from_trajectory, runs_from_episodes, score_dog, score_round,
)

from helpers import FLAT


def run(*events, random_start=True):
    return DogRun(events=tuple(Event(t=t, kind=k) for t, k in events), random_start=random_start)


def test_dog_points_by_hand():
    assert score_dog(run((3.0, "inner_fence"), (4.0, "centre"))).points == 2
    assert score_dog(run((3.0, "inner_fence"))).points == 1
    assert score_dog(run()).points == 0
    # entering twice scores once; the time to centre is the first entry
    s = score_dog(run((3.0, "inner_fence"), (4.0, "centre"), (9.0, "inner_fence"), (9.5, "centre")))
    assert s.points == 2 and s.time_to_centre == 4.0


def test_voids_cost_that_dog_only():
    fell_after = score_dog(run((3.0, "inner_fence"), (4.0, "centre"), (12.0, "fell")))
    assert fell_after.points == 0 and fell_after.voided and fell_after.void_reason == "fell"
    assert fell_after.time_to_centre == 4.0
    assert score_dog(run((5.0, "inner_fence"), (6.0, "out_of_bounds"))).void_reason == "out_of_bounds"
    assert score_dog(run((3.0, "inner_fence"), (4.0, "centre"), random_start=False)).void_reason == "non_random_start"
    # round of ten: 6 perfect (12) + 2 fence only (2) + 1 fell after the centre (0) + 1 non-random (0) = 14
    dogs = ([run((3, "inner_fence"), (4, "centre"))] * 6 + [run((3, "inner_fence"))] * 2
            + [run((3, "inner_fence"), (4, "centre"), (5, "fell"))]
            + [run((3, "inner_fence"), (4, "centre"), random_start=False)])
    r = score_round(dogs)
    assert r.total == 14 and r.max_points == 20
    assert [d.points for d in r.dogs] == [2] * 6 + [1] * 2 + [0, 0]
    with pytest.raises(ValueError, match="10 dogs, got 9"):
        score_round(dogs[:9])


def test_events_from_a_teleported_trajectory():
    t = np.arange(6) * 1.0
    xy = np.array([[10, 0], [5, 0], [0.9, 0], [0.5, 0], [0.2, 0], [0.1, 0.0]])
    ev = events_from_trajectory(t, xy)
    assert [(e.kind, e.t) for e in ev] == [("inner_fence", 2.0), ("centre", 4.0)]
    assert score_dog(DogRun(events=ev)).points == 2
    fell = np.array([0, 0, 0, 0, 0, 1], bool)
    assert score_dog(DogRun(events=events_from_trajectory(t, xy, fell=fell))).points == 0


def test_leaving_the_disc_is_read_from_the_positions():
    t = np.arange(4) * 1.0
    walk_off = np.array([[11.0, 0], [12.0, 0], [12.6, 0], [0.1, 0.0]])  # past the 12.5 m edge, then the centre
    ev = events_from_trajectory(t, walk_off)
    assert ("out_of_bounds", 2.0) in [(e.kind, e.t) for e in ev]
    assert score_dog(DogRun(events=ev)).void_reason == "out_of_bounds"
    # strictly inside: exactly on the edge is out, exactly on the centre radius is not in
    edge = events_from_trajectory(np.array([0.0]), np.array([[12.5, 0.0]]))
    assert [e.kind for e in edge] == ["out_of_bounds"]
    assert [e.kind for e in events_from_trajectory(np.array([0.0]), np.array([[0.3, 0.0]]))] == ["inner_fence"]


@pytest.mark.parametrize("t, xy, match", [
    (np.arange(3.0), np.full((3, 2), np.nan), "finite"),
    (np.array([0.0, np.inf]), np.zeros((2, 2)), "finite"),
    (np.arange(2.0), np.zeros((3, 2)), r"\(T,\)"),
    (np.arange(3.0), np.zeros((3, 3)), r"\(T, 2\)"),
])
def test_bad_trajectories_are_refused(t, xy, match):
    with pytest.raises(EventLogError, match=match):
        events_from_trajectory(t, xy)
    with pytest.raises(EventLogError, match="flags have shape"):
        events_from_trajectory(np.arange(3.0), np.zeros((3, 2)), fell=np.zeros(2, bool))


def test_event_logs_take_pairs_and_refuse_unknown_kinds():
    pairs = DogRun(events=[(3.0, "inner_fence"), (4.0, "centre")])
    assert score_dog(pairs) == score_dog(run((3.0, "inner_fence"), (4.0, "centre")))
    assert score_dog(DogRun(events=(p for p in [(3.0, "inner_fence")]))).points == 1
    for bad, match in (([(1.0, "Centre")], "unknown kind 'Centre'"), ([(float("inf"), "centre")], "finite"),
                       ([(1.0, "smiley_1")], "unknown kind 'smiley_1'")):
        with pytest.raises(EventLogError, match=match):
            DogRun(events=bad)


def test_env_episodes_feed_the_scorer():
    """Teleport dogs in a real env: the env's events turn into the official points."""
    env = make_env(FLAT, num_envs=10, seed=0, termination={"episode_seconds": 0.05})
    env.qpos[0:4, 0:2] = [0.1, 0.0]  # at the centre → 2 points each
    env.qpos[4:6, 0:2] = [0.7, 0.0]  # inside the fence only → 1 point each
    env.qpos[6, 2] = 0.05  # body in the ground → fell → 0
    runs = {}
    for _ in range(5):
        r = env.step(np.zeros((10, 12)))
        if r.episodes is not None:
            runs.update(zip(r.episodes.env_ids.tolist(), runs_from_episodes(r.episodes, env.dt)))
    runs = [runs[i] for i in range(10)]
    score = score_round(runs)
    assert [d.points for d in score.dogs] == [2, 2, 2, 2, 1, 1, 0, 0, 0, 0]
    assert score.total == 10
    assert score.dogs[0].time_to_centre == pytest.approx(0.01)
