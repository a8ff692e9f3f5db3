"""The left-right mirror: maps are involutions, and a mirrored world really evolves as the mirror."""

import numpy as np
import pytest

from starter_kit import make_env, symmetry
from starter_kit.config import ObservationConfig

from helpers import FLAT


def test_maps_are_signed_permutations_and_their_own_inverse():
    env = make_env(FLAT, num_envs=1, seed=0, observation={"height_scan": True})
    maps = {**env.mirror_maps(), "actions": symmetry.action_map()}
    assert sorted(maps) == ["actions", "critic", "height_scan", "policy"]
    rng = np.random.default_rng(0)
    for name, (perm, sign) in maps.items():
        assert sorted(perm) == list(range(len(perm))), name
        assert set(np.abs(sign)) == {1.0}, name
        x = rng.normal(size=(3, len(perm)))
        np.testing.assert_array_equal(symmetry.mirror(symmetry.mirror(x, maps[name]), maps[name]), x)


def test_map_by_hand():
    perm, sign = symmetry.action_map()
    a = np.zeros(12)
    a[0], a[1] = 0.7, 0.4  # FR hip, FR thigh
    m = symmetry.mirror(a, (perm, sign))
    assert m[3] == -0.7 and m[4] == 0.4 and np.count_nonzero(m) == 2  # FL hip flips, FL thigh keeps
    obs = np.zeros(54)
    obs[5], obs[45:48], obs[50] = 0.3, (1.0, 0.5, 0.2), 0.25  # turning left toward a target on the left
    m = symmetry.mirror(obs, symmetry.policy_map())
    assert m[5] == -0.3 and m[45:48].tolist() == [1.0, -0.5, -0.2] and m[50] == -0.25
    scan = symmetry.height_scan_map(ObservationConfig())
    grid = np.arange(50.0).reshape(10, 5)
    np.testing.assert_array_equal(symmetry.mirror(grid.ravel(), scan).reshape(10, 5), grid[:, ::-1])


def test_asymmetric_scan_grid_or_unknown_group_refused():
    with pytest.raises(ValueError, match="height_scan_y"):
        symmetry.height_scan_map(ObservationConfig(height_scan_y=(0.0, 0.1)))
    with pytest.raises(ValueError, match="lidar"):
        symmetry.observation_maps({"policy": 54, "lidar": 8}, ObservationConfig())


def mirror_world(env, src, dst):
    """World dst := the mirror image of world src (positions, orientation, joints, velocities)."""
    q, v = env.qpos[src].copy(), env.qvel[src].copy()
    joints = symmetry.action_map()
    env.qpos[dst, 0:3] = q[0:3] * (1, -1, 1)
    env.qpos[dst, 3:7] = q[3:7] * (1, -1, 1, -1)  # the quaternion of M R M
    env.qpos[dst, 7:19] = symmetry.mirror(q[7:19], joints)
    env.qvel[dst, 0:3] = v[0:3] * (1, -1, 1)
    env.qvel[dst, 3:6] = v[3:6] * (-1, 1, -1)  # angular velocity is an axial vector
    env.qvel[dst, 6:18] = symmetry.mirror(v[6:18], joints)


def symmetric_robot(env):
    """Make every world's robot exactly left-right symmetric. The organisers' robot is not quite
    (base COM y 0.28 mm, base Ixy and Iyz, knee plates at y 0.014268 / -0.014448), and a mirrored
    world drifts from the mirror through those alone; with them removed, only a wrong map can."""
    import mujoco

    m, b = env.model, env.physics.batch
    base = m.body("base").id
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, m.body_iquat[base])
    R = R.reshape(3, 3)
    full = R @ np.diag(m.body_inertia[base]) @ R.T
    full[0, 1] = full[1, 0] = full[1, 2] = full[2, 1] = 0.0  # the products that couple y
    moments, axes = np.linalg.eigh(full)
    axes *= np.sign(np.linalg.det(axes))
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, axes.ravel())
    ipos, iquat, inertia, gpos = (b.expand(f) for f in ("body_ipos", "body_iquat", "body_inertia", "geom_pos"))
    ipos[:, base, 1] = 0.0
    iquat[:, base], inertia[:, base] = quat, moments
    for leg in ("FR", "FL", "RR", "RL"):
        plate = m.geom(f"{leg}_knee_plate_out").id
        gpos[:, plate, 1] = -gpos[:, m.geom(f"{leg}_knee_plate_in").id, 1]
    b.set_const(np.arange(env.num_envs))


def test_mirrored_world_evolves_as_the_mirror_of_the_original():
    env = make_env(FLAT, num_envs=2, seed=3, observation={"height_scan": True})
    symmetric_robot(env)
    env.reset()
    rng = np.random.default_rng(1)
    env.qpos[0, 7:19] += rng.uniform(-0.2, 0.2, 12)
    env.qvel[0] = rng.normal(0, 0.5, 18)
    mirror_world(env, 0, 1)
    maps, act = env.mirror_maps(), symmetry.action_map()
    for _ in range(60):
        a0 = rng.uniform(-1, 1, 12)
        r = env.step(np.stack([a0, symmetry.mirror(a0, act)]))
        assert not r.terminated.any()
        for group, m in maps.items():
            np.testing.assert_allclose(r.obs[group][1], symmetry.mirror(r.obs[group][0], m), atol=1e-6, err_msg=group)
    assert np.abs(r.obs["policy"][0, 9:21]).max() > 0.05  # it moved: the check compared real motion


def test_a_policy_played_in_the_mirror_drives_the_mirror_world_as_the_policy_drives_the_original():
    env = make_env(FLAT, num_envs=2, seed=5, observation={"height_scan": True})
    symmetric_robot(env)
    env.reset()
    mirror_world(env, 0, 1)
    w = np.random.default_rng(2).normal(0, 0.3, (54, 12))
    policy = lambda o: np.tanh(o["policy"] @ w)  # noqa: E731  (lopsided: a random linear map)
    played = symmetry.mirrored_policy(policy, env.mirror_maps())
    obs = env.step(np.zeros((2, 12))).obs  # observations of the mirrored pair (reset's predate it)
    np.testing.assert_allclose(symmetry.mirrored_policy(played, env.mirror_maps())(obs), policy(obs), atol=1e-12)
    for _ in range(40):
        r = env.step(np.stack([policy(obs)[0], played(obs)[1]]))
        obs = r.obs
        np.testing.assert_allclose(obs["policy"][1], symmetry.mirror(obs["policy"][0], symmetry.policy_map()), atol=1e-5)
    assert np.abs(obs["policy"][0, 9:21]).max() > 0.05
