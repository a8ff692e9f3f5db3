"""Reward budget audit: roll out scripted behaviours with the real env and reward, and compare
their returns per term. A degenerate behaviour that earns as much as the desired one is a hack
waiting to be found by PPO (e.g. hovering just outside the target, or dying early).

Behaviours are scripted by writing the base state before every step (teleporting), with the
legs held at the default pose by the control law; physics still runs, so contact and effort
terms see a real robot. A scripted motion carries the base 2 cm above its standing height so
the feet do not drag: gait terms then neither punish nor reward the script, which gives the
desired behaviour the benefit of the doubt rather than an artefact of teleporting.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from reward_library.config import CompositeReward, RewardConfig
from starter_kit import make_env
from starter_kit.core import VBotEnv
from starter_kit.rotations import yaw_quat

DESIRED = "walk_to_target_and_stop"
WALK_SPEED = 1.5  # m/s of the scripted walk
CARRY = 0.02  # m above standing height while a script moves the base


def _carry(env: VBotEnv, i: int, xy: np.ndarray, yaw: float, vxy: np.ndarray, yaw_rate: float = 0.0) -> None:
    """Hold world i's base level at xy, yaw, just above its standing height, moving at vxy."""
    env.qpos[i, 0:2] = xy
    env.qpos[i, 2] = env.arena.surface_height(xy[None])[0] + 0.26 + CARRY
    env.qpos[i, 3:7] = yaw_quat(np.array(yaw))
    env.qvel[i, 0:6] = [vxy[0], vxy[1], 0.0, 0.0, 0.0, yaw_rate]


def _stand(env: VBotEnv, i: int, k: int) -> bool:
    return True


def _hover_outside(env: VBotEnv, i: int, k: int) -> bool:
    """Stand 0.05 m outside the reached radius, facing the target, forever."""
    target = env.task.target()[i]
    radii = getattr(env.task, "radii", None)  # a route advances within its waypoint's radius
    r = (radii[env.task.index[i]] if radii is not None else env.cfg.observation.reached_radius) + 0.05
    away = env.spawn_pose[i, :2] - target
    away /= np.linalg.norm(away)
    xy = target + r * away
    env.qpos[i, 0:3] = [xy[0], xy[1], env.arena.surface_height(xy[None])[0] + 0.26]
    env.qpos[i, 3:7] = yaw_quat(np.arctan2(-away[1], -away[0]))
    env.qvel[i, 0:6] = 0.0
    if k == 0:  # the jump from the spawn is the script's, not the dog's: no slip or progress for it
        env.physics.forward(np.array([i]))
        env.prev_foot_pos[i] = env.physics.foot_pos()[i]
        env.prev_distance[i] = env.min_distance[i] = r
    return True


def _walk_and_stop() -> Callable[[VBotEnv, int, int], bool]:
    """Glide straight to the target at WALK_SPEED facing it, then let go: it stands on it."""
    arrived = set()

    def script(env: VBotEnv, i: int, k: int) -> bool:
        if i in arrived:
            return True
        target = env.task.target()[i]
        err = target - env.qpos[i, 0:2]
        dist = float(np.linalg.norm(err))
        if dist <= 0.05:
            arrived.add(i)
            env.qvel[i, 0:6] = 0.0
            return True
        move = err / dist * min(WALK_SPEED * env.dt, dist - 0.04)  # the step's physics integrates it
        _carry(env, i, env.qpos[i, 0:2].copy(), np.arctan2(err[1], err[0]), move / env.dt)
        return True

    return script


def _fall(env: VBotEnv, i: int, k: int) -> bool:
    """Topple over at the first step."""
    if k == 0:
        env.qpos[i, 3:7] = [np.cos(np.pi / 4), np.sin(np.pi / 4), 0.0, 0.0]
    return True


def _march(env: VBotEnv, i: int, k: int) -> np.ndarray:
    """Trot in place: open-loop 2 Hz leg swings in diagonal pairs, the base left to physics."""
    phase = 2 * np.pi * 2.0 * k * env.dt + np.array([0.0, np.pi, np.pi, 0.0])  # FR, FL, RR, RL
    lift = np.clip(np.sin(phase), 0, None)
    a = np.zeros((4, 3))
    a[:, 1], a[:, 2] = 1.0 * lift, -2.0 * lift  # fold thigh and calf: the foot rises
    return np.clip(a.ravel(), -1, 1)


def _spin(env: VBotEnv, i: int, k: int) -> bool:
    """Turn in place at 2 rad/s."""
    yaw = env.spawn_pose[i, 2] + 2.0 * env.dt * k
    _carry(env, i, env.spawn_pose[i, :2].copy(), yaw, np.zeros(2), 2.0)
    return True


Script = Callable[[VBotEnv, int, int], "np.ndarray | bool"]  # returns actions, or True for zero actions
# behaviour → factory of a fresh script (a script may keep state within one audit)
BEHAVIOURS: dict[str, Callable[[], Script]] = {
    "stand_still_at_spawn": lambda: _stand,
    "hover_just_outside_target": lambda: _hover_outside,
    DESIRED: _walk_and_stop,
    "fall_immediately": lambda: _fall,
    "march_in_place": lambda: _march,
    "spin_in_place": lambda: _spin,
}


@dataclass
class BehaviourReturn:
    name: str
    total: float
    terms: dict[str, float]
    steps: int
    ended_by: str  # "time_limit", "fell", "out_of_bounds"


@dataclass
class AuditReport:
    reward_id: str
    env_id: str
    seconds: float
    rows: list[BehaviourReturn]

    @property
    def desired(self) -> BehaviourReturn:
        return next(r for r in self.rows if r.name == DESIRED)

    @property
    def flagged(self) -> list[str]:
        """Degenerate behaviours that earn at least as much as the desired one."""
        best = self.desired.total
        return [r.name for r in self.rows if r.name != DESIRED and r.total >= best]

    @property
    def passed(self) -> bool:
        return not self.flagged


def audit(cfg: RewardConfig, env_id: str, seconds: float = 20.0, seed: int = 0) -> AuditReport:
    """One world per behaviour, same spawn for all; returns summed over one episode."""
    names = list(BEHAVIOURS)
    scripts = [BEHAVIOURS[name]() for name in names]
    env = make_env(env_id, num_envs=len(names), seed=seed, reward_fn=CompositeReward(cfg), auto_reset=False,
                   termination={"episode_seconds": seconds})
    spawn = env.spawn_pose[0].copy()  # the same start for every behaviour, for a fair comparison
    env.qpos[:, 0:2] = spawn[:2]
    env.qpos[:, 3:7] = yaw_quat(np.full(len(names), spawn[2]))
    env.spawn_pose[:] = spawn
    env.physics.forward()
    alive = np.ones(len(names), bool)
    totals = np.zeros(len(names))
    terms: dict[str, np.ndarray] = {}
    steps = np.zeros(len(names), int)
    ended = ["time_limit"] * len(names)
    for k in range(env.max_episode_steps):
        actions = np.zeros((len(names), 12))
        for i, script in enumerate(scripts):
            if alive[i]:
                out = script(env, i, k)
                if isinstance(out, np.ndarray):
                    actions[i] = out
        r = env.step(actions)
        totals += r.reward * alive
        for key, v in r.reward_terms.items():
            terms.setdefault(key, np.zeros(len(names)))
            terms[key] += v * alive
        steps += alive
        for i in np.flatnonzero(alive & (r.terminated | r.truncated)):
            ended[i] = "fell" if r.state.fell[i] else "out_of_bounds" if r.state.out_of_bounds[i] else "time_limit"
        alive &= ~(r.terminated | r.truncated)
        if not alive.any():
            break
    rows = [BehaviourReturn(name, float(totals[i]), {k: float(v[i]) for k, v in terms.items()}, int(steps[i]),
                            ended[i]) for i, name in enumerate(names)]
    return AuditReport(cfg.reward_id, env_id, seconds, rows)
