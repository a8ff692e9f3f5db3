"""Assemble the MuJoCo model of an env: the VBot, its terrain and the physics options."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

from starter_kit.config import EnvConfig
from starter_kit.terrain import Arena

VBOT_XML = Path(__file__).parent / "robot" / "vbot.xml"

LEGS = ("FR", "FL", "RR", "RL")
JOINTS_PER_LEG = ("hip", "thigh", "calf")
JOINT_NAMES = tuple(f"{leg}_{j}_joint" for leg in LEGS for j in JOINTS_PER_LEG)
FOOT_GEOMS = tuple(f"{leg}_foot" for leg in LEGS)
BODY_GEOMS = ("collision_middle_box", "collision_head_box")  # their contact with the terrain is a fall
LEG_BODIES = tuple(f"{leg}_{part}" for leg in LEGS for part in ("thigh", "calf"))

_INTEGRATORS = {
    "Euler": mujoco.mjtIntegrator.mjINT_EULER,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
    "RK4": mujoco.mjtIntegrator.mjINT_RK4,
}
_CONES = {"elliptic": mujoco.mjtCone.mjCONE_ELLIPTIC, "pyramidal": mujoco.mjtCone.mjCONE_PYRAMIDAL}


def default_joint_pose(cfg: EnvConfig) -> np.ndarray:
    """The 12 default joint angles in actuator order."""
    return np.tile(np.asarray(cfg.control.default_pose, dtype=float), len(LEGS))


def torque_limits(cfg: EnvConfig) -> np.ndarray:
    return np.tile(np.asarray(cfg.control.torque_limits, dtype=float), len(LEGS))


def build_spec(cfg: EnvConfig, arena: Arena) -> mujoco.MjSpec:
    """The editable scene: robot from the hand-written MJCF, terrain from the arena."""
    spec = mujoco.MjSpec.from_file(str(VBOT_XML))
    spec.option.timestep = cfg.sim.control_dt / cfg.sim.steps_per_action
    spec.option.integrator = _INTEGRATORS[cfg.sim.integrator]
    spec.option.cone = _CONES[cfg.sim.cone]
    spec.option.impratio = cfg.sim.impratio
    spec.option.iterations = cfg.sim.iterations
    spec.option.tolerance = cfg.sim.tolerance
    spec.visual.global_.offwidth = 1920
    spec.visual.global_.offheight = 1080
    arena.build(spec)
    home = np.zeros(19)
    home[2] = cfg.task.spawn_height
    home[3] = 1.0
    home[7:] = default_joint_pose(cfg)
    spec.add_key(name="home", qpos=home.tolist())
    return spec


def build_model(cfg: EnvConfig, arena: Arena) -> mujoco.MjModel:
    """Compile the scene and check that the joint order is the official one."""
    return compile_model(build_spec(cfg, arena))


def compile_model(spec: mujoco.MjSpec) -> mujoco.MjModel:
    """Compile a scene spec and check that the joint order is the official one."""
    model = spec.compile()
    names = tuple(model.joint(model.actuator_trnid[i, 0]).name for i in range(model.nu))
    if names != JOINT_NAMES:
        raise RuntimeError(f"actuator order {names} differs from the official {JOINT_NAMES}")
    return model
