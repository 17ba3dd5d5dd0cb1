"""Plotting helpers shared by the chapters: frames, cameras, point sets, 2D panels.

Conventions are the course's (:mod:`camgeo.conventions`): a frame's pose ``T`` is the 4x4
matrix whose columns are the frame's axes and origin in world coordinates; a camera is
given by its world-to-camera ``R, t`` (X_c = R X_w + t) and looks along its +z axis.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

AXIS_COLOURS = ("tab:red", "tab:green", "tab:blue")


def axes3d(ax=None, title: str | None = None, size: float = 5.0):
    """Return a 3D axes (a new figure unless ``ax`` is given), labelled x, y, z."""
    if ax is None:
        fig = plt.figure(figsize=(size, size))
        ax = fig.add_subplot(projection="3d")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    if title:
        ax.set_title(title)
    return ax


def draw_frame(ax, T=None, length: float = 1.0, label: str | None = None, alpha: float = 1.0):
    """Draw a frame triad: x red, y green, z blue.

    ``T`` is the (4, 4) pose of the frame in the plotted coordinates (identity if None);
    its first three columns are the axes, the last one the origin.
    """
    T = np.eye(4) if T is None else np.asarray(T, dtype=float)
    origin = T[:3, 3]
    for k in range(3):
        tip = origin + length * T[:3, k]
        ax.plot(*np.stack([origin, tip]).T, color=AXIS_COLOURS[k], alpha=alpha, lw=2)
    if label:
        ax.text(*(origin - 0.1 * length * T[:3, 2]), label)
    return ax


def camera_frustum_corners(K, image_size, depth: float = 1.0) -> np.ndarray:
    """Corners of the image plane at ``depth`` along +z, in camera coordinates, (4, 3).

    ``image_size`` is (width, height) in pixels; the corners are the outer edges of the
    corner pixels, half a pixel beyond the pixel centres.
    """
    width, height = image_size
    uv = np.array([[-0.5, -0.5], [width - 0.5, -0.5], [width - 0.5, height - 0.5], [-0.5, height - 0.5]])
    rays = np.linalg.solve(np.asarray(K, float), np.column_stack([uv, np.ones(4)]).T).T
    return depth * rays / rays[:, 2:3]


def draw_camera(ax, K, R, t, image_size=(640, 480), depth: float = 1.0, label: str | None = None,
                colour: str = "k"):
    """Draw a camera as a frustum plus its frame, from world-to-camera ``R, t``."""
    R = np.asarray(R, float)
    t = np.asarray(t, float).reshape(3)
    centre = -R.T @ t
    corners = camera_frustum_corners(K, image_size, depth) @ R + centre  # camera -> world
    for c in corners:
        ax.plot(*np.stack([centre, c]).T, color=colour, lw=1)
    ax.plot(*np.vstack([corners, corners[:1]]).T, color=colour, lw=1)
    pose = np.eye(4)
    pose[:3, :3] = R.T
    pose[:3, 3] = centre
    draw_frame(ax, pose, length=0.5 * depth, label=label)
    return ax


def draw_points3d(ax, X, **kwargs):
    """Scatter an (N, 3) point set."""
    X = np.asarray(X, float).reshape(-1, 3)
    kwargs.setdefault("s", 8)
    ax.scatter(X[:, 0], X[:, 1], X[:, 2], **kwargs)
    return ax


def set_equal_3d(ax):
    """Give the three axes the same scale, so that right angles look right."""
    limits = np.array([ax.get_xlim3d(), ax.get_ylim3d(), ax.get_zlim3d()])
    centre = limits.mean(axis=1)
    radius = 0.5 * np.max(limits[:, 1] - limits[:, 0])
    ax.set_xlim3d(centre[0] - radius, centre[0] + radius)
    ax.set_ylim3d(centre[1] - radius, centre[1] + radius)
    ax.set_zlim3d(centre[2] - radius, centre[2] + radius)
    ax.set_box_aspect((1, 1, 1))
    return ax


def panels(n: int, titles=None, size: float = 4.0, image_axes: bool = False):
    """A row of ``n`` side-by-side 2D axes; returns ``(fig, axes)``.

    With ``image_axes=True`` each panel has v pointing down, as in an image.
    """
    fig, axes = plt.subplots(1, n, figsize=(size * n, size), squeeze=False)
    axes = axes[0]
    for k, ax in enumerate(axes):
        if titles is not None:
            ax.set_title(titles[k])
        ax.set_aspect("equal")
        if image_axes:
            ax.invert_yaxis()
    fig.tight_layout()
    return fig, axes


def draw_image_points(ax, uv, **kwargs):
    """Scatter (N, 2) pixel coordinates on an image axes."""
    uv = np.asarray(uv, float).reshape(-1, 2)
    kwargs.setdefault("s", 10)
    ax.scatter(uv[:, 0], uv[:, 1], **kwargs)
    return ax
