"""Each reward term on hand-built states."""

import numpy as np
import pytest

from reward_library.terms import TERMS

from reward_states import state


def term(name, s, **params):
    t = TERMS[name]
    return t.fn(s, **t.params.model_validate(params).model_dump())


def test_progress_is_speed_toward_the_target():
    s = state(prev_distance=np.array([5.0, 5.0]), distance=np.array([4.99, 5.01]))
    np.testing.assert_allclose(term("progress", s), [1.0, -1.0])


def test_progress_can_be_gated_by_alignment():
    # Three dogs gain 1 m/s on the target: facing it (paid in full), turned 60° (cos² = 0.25), facing
    # away (sliding toward it while turning round earns nothing); the gate is off within 1 m.
    s = state(n=3, heading_error=np.array([0.0, np.pi / 3, 2.5]), prev_distance=np.full(3, 5.0),
              distance=np.full(3, 4.99))
    np.testing.assert_allclose(term("progress", s, align_exponent=2.0), [1.0, 0.25, 0.0], atol=1e-9)
    np.testing.assert_allclose(term("progress", s), [1.0, 1.0, 1.0])  # ungated by default
    near = state(n=1, heading_error=np.array([2.5]), prev_distance=np.array([0.51]), distance=np.array([0.5]))
    np.testing.assert_allclose(term("progress", near, align_exponent=2.0, align_min_distance=1.0), [1.0])


def test_approach_velocity_and_its_gate():
    s = state(lin_vel_world=np.array([[1.5, 0, 0], [0, 0, 0]]))
    v = term("approach_velocity", s, max_speed=1.5, gain=5.0, sigma=0.5)
    assert v[0] == pytest.approx(1.0) and v[1] == pytest.approx(np.exp(-1.5**2 / 0.5))
    assert not term("approach_velocity", state(reached=np.array([True, True]))).any()


def test_approach_velocity_ramps_its_desired_speed_at_launch():
    # Both dogs run at 1.5 m/s toward the target; 0.5 s and 3 s into the episode with a 1.5 s ramp the
    # desired speeds are 0.5 and 1.5 m/s: the early sprint is off the kernel's peak, the later cruise on it.
    s = state(lin_vel_world=np.array([[1.5, 0, 0], [1.5, 0, 0]]), episode_step=np.array([50, 300]))
    v = term("approach_velocity", s, max_speed=1.5, gain=5.0, sigma=0.5, ramp_time=1.5)
    np.testing.assert_allclose(v, [np.exp(-1.0 / 0.5), 1.0])


def test_approach_velocity_asks_for_less_speed_while_facing_away():
    # Three dogs stand still 5 m out: one faces the target, one is turned 60° (g = cos² = 0.25: a
    # quarter of the speed asked, a quarter of the pay), one faces away and earns nothing.
    s = state(n=3, heading_error=np.array([0.0, np.pi / 3, 2.5]), distance=np.full(3, 5.0))
    v = term("approach_velocity", s, max_speed=2.0, gain=5.0, sigma=0.5, align_exponent=2.0)
    np.testing.assert_allclose(v, [np.exp(-4.0 / 0.5), 0.25 * np.exp(-0.25 / 0.5), 0.0], atol=1e-12)
    ungated = term("approach_velocity", s, max_speed=2.0, gain=5.0, sigma=0.5)
    np.testing.assert_allclose(ungated, np.exp(-4.0 / 0.5))
    # Near the target the bearing swings as the dog arrives: the gate is off there.
    near = state(n=2, heading_error=np.array([2.5, 2.5]), distance=np.array([0.6, 1.5]),
                 target_error=np.array([[0.6, 0.0], [1.5, 0.0]]))
    v = term("approach_velocity", near, max_speed=2.0, gain=1.0, sigma=0.5, align_exponent=2.0, align_min_distance=1.0)
    np.testing.assert_allclose(v, [np.exp(-0.36 / 0.5), 0.0], atol=1e-12)


def test_arrival_speed_excess_costs_only_speed_beyond_the_braking_envelope():
    # envelope 0.2 + sqrt(2 * 1.0 * d): 1.2 m/s at 0.5 m, 0.2 on the target, 2.2 at 2 m
    s = state(3, distance=np.array([0.5, 0.0, 2.0]),
              lin_vel_world=np.array([[1.0, 1.0, 0.0], [0.0, -0.5, 0.0], [1.5, 0.0, 0.0]]))
    np.testing.assert_allclose(term("arrival_speed_excess", s, decel=1.0, min_speed=0.2),
                               [np.sqrt(2.0) - 1.2, 0.3, 0.0])


def test_drift_after_arrival_costs_the_metres_beyond_the_closest_approach_once_arrived():
    # arrived (closest 0.05) and crept to 0.35, out of the circle; arrived and on its closest point;
    # never arrived (closest 0.8); arriving on this very step (closest is the current distance)
    s = state(4, distance=np.array([0.35, 0.05, 1.2, 0.25]), min_distance=np.array([0.05, 0.05, 0.8, 0.4]),
              arrived=np.array([True, True, False, True]))
    np.testing.assert_allclose(term("drift_after_arrival", s), [0.3, 0.0, 0.0, 0.0])


def test_fine_position_pays_only_once_reached():
    s = state(distance=np.array([0.35, 0.1]), reached=np.array([False, True]))
    v = term("fine_position", s, sigma=0.05)
    assert v[0] == 0.0 and v[1] == pytest.approx(np.exp(-0.01 / 0.05))


def test_heading_kernel_and_distance_gate():
    s = state(heading_error=np.array([0.0, 1.0]), distance=np.array([5.0, 5.0]))
    np.testing.assert_allclose(term("heading", s, sigma=0.5), [1.0, np.exp(-2.0)])
    assert not term("heading", state(distance=np.array([0.2, 0.2])), min_distance=0.5).any()


def test_stability_terms():
    s = state(projected_gravity=np.array([[0.1, 0.2, -0.97], [0, 0, -1]]),
              lin_vel_world=np.array([[0, 0, 0.5], [0, 0, 0]]), ang_vel_body=np.array([[1.0, 2.0, 5.0], [0, 0, 0]]),
              base_height=np.array([0.16, 0.26]))
    np.testing.assert_allclose(term("orientation", s), [0.05, 0.0])
    np.testing.assert_allclose(term("lin_vel_z", s), [0.25, 0.0])
    np.testing.assert_allclose(term("ang_vel_xy", s), [5.0, 0.0])  # yaw rate is not penalised
    np.testing.assert_allclose(term("base_height", s, target=0.26), [0.01, 0.0])
    spin = state(3, yaw_rate=np.array([1.0, -2.5, 4.0]))
    np.testing.assert_allclose(term("yaw_rate_excess", spin, max_rate=1.5), [0.0, 1.0, 6.25])
    dive = state(3, projected_gravity=np.array([[0.2, 0.0, -0.98], [0.3, 0.4, -0.87], [0.0, -0.6, -0.8]]))
    np.testing.assert_allclose(term("tilt_excess", dive, max_tilt=0.25), [0.0, 0.25, 0.35])


def test_effort_terms():
    s = state(torques=np.full((2, 12), 2.0), joint_vel=np.full((2, 12), 1.0), joint_acc=np.full((2, 12), 10.0),
              filtered_action=np.full((2, 12), 0.5), prev_filtered_action=np.full((2, 12), 0.25))
    assert term("torques", s)[0] == pytest.approx(48.0)
    assert term("joint_vel", s)[0] == pytest.approx(12.0)
    assert term("joint_acc", s)[0] == pytest.approx(1200.0)
    assert term("action_rate", s)[0] == pytest.approx(12 * 0.0625)
    raw = np.zeros((2, 12))
    raw[0, :3] = [1.5, -3.0, 0.9]  # only what lies beyond the ±1 clip costs
    np.testing.assert_allclose(term("action_excess", state(action=raw)), [0.25 + 4.0, 0.0])
    # under a ±2 clip (the stairs' control law) only -3.0 lies beyond it
    np.testing.assert_allclose(term("action_excess", state(action=raw), limit=2.0), [1.0, 0.0])


def test_hip_splay_charges_the_hips_off_their_default_only():
    q = np.zeros((2, 12))
    q[0, [0, 3, 6, 9]] = [0.5, -0.5, 0.1, 0.0]
    q[1, [1, 2, 4, 5, 7, 8, 10, 11]] = 1.0  # thighs and calves anywhere: no charge
    np.testing.assert_allclose(term("hip_splay", state(joint_pos=q, default_joint_pos=np.zeros(12))), [0.51, 0.0])


def test_feet_stumble_counts_the_feet_pushed_more_sideways_than_up():
    force = np.zeros((2, 4, 3))
    force[0] = [[30.0, 0, 10], [0, 5, 40], [3, 4, 2], [0, 0, 60]]  # against a riser, on a tread, 5 N sideways on 2 N up
    force[1, :, 2] = 40.0  # standing: every foot pushed up
    contact = np.array([[True, True, True, True], [True, True, True, True]])
    np.testing.assert_allclose(term("feet_stumble", state(foot_force=force, foot_contact=contact), ratio=2.0), [2.0, 0.0])
    lifted = contact.copy()
    lifted[0, 0] = False  # a foot off the ground does not stumble whatever its (stale) force
    assert term("feet_stumble", state(foot_force=force, foot_contact=lifted), ratio=2.0)[0] == 1.0


def test_feet_air_time_pays_swings_while_walking_only():
    first = np.array([[True, False, False, True]] * 2)
    air = np.array([[0.4, 0.0, 0.0, 0.1]] * 2)
    moving = state(feet_first_contact=first, feet_air_time=air, lin_vel_world=np.array([[1.0, 0, 0], [0.1, 0, 0]]))
    v = term("feet_air_time", moving, target=0.2, max_time=0.5, min_speed=0.3)
    assert v[0] == pytest.approx((0.4 - 0.2) + (0.1 - 0.2)) and v[1] == 0.0  # marching in place earns nothing
    capped = state(feet_first_contact=first, feet_air_time=np.full((2, 4), 2.0), lin_vel_world=np.tile([1.0, 0, 0], (2, 1)))
    assert term("feet_air_time", capped, target=0.2, max_time=0.5)[0] == pytest.approx(2 * 0.3)


def test_foot_slip_and_clearance():
    vel = np.zeros((2, 4, 3))
    vel[:, 0, 0] = 2.0
    contact = np.array([[True, True, True, True], [False, True, True, True]])
    s = state(foot_vel=vel, foot_contact=contact, foot_height=np.full((2, 4), 0.02))
    np.testing.assert_allclose(term("foot_slip", s), [4.0, 0.0])
    np.testing.assert_allclose(term("foot_clearance", s, target=0.06), [0.0, (0.04**2) * 2.0])


def test_safety_terms():
    s = state(fell=np.array([True, False]), timed_out=np.array([False, True]),
              leg_contact=np.array([[True, False, True] + [False] * 5, [False] * 8]))
    np.testing.assert_allclose(term("termination", s), [1.0, 0.0])  # a time-out is not punished
    np.testing.assert_allclose(term("alive", s), [0.0, 1.0])
    np.testing.assert_allclose(term("leg_collision", s), [2.0, 0.0])
    q = np.tile([0.0, 0.9, -1.8] * 4, (2, 1))
    q[0, 0] = 0.733  # hip at its hard limit: beyond the 90% soft range by 0.0733
    np.testing.assert_allclose(term("joint_limits", state(joint_pos=q), soft_fraction=0.9), [0.0733, 0.0], atol=1e-9)


def test_task_terms():
    s = state(task_events={"centre": np.array([True, False])}, reached=np.array([True, False]),
              lin_vel_world=np.array([[0.1, 0, 0], [0, 0, 0]]), yaw_rate=np.array([0.2, 0.0]),
              joint_pos=np.tile([0.1, 0.9, -1.8] * 4, (2, 1)))
    np.testing.assert_allclose(term("task_event", s, event="centre"), [1.0, 0.0])
    assert not term("task_event", s, event="smiley_1").any()
    np.testing.assert_allclose(term("stand_still", s, sigma=0.1), [np.exp(-0.05 / 0.1), 0.0])
    np.testing.assert_allclose(term("pose_at_target", s), [0.4, 0.0])
    slow = state(prev_distance=np.array([5.0, 5.0]), distance=np.array([4.999, 4.99]))
    np.testing.assert_allclose(term("stagnation", slow, min_speed=0.2), [1.0, 0.0])


def test_feet_off_ground_after_arrival_counts_lifted_feet_once_arrived():
    contact = np.array([[True, False, True, False], [False, False, False, True], [True] * 4])
    s = state(3, foot_contact=contact, arrived=np.array([True, False, True]))
    np.testing.assert_allclose(term("feet_off_ground_after_arrival", s), [2.0, 0.0, 0.0])


def test_body_rates_after_arrival_charge_roll_and_pitch_once_arrived():
    rates = np.array([[3.0, 1.0, 5.0], [3.0, 1.0, 5.0]])  # yaw (the last) is free: turning in place
    s = state(ang_vel_body=rates, arrived=np.array([True, False]))
    np.testing.assert_allclose(term("body_rates_after_arrival", s), [10.0, 0.0])


def test_penalty_terms_are_never_negative():
    rng = np.random.default_rng(0)
    s = state(8, projected_gravity=rng.normal(size=(8, 3)), lin_vel_world=rng.normal(size=(8, 3)),
              ang_vel_body=rng.normal(size=(8, 3)), torques=rng.normal(size=(8, 12)) * 10,
              joint_vel=rng.normal(size=(8, 12)), joint_acc=rng.normal(size=(8, 12)),
              filtered_action=rng.normal(size=(8, 12)), action=rng.normal(size=(8, 12)) * 2, foot_vel=rng.normal(size=(8, 4, 3)),
              foot_height=rng.normal(size=(8, 4)), joint_pos=rng.normal(size=(8, 12)) * 2,
              base_height=rng.uniform(0, 0.5, 8), leg_contact=rng.random((8, 8)) > 0.5,
              reached=rng.random(8) > 0.5, fell=rng.random(8) > 0.5, yaw_rate=rng.normal(size=8) * 3)
    for name in ("orientation", "lin_vel_z", "ang_vel_xy", "base_height", "torques", "joint_vel", "joint_acc",
                 "action_rate", "action_excess", "foot_slip", "foot_clearance", "termination", "leg_collision", "joint_limits",
                 "pose_at_target", "stagnation", "yaw_rate_excess", "tilt_excess", "arrival_speed_excess",
                 "drift_after_arrival", "feet_off_ground_after_arrival", "body_rates_after_arrival", "hip_splay",
                 "feet_stumble"):
        assert (term(name, s) >= 0).all(), name


def test_the_celebration_turn_is_paid_until_it_is_done_and_then_the_stand():
    # Three upright dogs on the last waypoint turn at 1.5 rad/s: the first has celebrated already, the
    # second not; the third stands still after its celebration.
    events = {"route_done_now": np.array([True, True, True]),
              "celebrated_at_finish": np.array([True, False, True])}
    s = state(n=3, yaw_rate=np.array([1.5, 1.5, 0.0]), task_events=events)
    np.testing.assert_allclose(term("celebration_spin", s, max_rate=1.5, until_celebrated=True), [0.0, 1.0, 0.0])
    np.testing.assert_allclose(term("celebration_spin", s, max_rate=1.5), [1.0, 1.0, 0.0])  # the old rule
    np.testing.assert_allclose(term("still_after_celebration", s, sigma=0.1), [np.exp(-1.5**2 / 0.1), 0.0, 1.0])
    assert not term("still_after_celebration", state(n=3, yaw_rate=np.zeros(3))).any()  # no latch, no pay
