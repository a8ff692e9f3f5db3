"""Reward terms: small named pure functions over the env's StepState, in one table.

Each term returns a per-world value, (N,). Penalties return non-negative values and get
negative weights in a RewardConfig. A term is either a *rate* (paid per second: its
contribution is weight × value × dt when the config scales by dt) or an *event* (paid once
when it happens: weight × value, never scaled by dt).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Literal

import numpy as np
from pydantic import Field

from starter_kit.state import StepState
from starter_kit.validation import FrozenFinite


class Params(FrozenFinite):
    """Base for a term's typed parameters (frozen, unknown keys rejected, finite numbers)."""


class NoParams(Params):
    pass


@dataclass(frozen=True)
class Term:
    name: str
    fn: Callable[..., np.ndarray]
    params: type[Params]
    kind: Literal["rate", "event"]
    group: str
    doc: str


TERMS: dict[str, Term] = {}


def term(group: str, kind: Literal["rate", "event"] = "rate", params: type[Params] = NoParams):
    """Register fn as a term named after itself."""

    def register(fn):
        TERMS[fn.__name__] = Term(fn.__name__, fn, params, kind, group, (fn.__doc__ or "").strip())
        return fn

    return register


def _sq(v: np.ndarray) -> np.ndarray:
    return np.einsum("n...i,n...i->n...", v, v)


def _norm_xy(v: np.ndarray) -> np.ndarray:
    """Length of the horizontal (x, y) part of the last axis: speeds over the ground, tilt from gravity."""
    return np.sqrt(_sq(v[..., :2]))


# ------------------------------------------------------------------ tracking

class AlignParams(Params):
    align_exponent: float = Field(0.0, ge=0, description="pay × max(cos heading error, 0)^this; 0: ungated")
    align_min_distance: float = Field(0.0, ge=0, description="m; closer than this the alignment gate is off")


def _alignment(s: StepState, align_exponent: float, align_min_distance: float) -> np.ndarray:
    """g = max(cos heading error, 0)^exponent, 1 closer than align_min_distance (there the bearing
    swings as the dog nears the target). Exponent 0 gives 1 everywhere (numpy's 0.0 ** 0 is 1)."""
    return np.where(s.distance < align_min_distance, 1.0, np.maximum(np.cos(s.heading_error), 0.0) ** align_exponent)


@term("tracking", params=AlignParams)
def progress(s: StepState, align_exponent: float, align_min_distance: float) -> np.ndarray:
    """Speed toward the target (m/s from the distance gained this step); bounded per episode.
    With align_exponent > 0 it is paid × g (see _alignment): a fast walker facing away earned it by
    sliding sideways at 0.5-1.2 m/s through a 3.9 rad/s turn-round, and fell in 0.6% of such launches."""
    return (s.prev_distance - s.distance) / s.dt * _alignment(s, align_exponent, align_min_distance)


class ApproachParams(AlignParams):
    max_speed: float = Field(1.5, gt=0, description="desired speed far from the target, m/s")
    gain: float = Field(1.0, gt=0, description="desired speed per metre of distance near the target")
    sigma: float = Field(0.5, gt=0, description="kernel width, (m/s)²")
    ramp_time: float = Field(
        0.0, ge=0, description="s; the desired speed rises linearly from 0 over the episode's first this-many seconds"
    )


@term("tracking", params=ApproachParams)
def approach_velocity(
    s: StepState, max_speed: float, gain: float, sigma: float, align_exponent: float, align_min_distance: float,
    ramp_time: float,
) -> np.ndarray:
    """exp(−|v_xy − v_desired|²/σ) with v_desired toward the target; not paid once reached.
    With align_exponent > 0 both the desired speed and the pay scale with g = max(cos heading
    error, 0)^align_exponent: turn first, then run (asking for full speed sideways or backwards made
    fast walkers roll over in the start-up turn), and standing while facing away earns nothing.
    Closer than align_min_distance the gate is off: there the bearing swings as the dog nears the
    target, and a gate that follows it asks for sharp turns on arrival (a gated walker rolled over so).
    ramp_time > 0 asks for a gentle launch: fast walkers that sprinted from standing nose-dived 1.4–1.8 s in."""
    direction = s.target_error / np.maximum(s.distance, 1e-6)[:, None]
    align = _alignment(s, align_exponent, align_min_distance)
    speed_cap = max_speed * np.minimum(1.0, s.episode_step * s.dt / ramp_time) if ramp_time > 0 else max_speed
    desired = direction * (np.minimum(speed_cap, gain * s.distance) * align)[:, None]
    return np.exp(-_sq(s.lin_vel_world[:, :2] - desired) / sigma) * align * ~s.reached


class ArrivalParams(Params):
    decel: float = Field(1.0, gt=0, description="m/s²; the braking the envelope allows")
    min_speed: float = Field(0.2, ge=0, description="m/s allowed on the target itself")


@term("tracking", params=ArrivalParams)
def arrival_speed_excess(s: StepState, decel: float, min_speed: float) -> np.ndarray:
    """|v_xy| beyond the braking envelope min_speed + √(2·decel·d) (linear). Why: the fast walker
    runs into the 0.3 m circle at 1.44 m/s (median) and brakes entirely inside it. Far out the
    envelope is above any walking speed, so only the last metre costs. (flat_nav_v21 slowed arrivals
    to 1.24 m/s, but its stop failures arrived no faster than the rest: see its notes.)"""
    envelope = min_speed + np.sqrt(2.0 * decel * s.distance)
    return np.maximum(_norm_xy(s.lin_vel_world) - envelope, 0.0)


@term("task")
def drift_after_arrival(s: StepState) -> np.ndarray:
    """Once the dog has arrived (the env's latch, at its own reach radius): metres beyond its closest
    approach (linear), inside the circle or out. Why: walkers' stands creep off the spot (0.2 m in 25 s)
    to the circle's edge, where the reached-gated stand terms stop paying, and fall there; a push or a
    creep should be walked back."""
    return (s.distance - np.minimum(s.min_distance, s.distance)) * s.arrived


class KernelParams(Params):
    sigma: float = Field(0.25, gt=0)


@term("tracking", params=KernelParams)
def fine_position(s: StepState, sigma: float) -> np.ndarray:
    """exp(−d²/σ), gated behind "reached": hovering just outside the target earns nothing."""
    return np.exp(-s.distance**2 / sigma) * s.reached


@term("tracking", params=KernelParams)
def yaw_rate_tracking(s: StepState, sigma: float) -> np.ndarray:
    """exp(−(yaw rate − commanded yaw rate)²/σ): turn toward the target as the official command asks."""
    return np.exp(-(s.yaw_rate - s.command[:, 2]) ** 2 / sigma)


class HeadingParams(Params):
    sigma: float = Field(0.5, gt=0, description="rad²")
    min_distance: float = Field(0.5, ge=0, description="not paid closer than this (heading is ill-defined)")


@term("tracking", params=HeadingParams)
def heading(s: StepState, sigma: float, min_distance: float) -> np.ndarray:
    """exp(−heading_error²/σ) while farther than min_distance from the target."""
    return np.exp(-s.heading_error**2 / sigma) * (s.distance > min_distance)


# ------------------------------------------------------------------ stability

@term("stability")
def orientation(s: StepState) -> np.ndarray:
    """|gravity_xy in the body frame|²: zero when level."""
    return _sq(s.projected_gravity[:, :2])


@term("stability")
def lin_vel_z(s: StepState) -> np.ndarray:
    """Vertical base velocity squared."""
    return s.lin_vel_world[:, 2] ** 2


@term("stability")
def ang_vel_xy(s: StepState) -> np.ndarray:
    """Roll and pitch rates squared."""
    return _sq(s.ang_vel_body[:, :2])


class YawRateParams(Params):
    max_rate: float = Field(1.5, ge=0, description="rad/s turned freely; only the excess costs")


@term("stability", params=YawRateParams)
def yaw_rate_excess(s: StepState, max_rate: float) -> np.ndarray:
    """(|yaw rate| − max_rate)² beyond max_rate. Why: fast walkers whip round at 3-4 rad/s in the
    start-up turn and on arrival, and that is where they roll over; a slower turn costs ~0.1 s."""
    return np.maximum(np.abs(s.yaw_rate) - max_rate, 0.0) ** 2


class TiltParams(Params):
    max_tilt: float = Field(0.25, ge=0, lt=1, description="|gravity_xy| in the body frame (sin of the tilt) that is free")


@term("stability", params=TiltParams)
def tilt_excess(s: StepState, max_tilt: float) -> np.ndarray:
    """|gravity_xy| − max_tilt beyond max_tilt (linear: the first degrees past it already cost).
    Why: fast walkers that fall in the start-up turn dive nose-first, tilted beyond 0.3 (17°) 0.3 s
    before they fall, where 99% of the tilts of those that don't fall stay under 0.21; the quadratic
    orientation term barely notices the difference."""
    return np.maximum(_norm_xy(s.projected_gravity) - max_tilt, 0.0)


class HeightParams(Params):
    target: float = Field(0.26, gt=0, description="m above the terrain")


@term("stability", params=HeightParams)
def base_height(s: StepState, target: float) -> np.ndarray:
    """(base height − target)²."""
    return (s.base_height - target) ** 2


# ------------------------------------------------------------------ effort

@term("effort")
def torques(s: StepState) -> np.ndarray:
    """Σ τ²."""
    return _sq(s.torques)


@term("effort")
def joint_vel(s: StepState) -> np.ndarray:
    """Σ q̇²."""
    return _sq(s.joint_vel)


@term("effort")
def joint_acc(s: StepState) -> np.ndarray:
    """Σ q̈²."""
    return _sq(s.joint_acc)


@term("effort")
def action_rate(s: StepState) -> np.ndarray:
    """Σ (filtered action − previous filtered action)²."""
    return _sq(s.filtered_action - s.prev_filtered_action)


class ExcessParams(Params):
    limit: float = Field(1.0, gt=0, description="the env's action clip (control.action_clip)")


@term("effort", params=ExcessParams)
def action_excess(s: StepState, limit: float) -> np.ndarray:
    """Σ (|raw action| − limit)² beyond the control law's clip. Why: a policy mean far outside the
    clip acts like the clip, so Gaussian noise there explores nothing, and its drift still counts as
    KL, which drives rsl-rl's adaptive learning rate to its floor. This keeps means where noise acts."""
    return _sq(np.maximum(np.abs(s.action) - limit, 0.0))


# ------------------------------------------------------------------ gait

class AirTimeParams(Params):
    target: float = Field(0.25, gt=0, description="swing duration that breaks even, s")
    max_time: float = Field(0.5, gt=0, description="longer swings earn no more")
    min_speed: float = Field(0.3, ge=0, description="paid only while the base moves faster, m/s")


@term("gait", kind="event", params=AirTimeParams)
def feet_air_time(s: StepState, target: float, max_time: float, min_speed: float) -> np.ndarray:
    """At each touchdown, Σ (swing time − target); only while walking: not reached and moving
    (marching in place earns nothing)."""
    swing = np.minimum(s.feet_air_time, max_time) - target
    moving = _norm_xy(s.lin_vel_world) > min_speed
    return (swing * s.feet_first_contact).sum(axis=1) * (~s.reached & moving)


@term("gait")
def foot_slip(s: StepState) -> np.ndarray:
    """Σ over feet in contact of their horizontal speed squared."""
    return (_sq(s.foot_vel[:, :, :2]) * s.foot_contact).sum(axis=1)


class StumbleParams(Params):
    ratio: float = Field(2.0, gt=0, description="a foot stumbles when its horizontal contact force exceeds this × its vertical")


@term("gait", params=StumbleParams)
def feet_stumble(s: StepState, ratio: float) -> np.ndarray:
    """Number of feet in contact pushed more sideways than up (|F_xy| > ratio · |F_z|): a toe driven into a
    riser or a bump's face rather than set on its tread. Why: course-10's stairs dogs stall on the first
    riser with their front feet against it, then roll over."""
    f = s.foot_force
    return ((_norm_xy(f) > ratio * np.abs(f[..., 2])) & s.foot_contact).sum(axis=1).astype(float)


class ClearanceParams(Params):
    target: float = Field(0.06, gt=0, description="swing-foot height above the terrain, m")


@term("gait", params=ClearanceParams)
def foot_clearance(s: StepState, target: float) -> np.ndarray:
    """Σ over swinging feet of (height − target)² weighted by their horizontal speed."""
    speed = _norm_xy(s.foot_vel)
    return ((s.foot_height - target) ** 2 * speed * ~s.foot_contact).sum(axis=1)


# ------------------------------------------------------------------ safety

@term("safety", kind="event")
def termination(s: StepState) -> np.ndarray:
    """1 on a fall or leaving the arena (not on a time-out)."""
    return (s.fell | s.out_of_bounds).astype(float)


@term("safety")
def alive(s: StepState) -> np.ndarray:
    """1 per second alive. Keeps living worth more than dying while penalties dominate early on."""
    return (~s.terminated).astype(float)


HIPS = np.array([0, 3, 6, 9])  # the hip (abduction) joints in actuator order FR, FL, RR, RL × (hip, thigh, calf)


@term("stability")
def hip_splay(s: StepState) -> np.ndarray:
    """Σ over the four hips of (q − default)². Why: course-10's stairs dogs that roll over at the first riser
    splay their hips to the action clip (±0.5 rad off the default) and end on one foot; a stance keeps
    the feet under the body."""
    return _sq(s.joint_pos[:, HIPS] - s.default_joint_pos[HIPS])


@term("safety")
def leg_collision(s: StepState) -> np.ndarray:
    """Number of thigh/calf boxes touching the terrain (knees and shins are not feet)."""
    return s.leg_contact.sum(axis=1).astype(float)


class LimitParams(Params):
    soft_fraction: float = Field(0.9, gt=0, le=1, description="share of the range that is free")


@term("safety", params=LimitParams)
def joint_limits(s: StepState, soft_fraction: float) -> np.ndarray:
    """Σ rad beyond the soft joint range (the middle soft_fraction of each range)."""
    lo, hi = s.joint_limits[:, 0], s.joint_limits[:, 1]
    mid, half = (lo + hi) / 2, (hi - lo) / 2 * soft_fraction
    return (np.clip(mid - half - s.joint_pos, 0, None) + np.clip(s.joint_pos - mid - half, 0, None)).sum(axis=1)


# ------------------------------------------------------------------ task

class EventParams(Params):
    event: str = Field("centre", description="task event name, e.g. centre, inner_fence")


@term("task", kind="event", params=EventParams)
def task_event(s: StepState, event: str) -> np.ndarray:
    """1 the first time the named task event happens in an episode."""
    hit = s.task_events.get(event)
    return np.zeros(s.num_envs) if hit is None else hit.astype(float)


class EventsParams(Params):
    events: tuple[str, ...] = Field((), description="task event names, e.g. smiley_1, celebrate_platform_2026")


@term("task", kind="event", params=EventsParams)
def zone_entries(s: StepState, events: tuple[str, ...]) -> np.ndarray:
    """How many of the named task events happen this step (zone bonuses, celebrations)."""
    total = np.zeros(s.num_envs)
    for name in events:
        hit = s.task_events.get(name)
        if hit is not None:
            total += hit
    return total


class SpinParams(Params):
    max_rate: float = Field(2.0, gt=0, description="yaw rate that earns the full reward, rad/s")
    until_celebrated: bool = Field(False, description="stop paying once the celebration on the last platform "
                                   "is done (a dog paid to spin on spins until it falls)")


def _celebrated(s: StepState) -> np.ndarray:
    return s.task_events.get("celebrated_at_finish", np.zeros(s.num_envs, bool))


@term("task", params=SpinParams)
def celebration_spin(s: StepState, max_rate: float, until_celebrated: bool) -> np.ndarray:
    """At the final target, |yaw rate| (capped): the turn in place that the celebration detector wants."""
    final = s.task_events.get("route_done_now", s.reached)
    if until_celebrated:
        final = final & ~_celebrated(s)
    return np.minimum(np.abs(s.yaw_rate), max_rate) / max_rate * final * (s.projected_gravity[:, 2] < -0.9)


class SigmaParams(Params):
    sigma: float = Field(0.1, gt=0, description="(m/s)² + (rad/s)²")


@term("task", params=SigmaParams)
def still_after_celebration(s: StepState, sigma: float) -> np.ndarray:
    """Once celebrated on the last platform: exp(−(|v_xy|² + yaw rate²)/σ), upright. Why: course-9's
    stairs dogs that celebrated kept turning (paid per step) and fell on the platform."""
    motion = _sq(s.lin_vel_world[:, :2]) + s.yaw_rate**2
    return np.exp(-motion / sigma) * _celebrated(s) * (s.projected_gravity[:, 2] < -0.9)


class StillParams(SigmaParams):
    include_yaw: bool = Field(True, description="false: turning in place (a celebration) is still standing")


@term("task", params=StillParams)
def stand_still(s: StepState, sigma: float, include_yaw: bool) -> np.ndarray:
    """At the target: exp(−(|v_xy|² + yaw rate²)/σ); zero elsewhere."""
    motion = _sq(s.lin_vel_world[:, :2]) + (s.yaw_rate**2 if include_yaw else 0.0)
    return np.exp(-motion / sigma) * s.reached


@term("task")
def feet_off_ground_after_arrival(s: StepState) -> np.ndarray:
    """Once the dog has arrived (the env's latch): the number of feet off the ground. Why: walkers
    "stand" by trotting in place (0–2 feet down, roll rate 2–4 rad/s); MuJoCo's elliptic cone holds
    that, MotrixSim's pyramidal PGS tips it over 5–20 s after arrival. Four feet down is the stand."""
    return (~s.foot_contact).sum(axis=1) * s.arrived


@term("task")
def body_rates_after_arrival(s: StepState) -> np.ndarray:
    """Once arrived: roll rate² + pitch rate² of the base. Why: the v22/v23 walkers' stands rock at
    |roll rate| 2.7–3.4 rad/s on average in both engines (scratch probe, 50 worlds × 15 s); MuJoCo
    holds that, MotrixSim tips 14 % of them within 15 s. A still stand does not rock."""
    return _sq(s.ang_vel_body[:, :2]) * s.arrived


@term("task")
def pose_at_target(s: StepState) -> np.ndarray:
    """At the target: Σ |q − default| (stand square when done)."""
    return np.abs(s.joint_pos - s.default_joint_pos).sum(axis=1) * s.reached


# ------------------------------------------------------------------ anti-stagnation

class StagnationParams(Params):
    min_speed: float = Field(0.2, ge=0, description="m/s toward the target below which the dog dawdles")


@term("anti_stagnation", params=StagnationParams)
def stagnation(s: StepState, min_speed: float) -> np.ndarray:
    """1 while not at the target and approaching slower than min_speed."""
    return ((s.prev_distance - s.distance) / s.dt < min_speed) * ~s.reached


def known_terms() -> list[str]:
    return sorted(TERMS)
