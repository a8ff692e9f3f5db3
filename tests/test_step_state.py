"""StepState on demand: derived fields are computed only when a reward reads them, within the step."""

import numpy as np
import pytest

from starter_kit import make_env
from starter_kit.state import FIELDS, StepState

from helpers import FLAT, zeros
from reward_states import state as hand_state


def test_a_lazy_field_is_computed_once_on_first_read_and_a_sealed_state_computes_nothing():
    calls = []
    fields = {k: getattr(hand_state(), k) for k in FIELDS - {"foot_height", "joint_acc"}}
    s = StepState({"foot_height": lambda: calls.append(1) or np.ones((2, 4)),
                   "joint_acc": lambda: calls.append(2) or np.zeros((2, 12))}, **fields)
    assert calls == []
    np.testing.assert_array_equal(s.foot_height, 1.0)
    np.testing.assert_array_equal(s.foot_height, 1.0)
    assert calls == [1]
    s.seal()
    with pytest.raises(AttributeError, match="joint_acc was not read during its step"):
        s.joint_acc
    assert calls == [1]


def test_a_state_names_what_is_unknown_missing_or_given_twice():
    fields = {k: getattr(hand_state(), k) for k in FIELDS}
    with pytest.raises(TypeError, match=r"unknown fields \['speed'\]"):
        StepState(speed=1.0, **fields)
    with pytest.raises(TypeError, match=r"missing \['dt'\]"):
        StepState(**{k: v for k, v in fields.items() if k != "dt"})
    with pytest.raises(TypeError, match=r"given and lazy \['dt'\]"):
        StepState({"dt": lambda: 0.01}, **fields)


def test_the_env_computes_foot_heights_only_for_a_reward_that_reads_them():
    def blind(s):
        return np.zeros(s.num_envs), {}

    seen = {}

    def feet(s):
        seen["height"] = s.foot_height.copy()
        seen["acc"] = s.joint_acc.copy()
        return np.zeros(s.num_envs), {}

    for reward in (blind, feet):
        env = make_env(FLAT, num_envs=3, seed=0, reward_fn=reward)
        calls = []
        original = env._foot_height
        env._foot_height = lambda pos: calls.append(1) or original(pos)
        prev_vel = env.qvel[:, 6:].copy()
        r = env.step(zeros(env))
        assert len(calls) == (reward is feet)
        with pytest.raises(AttributeError, match="not read during its step"):
            r.state.foot_vel  # nobody read it during the step
    # standing on flat ground at z = 0: the feet's centres are their radius above it
    np.testing.assert_allclose(seen["height"], r.state.foot_pos[:, :, 2], atol=1e-9)
    np.testing.assert_allclose(seen["acc"], (r.state.joint_vel - prev_vel) / env.dt, atol=1e-9)
