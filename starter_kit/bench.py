"""Benchmarks of the simulation, measured side by side in one run (the machine is noisy).

- `env_throughput`: control steps/s of the full env step (PD, observation, reward, resets)
  against raw `Batch.step` physics replaying exactly the same states, and their ratio.
- `timestep_study`: what each physics step size costs and buys (the SimConfig choice).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import mujoco.batch as mjb
import numpy as np

from starter_kit.config import SimConfig
from starter_kit.registry import env_config, make_env
from starter_kit.scene import FOOT_GEOMS


def _policy(n: int, seed: int, amplitude: float):
    rng = np.random.default_rng(seed)
    return lambda: rng.uniform(-amplitude, amplitude, (n, 12))


@dataclass
class ThroughputRow:
    num_envs: int
    env_steps_per_s: float
    physics_steps_per_s: float

    @property
    def ratio(self) -> float:
        return self.env_steps_per_s / self.physics_steps_per_s


def env_throughput(env_id: str, num_envs: int, steps: int = 200, warmup: int = 20, amplitude: float = 0.3,
                   seed: int = 0, overrides: dict | None = None) -> ThroughputRow:
    """Full env step vs raw physics on the same trajectory (random actions of the given amplitude);
    overrides: env config overrides (e.g. terrain levels)."""

    def run(record: bool):
        env = make_env(env_id, num_envs=num_envs, seed=seed, **(overrides or {}))
        act = _policy(num_envs, seed, amplitude)
        for _ in range(warmup):
            env.step(act())
        states, ctrls = [], []
        start = time.perf_counter()
        for _ in range(steps):
            if record:
                states.append(env.physics.batch.state.copy())
            env.step(act())
            if record:
                ctrls.append(env.ctrl.copy())
        return env, time.perf_counter() - start, states, ctrls

    env, env_time, _, _ = run(record=False)
    _, _, states, ctrls = run(record=True)  # deterministic: the same trajectory again
    raw = mjb.Batch(env.model, num_envs, env.physics.batch.nthread)
    if env.physics.batch.models is not None:  # terrain levels: each world on its own level's model
        raw.set_models(env.physics.batch.models)
    sim, ctrl = raw.state, raw.bind("ctrl")
    physics_time = 0.0
    for s, u in zip(states, ctrls):
        sim[:] = s
        ctrl[:] = u
        t = time.perf_counter()
        raw.step(nstep=env.cfg.sim.steps_per_action)
        physics_time += time.perf_counter() - t
    n = steps * num_envs
    return ThroughputRow(num_envs, n / env_time, n / physics_time)


@dataclass
class TimestepRow:
    substeps: int
    physics_dt: float
    pd_every_substep: bool
    stand_height: float
    penetration_p99_mm: float
    penetration_max_mm: float
    max_joint_speed: float
    steps_per_s: float


def timestep_study(num_envs: int = 128, steps: int = 600, seed: int = 0) -> list[TimestepRow]:
    """Standing height, foot penetration under random actions, and cost, per physics step choice."""
    rows = []
    for substeps, pd_each in ((1, False), (2, False), (2, True), (4, False)):
        sim = SimConfig(substeps=substeps, pd_every_substep=pd_each)
        cfg = env_config("vbot_navigation_section001").model_copy(update={"sim": sim})
        # standing: zero actions for 5 s
        env = make_env(cfg.env_id, num_envs=4, seed=seed, config=cfg)
        for _ in range(500):
            r = env.step(np.zeros((4, 12)))
        stand = float(r.state.base_height.mean())
        # stress: full-range random actions
        env = make_env(cfg.env_id, num_envs=num_envs, seed=seed, config=cfg)
        act = _policy(num_envs, seed, 1.0)
        radius = env.model.geom_size[env.model.geom(FOOT_GEOMS[0]).id, 0]
        pens, speed = [], 0.0
        start = time.perf_counter()
        for _ in range(steps):
            r = env.step(act())
            depth = radius - env.physics.foot_pos()[:, :, 2]
            pens.append(depth[depth > 0])
            speed = max(speed, float(np.abs(r.state.joint_vel).max()))
        elapsed = time.perf_counter() - start
        pen = np.concatenate(pens)
        rows.append(TimestepRow(substeps, sim.control_dt / substeps, pd_each, stand, 1000 * np.percentile(pen, 99),
                                1000 * pen.max(), speed, steps * num_envs / elapsed))
    return rows
