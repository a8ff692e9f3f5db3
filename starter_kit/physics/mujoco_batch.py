"""MuJoCo's `mujoco.batch.Batch`: N worlds stepped in C on every owned core; contacts from sensors.

After a step the geom positions (feet) are those the last physics step started from: MuJoCo
computes kinematics before it integrates. At 5 ms per physics step that is the lag the env has
always had; `forward()` brings them up to the state.
"""

from __future__ import annotations

import copy

import mujoco
import mujoco.batch as mjb
import numpy as np

from starter_kit.physics.base import ContactReadout, Physics
from starter_kit.scene import BODY_GEOMS, FOOT_GEOMS, LEG_BODIES, LEGS


class MujocoPhysics(Physics):
    def __init__(self, model: mujoco.MjModel, num_envs: int, nthread: int):
        self.model, self.num_envs = model, num_envs
        self.batch = mjb.Batch(model, num_envs, nthread)
        b = self.batch
        self.qpos, self.qvel, self.ctrl = b.bind("qpos"), b.bind("qvel"), b.bind("ctrl")
        self._sensordata, self._geom_xpos = b.bind("sensordata"), b.bind("geom_xpos")
        self._home = model.keyframe("home").id
        self._feet = np.array([model.geom(g).id for g in FOOT_GEOMS])

        def adr(name: str) -> slice:
            s = model.sensor(name)
            return slice(int(s.adr[0]), int(s.adr[0] + s.dim[0]))

        self._foot_force = np.r_[tuple(adr(f"{leg}_foot_contact") for leg in LEGS)]
        self._body = np.array([adr(f"{g}_contact").start for g in BODY_GEOMS])
        self._legs = np.array([adr(f"{b}_contact").start for b in LEG_BODIES])
        balls = [s for s in range(model.nsensor) if (model.sensor(s).name or "").endswith("_touch")]
        self._balls = np.array([int(model.sensor_adr[s]) for s in balls], dtype=int)
        self._warnings_seen = np.zeros(num_envs, np.int64)
        colliding = np.flatnonzero((model.geom_contype != 0) | (model.geom_conaffinity != 0))
        robot = model.body_rootid[model.geom_bodyid[colliding]] == model.body_rootid[model.body("base").id]
        self._world_geoms = colliding[~robot]
        self._world_friction0 = model.geom_friction[self._world_geoms, 0].copy()
        self._mass0 = model.body_mass.copy()
        self._models: list[mujoco.MjModel] | None = None  # per world, once `use_models` is called
        self._owned = np.zeros(num_envs, bool)  # world i's model is its own copy (randomised)

    @property
    def geom_xpos(self) -> np.ndarray:
        return self._geom_xpos

    def reset(self, ids: np.ndarray) -> None:
        self.batch.reset(ids, keyframe=self._home, stage=mujoco.mjtStage.mjSTAGE_NONE)
        self.qvel[ids] = 0.0
        self.ctrl[ids] = 0.0

    def forward(self, ids: np.ndarray | None = None) -> None:
        self.batch.forward(ids) if ids is not None else self.batch.forward()
        if ids is not None:  # a world's warnings count from its reset
            self._warnings_seen[ids] = self.batch.warning[ids, :, 1].sum(axis=1)

    def step(self, nstep: int) -> np.ndarray:
        failed = np.zeros(self.num_envs, bool)
        try:
            self.batch.step(nstep=nstep)
        except mjb.SimulationError as err:  # those worlds kept their old state
            failed[err.ids] = True
        warnings = self.batch.warning[:, :, 1].sum(axis=1)
        failed |= warnings > self._warnings_seen  # e.g. bad qacc: MuJoCo silently reset that world
        self._warnings_seen = warnings
        return failed

    def foot_pos(self) -> np.ndarray:
        return self._geom_xpos[:, self._feet]

    def contacts(self) -> ContactReadout:
        sd = self._sensordata
        n = self.num_envs
        return ContactReadout(
            foot_force=-sd[:, self._foot_force].reshape(n, 4, 3),  # the sensor gives the foot's push
            body=(sd[:, self._body] > 0).any(axis=1), legs=sd[:, self._legs] > 0,
            balls=sd[:, self._balls] > 0 if self._balls.size else np.zeros((n, 0), bool))

    def scale_world_friction(self, ids: np.ndarray, scale: np.ndarray) -> None:
        if self._models is not None:
            for i, s in zip(ids, scale):
                self._own(i).geom_friction[self._world_geoms, 0] = s * self._world_friction0
            self.batch.set_models(tuple(self._models))
            return
        fr = self.batch.expand("geom_friction")
        fr[np.ix_(ids, self._world_geoms, [0])] = scale[:, None, None] * self._world_friction0[None, :, None]

    def set_body_mass(self, ids: np.ndarray, body: int, mass: np.ndarray) -> None:
        if self._models is not None:
            for i, m in zip(ids, mass):
                model = self._own(i)
                model.body_mass[body] = m
                mujoco.mj_setConst(model, mujoco.MjData(model))
            self.batch.set_models(tuple(self._models))
            return
        self.batch.expand("body_mass")[ids, body] = mass
        self.batch.set_const(ids)

    # per-world models (terrain levels): the batch's expanded fields cannot be used beside them, so a
    # randomised world gets its own copy of its level's model
    def use_models(self, ids: np.ndarray, models: list[mujoco.MjModel]) -> None:
        if self._models is None:
            self._models = [self.model] * self.num_envs
        for i, model in zip(ids, models):
            self._models[i] = model
        self._owned[ids] = False
        self.batch.set_models(tuple(self._models))

    def _own(self, i: int) -> mujoco.MjModel:
        if not self._owned[i]:
            self._models[i] = copy.copy(self._models[i])
            self._owned[i] = True
        return self._models[i]

    def world(self, i: int) -> tuple[mujoco.MjModel, mujoco.MjData]:
        model, data = self.batch.get_model(i), self.batch.get_data(i)
        mujoco.mj_forward(model, data)
        return model, data
