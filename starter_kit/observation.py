"""The official 54-number observation (spec §3) and its velocity command, vectorised.

| index | content                                   | scale          |
|-------|-------------------------------------------|----------------|
| 0–2   | base linear velocity (body frame)         | × 2.0          |
| 3–5   | gyro (body frame)                         | × 0.25         |
| 6–8   | gravity in the body frame                 | —              |
| 9–20  | joint angle − default                     | × 1.0          |
| 21–32 | joint velocity                            | × 0.05         |
| 33–44 | last filtered action                      | —              |
| 45–47 | velocity command (vx, vy, yaw rate)       | × (2, 2, 0.25) |
| 48–49 | target xy − robot xy                      | ÷ 5            |
| 50    | heading error to target, wrapped          | ÷ π            |
| 51    | clip(distance / 5, 0, 1)                  | —              |
| 52    | reached flag (distance < 0.3 m)           | —              |
| 53    | stop-ready flag (reached, |yaw rate| < 0.05) | —            |
"""

from __future__ import annotations

import numpy as np

from starter_kit.config import ObservationConfig
from starter_kit.rotations import wrap_angle

POLICY_DIM = 54
PRIVILEGED_EXTRA_DIM = 4  # base height, true world linear velocity (3)

SLICES = {
    "lin_vel": slice(0, 3),
    "gyro": slice(3, 6),
    "gravity": slice(6, 9),
    "joint_pos": slice(9, 21),
    "joint_vel": slice(21, 33),
    "last_action": slice(33, 45),
    "command": slice(45, 48),
    "target_error": slice(48, 50),
    "heading_error": slice(50, 51),
    "distance": slice(51, 52),
    "reached": slice(52, 53),
    "stop_ready": slice(53, 54),
}


def navigation(xy: np.ndarray, yaw: np.ndarray, target: np.ndarray, cfg: ObservationConfig) -> dict[str, np.ndarray]:
    """Target error, distance, heading error, reached flag and the velocity command."""
    err = target - xy
    distance = np.hypot(err[:, 0], err[:, 1])
    heading_error = wrap_angle(np.arctan2(err[:, 1], err[:, 0]) - yaw)
    reached = distance < cfg.reached_radius
    command = np.empty((xy.shape[0], 3))
    command[:, :2] = np.clip(err, -cfg.command_clip, cfg.command_clip)
    yaw_cmd = np.clip(heading_error, -cfg.command_clip, cfg.command_clip)
    yaw_cmd[np.abs(heading_error) < np.deg2rad(cfg.yaw_deadband_deg)] = 0.0
    command[:, 2] = yaw_cmd
    command[reached] = 0.0
    return dict(target_error=err, distance=distance, heading_error=heading_error, reached=reached,
                command=command, yaw=yaw)


def policy_obs(kin: dict, default_q: np.ndarray, filtered_action: np.ndarray, stop_ready: np.ndarray,
               cfg: ObservationConfig) -> np.ndarray:
    """The 54 numbers, (N, 54), from the kinematics of `VBotEnv._kinematics`."""
    n = kin["qpos"].shape[0]
    out = np.empty((n, POLICY_DIM))
    out[:, 0:3] = kin["lin_vel_body"] * cfg.lin_vel_scale
    out[:, 3:6] = kin["ang_vel_body"] * cfg.gyro_scale
    out[:, 6:9] = kin["gravity"]
    out[:, 9:21] = kin["qpos"][:, 7:19] - default_q
    out[:, 21:33] = kin["qvel"][:, 6:18] * cfg.joint_vel_scale
    out[:, 33:45] = filtered_action
    out[:, 45:48] = kin["command"] * np.asarray(cfg.command_scale)
    out[:, 48:50] = kin["target_error"] / cfg.target_scale
    out[:, 50] = kin["heading_error"] / np.pi
    out[:, 51] = np.clip(kin["distance"] / cfg.distance_scale, 0.0, 1.0)
    out[:, 52] = kin["reached"]
    out[:, 53] = stop_ready
    return out


def height_scan(kin: dict, arena, cfg: ObservationConfig) -> np.ndarray:
    """Terrain height minus base height on a grid around the robot, in its heading frame, (N, nx·ny),
    clipped to ±1 m. Rotating with the heading (not with roll/pitch) keeps the grid level."""
    gx, gy = np.meshgrid(np.asarray(cfg.height_scan_x), np.asarray(cfg.height_scan_y), indexing="ij")
    local = np.stack([gx.ravel(), gy.ravel()], axis=1)  # (P, 2)
    c, s = np.cos(kin["yaw"]), np.sin(kin["yaw"])
    base = kin["qpos"][:, :3]
    wx = base[:, 0:1] + c[:, None] * local[:, 0] - s[:, None] * local[:, 1]
    wy = base[:, 1:2] + s[:, None] * local[:, 0] + c[:, None] * local[:, 1]
    pts = np.stack([wx, wy], axis=2).reshape(-1, 2)
    z = np.repeat(base[:, 2], local.shape[0])
    # the world of each scan point only where worlds differ (terrain levels): no array per step otherwise
    worlds = np.repeat(kin["worlds"], local.shape[0]) if getattr(arena, "world_level", None) is not None else None
    h = arena.surface_height(pts, z, worlds=worlds).reshape(base.shape[0], -1)
    return np.clip(np.nan_to_num(h - base[:, 2:3], neginf=-1.0), -1.0, 1.0)


def height_scan_dim(cfg: ObservationConfig) -> int:
    return len(cfg.height_scan_x) * len(cfg.height_scan_y)


def ball_obs(kin: dict, ball_pos: np.ndarray, ball_vel: np.ndarray) -> np.ndarray:
    """Each ball's position and velocity relative to the robot, heading frame, (N, 6·balls)."""
    c, s = np.cos(kin["yaw"])[:, None], np.sin(kin["yaw"])[:, None]
    rel = ball_pos - kin["qpos"][:, None, :3]
    rot = lambda v: np.stack([c * v[..., 0] + s * v[..., 1], -s * v[..., 0] + c * v[..., 1], v[..., 2]], -1)  # noqa: E731
    return np.concatenate([rot(rel), rot(ball_vel)], axis=2).reshape(ball_pos.shape[0], -1)


def privileged_extra(kin: dict, arena) -> np.ndarray:
    """Critic-only inputs: true base height above the terrain and world linear velocity."""
    qpos = kin["qpos"]
    height = qpos[:, 2] - arena.surface_height(qpos[:, :2], worlds=kin["worlds"])
    return np.concatenate([height[:, None], kin["qvel"][:, 0:3]], axis=1)
