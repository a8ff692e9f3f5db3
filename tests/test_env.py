"""The batched flat-ground env: observation, spawn, terminations, resets, seeds, bad input."""

import numpy as np
import pytest

from starter_kit import env_config, make_env
from starter_kit.config import ObservationConfig
from starter_kit.observation import SLICES, navigation
from starter_kit.registry import EnvConfigError, UnknownEnvError
from starter_kit.rotations import wrap_angle

from helpers import FLAT, zeros


def teleport(env, i, xy=None, z=None, quat=None, qvel=None):
    if xy is not None:
        env.qpos[i, 0:2] = xy
    if z is not None:
        env.qpos[i, 2] = z
    if quat is not None:
        env.qpos[i, 3:7] = quat
    if qvel is not None:
        env.qvel[i] = qvel


def test_navigation_command_by_hand():
    cfg = ObservationConfig()
    xy = np.array([[3.0, 0.0], [0.1, 0.1], [0.0, -0.5], [-2.0, 0.0]])
    yaw = np.array([np.pi, 0.0, np.pi / 2 + 0.05, 0.0])
    nav = navigation(xy, yaw, np.zeros((4, 2)), cfg)
    # world 0: target straight ahead (bearing π, yaw π): error -3,0 → vx clipped to -1, no turn
    np.testing.assert_allclose(nav["command"][0], [-1.0, 0.0, 0.0])
    # world 1: within 0.3 m → reached, command all zero
    assert nav["reached"][1] and not nav["command"][1].any()
    # world 2: bearing +π/2, yaw π/2+0.05 → error −0.05 rad, inside the 8° dead band
    assert nav["command"][2, 2] == 0.0 and nav["command"][2, 1] == pytest.approx(0.5)
    # world 3: target behind (bearing 0, yaw 0... error 0) vs a left turn case
    assert nav["heading_error"][3] == pytest.approx(0.0)
    turn = navigation(np.array([[0.0, -3.0]]), np.array([0.0]), np.zeros((1, 2)), cfg)
    assert turn["command"][0, 2] == pytest.approx(1.0)  # bearing +π/2, clipped to 1


def test_observation_layout_at_spawn(flat_env):
    obs = flat_env.obs["policy"]
    assert obs.shape == (8, 54) and obs.dtype == np.float32
    xy, yaw = flat_env.qpos[:, :2], flat_env.spawn_pose[:, 2]
    np.testing.assert_allclose(obs[:, SLICES["gravity"]], np.tile([0, 0, -1], (8, 1)), atol=1e-6)
    np.testing.assert_allclose(obs[:, SLICES["target_error"]], -xy / 5, atol=1e-6)
    dist = np.hypot(xy[:, 0], xy[:, 1])
    np.testing.assert_allclose(obs[:, 51], np.clip(dist / 5, 0, 1), atol=1e-6)
    bearing = np.arctan2(-xy[:, 1], -xy[:, 0])
    expected = (bearing - yaw + np.pi) % (2 * np.pi) - np.pi
    np.testing.assert_allclose(obs[:, 50], expected / np.pi, atol=1e-6)
    np.testing.assert_allclose(obs[:, SLICES["command"]][:, :2], 2 * np.clip(-xy, -1, 1), atol=1e-6)
    assert not obs[:, 52:54].any()
    assert not obs[:, SLICES["joint_pos"]].any() and not obs[:, SLICES["last_action"]].any()


def test_observation_tracks_motion_and_actions(flat_env):
    env = flat_env
    yaw = env.spawn_pose[0, 2]
    teleport(env, 0, qvel=np.r_[np.cos(yaw), np.sin(yaw), 0.0, 0, 0, 0.8, np.zeros(12)])
    a = np.zeros((8, 12))
    a[0, 0] = 1.0
    r = env.step(a)
    obs = r.obs["policy"][0]
    np.testing.assert_allclose(obs[SLICES["last_action"]][0], 0.3)  # filter: 0.3 × new + 0.7 × 0
    assert obs[0] > 1.0  # forward body velocity × 2, after one step of drag
    assert obs[5] > 0.05  # yaw gyro × 0.25
    r = env.step(a)
    np.testing.assert_allclose(r.obs["policy"][0, 33], 0.3 + 0.7 * 0.3)
    a[0, 0] = 4.0  # beyond the control law's range: applied as 1, but the reward sees what was asked
    r = env.step(a)
    np.testing.assert_allclose(r.obs["policy"][0, 33], 0.3 + 0.7 * (0.3 + 0.7 * 0.3))
    assert r.state.action[0, 0] == 4.0


@pytest.mark.parametrize("clip, applied", [(None, 4.0), (2.0, 2.0)])
def test_action_clip_is_configurable(clip, applied):
    """The organisers' kit never clips: action_clip None passes the raw output into the filter."""
    env = make_env(FLAT, num_envs=2, seed=0, control={"action_clip": clip})
    a = np.zeros((2, 12))
    a[0, 1] = 4.0
    r = env.step(a)
    np.testing.assert_allclose(r.obs["policy"][0, 33 + 1], 0.3 * applied)
    np.testing.assert_allclose(env.filtered[0, 1], 0.3 * applied)


def test_reached_and_stop_ready_flags(flat_env):
    env = flat_env
    teleport(env, 3, xy=[0.1, 0.0])
    r = env.step(zeros(env))
    assert r.obs["policy"][3, 52] == 1.0 and r.obs["policy"][3, 53] == 1.0
    assert not r.obs["policy"][3, 45:48].any()
    assert r.state.task_events["centre"][3] and r.state.task_events["inner_fence"][3]
    r = env.step(zeros(env))
    assert not r.state.task_events["centre"][3]  # first time only


def test_spawn_ring_bearing_and_yaw():
    env = make_env(FLAT, num_envs=256, seed=5)
    r = np.hypot(env.qpos[:, 0], env.qpos[:, 1])
    assert r.min() >= 10.0 and r.max() <= 11.5
    bearing = np.arctan2(env.qpos[:, 1], env.qpos[:, 0])
    assert np.histogram(bearing, bins=4, range=(-np.pi, np.pi))[0].min() > 40
    assert np.histogram(env.spawn_pose[:, 2], bins=4, range=(-np.pi, np.pi))[0].min() > 40


def _facing_away_share(env) -> float:
    """Share of spawns whose heading error to the centre exceeds 120°."""
    x, y, yaw = env.spawn_pose.T
    error = wrap_angle(np.arctan2(-y, -x) - yaw)
    return float((np.abs(error) > np.radians(120)).mean())


def test_facing_away_share_over_samples_the_hard_start_only_when_asked():
    uniform = make_env(FLAT, num_envs=512, seed=5)
    asked = make_env(FLAT, num_envs=512, seed=5, curriculum={"facing_away_share": 0.5})
    assert abs(_facing_away_share(uniform) - 1 / 3) < 0.07  # uniform yaw: a third face away
    assert abs(_facing_away_share(asked) - (0.5 + 0.5 / 3)) < 0.07
    assert np.abs(asked.spawn_pose[:, 2]).max() <= np.pi  # wrapped like the uniform draw
    np.testing.assert_array_equal(uniform.spawn_pose, make_env(FLAT, num_envs=512, seed=5).spawn_pose)


def test_per_world_seeds_are_independent_of_batch_size():
    a = make_env(FLAT, num_envs=1, seed=11)
    b = make_env(FLAT, num_envs=5, seed=11)
    c = make_env(FLAT, num_envs=5, seed=12)
    np.testing.assert_array_equal(a.spawn_pose[0], b.spawn_pose[0])
    assert not np.allclose(b.spawn_pose, c.spawn_pose)
    for _ in range(20):
        ra, rb = a.step(np.full((1, 12), 0.2)), b.step(np.full((5, 12), 0.2))
    np.testing.assert_allclose(ra.obs["policy"][0], rb.obs["policy"][0], atol=1e-5)


def test_fall_by_tilt_and_body_contact(flat_env):
    env = flat_env
    roll = np.array([np.cos(np.pi / 4), np.sin(np.pi / 4), 0, 0])  # 90° roll
    teleport(env, 1, quat=roll)
    teleport(env, 2, z=0.05)  # body box in the ground
    r = env.step(zeros(env))
    assert r.terminated[1] and r.state.fell[1]
    assert r.terminated[2] and r.state.fell[2] and r.state.body_contact[2]
    assert not r.truncated[1:3].any()
    assert r.episodes is not None and set(r.episodes.env_ids) == {1, 2}
    assert r.episodes.fell.all()
    # auto-reset: the worlds are back in the ring, upright, with a fresh episode
    assert env.episode_step[1] == 0 and env.episode_step[2] == 0
    assert 10.0 <= np.hypot(*env.qpos[1, :2]) <= 11.5
    np.testing.assert_allclose(r.obs["policy"][1, 6:9], [0, 0, -1], atol=1e-6)


def test_out_of_bounds(flat_env):
    env = flat_env
    teleport(env, 4, xy=[12.6, 0.0])
    r = env.step(zeros(env))
    assert r.terminated[4] and r.state.out_of_bounds[4] and not r.state.fell[4]
    assert r.episodes.out_of_bounds.tolist() == [True]


def test_time_limit_is_a_time_out_not_a_terminal():
    env = make_env(FLAT, num_envs=3, seed=0, termination={"episode_seconds": 0.05})
    for k in range(5):
        r = env.step(zeros(env))
    assert r.truncated.all() and not r.terminated.any()
    assert r.episodes.timed_out.all() and (r.episodes.length == 5).all()
    assert (env.episode_step == 0).all()


def test_episode_records_sum_reward_terms(flat_env):
    env = flat_env
    total = np.zeros(8)
    for _ in range(30):
        r = env.step(zeros(env))
        total += r.reward
        for name, v in r.reward_terms.items():
            assert v.shape == (8,)
    np.testing.assert_allclose(env.episode_return, total)
    np.testing.assert_allclose(sum(env.term_sums.values()), total)


def test_injected_reward_function_sees_the_state():
    seen = {}

    def reward(state):
        seen["n"] = state.num_envs
        seen["dist"] = state.distance.copy()
        return state.distance * 0 + 1.5, {"constant": np.full(state.num_envs, 1.5)}

    env = make_env(FLAT, num_envs=2, seed=0, reward_fn=reward)
    r = env.step(zeros(env))
    assert seen["n"] == 2 and np.all(seen["dist"] > 9)
    np.testing.assert_allclose(r.reward, 1.5)
    assert list(r.reward_terms) == ["constant"]


def test_diverged_world_is_reset_and_counted(flat_env):
    env = flat_env
    before = env.qpos[[0, 2]].copy()
    env.qvel[5, 0] = np.nan
    r = env.step(zeros(env))
    assert r.state.diverged[5] and r.terminated[5] and env.diverged_total == 1
    assert r.reward[5] == 0.0 and np.isfinite(r.obs["policy"]).all()
    assert r.episodes.diverged.tolist() == [True]
    assert np.isfinite(env.qpos).all() and np.abs(env.qpos[[0, 2]] - before).max() < 0.05  # others unharmed


def test_bad_input_messages():
    with pytest.raises(UnknownEnvError, match="known: .*vbot_navigation_section001"):
        make_env("vbot_navigation_sectoin001")
    with pytest.raises(EnvConfigError, match="task.spawn_radiuss.*known: .*spawn_radius"):
        env_config(FLAT, task={"spawn_radiuss": (1, 2)})
    with pytest.raises(EnvConfigError, match="randomization.friction.*known: .*added_base_mass, .*terrain_friction_scale"):
        env_config(FLAT, randomization={"friction": {"low": 0.5, "high": 1.0}})  # the hook's old name
    with pytest.raises(EnvConfigError, match="termination.episode_seconds"):
        env_config(FLAT, termination={"episode_seconds": -1})
    with pytest.raises(EnvConfigError, match=r"target_moves.distance must satisfy 0 <= min <= max, got \(3.0, 1.0\)"):
        env_config(FLAT, curriculum={"target_moves": {"distance": (3.0, 1.0)}})
    env = make_env(FLAT, num_envs=2)
    with pytest.raises(ValueError, match=r"shape \(2, 12\), got \(12,\)"):
        env.step(np.zeros(12))
    bad = np.zeros((2, 12))
    bad[1, 3] = np.nan
    with pytest.raises(ValueError, match=r"NaN/inf in worlds \[1\]"):
        env.step(bad)


def test_config_is_frozen_and_hashable():
    cfg = env_config(FLAT)
    with pytest.raises(Exception):
        cfg.sim.substeps = 4
    assert cfg.config_hash() == env_config(FLAT).config_hash()
    assert cfg.config_hash() != env_config(FLAT, sim={"substeps": 4}).config_hash()


def test_domain_randomisation_hooks():
    env = make_env(FLAT, num_envs=4, seed=0, randomization={
        "terrain_friction_scale": {"low": 0.5, "high": 0.6}, "added_base_mass": {"low": 1.0, "high": 2.0},
        "push_interval_s": 0.02, "push_velocity": 1.0})
    mass = env.physics.batch.expanded("body_mass")[:, env.base_body]
    assert ((mass >= env.base_mass0 + 1.0) & (mass <= env.base_mass0 + 2.0)).all() and np.ptp(mass) > 0
    assert not env.qvel[:, :2].any()
    env.step(zeros(env))
    assert np.abs(env.qvel[:, :2]).max() < 0.05  # a push every 2 steps lands before the physics of steps 2, 4, ...
    env.step(zeros(env))
    assert np.abs(env.qvel[:, :2]).max() > 0.1  # (the robot is still airborne: nothing has braked it)
    assert env.events.names() == ["terrain_friction", "added_base_mass", "push"]
    default = make_env(FLAT, num_envs=2)
    assert default.physics.batch.expanded("body_mass") is None and default.events.names() == []


def _foot_contact_frictions(env, world: int) -> list[float]:
    _, data = env.world(world)
    feet = set(env.foot_geom_ids.tolist())
    return [float(c.friction[0]) for c in data.contact[:data.ncon] if {c.geom1, c.geom2} & feet]


def test_terrain_friction_scale_changes_the_friction_the_feet_stand_on():
    # MuJoCo uses the larger of two geoms' frictions: scaling the robot's 0.4 would change nothing
    scaled = make_env(FLAT, num_envs=3, seed=1, randomization={"terrain_friction_scale": {"low": 0.5, "high": 0.7}})
    default = make_env(FLAT, num_envs=1, seed=1)
    for env in (scaled, default):
        for _ in range(40):  # dropped from 0.30 m: standing on its feet well within 0.4 s
            env.step(zeros(env))
    per_world = [_foot_contact_frictions(scaled, w) for w in range(3)]
    assert all(per_world) and _foot_contact_frictions(default, 0)
    assert set(_foot_contact_frictions(default, 0)) == {1.0}
    for frictions in per_world:
        assert len(set(frictions)) == 1 and 0.5 <= frictions[0] <= 0.7
    assert len({f[0] for f in per_world}) == 3  # a draw per world


def test_facing_away_spawns_can_be_narrowed_to_one_side_and_the_hardest_angles():
    both = make_env(FLAT, num_envs=400, seed=6, curriculum={"facing_away_share": 1.0})
    left = make_env(FLAT, num_envs=400, seed=6, curriculum={"facing_away_share": 1.0, "facing_away_side": "left",
                                                      "facing_away_min_error": 2.8})
    right = make_env(FLAT, num_envs=400, seed=6, curriculum={"facing_away_share": 1.0, "facing_away_side": "right"})
    assert np.abs(both.spawn_heading_error).min() >= 2 * np.pi / 3 - 1e-9
    assert 0.4 < np.mean(both.spawn_heading_error > 0) < 0.6
    assert left.spawn_heading_error.min() >= 2.8 - 1e-9 and left.spawn_heading_error.max() <= np.pi
    assert right.spawn_heading_error.max() <= -2 * np.pi / 3 + 1e-9
    np.testing.assert_array_equal(both.spawn_pose[:, :2], left.spawn_pose[:, :2])  # same draws, only the yaw moved
    with pytest.raises(EnvConfigError, match="facing_away_side"):
        make_env(FLAT, num_envs=1, seed=0, curriculum={"facing_away_share": 1.0, "facing_away_side": "up"})


def test_arrived_latches_on_reaching_and_clears_with_a_new_episode(flat_env):
    env = flat_env
    teleport(env, 3, xy=[0.1, 0.0])
    assert env.step(zeros(env)).state.arrived[3]
    teleport(env, 3, xy=[2.0, 0.0])  # off the spot again: no longer reached, still arrived
    st = env.step(zeros(env)).state
    assert not st.reached[3] and st.arrived[3] and not st.arrived[[0, 1, 2]].any()
    env.reset_worlds(np.array([3]))
    assert not env.step(zeros(env)).state.arrived[3]


def test_target_moves_put_a_new_target_in_the_observation_after_a_stop():
    """A dog standing on its target for after_s sees a target `distance` away; a new episode starts at the centre."""
    moves = {"after_s": [0.2, 0.2], "distance": [2.0, 2.0], "max_moves": 1}
    env = make_env(FLAT, num_envs=4, seed=3, task={"spawn_radius": [0.0, 0.0]}, curriculum={"target_moves": moves})
    seen, arrived = [], []
    for _ in range(40):
        out = env.step(zeros(env))
        seen.append(out.obs["policy"][:, SLICES["distance"]][:, 0] * env.cfg.observation.distance_scale)
        arrived.append(out.state.arrived.copy())
    seen = np.array(seen)
    assert (seen[:15] < 0.3).all()  # standing on the centre
    moved_at = (seen > 1.0).argmax(axis=0)
    assert (moved_at == 19).all()  # 0.2 s on the target = 20 steps: the 20th step observes the new target
    assert np.array(arrived)[19].all() and not np.array(arrived)[20:].any()  # a new target: not arrived at yet
    xy = env.qpos[:, :2]
    np.testing.assert_allclose(np.hypot(*(env.task.target() - xy).T), seen[-1], atol=1e-6)
    assert (np.abs(seen[-1] - 2.0) < 0.1).all()  # drawn 2 m from where the dog stood (it barely moves)
    assert len({tuple(t) for t in env.task.target().round(6)}) == 4  # a direction of its own per world
    env.reset_worlds(np.array([0]))
    np.testing.assert_array_equal(env.task.target()[0], [0.0, 0.0])
    fixed = make_env(FLAT, num_envs=4, seed=3, task={"spawn_radius": [0.0, 0.0]})
    for _ in range(40):
        fixed.step(zeros(fixed))
    np.testing.assert_array_equal(fixed.task.target(), np.zeros((4, 2)))  # the official task never moves it


@pytest.mark.parametrize("backend", ["mujoco", "motrixsim"])
def test_motor_strength_scale_scales_the_torque_and_the_robot_sags_under_a_weaker_motor(backend):
    weak = make_env(FLAT, num_envs=2, seed=2, sim={"backend": backend},
                    randomization={"motor_strength_scale": {"low": 0.5, "high": 0.5}})
    nominal = make_env(FLAT, num_envs=2, seed=2, sim={"backend": backend})
    first = [env.step(zeros(env)) for env in (weak, nominal)]
    np.testing.assert_allclose(first[0].state.torques, 0.5 * first[1].state.torques, rtol=1e-6)  # same first state
    for _ in range(150):
        heights = [env.step(zeros(env)).state.base_height for env in (weak, nominal)]
    assert (heights[0] < heights[1] - 0.005).all()  # half the stiffness: the knees give more under its weight


def test_action_delay_steps_act_on_the_target_that_many_steps_late():
    delayed = make_env(FLAT, num_envs=3, seed=4, randomization={"action_delay_steps": {"low": 2, "high": 2}})
    prompt = make_env(FLAT, num_envs=3, seed=4)
    kick = np.zeros((3, 12))
    kick[:, 2] = 1.0  # one knee's target moves
    change = {}
    for name, env in (("delayed", delayed), ("prompt", prompt)):
        for _ in range(60):  # standing still: the knee torque holds steady
            before = env.step(zeros(env)).state.torques[:, 2]
        change[name] = [np.abs(env.step(kick).state.torques[:, 2] - before).min() for _ in range(3)]
    assert change["prompt"][0] > 5.0  # Nm: at once
    assert max(change["delayed"][:2]) < 1.0 < 5.0 < change["delayed"][2]  # two control steps later
    draws = make_env(FLAT, num_envs=64, seed=1, randomization={"action_delay_steps": {"low": 0, "high": 3}})
    assert set(draws.action_delay.tolist()) == {0, 1, 2, 3}
    with pytest.raises(EnvConfigError, match="action_delay_steps"):
        env_config(FLAT, randomization={"action_delay_steps": {"low": 0, "high": 9}})
    with pytest.raises(EnvConfigError, match="motor_strength_scale"):
        env_config(FLAT, randomization={"motor_strength_scale": {"low": 0.0, "high": 1.0}})


def test_training_curricula_live_outside_the_official_task_and_old_placements_still_load():
    assert "facing_away_share" not in env_config(FLAT).task.model_dump()  # the official task: official rules
    old = env_config(FLAT, task={"facing_away_share": 0.4, "target_moves": {"max_moves": 2}})  # as checkpoints wrote it
    assert old.curriculum.facing_away_share == 0.4 and old.curriculum.target_moves.max_moves == 2
    both = env_config(FLAT, task={"facing_away_share": 0.4}, curriculum={"facing_away_share": 0.9})
    assert both.curriculum.facing_away_share == 0.9
    with pytest.raises(EnvConfigError, match="curriculum .* stage-1 centre task"):
        env_config("vbot_navigation_section01", curriculum={"facing_away_share": 0.5})
