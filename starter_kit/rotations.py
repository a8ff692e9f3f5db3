"""Vectorised rotation helpers over MuJoCo (w, x, y, z) quaternions, shape (N, 4)."""

from __future__ import annotations

import numpy as np


def quat_to_mat(q: np.ndarray) -> np.ndarray:
    """Rotation matrices (N, 3, 3), body → world, from unit quaternions (N, 4)."""
    w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    m = np.empty((q.shape[0], 3, 3))
    xx, yy, zz = x * x, y * y, z * z
    xy, xz, yz, wx, wy, wz = x * y, x * z, y * z, w * x, w * y, w * z
    m[:, 0, 0] = 1 - 2 * (yy + zz)
    m[:, 0, 1] = 2 * (xy - wz)
    m[:, 0, 2] = 2 * (xz + wy)
    m[:, 1, 0] = 2 * (xy + wz)
    m[:, 1, 1] = 1 - 2 * (xx + zz)
    m[:, 1, 2] = 2 * (yz - wx)
    m[:, 2, 0] = 2 * (xz - wy)
    m[:, 2, 1] = 2 * (yz + wx)
    m[:, 2, 2] = 1 - 2 * (xx + yy)
    return m


def world_to_body(rot: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Express world vectors v (N, 3) in the body frames given by rot (N, 3, 3)."""
    return np.einsum("nji,nj->ni", rot, v)


def yaw_of(rot: np.ndarray) -> np.ndarray:
    """Heading angle of the body x axis in the world xy plane."""
    return np.arctan2(rot[:, 1, 0], rot[:, 0, 0])


def wrap_angle(a: np.ndarray) -> np.ndarray:
    """Wrap angles to [-π, π)."""
    return (a + np.pi) % (2 * np.pi) - np.pi


def yaw_quat(yaw: np.ndarray) -> np.ndarray:
    """Quaternions (N, 4) of pure rotations about z."""
    half = 0.5 * np.asarray(yaw, dtype=float)
    q = np.zeros(half.shape + (4,))
    q[..., 0] = np.cos(half)
    q[..., 3] = np.sin(half)
    return q
