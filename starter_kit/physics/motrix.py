"""MotrixSim 0.10.1, the judges' engine: N worlds in one batched `SceneData`, float32, PGS solver.

Its state arrays are copies, so this backend keeps MuJoCo-layout mirrors (`qpos`, `qvel`, `ctrl`)
for the env: before a step it pushes the worlds the env rewrote (teleports, resets), after it
pulls every world back. The one convention that differs, the free-joint quaternion (MotrixSim
x y z w, MuJoCo w x y z), is converted here and nowhere else. Free-joint velocities share
MuJoCo's frames (linear in the world, angular in the body frame).

MotrixSim has no warning counter, and a blown-up world can make a whole batched step abort with a
Rust panic: worlds whose state is no longer finite or sane are reset before the step, and a
panicking step is undone and retried without the suspect worlds (`step`).
"""

from __future__ import annotations

import os

import mujoco
import numpy as np

from starter_kit.physics.base import ContactReadout, Physics, PhysicsError
from starter_kit.physics.motrix_mjcf import TERRAIN_BODY, motrix_mjcf
from starter_kit.scene import BODY_GEOMS, FOOT_GEOMS, LEG_BODIES, LEGS

SANE_SPEED = 100.0  # |qvel| beyond this before a step: a world about to take the batch down with it
# the judges' solver, whatever MuJoCo's options say (MotrixSim reads MJCF `tolerance` as its square)
SOLVER_ITERATIONS, SOLVER_TOLERANCE = 100, 1e-4


def _import_motrixsim():
    os.environ.setdefault("RUST_LOG", "error")  # its unsupported-field warnings are known (motrix_mjcf)
    try:
        import motrixsim
    except ImportError:
        raise PhysicsError("the motrixsim backend needs the motrixsim package (pip install motrixsim==0.10.1)") from None
    return motrixsim


def _swap_quats(q: np.ndarray, starts: np.ndarray, order: list[int]) -> np.ndarray:
    for a in starts:
        q[:, a + 3:a + 7] = q[:, a + 3:a + 7][:, order]
    return q


TO_XYZW, TO_WXYZ = [1, 2, 3, 0], [3, 0, 1, 2]


class MotrixPhysics(Physics):
    def __init__(self, spec: mujoco.MjSpec, model: mujoco.MjModel, num_envs: int, nthread: int):
        ms = self._ms = _import_motrixsim()
        try:
            ms.init_thread_pool(num_threads=nthread)  # once per process, before the first step
        except RuntimeError:  # already set up by an earlier env of this process
            pass
        try:
            self.m = m = ms.load_mjcf_str(motrix_mjcf(spec.to_xml()))
        except (RuntimeError, ValueError) as err:
            raise PhysicsError(f"MotrixSim refused the scene: {err}") from None
        self.model, self.num_envs = model, num_envs
        m.options.max_iterations, m.options.solver_tolerance = SOLVER_ITERATIONS, SOLVER_TOLERANCE
        m.reports.contact_forces = True  # the feet's contact forces are read from link wrenches
        self.d = ms.SceneData(m, batch=[num_envs])
        self._check_masses(model)
        free = np.flatnonzero(model.jnt_type == mujoco.mjtJoint.mjJNT_FREE)
        self._free_q = model.jnt_qposadr[free]
        self._home = model.key_qpos[model.keyframe("home").id].copy()
        self.qpos = np.tile(self._home, (num_envs, 1))
        self.qvel = np.zeros((num_envs, model.nv))
        self.ctrl = np.zeros((num_envs, model.nu))
        self._pushed_q, self._pushed_v = np.full_like(self.qpos, np.nan), np.full_like(self.qvel, np.nan)
        g = m.get_geom_index
        self._feet_links = [m.get_link_index(f"{leg}_foot") for leg in LEGS]
        self._feet_geoms = [m.geoms[g(name)] for name in FOOT_GEOMS]
        solid = [x for x in m.geoms if not x.visual_only and x.link is not None]
        robot_links = {link.index for link in m.get_body("base").links}
        robot = [x.index for x in solid if x.link.index in robot_links]
        self._terrain = [x for x in solid if x.link.body is not None and x.link.body.name == TERRAIN_BODY]
        self._box_pairs = np.array([[g(b), t.index] for b in BODY_GEOMS for t in self._terrain], np.uint32)
        balls = [x.index for x in solid if (x.name or "").startswith("ball_")]
        self._ball_pairs = [np.array([[b, r] for r in robot], np.uint32) for b in balls]
        self._leg_sensors = [f"{b}_contact" for b in LEG_BODIES]
        self._friction0 = np.array([t.friction for t in self._terrain], np.float32).reshape(-1, 3)
        self._links = {name: m.get_link(name) for name in ("base",)}
        self.forward()

    def _check_masses(self, model: mujoco.MjModel) -> None:
        """The same robot in both engines: MotrixSim's link masses against MuJoCo's bodies."""
        for link in self.m.get_body("base").links:
            want = model.body(link.name).mass[0]
            if abs(link.mass - want) > 1e-4 * max(want, 1.0):
                raise PhysicsError(f"MotrixSim reads body {link.name!r} as {link.mass:.6g} kg, MuJoCo "
                                   f"{want:.6g} kg: the scene translation is wrong (physics/motrix_mjcf.py)")

    # ---------------------------------------------------------------- state

    def _push(self, ids: np.ndarray) -> None:
        """Worlds ids from the mirrors into MotrixSim (positions, velocities), kinematics updated."""
        if ids.size == 0:
            return
        q = _swap_quats(self.qpos[ids].astype(np.float32), self._free_q, TO_XYZW)
        for a in self._free_q:
            norm = np.linalg.norm(q[:, a + 3:a + 7], axis=1, keepdims=True)
            q[:, a + 3:a + 7] = np.where(norm > 0, q[:, a + 3:a + 7] / np.where(norm > 0, norm, 1), [0, 0, 0, 1])
        sub = self.d[self._ms.DisjointIndices(ids)]
        sub.reset(self.m, dof_pos=q, dof_vel=self.qvel[ids].astype(np.float32), forward_kinematic=True,
                  reset_overrides=False)
        self._pushed_q[ids], self._pushed_v[ids] = self.qpos[ids], self.qvel[ids]

    def _pull(self) -> None:
        self.qpos[:] = _swap_quats(self.d.dof_pos.astype(np.float64), self._free_q, TO_WXYZ)
        self.qvel[:] = self.d.dof_vel
        self._pushed_q[:], self._pushed_v[:] = self.qpos, self.qvel
        self._foot_pos = np.stack([x.get_pose(self.d)[:, :3] for x in self._feet_geoms], axis=1).astype(np.float64)

    def _written(self) -> np.ndarray:
        """Worlds whose mirrors the env changed since they were last pushed or pulled."""
        return np.flatnonzero((self.qpos != self._pushed_q).any(axis=1) | (self.qvel != self._pushed_v).any(axis=1))

    def reset(self, ids: np.ndarray) -> None:
        self.qpos[ids] = self._home
        self.qvel[ids] = 0.0
        self.ctrl[ids] = 0.0

    def forward(self, ids: np.ndarray | None = None) -> None:
        self._push(np.arange(self.num_envs) if ids is None else np.asarray(ids))
        self._pull()

    def step(self, nstep: int) -> np.ndarray:
        failed = ~(np.abs(self.qvel).max(axis=1) <= SANE_SPEED) | ~np.isfinite(self.qpos).all(axis=1)
        if failed.any():  # the env resets them as diverged; until then they must not poison the batch
            self.reset(np.flatnonzero(failed))
        self._push(self._written())
        self.d.actuator_ctrls = self.ctrl.astype(np.float32)
        before_q, before_v = self.qpos.copy(), self.qvel.copy()
        try:
            self.m.step_n(self.d, nstep) if nstep > 1 else self.m.step(self.d)
        except BaseException as err:  # a Rust panic is a BaseException: undo the step, drop the suspects
            if isinstance(err, (KeyboardInterrupt, SystemExit)):
                raise
            self.qpos[:], self.qvel[:] = before_q, before_v
            suspects = np.abs(before_v).max(axis=1) > 0.2 * SANE_SPEED
            failed |= suspects if suspects.any() else np.ones(self.num_envs, bool)
            self.reset(np.flatnonzero(failed))
            self._pushed_q[:] = np.nan  # every world is pushed again
            self._push(np.arange(self.num_envs))
            self.d.actuator_ctrls = self.ctrl.astype(np.float32)
            self.m.step_n(self.d, nstep) if nstep > 1 else self.m.step(self.d)
        self._pull()
        return failed

    # ---------------------------------------------------------------- readouts

    def foot_pos(self) -> np.ndarray:
        return self._foot_pos

    def contacts(self) -> ContactReadout:
        cq = self.m.get_contact_query(self.d)
        n = self.num_envs
        force = self.m.get_link_net_contact_forces(self.d, indices=self._feet_links)[..., :3]  # on the foot, world
        body = cq.is_colliding(self._box_pairs).any(axis=1) if len(self._box_pairs) else np.zeros(n, bool)
        balls = np.stack([cq.is_colliding(p).any(axis=1) for p in self._ball_pairs], axis=1) if self._ball_pairs \
            else np.zeros((n, 0), bool)
        legs = self.m.get_sensor_values(self._leg_sensors, self.d) > 0
        return ContactReadout(foot_force=np.asarray(force, np.float64), body=body, legs=legs.reshape(n, -1),
                              balls=balls)

    # ---------------------------------------------------------------- randomisation

    def scale_world_friction(self, ids: np.ndarray, scale: np.ndarray) -> None:
        sub = self.d[self._ms.DisjointIndices(np.asarray(ids))]
        for geom, nominal in zip(self._terrain, self._friction0):
            f = np.tile(nominal, (len(ids), 1))
            f[:, 0] *= scale
            geom.set_friction_override(sub, f)

    def set_body_mass(self, ids: np.ndarray, body: int, mass: np.ndarray) -> None:
        link = self.m.get_link(self.model.body(body).name)
        link.set_mass_override(self.d[self._ms.DisjointIndices(np.asarray(ids))], np.asarray(mass, np.float32))

    def world(self, i: int) -> tuple[mujoco.MjModel, mujoco.MjData]:
        """World i's state in the MuJoCo model (for rendering: MotrixSim has no MjData)."""
        data = mujoco.MjData(self.model)
        data.qpos[:], data.qvel[:], data.ctrl[:] = self.qpos[i], self.qvel[i], self.ctrl[i]
        mujoco.mj_forward(self.model, data)
        return self.model, data
