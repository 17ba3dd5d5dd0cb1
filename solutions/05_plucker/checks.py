"""Trusted checks of chapter 05 (Plücker lines and calibration from lines).

One check per autograded test cell. The grader calls the reference (the solution notebook) and
the student's function on the same seeded cases; homogeneous results (points, planes' meet,
image lines, M~) are compared up to scale and sign, the camera M of ``recover_camera`` exactly
(its docstring fixes the norm and the sign). Where the reference raises ``ValueError`` (a line
in the plane, coincident planes, a line through the optical centre, a degenerate set of lines,
...) the student's function must raise it too.
"""
import itertools

import numpy as np

from autograder.checks import Check, allclose, custom, equal, up_to_scale


# ----------------------------------------------------------------- plain helpers (no answers)
def _h(X):
    X = np.atleast_2d(np.asarray(X, float))
    return np.hstack([X, np.ones((len(X), 1))])


def _wedge(a, b):
    """Independent exterior product (loops), used only to build inputs."""
    a, b = np.atleast_2d(a), np.atleast_2d(b)
    return np.array([[p[i] * q[j] - p[j] * q[i] for i, j in itertools.combinations(range(4), 2)]
                     for p, q in zip(a, b)])


def _rotation(rng):
    Q, R = np.linalg.qr(rng.normal(size=(3, 3)))
    Q = Q * np.sign(np.diag(R))
    return Q if np.linalg.det(Q) > 0 else -Q


def _camera(rng, centre=None):
    """A pinhole camera K [R | t] looking roughly at the origin from about 6 units away."""
    K = np.array([[rng.uniform(500, 1000), rng.normal(0, 2), rng.uniform(250, 400)],
                  [0.0, rng.uniform(500, 1000), rng.uniform(200, 300)],
                  [0.0, 0.0, 1.0]])
    R = _rotation(rng)
    if centre is None:
        t = np.array([rng.normal(0, 0.3), rng.normal(0, 0.3), rng.uniform(5, 8)])
    else:
        t = -R @ np.asarray(centre, float)
    return K @ np.hstack([R, t[:, None]])


def _random_lines(rng, n, half=1.0):
    return _wedge(_h(rng.uniform(-half, half, (n, 3))), _h(rng.uniform(-half, half, (n, 3))))


def _rows_up_to_scale(atol):
    """Each row of an (N, 3) result equals the expected row up to a nonzero factor (sign too)."""
    def compare(expected, got, args):
        e = np.atleast_2d(np.asarray(expected, float))
        g = np.asarray(got, float)
        if g.shape != np.shape(expected):
            return False, "expected shape %s, got shape %s" % (np.shape(expected), g.shape)
        g = np.atleast_2d(g)
        if not np.all(np.isfinite(g)):
            return False, "got non-finite values"
        for k, (ek, gk) in enumerate(zip(e, g)):
            ng = np.linalg.norm(gk)
            if ng == 0:
                return False, "line %d: got the zero vector, which is no image line" % k
            eu, gu = ek / np.linalg.norm(ek), gk / ng
            if min(np.abs(eu - gu).max(), np.abs(eu + gu).max()) > atol:
                return False, "line %d: not the same image line up to scale: expected %s, got %s" % (k, ek, gk)
        return True, ""
    compare.__name__ = "rows_up_to_scale"
    return compare


# ----------------------------------------------------------------------------------- cases
def _cases_exterior_product(rng):
    cases = [(rng.normal(size=4), rng.normal(size=4)) for _ in range(3)]
    cases.append((rng.normal(size=(6, 4)), rng.normal(size=(6, 4))))
    P = _h(rng.normal(size=(4, 3))) * rng.uniform(0.2, 3.0, (4, 1))
    cases.append((P, _h(rng.normal(size=(4, 3)))))
    cases.append((np.array([1.0, 0, 0, 0]), rng.normal(size=4)))      # a point at infinity
    cases.append((rng.normal(size=(2, 3, 4)), rng.normal(size=(2, 3, 4))))
    v = rng.normal(size=4)
    cases.append((v, -2.5 * v))                                          # proportional: zero
    cases.append((rng.normal(size=3), rng.normal(size=3)))               # ValueError
    return cases


def _cases_direction_moment(rng):
    return [(rng.normal(size=6),), (_random_lines(rng, 5),), (rng.normal(size=(2, 4, 6)),),
            (rng.normal(size=5),)]                                       # ValueError


def _cases_is_plucker(rng):
    cases = []
    for _ in range(6):
        cases.append((_random_lines(rng, 1)[0] * 10.0 ** rng.uniform(-5, 5),))
        cases.append((rng.normal(size=6) * 10.0 ** rng.uniform(-5, 5),))
    E = np.eye(6)
    cases += [(E[0] + E[5],), (E[1] + E[4],), (E[2] + E[3],), (E[0] + E[1],), (E[1] + E[2],),
              (E[5],), (np.zeros(6),)]
    return cases


def _cases_reciprocal_product(rng):
    cases = [(rng.normal(size=6), rng.normal(size=6)) for _ in range(3)]
    L = _random_lines(rng, 2)
    cases.append((L[0], L[0]))
    cases.append((_random_lines(rng, 5), _random_lines(rng, 5)))
    E = np.eye(6)
    cases += [(E[1], E[4]), (E[4], E[1]), (E[2], E[3]), (E[0], E[5])]
    return cases


def _cases_are_coplanar(rng):
    cases = []
    for _ in range(3):
        P, Q, S, T = rng.normal(size=(4, 4))
        cases.append((_wedge(P, Q)[0], -7.0 * _wedge(P, S)[0]))               # common point
        cases.append((_wedge(P, Q)[0] * 1e4, _wedge(S, T)[0] * 1e-3))         # skew
        d = rng.normal(size=3)
        a, b = rng.normal(size=(2, 3))
        cases.append((_wedge(_h(a), _h(a + d))[0], _wedge(_h(b), _h(b - 2 * d))[0]))  # parallel
    L = _random_lines(rng, 1)[0]
    cases.append((L, 3.0 * L))
    P, Q, S, T = rng.normal(size=(4, 4))
    cases.append((1e6 * _wedge(P, Q)[0], 1e6 * _wedge(Q, S)[0]))          # coplanar, large scales
    cases.append((1e-6 * _wedge(P, Q)[0], 1e-6 * _wedge(S, T)[0]))        # skew, tiny scales
    cases.append((np.zeros(6), L))                                             # ValueError
    return cases


def _cases_intersect_line_plane(rng):
    cases = []
    for _ in range(4):
        cases.append((_random_lines(rng, 1)[0] * rng.uniform(-4, 4), rng.normal(size=4)))
    a, b = rng.normal(size=(2, 3))
    n = np.cross(b - a, rng.normal(size=3))                                    # normal _|_ direction
    cases.append((_wedge(_h(a), _h(b))[0], np.r_[n, -n @ a + 1.5]))           # parallel: at infinity
    P3 = _h(rng.normal(size=(3, 3)))
    cases.append((_wedge(P3[0], P3[1])[0], np.linalg.svd(P3)[2][-1]))          # in the plane: ValueError
    return cases


def _cases_plane_meet(rng):
    cases = [(rng.normal(size=4), rng.normal(size=4)) for _ in range(4)]
    n = rng.normal(size=3)
    cases.append((np.r_[n, 1.0], np.r_[-2 * n, 0.5]))                          # parallel planes
    p = rng.normal(size=4)
    cases.append((p, -2.0 * p))                                                # coincident: ValueError
    return cases


def _cases_line_distance(rng):
    cases = []
    for _ in range(4):
        La, Lb = _random_lines(rng, 2)
        cases.append((La * rng.uniform(0.1, 5), Lb * -rng.uniform(0.1, 5)))
    a, b, d = rng.normal(size=(3, 3))
    cases.append((_wedge(_h(a), _h(a + d))[0], _wedge(_h(b), _h(b + 0.5 * d))[0]))   # parallel
    cases.append((_wedge(_h(a), _h(a + d))[0], _wedge(_h(b), _h(b - 3 * d))[0]))     # antiparallel
    P, Q, S = _h(rng.normal(size=(3, 3)))
    cases.append((_wedge(P, Q)[0], _wedge(P, S)[0]))                                 # intersecting
    cases.append((_wedge(P, Q)[0], np.r_[rng.normal(size=2), 0.0, rng.normal(), 0.0, 0.0]))  # at infinity
    return cases


def _cases_line_projection_matrix(rng):
    return [(rng.normal(size=(3, 4)),), (_camera(rng),), (np.hstack([np.eye(3), np.zeros((3, 1))]),),
            (np.eye(3),)]                                                      # ValueError


def _cases_project_line(rng):
    M = _camera(rng)
    C = np.linalg.svd(M)[2][-1]
    through = _wedge(C, _h(rng.normal(size=3)))
    return [(M, _random_lines(rng, 1)[0]), (M, _random_lines(rng, 6)), (rng.normal(size=(3, 4)), _random_lines(rng, 3)),
            (M, np.vstack([_random_lines(rng, 2), through]))]                 # ValueError


def _cases_line_design_matrix(rng):
    return [(rng.normal(size=(1, 6)), rng.normal(size=(1, 3))),
            (rng.normal(size=(5, 6)), rng.normal(size=(5, 3))),
            (rng.normal(size=(4, 6)), rng.normal(size=(3, 3)))]               # ValueError


def _cases_estimate_line_matrix(rng):
    cases = []
    for n in (9, 14, 30):
        M = _camera(rng)
        X, Y = rng.uniform(-1, 1, (2, n, 3))
        L = _wedge(_h(X), _h(Y))
        l = np.cross(_h(X) @ M.T, _h(Y) @ M.T) * rng.uniform(0.2, 5, (n, 1)) * rng.choice([-1.0, 1.0], (n, 1))
        cases.append((L, l))
    M = _camera(rng)
    X, Y = rng.uniform(-1, 1, (2, 8, 3))
    cases.append((_wedge(_h(X), _h(Y)), np.cross(_h(X) @ M.T, _h(Y) @ M.T)))   # n = 8: ValueError
    X = np.tile(rng.uniform(-1, 1, 3), (12, 1))
    Y = rng.uniform(-1, 1, (12, 3))
    cases.append((_wedge(_h(X), _h(Y)), np.cross(_h(X) @ M.T, _h(Y) @ M.T)))   # a star: ValueError
    return cases


def _M_tilde(M):
    """Columns c_i x c_j of M (exercise 14), to build inputs for recover_camera."""
    c = np.asarray(M, float).T
    return np.stack([np.cross(c[i], c[j]) for i, j in itertools.combinations(range(4), 2)], axis=1)


def _cases_recover_camera(rng):
    cases = [(_M_tilde(_camera(rng)) * rng.uniform(-5, 5),) for _ in range(3)]
    cases.append((_M_tilde(_camera(rng, centre=np.zeros(3))),))              # centre at the origin
    cases.append((_M_tilde(_camera(rng, centre=[0.0, 0.0, -4.0])),))         # centre on an axis
    cases.append((np.zeros((3, 6)),))                                          # ValueError
    cases.append((_M_tilde(np.array([[1.0, 0, 0, 0], [0, 1, 0, 0], [1, 1, 0, 0]])),))  # rank 2: ValueError
    return cases


CHECKS = [
    Check(grade_id="test_exterior_product", function="exterior_product",
          cases=_cases_exterior_product, compare=allclose(rtol=1e-9, atol=1e-12)),
    Check(grade_id="test_direction_moment", function="direction_moment",
          cases=_cases_direction_moment, compare=allclose(rtol=1e-9, atol=1e-12)),
    Check(grade_id="test_is_plucker", function="is_plucker",
          cases=_cases_is_plucker, compare=equal()),
    Check(grade_id="test_reciprocal_product", function="reciprocal_product",
          cases=_cases_reciprocal_product, compare=allclose(rtol=1e-9, atol=1e-11)),
    Check(grade_id="test_are_coplanar", function="are_coplanar",
          cases=_cases_are_coplanar, compare=equal()),
    Check(grade_id="test_intersect_line_plane", function="intersect_line_plane",
          cases=_cases_intersect_line_plane, compare=up_to_scale(atol=1e-8)),
    Check(grade_id="test_plane_meet", function="plane_meet",
          cases=_cases_plane_meet, compare=up_to_scale(atol=1e-8)),
    Check(grade_id="test_line_distance", function="line_distance",
          cases=_cases_line_distance, compare=allclose(rtol=1e-7, atol=1e-9)),
    Check(grade_id="test_line_projection_matrix", function="line_projection_matrix",
          cases=_cases_line_projection_matrix, compare=allclose(rtol=1e-9, atol=1e-9)),
    Check(grade_id="test_project_line", function="project_line",
          cases=_cases_project_line, compare=custom(_rows_up_to_scale(1e-8))),
    Check(grade_id="test_line_design_matrix", function="line_design_matrix",
          cases=_cases_line_design_matrix, compare=allclose(rtol=1e-9, atol=1e-12)),
    Check(grade_id="test_estimate_line_matrix", function="estimate_line_matrix",
          cases=_cases_estimate_line_matrix, compare=up_to_scale(atol=1e-7)),
    Check(grade_id="test_recover_camera", function="recover_camera",
          cases=_cases_recover_camera, compare=allclose(rtol=0, atol=1e-7)),
]
