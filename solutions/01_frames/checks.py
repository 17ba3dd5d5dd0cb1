"""Trusted checks of chapter 01 (coordinate frames and homogeneous coordinates).

One check per autograded test cell of 01_frames.ipynb. Each ``_cases_*`` function draws plain
argument tuples from the grader's seeded generator and always appends the degenerate inputs on
which the reference raises ``ValueError`` (the student's function must raise the same type).
"""
import numpy as np

from autograder.checks import Check, allclose, custom, up_to_sign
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
