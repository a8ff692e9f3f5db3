"""Left-right mirror of the VBot's observations and actions, as index permutations and signs.

Reflecting the whole world in its x–z plane (y → −y) turns one valid state into another: the
robot's left legs become its right legs, hip abduction changes sign, lateral and yaw quantities
change sign. A learner can use the mirrored samples as free data (symmetry augmentation).
Each map is `(perm, sign)` with `mirror(x) = x[..., perm] * sign`; every map is its own inverse.
The stage-1 disc is mirror-symmetric about that plane; elsewhere the height scan carries the terrain.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from starter_kit.config import EnvConfigError, ObservationConfig
from starter_kit.observation import POLICY_DIM

Map = tuple[np.ndarray, np.ndarray]

LEG_SWAP = (1, 0, 3, 2)  # legs FR, FL, RR, RL → FL, FR, RL, RR
JOINT_SIGN = (-1.0, 1.0, 1.0)  # hip (about x) flips; thigh and calf (about y) do not


def _joints(offset: int) -> Map:
    perm = np.array([offset + 3 * leg + j for leg in LEG_SWAP for j in range(3)])
    return perm, np.tile(JOINT_SIGN, 4)


def _signs(offset: int, signs: tuple[float, ...]) -> Map:
    return np.arange(offset, offset + len(signs)), np.asarray(signs, dtype=float)


def _join(*maps: Map) -> Map:
    return np.concatenate([m[0] for m in maps]), np.concatenate([m[1] for m in maps])


def action_map() -> Map:
    """The 12 actions (joint order FR, FL, RR, RL × hip, thigh, calf)."""
    return _joints(0)


def policy_map() -> Map:
    """The official 54 numbers (spec §3)."""
    return _join(
        _signs(0, (1, -1, 1)),  # body linear velocity
        _signs(3, (-1, 1, -1)),  # gyro: an axial vector, so x and z flip
        _signs(6, (1, -1, 1)),  # gravity in the body frame
        _joints(9), _joints(21), _joints(33),  # joint angles, velocities, last filtered action
        _signs(45, (1, -1, -1)),  # command vx, vy, yaw rate
        _signs(48, (1, -1)),  # target error (world x, y: the mirror plane is the world's x–z plane)
        _signs(50, (-1, 1, 1, 1)),  # heading error, distance, reached, stop-ready
    )


def critic_map() -> Map:
    """Policy numbers + base height and world linear velocity."""
    return _join(policy_map(), _signs(POLICY_DIM, (1, 1, -1, 1)))


def height_scan_map(cfg: ObservationConfig) -> Map:
    """The heading-frame grid (x-major), its y rows reversed; needs a grid symmetric in y."""
    ys = np.asarray(cfg.height_scan_y)
    if not np.allclose(ys, -ys[::-1]):
        raise EnvConfigError(f"observation.height_scan_y {tuple(ys)}: a mirrored scan needs a grid symmetric about y = 0")
    perm = np.arange(len(cfg.height_scan_x) * len(ys)).reshape(-1, len(ys))[:, ::-1].ravel()
    return perm, np.ones(perm.size)


def balls_map(count: int) -> Map:
    """Each ball's heading-frame position and velocity: y flips."""
    return _join(*(_signs(6 * b, (1, -1, 1, 1, -1, 1)) for b in range(count)))


def observation_maps(dims: dict[str, int], cfg: ObservationConfig) -> dict[str, Map]:
    """A map for every observation group of an env (`VBotEnv.observation_dims()`)."""
    makers = {"policy": policy_map, "critic": critic_map, "height_scan": lambda: height_scan_map(cfg),
              "balls": lambda: balls_map(dims["balls"] // 6)}
    unknown = sorted(set(dims) - set(makers))
    if unknown:
        raise EnvConfigError(f"no mirror for observation groups {unknown}; known: {sorted(makers)}")
    maps = {group: makers[group]() for group in dims}
    for group, (perm, _) in maps.items():  # e.g. a layout constant changed without its map
        assert len(perm) == dims[group], f"{group}: mirror has {len(perm)} entries, group has {dims[group]}"
    return maps


def mirror(x: np.ndarray, m: Map) -> np.ndarray:
    """Apply a map along the last axis."""
    perm, sign = m
    return x[..., perm] * sign


def mirrored_policy(policy: Callable[[dict[str, np.ndarray]], np.ndarray],
                    obs_maps: dict[str, Map]) -> Callable[[dict[str, np.ndarray]], np.ndarray]:
    """The policy played in the mirror: it sees each state's mirror image and its action is mirrored
    back. A symmetric policy is unchanged by this; a lopsided one swaps its good and bad sides, which
    tells a one-sided weakness of the policy from an asymmetry of the physics."""
    act = action_map()

    def play(obs: dict[str, np.ndarray]) -> np.ndarray:
        return mirror(policy({k: mirror(v, obs_maps[k]) for k, v in obs.items()}), act)

    return play
