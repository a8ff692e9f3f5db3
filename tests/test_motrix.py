"""MotrixSim, the judges' engine, behind the physics seam: the scene it loads, the same observation
for the same state in both engines, the judges' timing, and a short evaluation in it."""

import xml.etree.ElementTree as ET

import numpy as np
import pytest

from starter_kit import env_config, make_env
from starter_kit.physics.motrix_mjcf import TERRAIN_BODY, motrix_mjcf
from starter_kit.physics.motrix import TO_WXYZ, TO_XYZW, _swap_quats
from starter_kit.scene import build_spec
from starter_kit.terrain import make_arena

from helpers import FLAT

PRETRAINED = "starter_kit_schedule/pretrained/flat_walker_kit_fast.pt"


@pytest.mark.parametrize("env_id", [FLAT, "vbot_navigation_section01", "vbot_navigation_section03"])
def test_the_scene_translation_loads_and_keeps_the_robot(env_id):
    import motrixsim

    cfg = env_config(env_id)
    text = motrix_mjcf(build_spec(cfg, make_arena(cfg)).to_xml())
    root = ET.fromstring(text)
    contacts = root.find("sensor").findall("contact")
    assert all(c.get("body2") == TERRAIN_BODY and c.get("body1") for c in contacts) and len(contacts) == 8
    assert not root.find("worldbody").findall("geom")  # every world geom moved into the terrain body
    assert 'colorspace="auto"' not in text and "\n" not in "".join(h.get("elevation", "") for h in root.iter("hfield"))
    model = motrixsim.load_mjcf_str(text)
    masses = {link.name: link.mass for link in model.get_body("base").links}
    assert masses["FR_foot"] == pytest.approx(0.0388, abs=1e-4)  # not doubled by the visual sphere
    assert sum(masses.values()) == pytest.approx(16.428, abs=1e-3)


def test_quaternion_order_round_trip():
    q = np.random.default_rng(0).normal(size=(3, 26))
    starts = np.array([0, 19])
    xyzw = _swap_quats(q.copy(), starts, TO_XYZW)
    np.testing.assert_array_equal(xyzw[:, 3:7], q[:, [4, 5, 6, 3]])
    np.testing.assert_array_equal(_swap_quats(xyzw, starts, TO_WXYZ), q)


def test_the_same_state_gives_the_same_observation_in_both_engines():
    kw = dict(num_envs=6, seed=4, observation={"height_scan": True, "privileged_critic": True})
    mj = make_env(FLAT, **kw)
    mx = make_env(FLAT, sim={"backend": "motrixsim"}, **kw)
    rng = np.random.default_rng(0)
    for _ in range(40):  # a moving, tilted, turning state of MuJoCo's
        mj.step(rng.uniform(-1, 1, (6, 12)))
    mx.qpos[:], mx.qvel[:], mx.filtered[:] = mj.qpos, mj.qvel, mj.filtered
    mx.physics.forward()
    mj.physics.forward()  # MuJoCo's geom positions after a step are those its last substep started from
    a, b = mj.observe(), mx.observe()
    assert np.abs(a["policy"][:, 21:33]).max() > 0.05  # joint velocities: a state in motion
    for group in a:
        np.testing.assert_allclose(b[group], a[group], atol=2e-5, rtol=1e-5, err_msg=group)  # float32
    np.testing.assert_allclose(mx.physics.foot_pos(), mj.physics.foot_pos(), atol=1e-5)


def test_motrixsim_is_stepped_as_the_judges_step_it():
    env = make_env(FLAT, num_envs=1, sim={"backend": "motrixsim", "iterations": 4, "tolerance": 1e-3})
    opts = env.physics.m.options  # MuJoCo's solver settings do not reach the judges' engine
    assert opts.max_iterations == 100 and opts.solver_tolerance == pytest.approx(1e-4)
    assert opts.timestep == pytest.approx(0.01)
    sim = env_config(FLAT, sim={"backend": "motrixsim"}).sim
    assert sim.steps_per_action == 1 and not sim.pd_every_substep  # one 10 ms step per action, torque held
    assert sim.describe() == "motrixsim: 1 × 10 ms physics step(s) per action, torque held"
    assert env_config(FLAT, sim={"backend": "motrixsim", "substeps": 2}).sim.steps_per_action == 2  # chosen: kept
    assert env_config(FLAT).sim.steps_per_action == 2
    assert env_config(FLAT).sim.describe().startswith("mujoco: 2 × 5 ms")


def test_standing_and_contacts_in_motrixsim():
    env = make_env(FLAT, num_envs=3, seed=1, sim={"backend": "motrixsim"})
    for _ in range(300):
        r = env.step(np.zeros((3, 12)))
    assert not r.terminated.any()
    assert 0.255 <= r.state.base_height.min() and r.state.base_height.max() <= 0.29
    assert r.state.foot_contact.all() and not r.state.body_contact.any() and not r.state.leg_contact.any()
    np.testing.assert_allclose(r.state.foot_force[..., 2].sum(axis=1), 16.428 * 9.81, rtol=0.02)
    env.qpos[0, 2] = 0.05  # the body in the ground: a fall, read from MotrixSim's contacts
    r = env.step(np.zeros((3, 12)))
    assert r.terminated[0] and r.state.body_contact[0]


def test_randomisation_hooks_reach_motrixsim():
    env = make_env(FLAT, num_envs=2, seed=0, sim={"backend": "motrixsim"},
                   randomization={"added_base_mass": {"low": 5.0, "high": 5.0}})
    for _ in range(200):
        r = env.step(np.zeros((2, 12)))
    np.testing.assert_allclose(r.state.foot_force[..., 2].sum(axis=1), (16.428 + 5.0) * 9.81, rtol=0.02)


def test_a_ten_dog_forty_second_evaluation_in_motrixsim():
    from starter_kit_schedule.trainer.evaluate import evaluate

    result = evaluate(PRETRAINED, episodes=10, seed=3, env_overrides={"sim": {"backend": "motrixsim"}})
    assert result.simulator.startswith("motrixsim: 1 × 10 ms")
    assert result.episodes == 10 and result.official is not None
    assert result.reach_centre_rate >= 0.9  # it walks there in the judges' engine (standing is another matter)
    lengths = result.env_steps / 10
    assert lengths > 900  # episodes run on after the arrival at ~7 s, until a fall or 40 s


def test_a_split_batch_steps_each_world_in_its_own_engine():
    """sim.motrix_share: the last share of the worlds steps in MotrixSim and the rest in MuJoCo; each
    world's trajectory (state, contacts, terminations) is what its own engine alone gives it."""
    kw = dict(num_envs=6, seed=4, observation={"height_scan": True})
    one_step = {"substeps": 1}
    split = make_env(FLAT, sim={**one_step, "motrix_share": 0.5}, **kw)
    mj = make_env(FLAT, sim=one_step, **kw)
    mx = make_env(FLAT, sim={**one_step, "backend": "motrixsim"}, **kw)
    rng = np.random.default_rng(0)
    for _ in range(60):
        a = rng.uniform(-1, 1, (6, 12))
        rs, rj, rx = split.step(a), mj.step(a), mx.step(a)
        for got, want in ((rs.state.base_pos[:3], rj.state.base_pos[:3]), (rs.state.base_pos[3:], rx.state.base_pos[3:]),
                          (rs.obs["policy"][:3], rj.obs["policy"][:3]), (rs.obs["policy"][3:], rx.obs["policy"][3:]),
                          (rs.state.foot_force[:3], rj.state.foot_force[:3]), (rs.state.foot_force[3:], rx.state.foot_force[3:])):
            np.testing.assert_allclose(got, want, atol=1e-6)
        np.testing.assert_array_equal(rs.terminated, np.r_[rj.terminated[:3], rx.terminated[3:]])
    assert np.abs(rj.state.base_pos[3:] - rx.state.base_pos[3:]).max() > 1e-3  # the engines differ: the split matters
    assert split.cfg.sim.describe() == "mujoco (50% of the worlds in motrixsim): 1 × 10 ms physics step(s) per action, torque held"


def test_randomisation_hooks_reach_both_parts_of_a_split_batch():
    env = make_env(FLAT, num_envs=4, seed=0, sim={"substeps": 1, "motrix_share": 0.5},
                   randomization={"added_base_mass": {"low": 5.0, "high": 5.0}})
    for _ in range(200):
        r = env.step(np.zeros((4, 12)))
    np.testing.assert_allclose(r.state.foot_force[..., 2].sum(axis=1), (16.428 + 5.0) * 9.81, rtol=0.02)
    assert [type(p).__name__ for p in env.physics.parts] == ["MujocoPhysics", "MotrixPhysics"]


@pytest.mark.parametrize("sim, why", [({"motrix_share": 0.5}, "needs sim.backend 'mujoco' and sim.substeps 1"),
                                      ({"motrix_share": 0.5, "substeps": 1, "backend": "motrixsim"}, "sim.backend 'mujoco'")])
def test_a_split_batch_needs_the_judges_timing(sim, why):
    from starter_kit.config import EnvConfigError

    with pytest.raises(EnvConfigError, match=why):
        env_config(FLAT, sim=sim)
    with pytest.raises(EnvConfigError, match="no sim.motrix_share"):
        env_config("vbot_navigation_section01", sim={"motrix_share": 0.25, "substeps": 1},
                   terrain={"levels": {"count": 3}})
