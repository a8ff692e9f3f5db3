"""Environment configuration: frozen pydantic models that forbid unknown keys.

Every number from shared/spec/competition.md lives here, once. Values the competition does not
publish are marked *(ours)*. An env id is a name for one `EnvConfig`; variants (course
sections, difficulty levels, training tweaks) are new configs, never new env classes.
"""

from __future__ import annotations

import hashlib
import json
import math
from typing import Annotated, Literal, Union

from pydantic import BaseModel, Field, model_validator

from starter_kit.terrain.course_geometry import CourseGeometry
from starter_kit.validation import Frozen  # the base of every config: immutable, unknown keys are errors


class EnvConfigError(ValueError):
    """An env config that does not fit the schema or the course; the message names the culprit."""


def _require_ordered(model: BaseModel, *names: str, prefix: str = "") -> None:
    """Each named (min, max) field must satisfy 0 <= min <= max."""
    for name in names:
        lo, hi = getattr(model, name)
        if not 0 <= lo <= hi:
            raise ValueError(f"{prefix}{name} must satisfy 0 <= min <= max, got {getattr(model, name)}")


class ControlConfig(Frozen):
    """The official control law (spec §1): filter, scale, PD gains, torque clipping."""

    action_filter_new: float = Field(0.3, gt=0, le=1, description="weight of the new action")
    action_scale: float = Field(0.25, gt=0)
    # The spec gives actions in [-1, 1] and so do we by default. The organisers' kit never clips
    # (its env feeds the raw policy output through the filter, its skrl model has
    # clip_actions=False), so a kit-trained policy may drive targets beyond ±0.25 rad:
    # None reproduces that, a number clips at ±that.
    action_clip: float | None = Field(1.0, gt=0)
    kp: float = Field(80.0, gt=0)
    kv: float = Field(6.0, ge=0)
    default_pose: tuple[float, float, float] = (0.0, 0.9, -1.8)  # hip, thigh, calf, every leg
    torque_limits: tuple[float, float, float] = (17.0, 17.0, 34.0)  # hip, thigh, calf


class SimConfig(Frozen):
    """Physics stepping. Control runs at 1 / control_dt; physics at control_dt / substeps."""

    control_dt: float = Field(0.01, gt=0)
    # Chosen by measurement (`automl bench timestep`, docs/benchmarks.md): every step size
    # stands the robot at the same 0.260 m, but under full-range random actions one 10 ms
    # step lets feet sink 9 mm (p99, 18 mm max) into the ground; 2 × 5 ms halves that
    # (4 mm / 7.5 mm) for 1.5× the cost, and 4 × 2.5 ms buys only 1 mm more for 2.4×.
    # None: the backend's own timing — MuJoCo 2 × 5 ms; MotrixSim as the judges step it, 1 × 10 ms.
    substeps: int | None = Field(None, ge=1, le=16)
    # Recompute the PD torque at every physics substep (C-side hold otherwise). The official
    # simulator computes it once per 0.01 s step, so the default holds it for the whole step.
    pd_every_substep: bool = False
    integrator: Literal["Euler", "implicitfast", "RK4"] = "implicitfast"
    cone: Literal["elliptic", "pyramidal"] = "elliptic"
    impratio: float = Field(100.0, ge=1)
    # MuJoCo's constraint solver (Newton): iterations and tolerance (MotrixSim: PGS, 100, 1e-4)
    iterations: int = Field(100, ge=1, le=1000)
    tolerance: float = Field(1e-8, ge=0, lt=1)
    nthread: int = Field(0, ge=0, description="Batch threads; 0 = the cores this process owns (starter_kit.threads)")
    # the engine: MuJoCo (training), or MotrixSim, which the judges run (float32 PGS, pyramidal
    # friction; it ignores integrator, cone and impratio)
    backend: Literal["mujoco", "motrixsim"] = "mujoco"
    # both engines in one batch (training for the judges without losing MuJoCo): this share of the
    # worlds, the last ones, steps in MotrixSim and the rest in MuJoCo; backend 'mujoco' and one 10 ms
    # step per action (the judges' timing for MotrixSim's worlds, one model timestep for both)
    motrix_share: float = Field(0.0, ge=0.0, lt=1.0)

    @model_validator(mode="after")
    def _one_timing_for_both(self) -> "SimConfig":
        if self.motrix_share > 0 and (self.backend != "mujoco" or self.substeps != 1):
            raise ValueError(f"sim.motrix_share {self.motrix_share} needs sim.backend 'mujoco' and sim.substeps 1 "
                             f"(got {self.backend!r}, {self.substeps}): the MotrixSim worlds step as the judges do")
        return self

    @property
    def steps_per_action(self) -> int:
        """Physics steps per control step: `substeps`, else the backend's own (MotrixSim: the judges'
        one 10 ms step, the torque computed once and held for it)."""
        return self.substeps or {"mujoco": 2, "motrixsim": 1}[self.backend]

    def describe(self) -> str:
        """The engine and the timing, as evaluation results name them."""
        n = self.steps_per_action
        torque = "recomputed every step" if self.pd_every_substep and n > 1 else "held"
        mix = f" ({self.motrix_share:.0%} of the worlds in motrixsim)" if self.motrix_share else ""
        return (f"{self.backend}{mix}: {n} × {self.control_dt / n * 1000:g} ms physics step(s) per action, "
                f"torque {torque}")


class ObservationConfig(Frozen):
    """The 54-number observation (spec §3) and its command generator."""

    lin_vel_scale: float = 2.0
    gyro_scale: float = 0.25
    joint_vel_scale: float = 0.05
    command_scale: tuple[float, float, float] = (2.0, 2.0, 0.25)
    target_scale: float = 5.0  # target xy error is divided by this
    distance_scale: float = 5.0
    reached_radius: float = Field(0.3, gt=0)
    stop_yaw_rate: float = Field(0.05, gt=0)
    command_clip: float = Field(1.0, gt=0)
    yaw_deadband_deg: float = Field(8.0, ge=0)
    # Extra observation groups, each a separate TensorDict entry beside "policy".
    privileged_critic: bool = Field(True, description="add a 'critic' group with true state")
    height_scan: bool = Field(False, description="add a 'height_scan' group: terrain heights around the robot")
    height_scan_x: tuple[float, ...] = (-0.45, -0.3, -0.15, 0.0, 0.15, 0.3, 0.45, 0.6, 0.75, 0.9)  # *(ours)*
    height_scan_y: tuple[float, ...] = (-0.3, -0.15, 0.0, 0.15, 0.3)  # *(ours)*, heading frame
    ball_obs: bool = Field(False, description="add a 'balls' group: ball positions/velocities, heading frame")


class DiscArena(Frozen):
    """Stage 1 ground: a flat disc (spec §4)."""

    kind: Literal["disc"] = "disc"
    radius: float = Field(12.5, gt=0)
    friction: float = Field(1.0, gt=0)  # *(ours)*: the spec gives 1.0 for boxes, 0.8 for height fields


class BallConfig(Frozen):
    """Rolling balls of section 3 (spec §5): count, lanes, speeds and timing are *(ours)*."""

    count: int = Field(3, ge=0, le=6)
    radius: float = Field(0.375, gt=0)
    density: float = Field(1000.0, gt=0)  # ≈ 221 kg at r 0.375
    lanes_y: tuple[float, ...] = (25.73, 26.33, 26.93)  # 0.6 m apart: neighbours park staggered in x
    speed: tuple[float, float] = (1.0, 3.0)  # m/s at difficulty 1, scaled by difficulty
    first_launch_s: tuple[float, float] = (0.0, 6.0)  # launch time of each ball after the episode starts
    pause_s: tuple[float, float] = (1.0, 4.0)  # wait after a crossing before the ball rolls back


class TerrainLevels(Frozen):
    """Training curriculum inside a stage: each world walks its own copy of the course at one of
    `count` difficulties from `min_difficulty` up to the terrain's own `difficulty` (the top level). A
    world moves up a level when its episode covered `promote_progress` of the route and down when it
    covered less than `demote_progress` (the legged_gym rule over route progress), and never up after a
    fall unless `promote_after_fall`; a world that finishes the top level goes to a random level, so the
    easy ones are not forgotten. MuJoCo only
    (each world steps its own level's model); evaluations build the course without levels."""

    count: int = Field(10, ge=2, le=20)
    min_difficulty: float = Field(0.0, ge=0.0, le=1.0)
    start_max_level: int = Field(0, ge=0, description="new worlds start on a level drawn from 0..this")
    promote_progress: float = Field(0.8, gt=0.0, le=1.0)
    demote_progress: float = Field(0.4, ge=0.0, lt=1.0)
    promote_after_fall: bool = Field(False, description="move up a world whose episode ended in a fall (or off "
                                     "the course) once it got far enough; the judges void a fallen run, and "
                                     "course-10's top-level worlds that fell on the far flight were sent away")

    @model_validator(mode="after")
    def _ordered(self) -> "TerrainLevels":
        if self.demote_progress >= self.promote_progress:
            raise ValueError(f"demote_progress ({self.demote_progress}) must be below promote_progress "
                             f"({self.promote_progress})")
        if self.start_max_level >= self.count:
            raise ValueError(f"start_max_level ({self.start_max_level}) must be below count ({self.count})")
        return self


class CourseArena(Frozen):
    """The stage-2 obstacle course, or the sections of it an env uses."""

    kind: Literal["course"] = "course"
    sections: tuple[int, ...] = (1, 2, 3)
    difficulty: float = Field(1.0, ge=0.0, le=1.0, description="scales height fields, stair rise, ball speed")
    terrain_seed: int = Field(0, ge=0, description="seed of the procedural height fields")
    stairs_only: bool = Field(False, description="section 2 as stairs and platforms: no waves, bridge, riverbed")
    balls: BallConfig | None = BallConfig()
    geometry: CourseGeometry = CourseGeometry()
    levels: TerrainLevels | None = Field(None, description="per-world difficulty levels (training only)")

    @model_validator(mode="after")
    def _known_sections(self) -> "CourseArena":
        bad = [s for s in self.sections if s not in (1, 2, 3)]
        if bad or not self.sections:
            raise ValueError(f"unknown course section(s) {bad or '()'}; known: 1, 2, 3")
        if self.levels is not None and self.levels.min_difficulty >= self.difficulty:
            raise ValueError(f"levels.min_difficulty ({self.levels.min_difficulty}) must be below the top "
                             f"level's difficulty ({self.difficulty})")
        return self


TerrainConfig = Annotated[Union[DiscArena, CourseArena], Field(discriminator="kind")]


class TargetMoves(Frozen):
    """Training curriculum: once a dog has stood on its target for a while, the target jumps to a new
    spot nearby, so one episode holds several arrivals and stops (from the policy's own gait) instead
    of one. The official task never moves its target."""

    after_s: tuple[float, float] = Field((2.0, 5.0), description="time on the target before it moves, s (uniform)")
    distance: tuple[float, float] = Field((1.5, 6.0), description="how far from the dog the new target lies, m")
    max_radius: float = Field(9.0, gt=0, description="new targets stay this close to the arena's centre")
    max_moves: int = Field(4, ge=1, le=16, description="moves per episode at most")

    @model_validator(mode="after")
    def _ordered(self) -> "TargetMoves":
        _require_ordered(self, "after_s", "distance", prefix="target_moves.")
        return self


class CentreTask(Frozen):
    """Stage 1 task: spawn in the outer ring, walk to the centre (spec §4)."""

    kind: Literal["centre"] = "centre"
    spawn_radius: tuple[float, float] = (10.0, 11.5)  # *(ours)*
    target: tuple[float, float] = (0.0, 0.0)
    inner_fence_radius: float = Field(1.0, gt=0)  # *(ours)*
    centre_radius: float = Field(0.3, gt=0)  # *(ours)*
    spawn_height: float = Field(0.30, gt=0, description="base height at spawn, drops onto the feet")
    random_yaw: bool = True

    @model_validator(mode="after")
    def _ring_is_ordered(self) -> "CentreTask":
        _require_ordered(self, "spawn_radius")
        return self


class CurriculumConfig(Frozen):
    """Training curricula of stage 1 (`starter_kit/curricula.py`), kept out of the official task:
    every one off by default, so an env config without them plays the official rules."""

    facing_away_share: float = Field(
        0.0, ge=0, le=1,
        description="share of spawns facing away from the target (heading error"
        " beyond facing_away_min_error) on top of the uniform draw; 0 = the official uniform yaw",
    )
    facing_away_min_error: float = Field(
        2 * math.pi / 3, ge=0, lt=math.pi,
        description="those spawns' |heading error to the target| lies in [this, π] rad (default 120°)")
    facing_away_side: Literal["both", "left", "right"] = Field(
        "both", description="those spawns' target lies to the dog's left (heading error > 0), right, or either")
    target_moves: TargetMoves | None = Field(
        None, description="move the target after each stop (None = the official fixed centre)")
    finish_spawn_share: float = Field(
        0.0, ge=0, le=1,
        description="course routes: share of spawns on the route's last waypoint with the route done (its zones "
                    "and bonuses spent), where the celebration can be practised; 0 = the official spawns")
    finish_spawn_radius: float = Field(0.3, gt=0, description="those spawns lie within this of the last waypoint, m")

    @property
    def active(self) -> bool:
        """A stage-1 (centre task) curriculum is on."""
        return self.facing_away_share > 0 or self.target_moves is not None


class Waypoint(Frozen):
    name: str
    x: float
    y: float
    radius: float = Field(0.5, gt=0, description="the route advances once the base is this close")


class SpawnArea(Frozen):
    x: tuple[float, float]
    y: tuple[float, float]
    yaw: float = Field(1.5708, description="mean heading, rad (+y = π/2: along the course)")
    yaw_spread: float = Field(0.5, ge=0, description="uniform ± spread around the mean, rad *(ours)*")


class RouteTask(Frozen):
    """Stage 2: spawn on a section's start platform, follow a route of waypoints; zones score."""

    kind: Literal["route"] = "route"
    sections: tuple[int, ...] = (1,)
    spawn: SpawnArea
    waypoints: tuple[Waypoint, ...] = Field(min_length=1)
    spawn_height: float = Field(0.30, gt=0, description="base above the surface at spawn")
    celebration_window_s: float = Field(6.0, gt=0)  # *(ours)*: one full turn within this time
    celebration_max_drift: float = Field(1.0, gt=0)  # *(ours)*: "in place": base moves less than this, m


TaskConfig = Annotated[Union[CentreTask, RouteTask], Field(discriminator="kind")]


class TerminationConfig(Frozen):
    """When an episode ends. Fall and out-of-bounds are terminal; the time limit is a time-out."""

    episode_seconds: float = Field(40.0, gt=0)
    finish_hold_seconds: float | None = Field(None, gt=0, description="a course episode times out this long "
                                              "after its route is done (None: at episode_seconds); training the "
                                              "stop and settle, not half an episode of noisy standing")
    body_contact_is_fall: bool = True
    tilt_limit_deg: float = Field(60.0, gt=0, le=180)  # *(ours)*
    min_base_height: float = Field(0.10, description="base below terrain + this = fall")  # *(ours)*
    divergence_speed: float = Field(100.0, gt=0, description="|qvel| above this = diverged")


class Range(Frozen):
    """A closed interval to sample uniformly from."""

    low: float
    high: float

    @model_validator(mode="after")
    def _ordered(self) -> "Range":
        if self.low > self.high:
            raise ValueError(f"low {self.low} > high {self.high}")
        return self


MAX_ACTION_DELAY = 5  # control steps (50 ms): the buffer the env keeps


class RandomizationConfig(Frozen):
    """Domain randomisation hooks; every one off (None) by default."""

    # Per world, multiplies the sliding friction of every geom the robot can touch (ground, terrain,
    # balls). MuJoCo takes the larger of two geoms' frictions, and the robot's are 0.4 against the
    # ground's 1.0, so a scale below 0.4 / 1.0 bottoms out at the robot's 0.4.
    terrain_friction_scale: Range | None = None
    added_base_mass: Range | None = None  # kg added to the base, per world
    # Per world, multiplies the PD torque before the torque limit (a weaker or stronger motor).
    motor_strength_scale: Range | None = None
    # Per world, control steps between a policy's action and the torque it commands (0 = the
    # judges' timing), drawn uniformly from [low, high] at each reset and rounded to a whole step.
    action_delay_steps: Range | None = None
    push_interval_s: float | None = Field(None, gt=0)
    push_velocity: float = Field(0.5, ge=0, description="max horizontal velocity kick, m/s")

    @model_validator(mode="after")
    def _physical(self) -> "RandomizationConfig":
        if self.motor_strength_scale is not None and self.motor_strength_scale.low <= 0:
            raise ValueError(f"motor_strength_scale.low must be > 0, got {self.motor_strength_scale.low}")
        if self.action_delay_steps is not None and not 0 <= self.action_delay_steps.low <= self.action_delay_steps.high <= MAX_ACTION_DELAY:
            raise ValueError(f"action_delay_steps must lie within [0, {MAX_ACTION_DELAY}] control steps, "
                             f"got [{self.action_delay_steps.low}, {self.action_delay_steps.high}]")
        return self


class EnvConfig(Frozen):
    """Everything that defines an environment. `make_env` builds one from this."""

    env_id: str
    control: ControlConfig = ControlConfig()
    sim: SimConfig = SimConfig()
    observation: ObservationConfig = ObservationConfig()
    terrain: TerrainConfig = DiscArena()
    task: TaskConfig = CentreTask()
    termination: TerminationConfig = TerminationConfig()
    randomization: RandomizationConfig = RandomizationConfig()
    curriculum: CurriculumConfig = CurriculumConfig()

    @model_validator(mode="after")
    def _curricula_fit_the_task(self) -> "EnvConfig":
        if self.curriculum.active and self.task.kind != "centre":
            raise ValueError(f"curriculum (facing-away spawns, moving targets) is for the stage-1 centre task, "
                             f"not task.kind {self.task.kind!r}")
        if self.curriculum.finish_spawn_share > 0 and self.task.kind != "route":
            raise ValueError("curriculum.finish_spawn_share is for course routes (task.kind 'route'), "
                             f"not task.kind {self.task.kind!r}")
        if self.termination.finish_hold_seconds is not None and self.task.kind != "route":
            raise ValueError(f"termination.finish_hold_seconds ({self.termination.finish_hold_seconds}) ends an "
                             f"episode after its route is done: it needs task.kind 'route', not {self.task.kind!r}")
        return self

    @model_validator(mode="after")
    def _levels_supported(self) -> "EnvConfig":
        if getattr(self.terrain, "levels", None) is None:
            return self
        if self.sim.backend != "mujoco" or self.sim.motrix_share:
            raise ValueError(f"terrain.levels needs sim.backend 'mujoco' and no sim.motrix_share (MotrixSim steps "
                             f"one model for every world), got {self.sim.backend!r}, {self.sim.motrix_share}")
        if self.task.kind != "route":
            raise ValueError(f"terrain.levels moves worlds by route progress: it needs task.kind 'route', "
                             f"got {self.task.kind!r}")
        return self

    @property
    def episode_steps(self) -> int:
        return int(round(self.termination.episode_seconds / self.sim.control_dt))

    def config_hash(self) -> str:
        """Stable short hash of the resolved config, for checkpoints and run folders."""
        blob = json.dumps(self.model_dump(mode="json"), sort_keys=True).encode()
        return hashlib.sha256(blob).hexdigest()[:16]
