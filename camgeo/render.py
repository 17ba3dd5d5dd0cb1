"""A small renderer of planar targets seen by a distorted pinhole camera, and the seeded synthetic
photo set of chapter 08 (a known camera, so every estimate can be compared with the truth).

Rendering runs backwards, from each image pixel to the plane: the pixel is undistorted to
normalised coordinates (``cv2.undistortPoints``, the same map for every photo of one camera,
computed once), its ray is intersected with the board plane Z = 0 of the board frame, and the
board's texture is sampled there (``cv2.remap``). Pixels are sampled ``ss`` x ``ss`` times and
averaged (``cv2.INTER_AREA``), so edges are anti-aliased and corners land where the projection
puts them. Optical blur, uneven light, sensor noise and 8-bit quantisation follow.

Conventions are the course's: world (here board) to camera ``X_c = R X_b + t`` with OpenCV's
``rvec, tvec``; pixel centres at integers; distortion ``(k1, k2, p1, p2, k3)`` on normalised
coordinates (Brown-Conrady, as OpenCV). Lengths on the board are in millimetres.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np

from . import targets


def ideal_rays(K, dist, size, ss=2) -> np.ndarray:
    """Normalised undistorted coordinates (h*ss, w*ss, 2) of the sub-pixel samples of an image (cached).

    Sample (i, j) of the fine grid sits at pixel ((j + 0.5) / ss - 0.5, (i + 0.5) / ss - 0.5), so the
    ss x ss samples of a pixel are centred on it. The array is shared between calls: do not modify it.
    """
    K = np.asarray(K, float)
    dist = np.asarray(dist, float).ravel()
    return _ideal_rays(K.tobytes(), dist.tobytes(), tuple(int(x) for x in size), int(ss))


@functools.lru_cache(maxsize=4)
def _ideal_rays(K_bytes, dist_bytes, size, ss) -> np.ndarray:
    import cv2

    K = np.frombuffer(K_bytes).reshape(3, 3)
    dist = np.frombuffer(dist_bytes)

    w, h = size
    v, u = np.mgrid[0:h * ss, 0:w * ss].astype(np.float64)
    uv = np.column_stack([(u.ravel() + 0.5) / ss - 0.5, (v.ravel() + 0.5) / ss - 0.5])
    xy = cv2.undistortPoints(uv.reshape(-1, 1, 2), K, dist,
                             criteria=(cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 30, 1e-10))
    out = xy.reshape(h * ss, w * ss, 2)
    out.flags.writeable = False
    return out


def render_plane(texture, mm_per_px, origin_mm, rays, rvec, tvec, ss=2, background=None) -> np.ndarray:
    """Float image (h, w) in [0, 255] of a textured plane seen along ``rays`` (from :func:`ideal_rays`).

    texture: (th, tw) uint8, texel (i, j) centred at board point origin_mm + ((j + 0.5), (i + 0.5)) * mm_per_px.
    background: (h*ss, w*ss) float image shown where a ray misses the texture (default mid grey).
    """
    import cv2

    R = cv2.Rodrigues(np.asarray(rvec, float).reshape(3, 1))[0]
    t = np.asarray(tvec, float).ravel()
    hs, ws = rays.shape[:2]
    x, y = rays[..., 0].astype(np.float32), rays[..., 1].astype(np.float32)
    n = R[:, 2]                                   # the board normal in the camera frame
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.float32(n @ t) / (x * np.float32(n[0]) + y * np.float32(n[1]) + np.float32(n[2]))
    c = R.T @ t
    # board coordinates R^T (s d - t) with d = (x, y, 1), written per component to stay in float32
    px = s * (x * np.float32(R[0, 0]) + y * np.float32(R[1, 0]) + np.float32(R[2, 0])) - np.float32(c[0])
    py = s * (x * np.float32(R[0, 1]) + y * np.float32(R[1, 1]) + np.float32(R[2, 1])) - np.float32(c[1])
    mx = (px - np.float32(origin_mm[0])) / np.float32(mm_per_px) - np.float32(0.5)
    my = (py - np.float32(origin_mm[1])) / np.float32(mm_per_px) - np.float32(0.5)
    bad = ~np.isfinite(s) | (s <= 0)
    mx[bad] = -1e6
    my[bad] = -1e6
    fine = cv2.remap(texture.astype(np.float32), mx, my, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT,
                     borderValue=-1.0)
    bg = np.full((hs, ws), 120.0, np.float32) if background is None else background.astype(np.float32)
    fine = np.where(fine < 0, bg, fine)
    return cv2.resize(fine, (ws // ss, hs // ss), interpolation=cv2.INTER_AREA)


def chessboard_texture(inner=(9, 6), square_mm=20.0, px_per_mm=4, margin_squares=1.0):
    """(texture, mm_per_px, origin_mm): a chessboard with a white margin; inner corner 0 at board (0, 0)."""
    cols, rows = inner
    sq = int(round(square_mm * px_per_mm))
    m = int(round(margin_squares * sq))
    tex = np.full(((rows + 1) * sq + 2 * m, (cols + 1) * sq + 2 * m), 235, np.uint8)
    for i in range(rows + 1):
        for j in range(cols + 1):
            if (i + j) % 2 == 0:
                tex[m + i * sq:m + (i + 1) * sq, m + j * sq:m + (j + 1) * sq] = 25
    origin = -(m + sq) / px_per_mm
    return tex, 1.0 / px_per_mm, (origin, origin)


def charuco_texture(squares=(7, 5), square_mm=27.0, marker_mm=20.0, px_per_mm=4, margin_mm=15.0):
    """(texture, mm_per_px, origin_mm) of a ChArUco board; board (0, 0) is its top-left square corner."""
    img = targets.charuco_image(squares, square_mm, marker_mm, px_per_mm)
    img = (25 + img.astype(np.float64) * (210.0 / 255.0)).astype(np.uint8)    # paper is not pure white
    m = int(round(margin_mm * px_per_mm))
    tex = np.pad(img, m, constant_values=235)
    return tex, 1.0 / px_per_mm, (-margin_mm, -margin_mm)


def finish(image, rng, blur_px=0.6, light=(1.0, 0.0, 0.0, 0.0), noise=2.0) -> np.ndarray:
    """Optics and sensor: Gaussian blur (sigma in px), a light field, Gaussian noise, 8 bits.

    light = (gain, gradient across the image, direction in radians, vignetting): the gain at pixel
    (u, v) is gain * (1 + gradient * x_dir) * (1 - vignetting * r^2), x_dir in [-1, 1] along the
    direction and r the distance to the centre over the half-diagonal.
    """
    import cv2

    h, w = image.shape
    img = cv2.GaussianBlur(image, (0, 0), blur_px) if blur_px > 0 else image
    v, u = np.mgrid[0:h, 0:w]
    x, y = (u - w / 2) / (w / 2), (v - h / 2) / (h / 2)
    gain, grad, ang, vig = light
    field = gain * (1 + grad * (x * np.cos(ang) + y * np.sin(ang))) * (1 - vig * (x**2 + y**2) / 2)
    img = img * field + noise * rng.normal(size=img.shape)
    return np.clip(np.round(img), 0, 255).astype(np.uint8)


def clutter(rng, size, ss=2) -> np.ndarray:
    """A smooth random background (a table, a wall), (h*ss, w*ss) float in [60, 200]."""
    import cv2

    w, h = size
    coarse = rng.uniform(60, 200, size=(h // 40 + 2, w // 40 + 2)).astype(np.float32)
    return cv2.resize(coarse, (w * ss, h * ss), interpolation=cv2.INTER_CUBIC).clip(0, 255)


@dataclasses.dataclass
class PhotoSet:
    """A synthetic photo set and its truth.

    images: list of (h, w) uint8; K (3, 3); dist (5,) in OpenCV's order; rvecs, tvecs (n, 3), mm;
    object_points: (m, 3) board corners in mm; corners: (n, m, 2) their true pixels (even when outside
    the image); kind: per photo "good", "blurred", "partial" or "dark"; blur_px: the optical blur
    sigma of each photo; size (w, h).
    """
    images: list
    K: np.ndarray
    dist: np.ndarray
    rvecs: np.ndarray
    tvecs: np.ndarray
    object_points: np.ndarray
    corners: np.ndarray
    kind: list
    blur_px: np.ndarray
    size: tuple
    square_mm: float
    inner: tuple


TRUE_K = np.array([[640.0, 0.0, 324.5], [0.0, 640.0, 236.0], [0.0, 0.0, 1.0]])
TRUE_DIST = np.array([-0.27, 0.11, 0.0012, -0.0008, -0.02])


def _pose_looking_at(rng, target_mm, distance_mm, tilt, azimuth, spin):
    """rvec, tvec of a camera at distance_mm from board point target_mm, the board tilted by `tilt`."""
    import cv2

    axis = np.array([np.cos(azimuth), np.sin(azimuth), 0.0])
    R = cv2.Rodrigues(tilt * axis)[0] @ cv2.Rodrigues(np.array([0.0, 0.0, spin]))[0]
    t = np.array([0.0, 0.0, distance_mm]) - R @ np.asarray(target_mm, float)
    return cv2.Rodrigues(R)[0].ravel(), t


def board_centre_at_pixel(K, R, uv, depth, target_mm):
    """tvec that puts board point target_mm at pixel uv (undistorted) at the given depth."""
    ray = np.linalg.solve(K, np.array([uv[0], uv[1], 1.0]))
    return ray * depth - R @ np.asarray(target_mm, float)


def chessboard_photo_set(seed=8, n=20, size=(640, 480), K=None, dist=None, inner=(9, 6), square_mm=20.0,
                         ss=2) -> PhotoSet:
    """The chapter's synthetic photo set: ``n`` seeded photos of a printed chessboard.

    Most photos are good (board tilted 15-50 degrees, placed around the image so the corners cover
    it); two are blurred (sigma 2.6-3.2 px, camera shake or focus), two have the board partly
    outside the frame, one is dark with strongly uneven light. The rest vary the light mildly.
    """
    import cv2

    rng = np.random.default_rng(seed)
    K = TRUE_K.copy() if K is None else np.asarray(K, float)
    dist = TRUE_DIST.copy() if dist is None else np.asarray(dist, float)
    rays = ideal_rays(K, dist, size, ss)
    tex, mmpp, origin = chessboard_texture(inner, square_mm)
    obj = targets.chessboard_geometry(inner, square_mm)
    centre = obj.mean(axis=0)
    kinds = ["good"] * n
    for i, k in ((4, "blurred"), (13, "blurred"), (7, "partial"), (16, "partial"), (10, "dark")):
        if i < n:
            kinds[i] = k
    w, h = size
    images, rvecs, tvecs, blurs = [], [], [], []
    for i in range(n):
        tilt = rng.uniform(0.25, 0.85)
        az = rng.uniform(0, 2 * np.pi)
        spin = rng.uniform(-0.5, 0.5)
        R = cv2.Rodrigues(tilt * np.array([np.cos(az), np.sin(az), 0.0]))[0] @ cv2.Rodrigues(np.array([0, 0, spin]))[0]
        depth = rng.uniform(300, 450)
        if kinds[i] == "partial":
            uv = (rng.choice([0.02, 0.98]) * w, rng.uniform(0.3, 0.7) * h)
            depth = rng.uniform(265, 320)
        else:
            uv = (rng.uniform(0.22, 0.78) * w, rng.uniform(0.22, 0.78) * h)
        t = board_centre_at_pixel(K, R, uv, depth, centre)
        if kinds[i] != "partial":   # move back until every corner is well inside the image
            for _ in range(40):
                p = cv2.projectPoints(obj, cv2.Rodrigues(R)[0], t, K, dist)[0].reshape(-1, 2)
                if np.all((p > 12) & (p < np.array(size) - 13)):
                    break
                t = t + 20.0 * t / np.linalg.norm(t)
        rv = cv2.Rodrigues(R)[0].ravel()
        img = render_plane(tex, mmpp, origin, rays, rv, t, ss, background=clutter(rng, size, ss))
        blur = {"blurred": rng.uniform(2.6, 3.2)}.get(kinds[i], rng.uniform(0.5, 0.8))
        light = (rng.uniform(0.85, 1.1), rng.uniform(0.0, 0.25), rng.uniform(0, 2 * np.pi), rng.uniform(0.0, 0.3))
        if kinds[i] == "dark":
            light = (0.3, 0.6, rng.uniform(0, 2 * np.pi), 0.5)
        images.append(finish(img, rng, blur, light, noise=rng.uniform(1.5, 3.0)))
        rvecs.append(rv)
        tvecs.append(t)
        blurs.append(blur)
    rvecs, tvecs = np.array(rvecs), np.array(tvecs)
    corners = np.array([cv2.projectPoints(obj, r, t, K, dist)[0].reshape(-1, 2) for r, t in zip(rvecs, tvecs)])
    return PhotoSet(images, K, dist, rvecs, tvecs, obj, corners, kinds, np.array(blurs), size, square_mm, inner)


def charuco_photo_set(seed=80, n=8, size=(640, 480), K=None, dist=None, squares=(7, 5), square_mm=30.0,
                      marker_mm=22.0, ss=2) -> PhotoSet:
    """``n`` seeded photos of a ChArUco board, most of them with the board partly outside the frame."""
    import cv2

    rng = np.random.default_rng(seed)
    K = TRUE_K.copy() if K is None else np.asarray(K, float)
    dist = TRUE_DIST.copy() if dist is None else np.asarray(dist, float)
    rays = ideal_rays(K, dist, size, ss)
    tex, mmpp, origin = charuco_texture(squares, square_mm, marker_mm)
    board = targets.charuco_board(squares, square_mm, marker_mm)
    obj = np.asarray(board.getChessboardCorners(), float)
    centre = obj.mean(axis=0)
    w, h = size
    images, rvecs, tvecs = [], [], []
    for _ in range(n):
        tilt, az, spin = rng.uniform(0.3, 0.8), rng.uniform(0, 2 * np.pi), rng.uniform(-0.4, 0.4)
        R = cv2.Rodrigues(tilt * np.array([np.cos(az), np.sin(az), 0.0]))[0] @ cv2.Rodrigues(np.array([0, 0, spin]))[0]
        uv = (rng.uniform(0.1, 0.9) * w, rng.uniform(0.15, 0.85) * h)
        t = board_centre_at_pixel(K, R, uv, rng.uniform(300, 420), centre)
        rv = cv2.Rodrigues(R)[0].ravel()
        img = render_plane(tex, mmpp, origin, rays, rv, t, ss, background=clutter(rng, size, ss))
        light = (rng.uniform(0.85, 1.1), rng.uniform(0.0, 0.25), rng.uniform(0, 2 * np.pi), rng.uniform(0.0, 0.3))
        images.append(finish(img, rng, rng.uniform(0.5, 0.8), light, noise=2.0))
        rvecs.append(rv)
        tvecs.append(t)
    rvecs, tvecs = np.array(rvecs), np.array(tvecs)
    corners = np.array([cv2.projectPoints(obj, r, t, K, dist)[0].reshape(-1, 2) for r, t in zip(rvecs, tvecs)])
    return PhotoSet(images, K, dist, rvecs, tvecs, obj, corners, ["charuco"] * n, np.zeros(n), size, square_mm,
                    (squares[0] - 1, squares[1] - 1))
