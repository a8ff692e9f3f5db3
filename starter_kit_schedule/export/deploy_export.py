"""The motrix-deploy export, and the task plugin that reads it: the one module that imports motrix_deploy.

A `motrix-deploy/v1` artifact is a folder: `manifest.json` (the policy's tensors and checksum, the
robot's joints in action order with the default pose, position range and torque limits, the
control mode and period, and a versioned task with its config) and the ONNX policy
(`onnx_export`). motrix-deploy resolves the task through the `motrix_deploy.tasks` entry-point
group, even to read or inspect an artifact, so the project ships one, `motrix_s1_navigation/v1`
(declared in pyproject.toml): its spec carries the policy's input contract (the official 54 numbers,
then the extra groups) and the control law (filter, scale, clip, gains); its task turns an action
into the joint servo command our env applies. It cannot yet run on a motrix-deploy runtime: the
target inputs (numbers 48-53) need the base position, and a height scan the terrain, neither of
which motrix-deploy 0.4.0's RobotState carries; a step says so instead of guessing.
"""

from __future__ import annotations

import os
from importlib import metadata
from pathlib import Path
from typing import Any, ClassVar

import numpy as np
from pydantic import Field, PositiveInt, model_validator

from motrix_deploy.artifact import (ControlSpec, DeploymentManifest, PolicySpec, SourceSpec, TaskSpec, inspect_artifact,
                                    read_artifact, sha256_bytes, write_artifact)
from motrix_deploy.artifact.schema import POLICY_COMPONENT_VERSION, SCHEMA_VERSION
from motrix_deploy.contracts import JointControlMode, JointServoCommand, RobotSpec, TensorSpec
from motrix_deploy.runtime.lifecycle import ControllerStep
from motrix_deploy.task import DeployTask

from starter_kit_schedule.export import ExportError

TASK_NAME = "motrix_s1_navigation/v1"
TASK_ENTRY_POINT = "motrix_deploy.tasks"
POLICY_FILE = "policy.onnx"
# ours: how stale a robot state may be before the runtime stops, in control periods (the simulator
# has no such limit; 5 periods = 50 ms at the official 100 Hz)
STATE_TIMEOUT_PERIODS = 5
NO_POSE = (f"{TASK_NAME} runs in this project's simulator (automl eval / play): its target inputs (numbers "
           "48-53 of the official 54) need the base position, and a height scan the terrain, which motrix-deploy "
           "0.4.0's RobotState does not carry")


class S1NavigationSpec(TaskSpec):
    """The policy's input contract and control law (the env's ControlConfig and ObservationConfig)."""

    task_name: ClassVar[str] = TASK_NAME

    env_id: str = Field(min_length=1)
    obs_layout: str = Field(min_length=1)
    input_groups: list[str] = Field(min_length=1)  # concatenated in this order: "policy" (54) first
    input_sizes: list[PositiveInt] = Field(min_length=1)
    num_actions: PositiveInt
    action_filter_new: float = Field(gt=0, le=1)  # filtered = f * action + (1 - f) * filtered
    action_scale: float = Field(gt=0)  # target = default pose + scale * filtered
    action_clip: float | None = Field(gt=0)  # actions clipped to ±this before the filter (None: raw)
    kp: float = Field(gt=0)  # torque = kp (target - q) - kd q̇, clipped to the robot's torque limits
    kd: float = Field(ge=0)
    observation: dict[str, float | bool | list[float]]  # the scales of the 54 numbers, the scan grid

    @model_validator(mode="after")
    def _inputs(self) -> "S1NavigationSpec":
        if len(self.input_groups) != len(self.input_sizes) or self.input_groups[0] != "policy":
            raise ValueError("input_groups and input_sizes must pair up, 'policy' first")
        return self


class S1NavigationTask(DeployTask[None]):
    """The task plugin of S1 navigation artifacts (see the module doc)."""

    spec_type: ClassVar[type[TaskSpec]] = S1NavigationSpec

    def __init__(self, spec: S1NavigationSpec, robot: RobotSpec, policy: Any, steps: int | None = None,
                 artifact: Any = None) -> None:
        self.spec, self.robot, self.policy, self.steps = spec, robot, policy, steps
        self.filtered = np.zeros(spec.num_actions, dtype=np.float32)
        self._stop = False

    def reset(self, state) -> None:
        self.filtered[:] = 0.0
        self._stop = False

    def process_action(self, action: np.ndarray) -> JointServoCommand:
        """The env's control law: clip (if set), low-pass filter, scale about the default pose, PD."""
        s = self.spec
        a = np.asarray(action, dtype=np.float32)
        if s.action_clip is not None:
            a = np.clip(a, -s.action_clip, s.action_clip)
        self.filtered = (s.action_filter_new * a + (1.0 - s.action_filter_new) * self.filtered).astype(np.float32)
        n = self.robot.joint_count
        target = (self.robot.default_joint_position + s.action_scale * self.filtered).astype(np.float32)
        return JointServoCommand(joint_position=target, joint_velocity=np.zeros(n, np.float32),
                                 feedforward_torque=np.zeros(n, np.float32), kp=np.full(n, s.kp, np.float32),
                                 kd=np.full(n, s.kd, np.float32))

    def step(self, state, context) -> ControllerStep:
        if self._stop:
            return ControllerStep(complete=True)
        return ControllerStep(error=NO_POSE)

    def request_stop(self) -> None:
        self._stop = True

    def validate_command(self, command) -> None:
        if command is not None:
            raise ValueError(f"{TASK_NAME} is autonomous (its target is in the observation): it takes no command")


def check_available() -> None:
    """motrix-deploy must find this module's task plugin through its entry point."""
    names = {e.name: e.value for e in metadata.entry_points(group=TASK_ENTRY_POINT)}
    if TASK_NAME not in names:
        raise ExportError(f"motrix-deploy finds no task plugin {TASK_NAME!r} (the project declares it in "
                          f"pyproject.toml, [project.entry-points.\"{TASK_ENTRY_POINT}\"]): reinstall the project "
                          "(make install, or pip install -e .)")
    from motrix_deploy.task import load_task_type

    if load_task_type(TASK_NAME) is not S1NavigationTask:
        raise ExportError(f"motrix-deploy's task plugin {TASK_NAME!r} is {names[TASK_NAME]}, not this project's "
                          f"{__name__}:S1NavigationTask (an older install?): reinstall the project")


def _f32(a) -> np.ndarray:
    return np.asarray(a, dtype=np.float32)


def manifest_for(policy, contract, onnx: bytes) -> DeploymentManifest:
    meta, actor = policy.meta, policy.actor
    run = meta.train_config().get("run_dir") or "unknown"
    c, obs = contract.control, contract.observation
    task = S1NavigationSpec(
        env_id=contract.env_id, obs_layout=meta.obs_layout, input_groups=[g for g, _ in actor.inputs],
        input_sizes=[n for _, n in actor.inputs], num_actions=meta.num_actions,
        action_filter_new=c["action_filter_new"], action_scale=c["action_scale"], action_clip=c["action_clip"],
        kp=c["kp"], kd=c["kv"], observation={k: v for k, v in obs.items() if isinstance(v, (int, float, list))},
    )
    return DeploymentManifest(
        schema_version=SCHEMA_VERSION,
        source=SourceSpec(framework="rsl-rl-lib 5 (motrix-automl)", run_id=f"{run}@{meta.iteration}",
                          checkpoint=str(policy.path)),
        policy=PolicySpec(component_version=POLICY_COMPONENT_VERSION, payload_path=POLICY_FILE,
                          sha256=sha256_bytes(onnx),
                          input=TensorSpec(name="obs", shape=(1, actor.in_dim)),
                          output=TensorSpec(name="actions", shape=(1, actor.out_dim))),
        robot=RobotSpec(base_link_name=contract.base_link, joint_names=tuple(contract.joint_names),
                        default_joint_position=_f32(contract.default_pose),
                        position_lower=_f32(contract.position_lower), position_upper=_f32(contract.position_upper),
                        torque_limit=_f32(contract.torque_limit)),
        task=task,
        control=ControlSpec(period_s=contract.control_dt, state_timeout_s=STATE_TIMEOUT_PERIODS * contract.control_dt,
                            mode=JointControlMode.SERVO),
    )


def write_deploy(path: Path, onnx: bytes, policy, contract) -> None:
    """Write the artifact folder at `path` (which must not exist) with motrix-deploy's own writer."""
    write_artifact(path, manifest_for(policy, contract, onnx), {POLICY_FILE: onnx})
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(path, 0o777 & ~umask)  # its writer's staging folder is private (mkdtemp); give the usual mode


def deploy_outputs(path: Path, obs: np.ndarray) -> tuple[np.ndarray, dict]:
    """Read the artifact with motrix-deploy's reader, inspect it with its inspector, build its task
    through its task factory, and run its ONNX policy one observation at a time, as its runtime does."""
    from motrix_deploy.policy import OnnxPolicy
    from motrix_deploy.task import create_task

    artifact = read_artifact(path)
    summary = inspect_artifact(path)
    m = artifact.manifest
    runtime_policy = OnnxPolicy(artifact.policy_path, m.policy.input, m.policy.output)
    create_task(m.task, m.robot, runtime_policy, artifact=artifact)
    actions = np.stack([runtime_policy.infer(np.asarray(o, dtype=np.float32)) for o in obs])
    return actions, summary
