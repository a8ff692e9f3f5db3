"""Procedural height fields for the course, within the published extents and maximum heights.

The organisers' height-field images are not public: these generators make fields of the same size
and height range from a seed, so a course is reproducible and can be varied for training. Each
returns heights in metres above the field's base, shape (rows along y, cols along x), with the
edges eased to zero (smoothstep over `edge_ramp` metres) so the field meets the neighbouring
platforms without a step, and its first rows are no steeper than its inside: a short linear taper
(0.15 m) cut bumps at the edge into walls of up to 62°, where most section-1 falls happened.
"""

from __future__ import annotations

import numpy as np


def _grid(width: float, length: float, cell: float) -> tuple[np.ndarray, np.ndarray]:
    nx, ny = int(round(width / cell)) + 1, int(round(length / cell)) + 1
    return np.meshgrid(np.linspace(0, width, nx), np.linspace(0, length, ny))


def _taper(y: np.ndarray, length: float, margin: float) -> np.ndarray:
    """1 inside, easing to 0 (smoothstep: no kink) within `margin` of the field's ends along y."""
    if margin <= 0:
        return np.ones_like(y)
    t = np.clip(np.minimum(y, length - y) / margin, 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def bumps(width: float, length: float, max_height: float, rng: np.random.Generator, cell: float = 0.05,
          edge_ramp: float = 0.75) -> np.ndarray:
    """A pothole/bump field: random round bumps of 0.3–0.8 m, scaled so the highest reaches max_height."""
    x, y = _grid(width, length, cell)
    h = np.zeros_like(x)
    for _ in range(int(width * length * 1.2)):
        cx, cy = rng.uniform(0, width), rng.uniform(0, length)
        r = rng.uniform(0.3, 0.8)
        h += rng.uniform(0.3, 1.0) * np.exp(-((x - cx) ** 2 + (y - cy) ** 2) / (2 * (r / 2) ** 2))
    h *= _taper(y, length, edge_ramp)
    return _scale(h, max_height)


def waves(width: float, length: float, max_height: float, rng: np.random.Generator, cell: float = 0.05,
          edge_ramp: float = 0.75) -> np.ndarray:
    """Waves across the course: crests about 1 m apart, gently varying along x."""
    x, y = _grid(width, length, cell)
    wavelength = rng.uniform(0.8, 1.2)
    phase, skew = rng.uniform(0, 2 * np.pi), rng.uniform(-0.15, 0.15)
    h = 0.5 * (1 + np.sin(2 * np.pi * (y + skew * x) / wavelength + phase))
    h *= 0.85 + 0.15 * np.sin(2 * np.pi * x / rng.uniform(2.5, 4.0))
    h *= _taper(y, length, edge_ramp)
    return _scale(h, max_height)


def rough(width: float, length: float, max_height: float, rng: np.random.Generator, cell: float = 0.05,
          edge_ramp: float = 0.0, block: float = 0.2) -> np.ndarray:
    """Random terrain: uniform heights on a `block` grid, bilinearly smoothed."""
    x, y = _grid(width, length, cell)
    coarse = rng.uniform(0, 1, (int(length / block) + 2, int(width / block) + 2))
    gy, gx = y / block, x / block
    i, j = np.floor(gy).astype(int), np.floor(gx).astype(int)
    fy, fx = gy - i, gx - j
    h = (coarse[i, j] * (1 - fy) * (1 - fx) + coarse[i + 1, j] * fy * (1 - fx)
         + coarse[i, j + 1] * (1 - fy) * fx + coarse[i + 1, j + 1] * fy * fx)
    h *= _taper(y, length, edge_ramp)
    return _scale(h, max_height)


def _scale(h: np.ndarray, max_height: float) -> np.ndarray:
    h = h - h.min()
    top = h.max()
    return h * (max_height / top) if top > 0 and max_height > 0 else np.zeros_like(h)


GENERATORS = {"bumps": bumps, "waves": waves, "rough": rough}
