"""Terrain levels: each world steps on its own level's course, is measured on it, and moves by its results."""

from __future__ import annotations

import numpy as np
import pytest

from starter_kit.registry import env_config, make_env
from starter_kit.terrain.levels import level_difficulties, next_levels

LEVELS = {"count": 3, "min_difficulty": 0.0, "start_max_level": 2}
LANDING = (-3.0, 14.9)  # the stairs' top landing: its height is the stair rise × steps × difficulty


@pytest.fixture(scope="module")
def stairs():
    return make_env("vbot_navigation_stairs", num_envs=6, seed=3, terrain={"levels": LEVELS})


def _levels(**kw):
    return env_config("vbot_navigation_stairs", terrain={"levels": {**LEVELS, **kw}}).terrain.levels


def test_next_levels_moves_up_far_runs_down_short_ones_and_sends_top_finishers_anywhere():
    cfg = _levels(promote_progress=0.8, demote_progress=0.4)
    rng = np.random.default_rng(0)
    new = next_levels(np.array([0, 1, 1, 0, 1]), np.array([0.9, 0.5, 0.1, 0.1, 0.8]), cfg, rng)
    assert new.tolist() == [1, 1, 0, 0, 2]
    tops = next_levels(np.full(200, 2), np.ones(200), cfg, rng)
    assert set(tops.tolist()) == {0, 1, 2}  # past the top: a random level, not stuck there
    assert level_difficulties(0.8, cfg).tolist() == [0.0, 0.4, 0.8]


def test_a_run_that_fell_far_along_is_not_moved_up_unless_the_plan_says_so():
    far, failed = np.array([0.9, 0.9, 0.9, 0.1]), np.array([True, False, True, True])
    rng = np.random.default_rng(0)
    assert next_levels(np.array([0, 0, 2, 1]), far, _levels(), rng, failed).tolist() == [0, 1, 2, 0]
    assert next_levels(np.array([0, 0, 1, 1]), far, _levels(promote_after_fall=True), rng, failed).tolist() == [1, 1, 2, 0]


def test_a_world_that_falls_at_the_finish_keeps_its_level_through_the_env_step():
    """The env hands each ended episode's fall to the levels: a dog that finished the route and then fell
    (course-10's finish platform) stays; with `promote_after_fall` it would have moved up."""
    for promote_after_fall, expected in [(False, 1), (True, 2)]:
        env = make_env("vbot_navigation_stairs", num_envs=2, seed=3,
                       terrain={"levels": {**LEVELS, "promote_after_fall": promote_after_fall}})
        env.reset()
        env.arena.world_level[:] = 1
        env.step(np.zeros((2, 12)))
        env.task.flags.done["route_done"][:] = True  # progress 1.0 in both
        env.qpos[0, 3:7] = [0.0, 1.0, 0.0, 0.0]  # world 0 upside down: a fall at the next step
        env.physics.forward()
        result = env.step(np.zeros((2, 12)))
        assert result.terminated.tolist() == [True, False]
        assert env.arena.world_level.tolist() == [expected, 1]


def test_each_world_stands_on_its_own_levels_stairs(stairs):
    env = stairs
    env.arena.world_level[:] = [0, 1, 2, 0, 1, 2]
    env.physics.use_models(np.arange(6), [env.levels.models[k] for k in env.arena.world_level])
    env.reset_worlds(np.arange(6))  # levels do not move: no episode has ended since the last reset
    assert env.arena.world_level.tolist() == [0, 1, 2, 0, 1, 2]
    xy = np.tile(LANDING, (6, 1))
    landing = env.arena.surface_height(xy, worlds=np.arange(6))
    env.qpos[:, 0:2] = xy
    env.qpos[:, 2] = landing + 0.35
    env.physics.forward()
    for _ in range(100):
        env.step(np.zeros((6, 12)))
    stand = env.qpos[:, 2] - landing
    rise = np.array([level_difficulties(1.0, env.arena.levels)[k] for k in env.arena.world_level])
    assert landing[2] - landing[0] > 0.3 and np.allclose(landing - landing[0], (rise - rise[0]) * (landing[2] - landing[0]),
                                                         atol=0.01)
    assert np.ptp(stand) < 0.03 and 0.2 < stand.mean() < 0.4, stand  # on its own landing, not above or inside it
    assert np.allclose(env.arena.surface_height(xy), landing[2])  # no worlds named: the top level


def test_finished_episodes_move_their_worlds_and_hand_the_physics_their_levels_model(stairs):
    env = stairs
    env.arena.world_level[:] = 1
    before = env.levels.moves.copy()
    env.levels.episodes_end(np.array([0, 1, 2, 3]), np.array([0.95, 0.5, 0.0, 0.0]), np.array([True, True, True, False]))
    assert env.arena.world_level[:4].tolist() == [2, 1, 0, 1]  # world 3 reset before it stepped: stays
    assert (env.levels.moves - before).tolist() == [1, 1, 1]
    models = env.physics.batch.models
    assert [models[i] is env.levels.models[k] for i, k in enumerate([2, 1, 0])] == [True] * 3
    assert env.levels.distribution().sum() == 6


def test_route_progress_runs_from_zero_at_the_spawn_to_one_at_the_route_end(stairs):
    env, task = stairs, stairs.task
    env.reset_worlds(np.arange(6))
    spawn = env.spawn_pose[:, :2]
    assert np.allclose(task.progress(np.arange(6), spawn, spawn), 0.0, atol=1e-9)
    first = np.tile(task.waypoints[0], (6, 1))
    part = task.progress(np.arange(6), first, spawn)
    assert np.all((part > 0.05) & (part < 0.6))  # the first leg done, not the route
    task.flags.done["route_done"][:] = True
    assert np.allclose(task.progress(np.arange(6), spawn, spawn), 1.0)
    task.flags.done["route_done"][:] = False


def test_zone_heights_follow_each_worlds_level():
    env = make_env("vbot_navigation_section02", num_envs=2, seed=0, terrain={"levels": LEVELS})
    env.arena.world_level[:] = [0, 2]
    zone = next(z for z in env.task.zones if z.name == "far_left_landing")
    low_top = env.arena.arenas[0].lift(env.arena.g.platform_2026[2])  # level 0: no rise at all
    base = np.array([[-3.0, 21.0, low_top + 0.3]] * 2)
    # standing on level 0's landing counts there; at the same height a level-2 dog is below its landing
    assert env.task._entered(zone, base, base[:, None, :2]).tolist() == [True, False]
    assert zone.entered(base, base[:, None, :2]).tolist() == [False, False]  # the official band alone


def test_a_randomised_world_gets_its_own_copy_of_its_levels_model():
    env = make_env("vbot_navigation_stairs", num_envs=4, seed=1, terrain={"levels": LEVELS},
                   randomization={"terrain_friction_scale": {"low": 0.5, "high": 0.6}})
    shared = env.levels.models
    for i in range(4):
        model = env.physics.batch.models[i]
        assert all(model is not m for m in shared)
        assert np.allclose(model.geom_friction[env.physics._world_geoms, 0] / env.physics._world_friction0, 0.55,
                           atol=0.051)
    assert np.allclose(shared[0].geom_friction[env.physics._world_geoms, 0], env.physics._world_friction0)


@pytest.mark.parametrize("overrides, culprit", [
    ({"sim": {"backend": "motrixsim"}}, "sim.backend 'mujoco'"),
    ({"terrain": {"levels": {**LEVELS, "start_max_level": 3}}}, "start_max_level (3) must be below count (3)"),
    ({"terrain": {"levels": {**LEVELS, "demote_progress": 0.9}}}, "demote_progress (0.9) must be below"),
    ({"terrain": {"difficulty": 0.3, "levels": {**LEVELS, "min_difficulty": 0.5}}}, "min_difficulty (0.5)"),
])
def test_bad_levels_are_refused_naming_the_key(overrides, culprit):
    base = {"terrain": {"levels": LEVELS}}
    merged = {**base, **overrides}
    with pytest.raises(ValueError, match=culprit.replace("(", r"\(").replace(")", r"\)")):
        env_config("vbot_navigation_stairs", **merged)


def test_a_full_reset_moves_no_world_and_a_saved_curriculum_restores(stairs):
    import json

    env = stairs
    env.reset()  # the shared env fresh, so that no episode an earlier test left running ends in the five steps
    env.arena.world_level[:] = [2, 2, 1, 1, 0, 0]
    env.physics.use_models(np.arange(6), [env.levels.models[k] for k in env.arena.world_level])
    for _ in range(5):
        env.step(np.zeros((6, 12)))
    env.reset()  # a run's (re)start, not six ended episodes
    assert env.arena.world_level.tolist() == [2, 2, 1, 1, 0, 0]
    saved = json.loads(json.dumps(env.levels.state()))  # as a checkpoint keeps it
    draws = env.levels.rng.integers(0, 10**9, 3)
    env.arena.world_level[:] = 0
    env.levels.restore(saved)
    assert env.arena.world_level.tolist() == [2, 2, 1, 1, 0, 0]
    assert env.physics.batch.models[0] is env.levels.models[2] and env.physics.batch.models[5] is env.levels.models[0]
    assert env.levels.rng.integers(0, 10**9, 3).tolist() == draws.tolist()  # the generator goes on where it was


def test_an_episode_begun_at_the_finish_does_not_move_its_worlds_level():
    """A finish spawn (curriculum.finish_spawn_share) starts with the route done: its progress says
    nothing of the level, so its end moves nothing, where the same episode begun at the start would."""
    env = make_env("vbot_navigation_stairs", num_envs=4, seed=3, terrain={"levels": LEVELS},
                   curriculum={"finish_spawn_share": 1.0})
    assert env.task.practising.all()
    env.arena.world_level[:] = 1
    for _ in range(5):
        env.step(np.zeros((4, 12)))
    env.reset_worlds(np.arange(4))
    assert env.arena.world_level.tolist() == [1, 1, 1, 1]
    env.task.practising[:] = False  # the same ends, had they begun at the spawn: full progress, all up
    for _ in range(5):
        env.step(np.zeros((4, 12)))
    env.reset_worlds(np.arange(4))
    assert env.arena.world_level.tolist() == [2, 2, 2, 2]


def test_an_episode_cut_short_by_the_staggered_start_does_not_move_its_worlds_level():
    """A run's start spreads the first time-outs (`stagger`): those episodes end early with little
    progress and must not demote their worlds; the episodes after them move levels again."""
    from starter_kit.vecenv import RslVecEnv
    import torch

    env = make_env("vbot_navigation_stairs", num_envs=4, seed=3, terrain={"levels": LEVELS},
                   termination={"episode_seconds": 0.1})  # 10 steps: a time-out with no progress demotes
    venv = RslVecEnv(env)
    env.arena.world_level[:] = 2
    env.physics.use_models(np.arange(4), [env.levels.models[2]] * 4)
    venv.episode_length_buf = torch.tensor([0, 3, 6, 9])  # world 0 runs a whole episode
    for _ in range(10):
        venv.step(torch.zeros(4, 12))
    assert env.arena.world_level.tolist() == [1, 2, 2, 2]  # every world timed out once; only world 0 moved
    for _ in range(10):
        venv.step(torch.zeros(4, 12))
    assert env.arena.world_level.tolist() == [0, 1, 1, 1]  # whole episodes since: each moved down
