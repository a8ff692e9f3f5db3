"""The VBot model: figures from spec §1, standing, joint limits."""

import numpy as np
import pytest

from starter_kit import env_config, make_env
from starter_kit.scene import JOINT_NAMES, build_model
from starter_kit.terrain import make_arena

from conftest import FLAT, zeros


@pytest.fixture(scope="module")
def model():
    cfg = env_config(FLAT)
    return build_model(cfg, make_arena(cfg))


def test_mass_and_structure(model):
    base = model.body("base").id
    assert model.body_subtreemass[base] == pytest.approx(16.27, abs=0.05)
    assert model.body_mass[base] == pytest.approx(9.016)
    assert model.nu == 12 and model.nq == 19
    assert [model.joint(model.actuator_trnid[i, 0]).name for i in range(12)] == list(JOINT_NAMES)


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


def test_collision_geometry(model):
    np.testing.assert_allclose(model.geom("base_main").size, [0.133, 0.101, 0.069])
    np.testing.assert_allclose(model.geom("base_head").pos, [0.184, 0, 0.166])
    assert model.geom("FR_foot").size[0] == pytest.approx(0.021)
    # robot geoms never collide with each other
    robot = [i for i in range(model.ngeom) if model.geom_bodyid[i] != 0 and model.geom_contype[i]]
    assert all(model.geom_conaffinity[i] == 0 for i in robot)


def test_zero_action_stands_for_ten_seconds():
    env = make_env(FLAT, num_envs=4, seed=1)
    heights = []
    for _ in range(1000):  # 10 s at 100 Hz
        r = env.step(zeros(env))
        assert not r.terminated.any() and not r.truncated.any()
        heights.append(r.state.base_height.copy())
    heights = np.array(heights)[100:]  # after one second of settling
    assert heights.min() >= 0.26 and heights.max() <= 0.29
    assert np.ptp(heights[-100:], axis=0).max() < 1e-3  # at rest, not drifting
    assert r.state.foot_contact.all()
    np.testing.assert_allclose(r.state.foot_force[..., 2].sum(axis=1), 16.27 * 9.81, rtol=0.02)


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
