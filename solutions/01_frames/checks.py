"""Trusted checks of chapter 01 (coordinate frames and homogeneous coordinates).

One check per autograded test cell of 01_frames.ipynb. Each ``_cases_*`` function draws plain
argument tuples from the grader's seeded generator and always appends the degenerate inputs on
which the reference raises ``ValueError`` (the student's function must raise the same type).
"""
import dataclasses

import numpy as np

from autograder.checks import Check, Contract, allclose, custom, equal, symbolic, up_to_sign
from camgeo.scenes import random_rotation

ACCURATE = allclose(rtol=1e-9, atol=1e-12)
FITTED = allclose(rtol=1e-7, atol=1e-8)   # least-squares answers: tolerant to lstsq vs normal equations
# OpenCV's estimators answer the 2D fitting exercises; the grader scans the student's cells for them.
CV2_ESTIMATORS = ("cv2.estimateAffine2D", "cv2.estimateAffinePartial2D", "cv2.getAffineTransform",
                  "cv2.findHomography")


# ----------------------------------------------------------------- helpers (case generators only)
def _rigid(rng, scale=3.0):
    T = np.eye(4)
    T[:3, :3] = random_rotation(rng)
    T[:3, 3] = rng.normal(scale=scale, size=3)
    return T


def _rot2(a):
    return np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])


def _map2(A, t, x):
    return x @ np.asarray(A).T + t


# ----------------------------------------------------------------- section 1
def _cases_to_homogeneous(rng):
    return [(rng.normal(size=(n, d)),) for n, d in ((1, 2), (6, 3), (15, 2), (4, 4))] + [
        (rng.normal(size=3),), (rng.integers(-5, 5, size=(3, 2)),)]


def _cases_from_homogeneous(rng):
    cases = []
    for n, d in ((1, 3), (8, 4), (5, 3)):
        X = rng.normal(size=(n, d))
        X[:, -1] = rng.uniform(0.2, 3.0, size=n) * rng.choice([-1.0, 1.0], size=n)
        cases.append((X,))
    cases.append((np.array([2.0, -4.0, 6.0, -2.0]),))
    cases.append((np.array([[1.0, 2.0, 1.0], [3.0, -1.0, 0.0]]),))      # a point at infinity: raises
    cases.append((np.zeros(3),))                                          # raises
    return cases


def _cases_line_through(rng):
    cases = [tuple(rng.normal(scale=4, size=(2, 2))) for _ in range(6)]
    cases.append((np.array([0.0, 0.0]), np.array([1.0, 0.0])))
    cases.append((np.array([3.0, 1.0]), np.array([3.0, -7.0])))           # vertical line
    p = rng.normal(size=2)
    cases.append((p, p.copy()))                                          # coincident: raises
    return cases


def _intersection_compare(expected, got, args):
    got = np.asarray(got, dtype=float)
    if got.shape != (3,):
        return False, "expected a homogeneous point of shape (3,), got shape %s" % (got.shape,)
    if expected[2] == 0.0:
        ok = (got[2] == 0.0 and np.isclose(np.linalg.norm(got), 1.0)
              and (np.allclose(got, expected, atol=1e-9) or np.allclose(got, -expected, atol=1e-9)))
        return ok, "" if ok else (
            "parallel lines: expected the unit point at infinity +-%s (last entry exactly 0), got %s"
            % (np.round(expected, 6), got))
    ok = np.allclose(got, expected, rtol=1e-9, atol=1e-9)
    return ok, "" if ok else "expected %s (last entry 1), got %s" % (np.round(expected, 6), got)


def _cases_intersect_lines(rng):
    cases = [tuple(rng.normal(size=(2, 3))) for _ in range(6)]
    ab = rng.normal(size=2)
    cases.append((np.array([*ab, rng.normal()]), np.array([*(-2.5 * ab), rng.normal()])))   # parallel
    cases.append((np.array([1.0, 1.0, 0.0]), np.array([2.0, 2.0, -4.0])))                  # parallel
    l = rng.normal(size=3)
    cases.append((l, -3.0 * l))                                                          # same line: raises
    return cases


def _cases_plane_through_points(rng):
    cases = [tuple(rng.normal(scale=3, size=(3, 3))) for _ in range(6)]
    cases.append((np.array([0.0, 0, 2]), np.array([1.0, 0, 2]), np.array([0.0, 1, 2])))
    P, u = rng.normal(size=3), rng.normal(size=3)
    cases.append((P, P + u, P - 2.0 * u))                                # collinear: raises
    cases.append((P, P.copy(), rng.normal(size=3)))                       # two equal points: raises
    return cases


def _cases_point_plane_distance(rng):
    cases = []
    for n in (1, 7, 20):
        plane = rng.normal(size=4) * rng.uniform(0.1, 10.0)
        cases.append((plane, rng.normal(scale=4, size=(n, 3))))
    cases.append((np.array([0.0, 0.0, -2.0, 4.0]), np.array([1.0, 2.0, 5.0])))   # a single point
    cases.append((np.array([0.0, 0.0, 0.0, 1.0]), rng.normal(size=(3, 3))))     # no normal: raises
    return cases


# ----------------------------------------------------------------- section 2
def _cases_make_rigid(rng):
    cases = [(random_rotation(rng), rng.normal(size=3)) for _ in range(5)]
    cases.append((np.eye(3), np.zeros(3)))
    cases.append((random_rotation(rng) @ np.diag([1.0, -1.0, 1.0]), rng.normal(size=3)))   # reflection: raises
    cases.append((1.5 * random_rotation(rng), rng.normal(size=3)))                        # scaling: raises
    return cases


def _cases_invert_rigid(rng):
    cases = [(_rigid(rng, scale=s),) for s in (0.1, 1.0, 10.0, 100.0)]
    bad_row = _rigid(rng)
    bad_row[3, 0] = 0.5
    cases.append((bad_row,))                                              # not rigid: raises
    bad_rot = _rigid(rng)
    bad_rot[:3, :3] *= 2.0
    cases.append((bad_rot,))                                              # not a rotation: raises
    return cases


def _cases_transform_points(rng):
    cases = [(_rigid(rng), rng.normal(size=(n, 3))) for n in (1, 6, 25)]
    affine = np.eye(4)
    affine[:3, :] = rng.normal(size=(3, 4))
    cases.append((affine, rng.normal(size=(5, 3))))
    proj = np.eye(4)
    proj[3, :3] = rng.normal(scale=0.1, size=3)
    cases.append((proj, rng.uniform(-1, 1, size=(8, 3))))
    cases.append((3.0 * _rigid(rng), rng.normal(size=(4, 3))))              # any scale of the matrix
    to_inf = np.eye(4)
    to_inf[3] = [1.0, 0.0, 0.0, 0.0]
    cases.append((to_inf, np.array([[0.0, 1.0, 2.0], [1.0, 1.0, 1.0]])))  # x = 0 goes to infinity: raises
    return cases


def _cases_express_displacement(rng):
    cases = [(_rigid(rng), _rigid(rng)) for _ in range(3)]
    affine = np.eye(4)
    affine[:3, :] = rng.normal(size=(3, 4))
    cases.append((affine, _rigid(rng)))
    cases.append((_rigid(rng), np.eye(4)))
    bad = _rigid(rng)
    bad[:3, :3] *= 1.5
    cases.append((_rigid(rng), bad))                                      # T_AB not rigid: raises
    return cases


# ----------------------------------------------------------------- section 3
def _cases_fit_euclidean_2d(rng):
    cases = []
    for n in (2, 5, 30):
        src = rng.normal(scale=3, size=(n, 2))
        dst = _map2(_rot2(rng.uniform(-np.pi, np.pi)), rng.normal(size=2), src) + 0.05 * rng.normal(size=(n, 2))
        cases.append((src, dst))
    src = rng.normal(size=(6, 2))
    cases.append((src, 2.5 * src))                                        # scaled copy: still a rotation
    cases.append((src[:1], src[:1] + 1.0))                                # one point: raises
    cases.append((np.ones((4, 2)), rng.normal(size=(4, 2))))              # coincident sources: raises
    cases.append((src, src[:4]))                                          # shape mismatch: raises
    return cases


def _cases_fit_similarity_2d(rng):
    cases = []
    for n in (2, 6, 40):
        src = rng.normal(scale=2, size=(n, 2))
        A = rng.uniform(0.2, 5.0) * _rot2(rng.uniform(-np.pi, np.pi))
        cases.append((src, _map2(A, rng.normal(size=2), src) + 0.05 * rng.normal(size=(n, 2))))
    src = rng.normal(size=(5, 2))
    cases.append((src, src @ np.diag([1.0, -1.0])))                       # a reflection: best similitude
    cases.append((np.ones((5, 2)), rng.normal(size=(5, 2))))              # coincident: raises
    cases.append((src[:1], src[:1]))                                      # one point: raises
    return cases


def _cases_fit_affine_2d(rng):
    cases = []
    for n in (3, 8, 50):
        src = rng.normal(scale=2, size=(n, 2))
        A = rng.normal(size=(2, 2)) + 2 * np.eye(2)
        cases.append((src, _map2(A, rng.normal(size=2), src) + 0.05 * rng.normal(size=(n, 2))))
    t = rng.normal(size=(6, 1))
    line = np.array([1.0, -2.0]) + t * np.array([0.5, 1.5])
    cases.append((line, rng.normal(size=(6, 2))))                         # collinear: raises
    cases.append((rng.normal(size=(2, 2)), rng.normal(size=(2, 2))))      # two points: raises
    return cases


# ----------------------------------------------------------------- section 4
def _cases_fit_plane(rng):
    cases = []
    for n, noise in ((3, 0.0), (12, 0.02), (150, 0.1)):
        normal = rng.normal(size=3)
        normal /= np.linalg.norm(normal)
        u = np.cross(normal, rng.normal(size=3))
        u /= np.linalg.norm(u)
        v = np.cross(normal, u)
        X = (rng.normal(scale=4) * normal + rng.normal(scale=3, size=(n, 1)) * u
             + rng.normal(scale=3, size=(n, 1)) * v + noise * rng.normal(size=(n, 3)))
        cases.append((X,))
    cases.append((np.array([[0.0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]]) + rng.normal(size=3),))
    cases.append((rng.normal(size=(2, 3)),))                               # too few: raises
    cases.append((np.outer(rng.normal(size=7), rng.normal(size=3)) + rng.normal(size=3),))   # collinear: raises
    cases.append((np.tile(rng.normal(size=3), (5, 1)),))                   # coincident: raises
    return cases


def _cases_fit_conic(rng):
    cases = []
    for n, noise in ((5, 0.0), (20, 0.01), (80, 0.03)):
        t = rng.uniform(0, 2 * np.pi, n)
        a, b = rng.uniform(0.5, 3.0, size=2)
        pts = np.c_[a * np.cos(t), b * np.sin(t)] @ _rot2(rng.uniform(0, np.pi)).T + rng.normal(size=2)
        cases.append((pts + noise * rng.normal(size=pts.shape),))
    s = np.linspace(1.0, 4.0, 9)
    cases.append((np.c_[s, 1.0 / s],))                                     # hyperbola x y = 1
    cases.append((rng.normal(size=(4, 2)),))                               # too few: raises
    t = rng.normal(size=(8, 1))
    cases.append((np.array([0.5, -1.0]) + t * rng.normal(size=2),))        # on a line: raises
    return cases



# ----------------------------------------------------------------- comparators with a contract of their own
def _floats_compare(expected, got, args):
    """Values as ACCURATE, and floating point as the docstring promises (also for integer input)."""
    g = np.asarray(got)
    if g.dtype.kind != "f":
        return False, "return floats (the docstring says 'ndarray of float'), got dtype %s" % g.dtype
    return ACCURATE(expected, got, args)


def _conic_compare(expected, got, args):
    """Up to sign; near the degeneracy threshold any unit theta with the minimal residual |D theta|."""
    ok, msg = up_to_sign(atol=1e-6)(expected, got, args)
    if ok:
        return ok, msg
    x = np.asarray(args[0], dtype=float)
    g = np.asarray(got, dtype=float)
    if g.shape != (6,) or not np.all(np.isfinite(g)):
        return False, msg
    u, v = x[:, 0], x[:, 1]
    D = np.c_[u * u, u * v, v * v, u, v, np.ones(len(x))]
    sv = np.linalg.svd(D, compute_uv=False)
    if sv[4] > 1e-6 * sv[0]:
        return False, msg                       # well conditioned: the minimiser is the reference's
    if abs(np.linalg.norm(g) - 1.0) > 1e-9:
        return False, "|theta| must be 1, got %.12g" % np.linalg.norm(g)
    best = np.linalg.norm(D @ np.asarray(expected, float))
    if np.linalg.norm(D @ g) <= best + 1e-12 * sv[0]:
        return True, ""
    return False, msg


# ----------------------------------------------------------------- contract tables (fixed cases, every run)
_R1 = np.array([[0.36, 0.48, -0.8], [-0.8, 0.6, 0.0], [0.48, 0.64, 0.6]])   # an exact rotation (3-4-5)
_T1 = np.eye(4)
_T1[:3, :3], _T1[:3, 3] = _R1, [1.0, -2.0, 0.5]
_T2 = np.eye(4)
_T2[:3, :3], _T2[:3, 3] = _R1.T @ _R1.T, [0.3, 4.0, -1.0]
_SQ = np.array([[-1.0, 0.0], [1.0, 0.0], [0.0, -1.0], [0.0, 1.0]])   # centred: mean exactly 0


def _flat(h):
    """Four centred points, nearly on the x axis: the design matrices have orthogonal columns."""
    return np.array([[-1.0, 0.0], [1.0, 0.0], [0.0, h], [0.0, -h]])


def _euclid_near(eps, scale=1.0):
    """src, dst with C = 0 and S = eps exactly: the rotation is determined iff eps/4 > 1e-12."""
    dst = np.array([[1.0, 0.0], [1.0, eps], [-1.0, 0.0], [-1.0, 0.0]])
    return (scale * _SQ, scale * dst)


def _flat_ellipse(h):
    t = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    return np.c_[np.cos(t), h * np.sin(t)]


CONTRACTS = {
    "to_homogeneous": [
        Contract("(N, d) -> (N, d + 1), the scale appended last and equal to 1", (np.array([[1.0, 2.0], [3.0, 4.0], [5.0, 6.0]]),)),
        Contract("a single point (d,) -> (d + 1,)", (np.array([1.0, 2.0, 3.0]),)),
        Contract("returns floats, also for integer input", (np.array([[1, 2], [3, 4]]),)),
        Contract("any d: (N, 1) and (N, 4)", (np.array([[2.0], [-1.0]]),)),
        Contract("any d: (N, 4)", (np.arange(8.0).reshape(2, 4),)),
    ],
    "from_homogeneous": [
        Contract("divide by the last coordinate, also when it is negative", (np.array([[2.0, 4.0, 2.0], [-3.0, 6.0, -3.0]]),)),
        Contract("(d + 1,) -> (d,)", (np.array([2.0, -4.0, 6.0, -2.0]),)),
        Contract("Raises ValueError if a point of the batch is at infinity", (np.array([[1.0, 2.0, 1.0], [1.0, 1.0, 0.0]]),)),
        Contract("Raises ValueError for the zero vector", (np.zeros(3),)),
        Contract("|w| <= 1e-12 * max|x_k|: just inside (w = 0.9e-9, max 1000) raises", (np.array([1000.0, 0.0, 0.9e-9]),)),
        Contract("|w| <= 1e-12 * max|x_k|: just outside (w = 1.1e-9, max 1000) divides", (np.array([1000.0, 0.0, 1.1e-9]),)),
        Contract("|w| <= 1e-12 * max|x_k| is relative: scaled by 1e-3, w = 0.9e-15 raises", (np.array([1e-3, 0.0, 0.9e-15]),)),
        Contract("|w| <= 1e-12 * max|x_k| is relative: scaled by 1e-3, w = 1.1e-15 divides", (np.array([1e-3, 0.0, 1.1e-15]),)),
        Contract("|w| <= 1e-12 * max|x_k|: the bound is included (w = 1e-12, max 1)", (np.array([1.0, 0.0, 1e-12]),)),
    ],
    "line_through": [
        Contract("a positive multiple of p~ x q~ with a^2 + b^2 = 1", (np.array([1.0, 2.0]), np.array([4.0, 6.0]))),
        Contract("signed distance positive to the left of p -> q (reversed points flip the sign)", (np.array([4.0, 6.0]), np.array([1.0, 2.0]))),
        Contract("a vertical line", (np.array([3.0, 1.0]), np.array([3.0, -7.0]))),
        Contract("Raises ValueError if p and q coincide", (np.array([0.3, -0.7]), np.array([0.3, -0.7]))),
        Contract("|q - p| <= 1e-12 * max(1, |p|, |q|): just inside at |p| = 1000 raises", (np.array([1000.0, 0.0]), np.array([1000.0 + 0.9e-9, 0.0]))),
        Contract("|q - p| <= 1e-12 * max(1, |p|, |q|): just outside at |p| = 1000", (np.array([1000.0, 0.0]), np.array([1000.0 + 1.1e-9, 0.0]))),
        Contract("|q - p| <= 1e-12 * max(1, |p|, |q|): the 1 matters near the origin, just inside raises", (np.array([1e-3, 0.0]), np.array([1e-3 + 0.9e-12, 0.0]))),
        Contract("|q - p| <= 1e-12 * max(1, |p|, |q|): near the origin, just outside", (np.array([1e-3, 0.0]), np.array([1e-3 + 1.1e-12, 0.0]))),
        Contract("|q - p| <= 1e-12 * max(1, |p|, |q|): near the origin, 1.05e-12 does not raise (the constant is 1)", (np.array([1e-3, 0.0]), np.array([1e-3 + 1.05e-12, 0.0]))),
        Contract("|q - p| <= 1e-12 * max(1, |p|, |q|): the bound is included", (np.array([0.0, 0.0]), np.array([1e-12, 0.0]))),
    ],
    "intersect_lines": [
        Contract("(x, y, 1) for a finite intersection", (np.array([1.0, 0.0, -2.0]), np.array([0.0, 1.0, -3.0]))),
        Contract("any non-zero scale of the lines, negative included", (np.array([-2.0, 0.0, 4.0]), np.array([0.0, 5.0, -15.0]))),
        Contract("parallel lines: a unit (dx, dy, 0) along the common direction", (np.array([1.0, 1.0, 0.0]), np.array([2.0, 2.0, -4.0]))),
        Contract("Raises ValueError if l and m are the same line", (np.array([1.0, -2.0, 3.0]), np.array([-3.0, 6.0, -9.0]))),
        Contract("|l x m| <= 1e-12 |l| |m|: just inside (ratio 5e-13) raises", (np.array([1.0, 0.0, 0.0]), np.array([1.0, 0.5e-12, 0.0]))),
        Contract("|l x m| <= 1e-12 |l| |m|: just outside (ratio 2e-12) intersects", (np.array([1.0, 0.0, 0.0]), np.array([1.0, 2e-12, 0.0]))),
        Contract("|l x m| <= 1e-12 |l| |m| is relative: scaled by 1e3, ratio 5e-13 raises", (np.array([1e3, 0.0, 0.0]), np.array([1e3, 0.5e-9, 0.0]))),
        Contract("|l x m| <= 1e-12 |l| |m| is relative: scaled by 1e-3, ratio 2e-12 intersects", (np.array([1e-3, 0.0, 0.0]), np.array([1e-3, 2e-15, 0.0]))),
        Contract("|l x m| <= 1e-12 |l| |m|: the bound is included", (np.array([1.0, 0.0, 0.0]), np.array([1.0, 1e-12, 0.0]))),
        Contract("parallel when |x_3| <= 1e-12 |x|: just outside (5e-12), a far but finite point", (np.array([0.0, 1.0, 0.0]), np.array([5e-12, 1.0, -1.0]))),
        Contract("parallel when |x_3| <= 1e-12 |x|: the bound is included (a point at infinity)", (np.array([0.0, 1.0, 0.0]), np.array([1e-12, 1.0, -1.0]))),
    ],
    "plane_through_points": [
        Contract("(n, -d) with |n| = 1 along (Q - P) x (R - P)", (np.array([0.0, 0.0, 2.0]), np.array([1.0, 0.0, 2.0]), np.array([0.0, 1.0, 2.0]))),
        Contract("the orientation follows the order of the points", (np.array([0.0, 0.0, 2.0]), np.array([0.0, 1.0, 2.0]), np.array([1.0, 0.0, 2.0]))),
        Contract("a general plane, d = n . P", (np.array([1.0, 2.0, -1.0]), np.array([-2.0, 0.5, 3.0]), np.array([0.5, -1.0, 2.0]))),
        Contract("Raises ValueError if two points are equal", (np.array([1.0, 2.0, 3.0]), np.array([1.0, 2.0, 3.0]), np.array([0.0, 1.0, 0.0]))),
        Contract("|(Q-P) x (R-P)| <= 1e-12 |Q-P| |R-P|: just inside raises", (np.zeros(3), np.array([1.0, 0.0, 0.0]), np.array([1.0, 0.5e-12, 0.0]))),
        Contract("|(Q-P) x (R-P)| <= 1e-12 |Q-P| |R-P|: just outside", (np.zeros(3), np.array([1.0, 0.0, 0.0]), np.array([1.0, 2e-12, 0.0]))),
        Contract("|(Q-P) x (R-P)| <= 1e-12 |Q-P| |R-P| is relative: scaled by 1e3, just inside raises", (np.zeros(3), np.array([1e3, 0.0, 0.0]), np.array([1e3, 0.5e-9, 0.0]))),
        Contract("|(Q-P) x (R-P)| <= 1e-12 |Q-P| |R-P| is relative: scaled by 1e-3, just outside", (np.zeros(3), np.array([1e-3, 0.0, 0.0]), np.array([1e-3, 2e-15, 0.0]))),
    ],
    "point_plane_distance": [
        Contract("signed distances (N,), positive on the side (a, b, c) points to", (np.array([0.0, 0.0, 2.0, -4.0]), np.array([[0.0, 0.0, 5.0], [1.0, 1.0, 0.0]]))),
        Contract("any non-zero scale of the plane", (np.array([0.0, 0.0, -2.0, 4.0]), np.array([[1.0, 2.0, 5.0], [0.0, 0.0, 1.0]]))),
        Contract("a float for a single point (3,)", (np.array([0.0, 0.0, -2.0, 4.0]), np.array([1.0, 2.0, 5.0]))),
        Contract("in the units of X, for a general plane", (np.array([1.0, -2.0, 2.0, 3.0]), np.array([[1.0, 1.0, 1.0], [-2.0, 0.5, 4.0]]))),
        Contract("Raises ValueError if (a, b, c) is the zero vector", (np.array([0.0, 0.0, 0.0, 1.0]), np.array([[1.0, 2.0, 3.0]]))),
    ],
    "make_rigid": [
        Contract("[[R, t], [0, 0, 0, 1]]", (_R1, np.array([1.0, -2.0, 0.5]))),
        Contract("t as a list", (np.eye(3), [0.0, 0.0, 3.0])),
        Contract("max |R^T R - I| > 1e-6 raises: just inside (8e-7) is accepted", (np.diag([1.0, 1.0, 1.0 + 4e-7]), np.zeros(3))),
        Contract("max |R^T R - I| > 1e-6 raises: just outside (1.2e-6) raises ValueError", (np.diag([1.0, 1.0, 1.0 + 6e-7]), np.zeros(3))),
        Contract("Raises ValueError if det R < 0 (a reflection)", (_R1 @ np.diag([1.0, -1.0, 1.0]), np.zeros(3))),
        Contract("Raises ValueError for a scaled rotation", (1.5 * _R1, np.zeros(3))),
    ],
    "invert_rigid": [
        Contract("[[R^T, -R^T t], [0, 0, 0, 1]]", (_T1,)),
        Contract("large translations keep their accuracy", (_T2 * np.r_[1, 1, 1, 1][:, None] + np.c_[np.zeros((4, 3)), [1e3, -2e3, 5e2, 0.0]],)),
        Contract("Raises ValueError if the last row is not (0, 0, 0, 1)", (np.r_[_T1[:3], [[0.5, 0.0, 0.0, 1.0]]],)),
        Contract("Raises ValueError if the last row is scaled (0, 0, 0, 2)", (np.r_[_T1[:3], [[0.0, 0.0, 0.0, 2.0]]],)),
        Contract("the last row (0, 0, 0, 1) to 1e-12: just inside (off by 5e-13) is accepted", (np.r_[_T1[:3], [[0.0, 0.0, 5e-13, 1.0]]],)),
        Contract("the last row (0, 0, 0, 1) to 1e-12: just outside (off by 5e-12) raises", (np.r_[_T1[:3], [[0.0, 0.0, 0.0, 1.0 + 5e-12]]],)),
        Contract("Raises ValueError if the rotation block is not a rotation", (np.r_[np.c_[2.0 * _R1, [1.0, 2.0, 3.0]], [[0.0, 0.0, 0.0, 1.0]]],)),
    ],
    "transform_points": [
        Contract("for T = make_rigid(R, t) this is X @ R.T + t", (_T1, np.array([[1.0, 0.0, 0.0], [0.0, 2.0, -1.0], [3.0, 1.0, 1.0]]))),
        Contract("any homogeneous 4x4: a projective T divides by the last coordinate",
                 (np.array([[1.0, 0, 0, 0], [0, 1.0, 0, 0], [0, 0, 1.0, 0], [0.1, -0.2, 0.05, 1.0]]), np.array([[1.0, 2.0, 3.0], [-1.0, 0.5, 2.0]]))),
        Contract("any scale of T", (3.0 * _T1, np.array([[1.0, 2.0, 3.0]]))),
        Contract("Raises ValueError if a point is mapped to infinity", (np.array([[1.0, 0, 0, 0], [0, 1.0, 0, 0], [0, 0, 1.0, 0], [1.0, 0, 0, 0]]), np.array([[0.0, 1.0, 2.0], [1.0, 1.0, 1.0]]))),
    ],
    "express_displacement": [
        Contract("D_B = T_AB^-1 @ D_A @ T_AB", (_T2, _T1)),
        Contract("any 4x4 displacement D_A (affine)", (np.array([[2.0, 0.1, 0, 1.0], [0, 1.0, 0.3, 0], [0.2, 0, 0.5, -1.0], [0, 0, 0, 1.0]]), _T1)),
        Contract("the identity pose leaves D unchanged", (_T1, np.eye(4))),
        Contract("Raises ValueError if T_AB is not rigid", (_T1, np.r_[np.c_[1.5 * _R1, np.zeros(3)], [[0.0, 0.0, 0.0, 1.0]]])),
    ],
    "fit_euclidean_2d": [
        Contract("an exact rotation and translation is recovered", (_SQ, _SQ @ np.array([[0.6, -0.8], [0.8, 0.6]]).T + [2.0, -1.0])),
        Contract("centred points: the rotation from the points minus their centroids", (_SQ + [5.0, -3.0], (_SQ + [5.0, -3.0]) @ np.array([[0.8, 0.6], [-0.6, 0.8]]).T + [1.0, 4.0])),
        Contract("N >= 2: two points are enough", (np.array([[0.0, 0.0], [2.0, 0.0]]), np.array([[1.0, 1.0], [1.0, 3.0]]))),
        Contract("a scaled copy still gives a rotation (least squares)", (_SQ, 2.5 * _SQ)),
        Contract("Raises ValueError for N < 2", (np.array([[1.0, 2.0]]), np.array([[0.0, 0.0]]))),
        Contract("Raises ValueError for mismatched shapes", (_SQ, _SQ[:3])),
        Contract("Raises ValueError for non-(N, 2) shapes", (np.ones((4, 3)), np.ones((4, 3)))),
        Contract("Raises ValueError for coincident source points (C = S = 0)", (np.ones((4, 2)), _SQ)),
        Contract("hypot(C, S) <= 1e-12 sqrt(sum|a|^2 sum|b|^2): just inside (ratio 4.5e-13) raises", _euclid_near(2.0**-39)),
        Contract("hypot(C, S) <= 1e-12 sqrt(sum|a|^2 sum|b|^2): just outside (ratio 3.6e-12)", _euclid_near(2.0**-36)),
        Contract("hypot(C, S) <= 1e-12 sqrt(...) is relative: scaled by 1e3 (1024), just inside raises", _euclid_near(2.0**-39, 1024.0)),
        Contract("hypot(C, S) <= 1e-12 sqrt(...) is relative: scaled by 1e-3 (1/1024), just outside", _euclid_near(2.0**-36, 1 / 1024)),
    ],
    "fit_similarity_2d": [
        Contract("[[a, -b, tx], [b, a, ty], [0, 0, 1]] for an exact similitude", (_SQ, 2.0 * _SQ @ np.array([[0.6, -0.8], [0.8, 0.6]]).T + [1.0, 2.0])),
        Contract("N >= 2: two points are enough", (np.array([[0.0, 0.0], [1.0, 0.0]]), np.array([[1.0, 1.0], [1.0, 3.0]]))),
        Contract("least squares: a reflection gets the best similitude", (_SQ + [0.5, 0.0], (_SQ + [0.5, 0.0]) @ np.diag([1.0, -1.0]))),
        Contract("Raises ValueError for N < 2", (np.array([[1.0, 2.0]]), np.array([[1.0, 2.0]]))),
        Contract("Raises ValueError for mismatched shapes", (_SQ, _SQ[:2])),
        Contract("Raises ValueError for coincident source points", (np.ones((5, 2)), np.arange(10.0).reshape(5, 2))),
        Contract("sigma_min <= 1e-10 sigma_max: just inside (ratio 5.8e-11) raises",
                 (np.array([[-2.0**-34, 0.0], [2.0**-34, 0.0]]), np.array([[0.0, -2.0**-34], [0.0, 2.0**-34]]))),
        Contract("sigma_min <= 1e-10 sigma_max: just outside (ratio 2.3e-10)",
                 (np.array([[-2.0**-32, 0.0], [2.0**-32, 0.0]]), np.array([[0.0, -2.0**-32], [0.0, 2.0**-32]]))),
    ],
    "fit_affine_2d": [
        Contract("[[a11, a12, tx], [a21, a22, ty], [0, 0, 1]] for an exact affine map",
                 (_SQ, _SQ @ np.array([[1.5, 0.25], [-0.5, 2.0]]).T + [3.0, -1.0])),
        Contract("N >= 3: three points are enough", (np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]), np.array([[1.0, 1.0], [3.0, 1.5], [0.5, 2.0]]))),
        Contract("Raises ValueError for N < 3", (np.array([[0.0, 0.0], [1.0, 0.0]]), np.array([[0.0, 0.0], [1.0, 0.0]]))),
        Contract("Raises ValueError for mismatched shapes", (_SQ, _SQ[:3])),
        Contract("Raises ValueError for collinear source points", (np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [3.0, 3.0]]), _SQ)),
        Contract("sigma_min <= 1e-10 sigma_max: just inside (ratio 8.2e-11) raises", (_flat(2.0**-33), _flat(2.0**-33) @ np.array([[0.0, -1.0], [1.0, 0.0]]).T)),
        Contract("sigma_min <= 1e-10 sigma_max: just outside (ratio 3.3e-10)", (_flat(2.0**-31), _flat(2.0**-31) @ np.array([[0.0, -1.0], [1.0, 0.0]]).T)),
    ],
    "fit_plane": [
        Contract("(n, -d) with |n| = 1 minimising the orthogonal distances, up to sign",
                 (np.array([[0.0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]]) + [0.5, -0.2, 0.0],)),
        Contract("N >= 3: three points are enough", (np.array([[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]]),)),
        Contract("Raises ValueError if N < 3", (np.array([[1.0, 0, 0], [0, 1.0, 0]]),)),
        Contract("Raises ValueError for coincident points", (np.tile([1.0, 2.0, 3.0], (5, 1)),)),
        Contract("Raises ValueError for collinear points", (np.outer([0.0, 1.0, 2.0, 3.0], [1.0, -1.0, 0.5]) + [1.0, 0.0, 2.0],)),
        Contract("sigma_2 <= 1e-10 sigma_1: just inside (ratio 5.8e-11) raises", (np.c_[_flat(2.0**-34), np.zeros(4)],)),
        Contract("sigma_2 <= 1e-10 sigma_1: just outside (ratio 2.3e-10)", (np.c_[_flat(2.0**-32), np.zeros(4)],)),
        Contract("sigma_2 <= 1e-10 sigma_1 is relative: scaled by 1e3 (1024), just inside raises", (1024.0 * np.c_[_flat(2.0**-34), np.zeros(4)],)),
        Contract("sigma_2 <= 1e-10 sigma_1 is relative: scaled by 1e-3 (1/1024), just outside", (np.c_[_flat(2.0**-32), np.zeros(4)] / 1024,)),
    ],
    "fit_conic": [
        Contract("(a, b, c, d, e, f) with |theta| = 1, up to sign, columns (x^2, xy, y^2, x, y, 1)",
                 (np.c_[2 + np.cos(np.linspace(0, 2 * np.pi, 12, endpoint=False)), -1 + np.sin(np.linspace(0, 2 * np.pi, 12, endpoint=False))],)),
        Contract("N >= 5: five points in general position", (np.array([[0.0, 1.0], [1.0, 0.0], [0.0, -1.0], [-1.0, 0.0], [0.6, 0.8]]),)),
        Contract("a hyperbola x y = 1", (np.c_[np.linspace(1, 4, 9), 1 / np.linspace(1, 4, 9)],)),
        Contract("Raises ValueError if N < 5", (np.array([[0.0, 1.0], [1.0, 0.0], [0.0, -1.0], [-1.0, 0.0]]),)),
        Contract("Raises ValueError for points on a line", (np.array([0.5, -1.0]) + np.linspace(-1.5, 2.0, 8)[:, None] * np.array([0.8, 1.7]),)),
        Contract("sigma_5 <= 1e-10 sigma_1: just inside (a flat ellipse, ratio 5e-11) raises", (_flat_ellipse(1.6e-10),)),
        Contract("sigma_5 <= 1e-10 sigma_1: just outside (ratio 2e-10)", (_flat_ellipse(6.4e-10),)),
    ],
}

# Every branch of the references is reached by the cases (tests/test_check_coverage.py).
UNREACHED_BRANCHES = {}

_COMPARE = {"to_homogeneous": custom(_floats_compare), "fit_conic": custom(_conic_compare)}

CHECKS = [
    Check("test_to_homogeneous", "to_homogeneous", _cases_to_homogeneous, ACCURATE),
    Check("test_from_homogeneous", "from_homogeneous", _cases_from_homogeneous, ACCURATE),
    Check("test_line_through", "line_through", _cases_line_through, ACCURATE),
    Check("test_intersect_lines", "intersect_lines", _cases_intersect_lines, custom(_intersection_compare)),
    Check("test_plane_through_points", "plane_through_points", _cases_plane_through_points, ACCURATE),
    Check("test_point_plane_distance", "point_plane_distance", _cases_point_plane_distance, ACCURATE),
    Check("test_make_rigid", "make_rigid", _cases_make_rigid, ACCURATE),
    Check("test_invert_rigid", "invert_rigid", _cases_invert_rigid, allclose(rtol=1e-9, atol=1e-10),
          forbid=("numpy.linalg.inv", "numpy.linalg.pinv", "numpy.linalg.solve", "scipy.linalg.inv",
                  "scipy.linalg.solve")),
    Check("test_transform_points", "transform_points", _cases_transform_points, allclose(rtol=1e-9, atol=1e-10)),
    Check("test_express_displacement", "express_displacement", _cases_express_displacement,
          allclose(rtol=1e-9, atol=1e-10)),
    Check("test_fit_euclidean_2d", "fit_euclidean_2d", _cases_fit_euclidean_2d, FITTED,
          forbid=CV2_ESTIMATORS),
    Check("test_fit_similarity_2d", "fit_similarity_2d", _cases_fit_similarity_2d, FITTED,
          forbid=CV2_ESTIMATORS),
    Check("test_fit_affine_2d", "fit_affine_2d", _cases_fit_affine_2d, FITTED, forbid=CV2_ESTIMATORS),
    Check("test_fit_plane", "fit_plane", _cases_fit_plane, up_to_sign(atol=1e-7)),
    Check("test_fit_conic", "fit_conic", _cases_fit_conic, up_to_sign(atol=1e-6)),
]

CHECKS = [dataclasses.replace(c, contracts=CONTRACTS[c.function], compare=_COMPARE.get(c.function, c.compare))
          for c in CHECKS]


# ----------------------------------------------------------------- derivations and quick checks
def _no_arguments(rng):
    """Derivations and quick checks take no input: one call, the same in every run."""
    return [()]


# A derivation's answer is a sympy object, judged symbolically (autograder.symbolic); the symbols are
# the ones the exercise names, with the assumptions it states.
CHECKS += [
    Check("test_derive_meet_point", "derive_meet_point", _no_arguments,
          symbolic(("a1", "b1", "c1", "a2", "b2", "c2"))),
    Check("test_derive_similarity_inverse", "derive_similarity_inverse", _no_arguments,
          symbolic(("s", "theta", "t_x", "t_y"), assumptions={"s": {"positive": True}})),
]
# Quick checks: a predicted letter, compared exactly.
CHECKS += [Check("test_%s" % name, name, _no_arguments, equal())
           for name in ("quick_point_at_infinity", "quick_direction_translation", "quick_rotate_rows")]
