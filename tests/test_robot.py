"""The VBot model against the organisers' figures (spec §1, corrected hip/thigh COM signs), body by
body; its contacts and self-collisions; standing and joint limits."""

import mujoco
import numpy as np
import pytest

from starter_kit import env_config, make_env
from starter_kit.scene import BODY_GEOMS, JOINT_NAMES, build_model
from starter_kit.terrain import make_arena

from helpers import FLAT, zeros

# spec §1, typed from the table (FR figures; left legs mirror y, rear legs mirror x)
HIP = dict(mass=0.079643, com=(-0.027882, 0.015355, 0.0), inertia=(8.72171e-5, 7.7874e-5, 2.29089e-5))
HIP_QUAT = {"FR": (-0.137609, 0.678417, 0.233155, 0.682973), "FL": (0.137609, 0.678417, -0.233155, 0.682973),
            "RR": (0.233155, 0.682973, -0.137609, 0.678417), "RL": (-0.233155, 0.682973, 0.137609, 0.678417)}
HIP_COM = {"FR": (-0.027882, 0.015355, 0), "FL": (-0.027882, -0.015355, 0), "RR": (0.027882, 0.015355, 0),
           "RL": (0.027882, -0.015355, 0)}
THIGH_COM = {"R": (-0.000498, 0.038065, -0.024467), "L": (-0.000498, -0.038065, -0.024467)}
THIGH_QUAT = {"R": (0.975282, -0.219111, 0.024734, 0.0142991), "L": (0.975282, 0.219111, 0.024734, -0.0142991)}
SIGN = {"FR": (1, -1), "FL": (1, 1), "RR": (-1, -1), "RL": (-1, 1)}


@pytest.fixture(scope="module")
def model():
    cfg = env_config(FLAT)
    return build_model(cfg, make_arena(cfg))


def same_rotation(q1, q2):
    return abs(abs(float(np.dot(q1, q2))) - 1.0) < 1e-5  # q and -q are one rotation


def test_every_body_matches_the_spec(model):
    base = model.body("base")
    assert base.mass[0] == pytest.approx(9.016326)
    np.testing.assert_allclose(base.ipos, [0.026103, 0.000278, 0.024686])
    # the full base inertia, rebuilt from MuJoCo's principal axes
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, base.iquat)
    R = R.reshape(3, 3)
    full = R @ np.diag(base.inertia) @ R.T
    want = np.array([[0.060632, -0.0002, -0.033265], [-0.0002, 0.144345, -0.000044], [-0.033265, -0.000044, 0.125819]])
    np.testing.assert_allclose(full, want, atol=2e-7)
    for leg, (sx, sy) in SIGN.items():
        side = "R" if sy < 0 else "L"
        hip, thigh, calf, foot = (model.body(f"{leg}_{p}") for p in ("hip", "thigh", "calf", "foot"))
        np.testing.assert_allclose(hip.pos, [sx * 0.18453, sy * 0.051, 0])
        np.testing.assert_allclose(thigh.pos, [0, sy * 0.0975, 0])
        np.testing.assert_allclose(calf.pos, [0, 0, -0.1985])
        np.testing.assert_allclose(foot.pos, [0, 0, -0.214])
        assert hip.mass[0] == pytest.approx(0.079643) and thigh.mass[0] == pytest.approx(1.55038)
        assert calf.mass[0] == pytest.approx(0.183986)
        np.testing.assert_allclose(hip.ipos, HIP_COM[leg], atol=1e-9)
        np.testing.assert_allclose(thigh.ipos, THIGH_COM[side], atol=1e-9)
        np.testing.assert_allclose(calf.ipos, [0.00261631, 0, -0.125302], atol=1e-9)
        # the hip and thigh centres of mass lie inboard (towards the robot's middle)
        assert np.sign(hip.ipos[1]) == -sy and np.sign(thigh.ipos[1]) == -sy
        np.testing.assert_allclose(hip.inertia, [8.72171e-5, 7.7874e-5, 2.29089e-5], rtol=1e-5)
        np.testing.assert_allclose(thigh.inertia, [6.79074e-3, 5.86921e-3, 2.04705e-3], rtol=1e-5)
        np.testing.assert_allclose(calf.inertia, [1.25035e-3, 1.2368e-3, 3.55485e-5], rtol=1e-5)
        assert same_rotation(hip.iquat, np.array(HIP_QUAT[leg]) / np.linalg.norm(HIP_QUAT[leg]))
        assert same_rotation(thigh.iquat, np.array(THIGH_QUAT[side]) / np.linalg.norm(THIGH_QUAT[side]))
        q = np.array([0.706944, -0.0151852, -0.0151852, 0.706944])
        assert same_rotation(calf.iquat, q / np.linalg.norm(q))
        # the foot: its sphere at the default density 1000 kg/m³
        assert foot.mass[0] == pytest.approx(1000 * 4 / 3 * np.pi * 0.021**3, rel=1e-6)
        assert foot.mass[0] == pytest.approx(0.0388, abs=5e-5)


def test_whole_robot(model):
    base = model.body("base").id
    assert model.body_subtreemass[base] == pytest.approx(16.428, abs=0.001)
    assert model.nu == 12 and model.nq == 19
    assert [model.joint(model.actuator_trnid[i, 0]).name for i in range(12)] == list(JOINT_NAMES)


def test_collision_primitives_and_contact_defaults(model):
    robot = [i for i in range(model.ngeom) if model.body_rootid[model.geom_bodyid[i]] == model.body("base").id
             and (model.geom_contype[i] or model.geom_conaffinity[i])]
    # the spec's table: 8 on the base, 5 on each thigh, 4 on each calf, 4 feet
    assert len(robot) == 8 + 4 * (5 + 4 + 1)
    for i in robot:
        assert model.geom_contype[i] == 1 and model.geom_conaffinity[i] == 1
        assert model.geom_margin[i] == pytest.approx(0.001)
        assert model.geom_friction[i, 0] == pytest.approx(0.4) and model.geom_condim[i] == 3
        np.testing.assert_allclose(model.geom_solref[i], [0.02, 1.0])
        np.testing.assert_allclose(model.geom_solimp[i], [0.9, 0.95, 0.001, 0.5, 2.0])
    np.testing.assert_allclose(model.geom("collision_middle_box").size, [0.133329, 0.101205, 0.068913])
    np.testing.assert_allclose(model.geom("collision_head_box").pos, [0.18389, 0, 0.16552])
    np.testing.assert_allclose(model.geom("FL_knee_motor").pos, [0, -0.02351, -0.000177])  # mirrored for a left leg
    np.testing.assert_allclose(model.geom("RR_knee_motor").pos, [0, 0.02351, -0.000177])  # rear = front, same side
    assert model.geom_type[model.geom("FR_knee_motor").id] == mujoco.mjtGeom.mjGEOM_CYLINDER
    assert model.geom("FR_foot").size[0] == pytest.approx(0.021)
    assert BODY_GEOMS == ("collision_middle_box", "collision_head_box")


def _contacts(model, qpos):
    d = mujoco.MjData(model)
    d.qpos[:] = qpos
    mujoco.mj_forward(model, d)
    base = model.body("base").id
    pairs = set()
    for c in d.contact[:d.ncon]:
        b1, b2 = model.geom_bodyid[c.geom1], model.geom_bodyid[c.geom2]
        if model.body_rootid[b1] == base and model.body_rootid[b2] == base:
            pairs.add(tuple(sorted((model.body(b1).name, model.body(b2).name))))
    return pairs


def test_self_collisions(model):
    """Decided: as in the organisers' file, the robot collides with itself except a body with its
    parent (MuJoCo's filter): none at the default pose; a leg folded onto the head, or a front foot
    swung back onto the rear leg, does."""
    home = model.key("home").qpos.copy()
    home[2] = 2.0  # in the air: only self-contacts
    assert _contacts(model, home) == set()
    fr = 7 + list(JOINT_NAMES).index("FR_hip_joint")

    def pose(hip, thigh, calf):
        q = home.copy()
        q[fr:fr + 3] = hip, thigh, calf
        return _contacts(model, q)

    assert ("FR_calf", "base") in pose(-0.733, -1.559, -2.639)  # knee shut, thigh up: the calf on the head box
    assert ("FR_foot", "RR_thigh") in pose(0.0, 1.85, -0.785)  # front foot swung back onto the rear thigh
    # a thigh and its own calf (parent and child) never touch, even with the knee shut
    assert not any({"FR_thigh", "FR_calf"} == set(p) for p in pose(0.0, 0.9, -2.639))


def test_joint_figures(model):
    hip, front, rear, calf = (model.joint(n) for n in ("FR_hip_joint", "FL_thigh_joint", "RR_thigh_joint", "RL_calf_joint"))
    np.testing.assert_allclose(hip.range, [-0.733, 0.733])
    np.testing.assert_allclose(front.range, [-1.559, 3.130])
    np.testing.assert_allclose(rear.range, [-0.512, 4.177])
    np.testing.assert_allclose(calf.range, [-2.639, -0.785])
    assert model.dof_armature[calf.dofadr[0]] == pytest.approx(0.04)
    assert model.dof_armature[hip.dofadr[0]] == pytest.approx(0.0043)
    assert model.dof_damping[hip.dofadr[0]] == pytest.approx(0.1)
    assert model.dof_frictionloss[front.dofadr[0]] == pytest.approx(0.2)
    np.testing.assert_allclose(model.actuator_ctrlrange[:3], [[-17, 17], [-17, 17], [-34, 34]])
    np.testing.assert_allclose(model.jnt_axis[hip.id], [1, 0, 0])
    np.testing.assert_allclose(model.jnt_axis[calf.id], [0, 1, 0])


def test_zero_action_stands_for_ten_seconds():
    env = make_env(FLAT, num_envs=4, seed=1)
    heights = []
    for _ in range(1000):  # 10 s at 100 Hz
        r = env.step(zeros(env))
        assert not r.terminated.any() and not r.truncated.any()
        heights.append(r.state.base_height.copy())
    heights = np.array(heights)[100:]  # after one second of settling
    assert heights.min() >= 0.255 and heights.max() <= 0.29
    assert np.ptp(heights[-100:], axis=0).max() < 1e-3  # at rest, not drifting
    assert r.state.foot_contact.all()
    np.testing.assert_allclose(r.state.foot_force[..., 2].sum(axis=1), 16.428 * 9.81, rtol=0.02)


def test_joint_limits_hold_under_random_actions():
    env = make_env(FLAT, num_envs=16, seed=2)
    rng = np.random.default_rng(0)
    lo, hi = env.joint_limits[:, 0], env.joint_limits[:, 1]
    worst = 0.0
    for _ in range(400):
        r = env.step(rng.uniform(-1, 1, (16, 12)))
        q = r.state.joint_pos
        worst = max(worst, float(np.max(lo - q)), float(np.max(q - hi)))
        assert (np.abs(r.state.torques) <= env.torque_limit + 1e-9).all()
    assert worst < 0.03  # MuJoCo limits are soft: a few centiradians at most
