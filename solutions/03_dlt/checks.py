"""Trusted checks of chapter 03 (camera model, DLT calibration, degenerate configurations).

One check per autograded test cell of 03_dlt.ipynb. Each ``_cases_*`` function draws plain argument
tuples from the grader's seeded generator: random cameras (with skew, at any scale and sign of P),
random point sets, and the degenerate inputs (coplanar points, points on a twisted cubic through the
optical centre, singular left blocks, too few points) on which the reference raises ``ValueError``;
there the student's function must raise the same type rather than return a wrong camera.
"""
import functools

import numpy as np

from autograder.checks import Check, allclose, custom, equal, up_to_scale
from camgeo.scenes import random_rotation

EXACT = allclose(rtol=1e-9, atol=1e-9)
DECOMPOSED = allclose(rtol=1e-7, atol=1e-7)
FITTED = allclose(rtol=1e-6, atol=1e-8)      # linear least squares with lstsq: agrees to ~1e-9
DECOMPOSERS = ("cv2.decomposeProjectionMatrix", "cv2.RQDecomp3x3")
HOMOGRAPHY_ESTIMATORS = ("cv2.findHomography", "cv2.getPerspectiveTransform")


# ----------------------------------------------------------------- helpers (case generators only)
def _look_at(eye, target):
    """World-to-camera R, t of a camera at eye whose +z points at target, with a deterministic roll."""
    f = np.asarray(target, float) - eye
    f /= np.linalg.norm(f)
    up = np.array([0.0, 0.0, 1.0]) if abs(f[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    r = np.cross(f, up)
    r /= np.linalg.norm(r)
    R = np.stack([r, np.cross(f, r), f])
    return R, -R @ eye


def _camera(rng):
    """K (skewed), R, t of a camera 5-10 m from the origin looking at the box [-1, 1]^3, random roll."""
    alpha = rng.uniform(600.0, 1200.0)
    K = np.array([[alpha, rng.uniform(-20.0, 20.0), rng.uniform(280.0, 360.0)],
                  [0.0, alpha * rng.uniform(0.9, 1.1), rng.uniform(200.0, 280.0)],
                  [0.0, 0.0, 1.0]])
    d = rng.normal(size=3)
    eye = d / np.linalg.norm(d) * rng.uniform(5.0, 10.0)
    R, t = _look_at(eye, rng.uniform(-0.3, 0.3, 3))
    a = rng.uniform(-np.pi, np.pi)
    roll = np.array([[np.cos(a), -np.sin(a), 0.0], [np.sin(a), np.cos(a), 0.0], [0.0, 0.0, 1.0]])
    return K, roll @ R, roll @ t


def _P(K, R, t):
    return K @ np.column_stack([R, t])


def _box(rng, n):
    return rng.uniform(-1.0, 1.0, size=(n, 3))


def _pixels(P, X):
    x = np.column_stack([X, np.ones(len(X))]) @ P.T
    return x[:, :2] / x[:, 2:]


def _cubic(P, L, s):
    """Points X(s) with P X = s L X (signed 3x3 minors of P - s L): a twisted cubic through the centre of P."""
    N = P[None] - np.asarray(s, float)[:, None, None] * L[None]
    c = np.stack([(-1) ** j * np.linalg.det(np.delete(N, j, axis=2)) for j in range(4)], axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        return c[:, :3] / c[:, 3:]


@functools.lru_cache(maxsize=None)
def _cubic_base(n=10):
    """A camera and n points on the twisted cubic {X : P X ~ L X} through its centre, near the scene.

    Fixed configuration (the one of the notebook's section 3.3); its normalised DLT spectrum has
    two zeros below 1e-15 and a third singular value above 1e-4 (relative), a wide margin.
    """
    K = np.array([[800.0, 3.0, 320.0], [0.0, 790.0, 240.0], [0.0, 0.0, 1.0]])
    R1, t1 = _look_at(np.array([6.0, -4.0, 3.0]), np.zeros(3))
    R2, t2 = _look_at(np.array([2.0, -7.0, 4.0]), np.zeros(3))
    P, L = _P(K, R1, t1), _P(K, R2, t2)
    X = _cubic(P, L, np.linspace(-3.0, 3.0, 20001))
    depth = np.column_stack([X, np.ones(len(X))]) @ P[2]
    keep = np.flatnonzero(np.all(np.isfinite(X), axis=1) & (np.linalg.norm(X, axis=1) < 3.0) & (depth > 0)
                          & (np.linalg.norm(X + R1.T @ t1, axis=1) > 1.0))
    arc = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(X[keep], axis=0), axis=1))]
    pick = np.searchsorted(arc, np.linspace(0.0, arc[-1], n).clip(0.0, arc[-1] - 1e-12))
    return P, X[keep[pick]]


def _cubic_case(rng):
    """The base cubic configuration moved by a random similarity of the world and of the image.

    Degeneracy is invariant under both, and so is the Hartley-normalised DLT spectrum.
    """
    P, X = (a.copy() for a in _cubic_base())
    T = np.eye(4)
    T[:3, :3] = rng.uniform(0.1, 10.0) * random_rotation(rng)
    T[:3, 3] = rng.normal(scale=5.0, size=3)
    a = rng.uniform(-np.pi, np.pi)
    S = np.array([[np.cos(a), -np.sin(a), rng.uniform(-500, 500)], [np.sin(a), np.cos(a), rng.uniform(-500, 500)],
                  [0.0, 0.0, 1.0]])
    S[:2, :2] *= rng.uniform(0.2, 5.0)
    X2 = (np.column_stack([X, np.ones(len(X))]) @ T.T)[:, :3]
    return S @ P @ np.linalg.inv(T), X2


def _plane_points(rng, X):
    Y = X.copy()
    Y[:, 2] = 0.4 * Y[:, 0] - 0.3 * Y[:, 1] + rng.uniform(-0.3, 0.3)
    return Y


# ----------------------------------------------------------------- section 1: the camera model
def _cases_intrinsics(rng):
    cases = [(800.0, 780.0, np.pi / 2, 320.0, 240.0), (800.0, 780.0, np.pi / 3, 320.0, 240.0)]
    for _ in range(6):
        cases.append((rng.uniform(300, 2000), rng.uniform(300, 2000), rng.uniform(0.2, 2.9),
                      rng.uniform(0, 640), rng.uniform(0, 480)))
    cases += [(800.0, 780.0, bad, 320.0, 240.0) for bad in (0.0, np.pi, -0.1, 100.0, 95.0)]   # raise
    return cases


def _cases_projection_matrix(rng):
    return [_camera(rng) for _ in range(5)]


def _cases_project(rng):
    cases = []
    for n in (1, 7, 20):
        P = _P(*_camera(rng)) * rng.uniform(-5.0, 5.0)
        cases.append((P, _box(rng, n)))
    K = np.array([[500.0, 0.0, 320.0], [0.0, 500.0, 240.0], [0.0, 0.0, 1.0]])
    P0 = K @ np.column_stack([np.eye(3), np.zeros(3)])
    cases.append((P0, np.array([[1.0, 1.0, 5.0], [0.5, -2.0, 0.0]])))   # on the principal plane: raise
    cases.append((P0, np.zeros((1, 3))))                                  # the optical centre: raise
    return cases


def _cases_optical_centre(rng):
    cases = [(_P(*_camera(rng)) * rng.uniform(-10.0, 10.0),) for _ in range(5)]
    P = _P(*_camera(rng))
    P[2, :3] = P[0, :3] + 2.0 * P[1, :3]
    cases.append((P,))                                                          # singular A: raise
    cases.append((np.array([[1.0, 0, 0, 0], [0, 1.0, 0, 0], [0, 0, 0, 1.0]]),))  # affine camera: raise
    return cases


# ----------------------------------------------------------------- section 3: the DLT
def _cases_dlt_system(rng):
    cases = [(rng.normal(size=(n, 3)), 100.0 * rng.normal(size=(n, 2))) for n in (1, 6, 13)]
    X = rng.normal(size=(5, 3))
    cases += [(X, rng.normal(size=(4, 2))), (X[:, :2], rng.normal(size=(5, 2))),
              (X, rng.normal(size=(2, 5)))]                                   # bad shapes: raise
    return cases


def _cases_hartley(rng):
    cases = []
    for d in (1, 2, 3):
        for _ in range(2):
            n = int(rng.integers(2, 30))
            cases.append((rng.normal(size=(n, d)) * rng.uniform(0.01, 1000.0) + rng.uniform(-1e4, 1e4, d),))
    cases.append((np.full((4, 2), 7.0),))                                     # coincident: raise
    return cases


def _cases_dlt_nullity(rng):
    cases = []
    for _ in range(2):
        P = _P(*_camera(rng))
        X = _box(rng, 12)
        uv = _pixels(P, X)
        Xp = _plane_points(rng, X)
        cases += [(X, uv), (X, uv + rng.normal(0.0, 0.5, uv.shape)), (Xp, _pixels(P, Xp)),
                  (Xp, _pixels(P, Xp) + rng.normal(0.0, 0.5, uv.shape)), (X[:5], uv[:5]), (X[:3], uv[:3])]
    P, Xc = _cubic_case(rng)
    cases.append((Xc, _pixels(P, Xc)))
    return cases


def _cases_calibrate_dlt(rng):
    cases = []
    for _ in range(3):
        P = _P(*_camera(rng))
        X = _box(rng, 15)
        uv = _pixels(P, X)
        noisy = uv + rng.normal(0.0, 0.5, uv.shape)
        cases += [(X, uv, True), (X, uv, False), (X, noisy, True), (X, noisy, False)]
        Xp = _plane_points(rng, X)
        cases += [(Xp, _pixels(P, Xp), True), (Xp, _pixels(P, Xp) + rng.normal(0.0, 0.5, uv.shape), True)]
        cases.append((X[:5], uv[:5], True))                                   # too few: raise
    P, Xc = _cubic_case(rng)
    cases += [(Xc, _pixels(P, Xc), True), (Xc, _pixels(P, Xc), False)]        # twisted cubic: raise
    return cases


def _compare_calibrate_dlt(expected, got, args):
    got = np.asarray(got, dtype=float)
    if got.shape != (3, 4):
        return False, "expected a 3x4 camera, got shape %s" % (got.shape,)
    if not np.all(np.isfinite(got)):
        return False, "got non-finite entries"
    if abs(np.linalg.norm(got) - 1.0) > 1e-8:
        return False, "P must have unit Frobenius norm (got %.6g)" % np.linalg.norm(got)
    if np.linalg.det(got[:, :3]) <= 0:
        return False, "P must be signed so that det P[:, :3] > 0"
    err = np.abs(got - expected).max()
    if err > 1e-7:
        hint = " (normalise=%s: check the normalisation and take the last right singular vector of the SVD)" % args[2]
        return False, "P differs from the reference by %.3g%s" % (err, hint)
    return True, ""


def _cases_calibrate_dlt_m34(rng):
    cases = []
    for _ in range(3):
        P = _P(*_camera(rng))
        X = _box(rng, 10)
        uv = _pixels(P, X)
        cases += [(X, uv), (X, uv + rng.normal(0.0, 0.5, uv.shape))]
        Xp = _plane_points(rng, X)
        cases.append((Xp, _pixels(P, Xp)))                                     # coplanar: raise
        cases.append((X[:5], uv[:5]))                                          # too few: raise
    P, Xc = _cubic_case(rng)
    cases.append((Xc, _pixels(P, Xc)))                                         # twisted cubic: raise
    return cases


# ----------------------------------------------------------------- section 4: decomposition
def _cases_decompose(rng):
    cases = []
    for _ in range(6):
        cases.append((_P(*_camera(rng)) * rng.choice([-1.0, 1.0]) * rng.uniform(1e-3, 1e3),))
    P = _P(*_camera(rng))
    P[1, :3] = 0.5 * P[0, :3] - P[2, :3]
    cases.append((P,))                                                          # singular A: raise
    cases.append((np.array([[1.0, 0, 0, 0], [0, 1.0, 0, 0], [0, 0, 0, 1.0]]),))  # raise
    return cases


def _cases_closed_form(rng):
    return _cases_decompose(rng) + [(rng.normal(size=(3, 4)),) for _ in range(3)]   # any non-singular M


# ----------------------------------------------------------------- section 5: planes, lines, rays
def _cases_homography(rng):
    cases = []
    for n in (4, 5, 20):
        for _ in range(2):
            H = rng.normal(size=(3, 3))
            H[2] = [1e-3 * rng.normal(), 1e-3 * rng.normal(), 1.0]
            xy = rng.uniform(-50.0, 50.0, (n, 2))
            w = np.column_stack([xy, np.ones(n)]) @ H.T
            cases.append((xy, w[:, :2] / w[:, 2:]))
    xy = rng.uniform(0.0, 200.0, (30, 2))
    H = np.array([[1.2, 0.1, 30.0], [-0.05, 0.9, 12.0], [1e-3, 2e-3, 1.0]])
    w = np.column_stack([xy, np.ones(30)]) @ H.T
    cases.append((xy, w[:, :2] / w[:, 2:] + rng.normal(0.0, 0.5, (30, 2))))   # noisy: the normalised DLT's answer
    sq = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [0.0, 1.0]])
    line = np.column_stack([np.linspace(0, 1, 6), 2 * np.linspace(0, 1, 6) + 1])
    cases += [(sq, 2.0 * sq + 1.0), (line, 3.0 * line), (sq[:3] + [[0, 0], [0, 1], [1, 1]], sq[:3])]   # raise
    return cases


def _cases_calibrate_line(rng):
    cases = []
    for n in (3, 4, 10):
        for _ in range(2):
            H = np.array([[rng.normal(), rng.normal()], [rng.uniform(-0.05, 0.05), 1.0]])
            x = rng.uniform(-10.0, 10.0, n)
            cases.append((x, (H[0, 0] * x + H[0, 1]) / (H[1, 0] * x + H[1, 1])))
    cases += [(np.array([0.0, 1.0]), np.array([1.0, 2.0])),                      # too few: raise
              (np.array([1.0, 1.0, 2.0]), np.array([3.0, 3.0, 4.0]))]            # two distinct: raise
    return cases


def _cases_backproject_ray(rng):
    cases = []
    for n in (1, 6):
        for _ in range(2):
            P = _P(*_camera(rng)) * rng.choice([-1.0, 1.0]) * rng.uniform(0.01, 100.0)
            cases.append((P, _pixels(P, _box(rng, n))))
    cases.append((np.array([[1.0, 0, 0, 0], [0, 1.0, 0, 0], [0, 0, 0, 1.0]]), np.array([[1.0, 2.0]])))  # raise
    return cases


def _cases_backproject_to_plane(rng):
    cases = []
    for _ in range(4):
        K, R, t = _camera(rng)
        P = _P(K, R, t)
        n = rng.normal(size=3)
        X = _box(rng, 5)
        X = X - np.outer(X @ n + 0.2, n) / (n @ n)
        cases.append((P * rng.uniform(-3.0, 3.0), _pixels(P, X), np.r_[n, 0.2]))
    C = -R.T @ t
    cases.append((P, _pixels(P, X), np.r_[n, -n @ C]))                           # centre on the plane: raise
    d = np.linalg.solve(P[:, :3], np.r_[_pixels(P, X[:1])[0], 1.0])
    m = np.cross(d, rng.normal(size=3))
    cases.append((P, _pixels(P, X[:1]), np.r_[m, 1.0 - m @ C]))                 # ray parallel: raise
    return cases


CHECKS = [
    Check("test_intrinsics_from_skew_angle", "intrinsics_from_skew_angle", _cases_intrinsics, EXACT),
    Check("test_projection_matrix", "projection_matrix", _cases_projection_matrix, EXACT),
    Check("test_project", "project", _cases_project, allclose(rtol=1e-9, atol=1e-7), forbid=("cv2.projectPoints",)),
    Check("test_optical_centre", "optical_centre", _cases_optical_centre, allclose(rtol=1e-7, atol=1e-8),
          forbid=DECOMPOSERS),
    Check("test_dlt_system", "dlt_system", _cases_dlt_system, EXACT),
    Check("test_hartley_normalisation", "hartley_normalisation", _cases_hartley, allclose(rtol=1e-9, atol=1e-12)),
    Check("test_dlt_nullity", "dlt_nullity", _cases_dlt_nullity, equal()),
    Check("test_calibrate_dlt", "calibrate_dlt", _cases_calibrate_dlt, custom(_compare_calibrate_dlt),
          forbid=("cv2.calibrateCamera",)),
    Check("test_calibrate_dlt_m34", "calibrate_dlt_m34", _cases_calibrate_dlt_m34, FITTED,
          forbid=("cv2.calibrateCamera",)),
    Check("test_decompose_rq", "decompose_rq", _cases_decompose, DECOMPOSED, forbid=DECOMPOSERS),
    Check("test_decompose_closed_form", "decompose_closed_form", _cases_closed_form, DECOMPOSED, forbid=DECOMPOSERS),
    Check("test_homography_dlt", "homography_dlt", _cases_homography, up_to_scale(atol=1e-7),
          forbid=HOMOGRAPHY_ESTIMATORS),
    Check("test_calibrate_line", "calibrate_line", _cases_calibrate_line, up_to_scale(atol=1e-7)),
    Check("test_backproject_ray", "backproject_ray", _cases_backproject_ray, allclose(rtol=1e-7, atol=1e-8)),
    Check("test_backproject_to_plane", "backproject_to_plane", _cases_backproject_to_plane,
          allclose(rtol=1e-7, atol=1e-7)),
]
