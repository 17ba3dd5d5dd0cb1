"""Trusted checks of chapter 03 (camera model, DLT calibration, degenerate configurations).

One check per autograded test cell of 03_dlt.ipynb. Each ``_cases_*`` function draws plain argument
tuples from the grader's seeded generator: random cameras (with skew, at any scale and sign of P),
random point sets, and the degenerate inputs (coplanar points, points on a twisted cubic through the
optical centre, singular left blocks, too few points) on which the reference raises ``ValueError``;
there the student's function must raise the same type rather than return a wrong camera.
"""
import functools

import numpy as np

from autograder.checks import Check, Contract, allclose, custom, equal, short, symbolic, up_to_scale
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
    cases.append((P0 * rng.uniform(-5.0, -0.1), np.array([[0.2, 0.1, 3.0], [0.0, 0.0, -rng.uniform(0.1, 5.0)]])))  # behind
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


def _compare_line(expected, got, args):
    """Unit Frobenius norm (the docstring's contract), then equal to the reference up to sign."""
    g = np.asarray(got, dtype=float)
    if g.shape != (2, 2) or not np.all(np.isfinite(g)):
        return False, "expected a finite 2x2 H1, got %s" % short(got)
    if abs(np.linalg.norm(g) - 1.0) > 1e-9:
        return False, "H1 must have unit Frobenius norm (got %.6g)" % np.linalg.norm(g)
    return up_to_scale(atol=1e-7)(expected, got, args)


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


def _NO_ARGS(rng):
    """A derivation or a quick check takes no arguments: one case."""
    return [()]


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
    Check("test_homography_dlt", "homography_dlt", _cases_homography, allclose(rtol=1e-6, atol=1e-8),
          forbid=HOMOGRAPHY_ESTIMATORS),
    Check("test_calibrate_line", "calibrate_line", _cases_calibrate_line, custom(_compare_line)),
    Check("test_backproject_ray", "backproject_ray", _cases_backproject_ray, allclose(rtol=1e-7, atol=1e-8)),
    Check("test_backproject_to_plane", "backproject_to_plane", _cases_backproject_to_plane,
          allclose(rtol=1e-7, atol=1e-7)),
    # derivations (issue 13): one case, no arguments; judged from the expression tree (autograder.symbolic)
    Check("test_derive_textbook_angle", "derive_textbook_angle", _NO_ARGS,
          symbolic(("alpha", "gamma", "beta_Z"), assumptions={"alpha": {"positive": True},
                                                              "beta_Z": {"positive": True}})),
    Check("test_derive_optical_centre", "derive_optical_centre", _NO_ARGS,
          symbolic(tuple("a%d%d" % (i, j) for i in (1, 2, 3) for j in (1, 2, 3)) + ("b1", "b2", "b3"))),
    # quick checks: a choice or a number, no arguments
    Check("test_quick_degrees", "quick_degrees", _NO_ARGS, equal()),
    Check("test_quick_behind_camera", "quick_behind_camera", _NO_ARGS, allclose(rtol=0.0, atol=1e-6)),
    Check("test_quick_point_at_infinity", "quick_point_at_infinity", _NO_ARGS, equal()),
    Check("test_quick_coplanar_nullity", "quick_coplanar_nullity", _NO_ARGS, allclose(rtol=0.0, atol=0.0)),
]


# ----------------------------------------------------------------- contract tables (fixed cases, every run)
# Every sentence of a docstring that states a contract has a fixed case here, drawn before the random ones,
# so that the verdict on it cannot depend on the grading run's seed. Near a stated threshold there is one case
# just inside and one just outside (a factor of about 10 each way, far above round-off), also with the inputs
# scaled by 1e-3 and 1e3 where an absolute test would differ from the stated relative one.
_FIX = np.random.default_rng(30300)
_K0 = np.array([[800.0, 2.0, 320.0], [0.0, 820.0, 240.0], [0.0, 0.0, 1.0]])
_R0, _t0 = _look_at(np.array([4.0, -3.0, 2.0]), np.zeros(3))
_P0 = _P(_K0, _R0, _t0)
_PI = np.array([[500.0, 0.0, 320.0, 0.0], [0.0, 500.0, 240.0, 0.0], [0.0, 0.0, 1.0, 0.0]])   # K [I | 0]
_AFFINE = np.array([[1.0, 0, 0, 0], [0, 1.0, 0, 0], [0, 0, 0, 1.0]])
_X15 = _FIX.uniform(-1.0, 1.0, (15, 3))
_UV15 = _pixels(_P0, _X15)
_NOISE15 = _FIX.normal(0.0, 0.5, (15, 2))


def _diag_camera(ratio, middle=1.0, scale=1.0):
    """P = scale [diag(1, middle, ratio) | b]: A has singular values (1, middle, ratio) exactly, C = (-1, -2, -3)."""
    A = np.diag([1.0, middle, ratio])
    return scale * np.column_stack([A, -A @ np.array([-1.0, -2.0, -3.0])])


def _near_singular(sentence):
    """Just inside / just outside the stated 1e-12 singular-value ratio, at scales 1, 1e-3, 1e3, and a case where a
    relative determinant test (det A / s1^3 = middle * ratio) disagrees with the ratio. With s = (1, 0.5, r), the
    outside case r = 0.75e-12 also tells s3 <= 1e-12 s1 from s3 <= 1e-12 s2."""
    out = []
    for scale in (1.0, 1e-3, 1e3):
        out.append(Contract(sentence + " (s3/s1 = 1.4e-12: just above 1e-12, scale %g)" % scale, (_diag_camera(1.4e-12, 0.5, scale),)))
        out.append(Contract(sentence + " (s3/s1 = 0.75e-12: just below 1e-12, raise, scale %g)" % scale, (_diag_camera(0.75e-12, 0.5, scale),)))
    out.append(Contract(sentence + " (s = (1, 1e-3, 1e-11): the ratio is above 1e-12 although det A / s1^3 = 1e-14)",
                        (_diag_camera(1e-11, 1e-3),)))
    return out


def _shifted_plane(X, off, axis=2):
    Y = X.copy()
    Y[:, axis] = off
    return Y


def _plane_plus(n_off, eps=0.0):
    """15 points: 15 - n_off on the plane z = 0.2 (moved off it by eps * a fixed pattern), n_off generic ones."""
    X = _X15.copy()
    X[: 15 - n_off, 2] = 0.2 + eps * np.sin(np.arange(15 - n_off) * 1.7)
    return X


def _others_ratio(X):
    """min over i of s4/s1 of the Hartley-normalised homogeneous coordinates of all points but i."""
    c = X.mean(axis=0)
    s = np.sqrt(3) / np.linalg.norm(X - c, axis=1).mean()
    Xh = np.column_stack([s * (X - c), np.ones(len(X))])
    sv = np.linalg.svd(np.stack([np.delete(Xh, i, axis=0) for i in range(len(X))]), compute_uv=False)
    return float(np.min(sv[:, 3] / sv[:, 0]))


def _others_s21(X):
    c = X.mean(axis=0)
    s = np.sqrt(3) / np.linalg.norm(X - c, axis=1).mean()
    Xh = np.column_stack([s * (X - c), np.ones(len(X))])
    sv = np.linalg.svd(np.stack([np.delete(Xh, i, axis=0) for i in range(len(X))]), compute_uv=False)
    i = np.argmin(sv[:, 3] / sv[:, 0])
    return float(sv[i, 1] / sv[i, 0])


def _outside(threshold, s21):
    """A ratio just below the threshold and above threshold * s2/s1: it tells 'ratio to s1' from 'ratio to s2'."""
    return threshold * max(0.7, (1.0 + s21) / 2.0)


def _eps_for_ratio(target):
    lo, hi = 1e-14, 1e-2          # the ratio grows linearly with eps
    for _ in range(80):
        mid = np.sqrt(lo * hi)
        lo, hi = (mid, hi) if _others_ratio(_plane_plus(1, mid)) < target else (lo, mid)
    return hi


_EPS_IN = _eps_for_ratio(3e-8)      # closer, noise-free data would already trip dlt_nullity's own 1e-8
_EPS_OUT = _eps_for_ratio(_outside(1e-8, _others_s21(_plane_plus(1, _EPS_IN))))
_PP_IN, _PP_OUT = _plane_plus(1, _EPS_IN), _plane_plus(1, _EPS_OUT)
_PLANE15 = _plane_plus(0)
_PP1, _PP2 = _plane_plus(1), _plane_plus(2)


def _line_near(delta):
    x = np.array([0.0, 1.0, 1.0 + delta])
    return x, (2.0 * x + 1.0) / (0.3 * x + 1.0)


def _ratio_line(delta):
    x, u = _line_near(delta)
    def n1(v):
        c = v.mean()
        return np.sqrt(1.0) / np.abs(v - c).mean() * (v - c)
    a, b = n1(x), n1(u)
    s = np.r_[np.linalg.svd(np.column_stack([a, np.ones(3), -b * a, -b]), compute_uv=False), 0.0]
    return s[-2] / s[0] if not _S21 else s[1] / s[0]


def _delta_for(target, ratio, lo=1e-16, hi=1e-1):
    for _ in range(80):
        mid = np.sqrt(lo * hi)
        lo, hi = (mid, hi) if ratio(mid) < target else (lo, mid)
    return hi


def _quad_near(delta):
    xy = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, delta], [0.3, 1.0]])
    H = np.array([[1.2, 0.1, 3.0], [-0.05, 0.9, 1.0], [0.01, 0.02, 1.0]])
    w = np.column_stack([xy, np.ones(4)]) @ H.T
    return xy, w[:, :2] / w[:, 2:]


def _ratio_quad(delta):
    xy, uv = _quad_near(delta)
    def n2(p):
        c = p.mean(axis=0)
        return np.sqrt(2.0) / np.linalg.norm(p - c, axis=1).mean() * (p - c)
    a = np.column_stack([n2(xy), np.ones(4)])
    b = n2(uv)
    M = np.zeros((8, 9))
    M[0::2, 0:3], M[0::2, 6:9] = a, -b[:, 0:1] * a
    M[1::2, 3:6], M[1::2, 6:9] = a, -b[:, 1:2] * a
    s = np.r_[np.linalg.svd(M, compute_uv=False), 0.0]
    return s[-2] / s[0] if not _S21 else s[1] / s[0]


_S21 = False
_DL_IN, _DQ_IN = _delta_for(1.4e-8, _ratio_line), _delta_for(1.4e-8, _ratio_quad)
_S21 = True
_line_s21, _quad_s21 = _ratio_line(_DL_IN), _ratio_quad(_DQ_IN)
_S21 = False
_DL_OUT = _delta_for(_outside(1e-8, _line_s21), _ratio_line)
_DQ_OUT = _delta_for(_outside(1e-8, _quad_s21), _ratio_quad)


def _dlt_spectrum(X, uv):
    def nrm(p):
        c = p.mean(axis=0)
        return np.sqrt(p.shape[1]) / np.linalg.norm(p - c, axis=1).mean() * (p - c)
    Xh = np.column_stack([nrm(X), np.ones(len(X))])
    un = nrm(uv)
    A = np.zeros((2 * len(X), 12))
    A[0::2, 0:4], A[0::2, 8:12] = Xh, -un[:, 0:1] * Xh
    A[1::2, 4:8], A[1::2, 8:12] = Xh, -un[:, 1:2] * Xh
    return np.linalg.svd(A, compute_uv=False)


_SPEC = _dlt_spectrum(_X15, _UV15 + _NOISE15)
_RTOL_K = 1.001 * _SPEC[9] / _SPEC[0]          # counts s10, s11, s12 as zero against s1 (not against s2)
_H_NEG = np.array([[-1.1, 0.2, 5.0], [0.1, -0.9, 3.0], [0.001, 0.002, -1.0]])     # H22 < 0 as given: any sign is the same H


def _hom_pixels(H, xy):
    w = np.column_stack([xy, np.ones(len(xy))]) @ H.T
    return w[:, :2] / w[:, 2:]


_XY8 = _FIX.uniform(-50.0, 50.0, (8, 2))
_SHIFTED = np.column_stack([np.eye(3), [0.0, 0.0, 9.0]])       # P = [I | t], centre (0, 0, -9)

CONTRACTS = {
    "intrinsics_from_skew_angle": [
        Contract("theta = pi/2: zero skew, beta_Z = beta", (800.0, 780.0, np.pi / 2, 320.0, 240.0)),
        Contract("gamma = -alpha cot(theta), beta_Z = beta / sin(theta) (theta = pi/3)", (800.0, 780.0, np.pi / 3, 320.0, 240.0)),
        Contract("theta > pi/2 gives a positive gamma", (800.0, 780.0, 2.0, 320.0, 240.0)),
        Contract("theta just inside (0, pi) is accepted", (800.0, 780.0, 1e-6, 320.0, 240.0)),
        Contract("theta just below pi is accepted", (800.0, 780.0, np.pi - 1e-6, 320.0, 240.0)),
        Contract("Raises ValueError when theta = 0", (800.0, 780.0, 0.0, 320.0, 240.0)),
        Contract("Raises ValueError when theta = pi", (800.0, 780.0, np.pi, 320.0, 240.0)),
        Contract("Raises ValueError when theta < 0", (800.0, 780.0, -0.1, 320.0, 240.0)),
        Contract("radians: theta = 95 (degrees) raises ValueError", (800.0, 780.0, 95.0, 320.0, 240.0)),
    ],
    "projection_matrix": [
        Contract("P = K [R | t] with world-to-camera R, t", (_K0, _R0, _t0)),
    ],
    "project": [
        Contract("pixels (N, 2), one point", (_P0, _X15[:1])),
        Contract("any scale or sign of P (-0.01 P)", (-0.01 * _P0, _X15)),
        Contract("depth between 0 and 1 is in front (z_c = 0.5 and 1e-9)", (_PI, np.array([[0.1, 0.2, 0.5], [1e-9, 0.0, 1e-9]]))),
        Contract("depth sign(det A) w: negative P, points in front", (-3.0 * _PI, np.array([[0.1, 0.2, 0.5], [0.3, -0.1, 4.0]]))),
        Contract("Raises ValueError if a point has depth <= 0: w = 0 (principal plane)", (_PI, np.array([[1.0, 1.0, 5.0], [0.5, -2.0, 0.0]]))),
        Contract("Raises ValueError if a point has depth <= 0: the optical centre", (_PI, np.zeros((1, 3)))),
        Contract("Raises ValueError if a point has depth <= 0: behind the camera", (_PI, np.array([[0.0, 0.0, 2.0], [0.1, 0.0, -1e-9]]))),
        Contract("Raises ValueError if a point has depth <= 0: behind a negative P (w > 0)", (-2.0 * _PI, np.array([[0.0, 0.0, -0.5]]))),
        Contract("Raises ValueError if a point has depth <= 0: behind, P scaled by 1e-3", (1e-3 * _P0, np.array([[0.0, 0.0, 0.0], [8.0, -6.0, 4.0]]))),
        Contract("Raises ValueError if a point has depth <= 0: singular left block (depth 0)", (_AFFINE, np.array([[1.0, 2.0, 3.0]]))),
    ],
    "optical_centre": [
        Contract("C (3,) with P (C, 1) = 0, any scale and sign of P", (-1e-3 * _P0,)),
        Contract("C for P scaled by 1e3", (1e3 * _P0,)),
        Contract("Raises ValueError when A is singular: an affine camera", (_AFFINE,)),
    ] + _near_singular("Raises ValueError when the smallest singular value of A is at most 1e-12 times its largest"),
    "dlt_system": [
        Contract("rows 2i, 2i+1: (P^T, 0, -u P^T), (0, P^T, -v P^T), one point", (np.array([[1.0, 2.0, 3.0]]), np.array([[10.0, 20.0]]))),
        Contract("rows interleaved point by point (3 points)", (_X15[:3], _UV15[:3])),
        Contract("Raises ValueError on inconsistent shapes: different n", (_X15[:5], _UV15[:4])),
        Contract("Raises ValueError on inconsistent shapes: X (n, 2)", (_X15[:5, :2], _UV15[:5])),
        Contract("Raises ValueError on inconsistent shapes: uv transposed", (_X15[:5], _UV15[:5].T.copy())),
        Contract("Raises ValueError on inconsistent shapes: uv (n, 3)", (_X15[:5], _X15[5:10])),
    ],
    "hartley_normalisation": [
        Contract("returns (normalised (n, d), T (d+1, d+1)): mean distance, not RMS (d = 2)",
                 (np.array([[100.0, 200.0], [300.0, 200.0], [300.0, 260.0], [100.0, 260.0], [220.0, 500.0]]),)),
        Contract("d = 1", (np.array([[3.0], [5.0], [11.0]]),)),
        Contract("d = 3, far from the origin", (_X15 + 1e4,)),
        Contract("Raises ValueError if all points coincide", (np.full((4, 2), 7.0),)),
        Contract("mean distance 1e-10 (1 + |c|): just above 1e-12 (1 + |c|), accepted",
                 (np.array([[1000.0, 0.0], [1000.0, 1.5e-7], [1000.0, -1.5e-7]]),)),
        Contract("mean distance 1e-11 at |c| = 1000: at most 1e-12 (1 + |c|) (relative, not absolute), raises ValueError",
                 (np.array([[1000.0, 0.0], [1000.0, 1.5e-11], [1000.0, -1.5e-11]]),)),
        Contract("mean distance 1.4e-12 (1 + |c|) at |c| = 0.5: just above 1e-12 (1 + |c|), accepted",
                 (np.array([[0.5, 0.0], [0.5, 3.15e-12], [0.5, -3.15e-12]]),)),
        Contract("mean distance 0.75e-12 (1 + |c|) at |c| = 0.5: at most 1e-12 (1 + |c|), raises ValueError",
                 (np.array([[0.5, 0.0], [0.5, 1.6875e-12], [0.5, -1.6875e-12]]),)),
        Contract("mean distance 1e-13 at |c| = 0.5: at most 1e-12 (1 + |c|), raises ValueError",
                 (np.array([[0.5, 0.0], [0.5, 1.5e-13], [0.5, -1.5e-13]]),)),
    ],
    "dlt_nullity": [
        Contract("generic, noise-free: 1", (_X15, _UV15)),
        Contract("generic, noisy: 0", (_X15, _UV15 + _NOISE15)),
        Contract("coplanar, noise-free: 4", (_PLANE15, _pixels(_P0, _PLANE15))),
        Contract("coplanar, noisy: 3", (_PLANE15, _pixels(_P0, _PLANE15) + _NOISE15)),
        Contract("plane plus one point, noise-free: 2", (_PP1, _pixels(_P0, _PP1))),
        Contract("plane plus one point, noisy: 1", (_PP1, _pixels(_P0, _PP1) + _NOISE15)),
        Contract("6 points: 1 (exactly 12 rows)", (_X15[:6], _UV15[:6])),
        Contract("5 points: missing singular values count as zero (2)", (_X15[:5], _UV15[:5])),
        Contract("3 points: 6", (_X15[:3], _UV15[:3])),
        Contract("rtol: zero when <= rtol * the largest (rtol = 1e-2 on noisy data)", (_X15, _UV15 + _NOISE15, 1e-2)),
        Contract("rtol: a large rtol counts more zeros", (_X15, _UV15 + _NOISE15, 0.3)),
        Contract("rtol times the largest singular value (not the second): rtol just above s10/s1", (_X15, _UV15 + _NOISE15, _RTOL_K)),
        Contract("scale: world in mm, pixels scaled (normalised, so the same count)", (1e3 * _PP1, 1e-3 * _pixels(_P0, _PP1))),
    ],
    "calibrate_dlt": [
        Contract("|P|_F = 1, det P[:, :3] > 0 (noise-free, normalised)", (_X15, _UV15, True)),
        Contract("unnormalised", (_X15, _UV15, False)),
        Contract("noisy, normalised", (_X15, _UV15 + _NOISE15, True)),
        Contract("noisy, unnormalised: a different camera", (_X15, _UV15 + _NOISE15, False)),
        Contract("n >= 6: exactly 6 points are enough", (_X15[:6], _UV15[:6] + 0.1 * _NOISE15[:6], True)),
        Contract("Raises ValueError for fewer than 6 points", (_X15[:5], _UV15[:5], True)),
        Contract("Raises ValueError for dlt_nullity > 1: coplanar, noisy", (_PLANE15, _pixels(_P0, _PLANE15) + _NOISE15, True)),
        Contract("Raises ValueError for all points but one on a plane: noisy pixels", (_PP1, _pixels(_P0, _PP1) + _NOISE15, True)),
        Contract("Raises ValueError for all points but one on a plane: noisy, unnormalised", (_PP1, _pixels(_P0, _PP1) + _NOISE15, False)),
        Contract("Raises ValueError for all points but one on a plane: world in mm", (1e3 * _PP1, _pixels(_P0, _PP1) + _NOISE15, True)),
        Contract("a plane plus two points is not degenerate", (_PP2, _pixels(_P0, _PP2) + _NOISE15, True)),
        Contract("plane plus one point moved off its plane: s_4 = 3e-8 s_1 of the others, above 1e-8 (noise-free)",
                 (_PP_IN, _pixels(_P0, _PP_IN), True)),
        Contract("plane plus one point: s_4 just below 1e-8 s_1 of the others (and above 1e-8 s_2): raise (noisy pixels)",
                 (_PP_OUT, _pixels(_P0, _PP_OUT) + _NOISE15, True)),
        Contract("s_4 = 3e-8 s_1 of the others, above 1e-8, world scaled by 1e-3 (normalised first): accepted",
                 (1e-3 * _PP_IN, _pixels(_P0, _PP_IN), True)),
        Contract("s_4 just below 1e-8 s_1, world scaled by 1e-3: raise", (1e-3 * _PP_OUT, _pixels(_P0, _PP_OUT) + _NOISE15, True)),
    ],
    "calibrate_dlt_m34": [
        Contract("P[2, 3] = 1, noise-free", (_X15, _UV15)),
        Contract("noisy", (_X15, _UV15 + _NOISE15)),
        Contract("exactly 6 points", (_X15[:6], _UV15[:6] + 0.1 * _NOISE15[:6])),
        Contract("Raises ValueError for fewer than 6 points", (_X15[:5], _UV15[:5])),
        Contract("Raises ValueError for dlt_nullity > 1 (coplanar)", (_PLANE15, _pixels(_P0, _PLANE15))),
        Contract("Raises ValueError wherever calibrate_dlt does: a plane plus one point, noisy", (_PP1, _pixels(_P0, _PP1) + _NOISE15)),
        Contract("s_4 <= 1e-8 s_1 of the other points: raise (just below, noisy)", (_PP_OUT, _pixels(_P0, _PP_OUT) + _NOISE15)),
        Contract("s_4 = 3e-8 s_1 of the other points, above 1e-8: a camera (noise-free)", (_PP_IN, _pixels(_P0, _PP_IN))),
    ],
    "decompose_rq": [
        Contract("K[2, 2] = 1, det R = +1 for a negative P", (-0.002 * _P0,)),
        Contract("any scale: 1e3 P", (1e3 * _P0,)),
        Contract("Raises ValueError if P[:, :3] is singular", (_AFFINE,)),
    ] + _near_singular("Raises ValueError if P[:, :3] is singular: its smallest singular value at most 1e-12 times its largest"),
    "decompose_closed_form": [
        Contract("alpha, beta > 0, theta in (0, pi) for a negative P", (-2.0 * _P0,)),
        Contract("any non-singular 3x4 matrix (sufficiency of Theorem 2)", (_FIX.normal(size=(3, 4)),)),
        Contract("Raises ValueError if P[:, :3] is singular", (_AFFINE,)),
    ] + _near_singular("Raises ValueError if P[:, :3] is singular: its smallest singular value at most 1e-12 times its largest"),
    "homography_dlt": [
        Contract("|H|_F = 1 and H[2, 2] >= 0, from exactly 4 points", (np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]),
                                                               np.array([[20.0, 30.0], [120.0, 30.0], [120.0, 130.0], [20.0, 130.0]]))),
        Contract("H[2, 2] >= 0 whatever sign the SVD gives (8 points)", (_XY8, _hom_pixels(_H_NEG, _XY8))),
        Contract("noisy: the normalised DLT's answer", (_XY8, _hom_pixels(_H_NEG, _XY8) + _FIX.normal(0, 0.3, (8, 2)))),
        Contract("Raises ValueError for n < 4", (_XY8[:3], _XY8[:3] * 2.0)),
        Contract("Raises ValueError for bad shapes", (_XY8[:5], _XY8[:4])),
        Contract("Raises ValueError for a degenerate configuration (three of four collinear)",
                 (np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [0.0, 1.0]]), np.array([[1.0, 1.0], [3.0, 1.0], [5.0, 1.0], [1.0, 3.0]]))),
        Contract("second-smallest singular value 1.4e-8 of the largest: above 1e-8, accepted", _quad_near(_DQ_IN)),
        Contract("second-smallest singular value just below 1e-8 of the largest (above 1e-8 of the second): raises ValueError", _quad_near(_DQ_OUT)),
        Contract("1e-8 ratio, inputs scaled by 1e3: still accepted", tuple(1e3 * a for a in _quad_near(_DQ_IN))),
        Contract("1e-8 ratio, inputs scaled by 1e-3: still raises", tuple(1e-3 * a for a in _quad_near(_DQ_OUT))),
    ],
    "calibrate_line": [
        Contract("three marks are enough", (np.array([0.0, 1.0, 2.0]), np.array([1.0, 2.3 / 1.3, 5.0 / 1.6]))),
        Contract("Raises ValueError for n < 3", (np.array([0.0, 1.0]), np.array([1.0, 2.0]))),
        Contract("Raises ValueError for mismatched lengths", (np.array([0.0, 1.0, 2.0, 3.0]), np.array([1.0, 2.0, 3.0]))),
        Contract("Raises ValueError for a degenerate set: two distinct marks", (np.array([1.0, 1.0, 2.0]), np.array([3.0, 3.0, 4.0]))),
        Contract("two marks nearly coincident, singular-value ratio 1.4e-8: above 1e-8, accepted", _line_near(_DL_IN)),
        Contract("singular-value ratio just below 1e-8 (above 1e-8 of the second largest): raises ValueError", _line_near(_DL_OUT)),
        Contract("1e-8 ratio, marks in mm (x 1e3): accepted", tuple(1e3 * a for a in _line_near(_DL_IN))),
        Contract("1e-8 ratio, scaled by 1e-3: raises", tuple(1e-3 * a for a in _line_near(_DL_OUT))),
    ],
    "backproject_ray": [
        Contract("C (3,), unit D (N, 3) pointing forward, for a negative P", (-5.0 * _P0, _UV15[:4])),
        Contract("Raises ValueError if P[:, :3] is singular", (_AFFINE, np.array([[1.0, 2.0]]))),
        Contract("smallest singular value 1.4e-12 of the largest: above 1e-12, accepted", (_diag_camera(1.4e-12, 0.5), np.array([[0.5, 0.25]]))),
        Contract("smallest singular value 0.75e-12 of the largest: at most 1e-12, raises ValueError", (_diag_camera(0.75e-12, 0.5), np.array([[0.5, 0.25]]))),
    ],
    "backproject_to_plane": [
        Contract("points on the plane; the normal need not be unit", (_P0, _pixels(_P0, _shifted_plane(_X15[:4], 0.0)), [0.0, 0.0, -2.0, 0.0])),
        Contract("an intersection behind the camera is returned", (np.eye(3, 4), np.array([[0.1, 0.2]]), [0.0, 0.0, 1.0, 1.0])),
        Contract("Raises ValueError if the optical centre is on the plane", (_P0, _UV15[:3], [1.0, 0.0, 0.0, -4.0])),
        Contract("centre 1e-10 off the plane: above 1e-12 |n| (1 + |C|), returned", (np.eye(3, 4), np.array([[0.1, 0.2]]), [0.0, 0.0, 1.0, 1e-10])),
        Contract("centre 1e-14 off the plane: at most 1e-12 |n| (1 + |C|), raises ValueError", (np.eye(3, 4), np.array([[0.1, 0.2]]), [0.0, 0.0, 1.0, 1e-14])),
        Contract("centre test relative to |n| (1e-12 |n|, n scaled by 1e3): returned", (np.eye(3, 4), np.array([[0.1, 0.2]]), [0.0, 0.0, 1e3, 1e-7])),
        Contract("ray with |n . d| = 1e-10 |n|: above 1e-12, returned", (np.eye(3, 4), np.array([[1e-10, 0.0]]), [1.0, 0.0, 0.0, -1.0])),
        Contract("ray with |n . d| = 1e-13 |n|: at most 1e-12, parallel, raises ValueError", (np.eye(3, 4), np.array([[1e-13, 0.0]]), [1.0, 0.0, 0.0, -1.0])),
        Contract("parallel test relative to |n| (1e-12 |n|, n = 1e-3): returned", (np.eye(3, 4), np.array([[1e-10, 0.0]]), [1e-3, 0.0, 0.0, -1e-3])),
        Contract("centre 1.05e-12 |n| (1 + |C|) off the plane, |C| = 9, |n| = 1e3: above 1e-12, returned",
                 (_SHIFTED, np.array([[0.1, 0.2]]), [0.0, 0.0, 1e3, 9000.0 + 1.05e-8])),
        Contract("centre 0.7e-12 |n| (1 + |C|) off the plane, |C| = 9, |n| = 1e3: at most 1e-12, raises ValueError",
                 (_SHIFTED, np.array([[0.1, 0.2]]), [0.0, 0.0, 1e3, 9000.0 + 0.7e-8])),
        Contract("|n . d| = 1.4e-12 |n| with |n| = 1e3: above 1e-12, returned", (np.eye(3, 4), np.array([[1.4e-12, 0.0]]), [1e3, 0.0, 0.0, -1e3])),
        Contract("|n . d| = 0.7e-12 |n| with |n| = 1e3: at most 1e-12, raises ValueError", (np.eye(3, 4), np.array([[0.7e-12, 0.0]]), [1e3, 0.0, 0.0, -1e3])),
    ],
}

CHECKS = [Check(c.grade_id, c.function, c.cases, c.compare, c.forbid, CONTRACTS.get(c.function, ())) for c in CHECKS]
