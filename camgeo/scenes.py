"""Seeded synthetic scenes, so that every run of a chapter sees the same data.

Each generator takes a ``numpy.random.Generator`` (make one with :func:`make_rng`) and never
reads global random state.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation


def make_rng(seed: int = 0) -> np.random.Generator:
    """A NumPy generator for a fixed seed."""
    return np.random.default_rng(seed)


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    """A rotation matrix drawn uniformly (Haar measure) from SO(3), (3, 3)."""
    return Rotation.random(random_state=rng).as_matrix()


def random_points_in_box(rng: np.random.Generator, n: int, lo, hi) -> np.ndarray:
    """``n`` points uniform in the axis-aligned box [lo, hi], (n, d) with d = len(lo)."""
    lo = np.asarray(lo, float)
    hi = np.asarray(hi, float)
    return lo + (hi - lo) * rng.random((n, lo.size))


def planar_grid(rows: int, cols: int, spacing: float = 1.0) -> np.ndarray:
    """Corners of a planar target at Z = 0, row by row, (rows * cols, 3).

    The first corner is at the origin; x grows along a row, y from row to row.
    """
    y, x = np.mgrid[0:rows, 0:cols]
    return np.column_stack([x.ravel() * spacing, y.ravel() * spacing, np.zeros(rows * cols)])


def look_at(eye, target, up=(0.0, 0.0, 1.0)):
    """World-to-camera ``R, t`` of a camera at ``eye`` looking at ``target``.

    The camera's +z points at the target, its +y (image down) is as close as possible to
    ``-up``. Raises ValueError when ``up`` is parallel to the viewing direction.
    """
    eye = np.asarray(eye, float)
    forward = np.asarray(target, float) - eye
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, np.asarray(up, float))
    if np.linalg.norm(right) < 1e-12:
        raise ValueError("look_at: 'up' is parallel to the viewing direction")
    right /= np.linalg.norm(right)
    down = np.cross(forward, right)
    R = np.stack([right, down, forward])  # rows: camera axes in world coordinates
    return R, -R @ eye
