"""Trusted checks of chapter 05 (Plücker lines and calibration from lines).

One check per autograded test cell. The grader calls the reference (the solution notebook) and
the student's function on the same seeded cases; homogeneous results (points, planes' meet,
image lines, M~) are compared up to scale and sign, the camera M of ``recover_camera`` exactly
(its docstring fixes the norm and the sign). Where the reference raises ``ValueError`` (a line
in the plane, coincident planes, a line through the optical centre, a degenerate set of lines,
...) the student's function must raise it too.

``CONTRACTS`` is the contract table of every check: one fixed case per sentence of the docstring
that states a contract, drawn in every grading run before the random cases, with cases just inside
and just outside every stated threshold (is_plucker's and are_coplanar's relative 1e-9,
estimate_line_matrix's s_17 < 1e-10 s_1, recover_camera's 1e-10), also at scales 1e-3 and 1e3.
Every branch of the reference is reached (tests/test_check_coverage.py); no UNREACHED_BRANCHES.
"""
import itertools

import numpy as np

from autograder.checks import Check, Contract, allclose, custom, equal, symbolic, up_to_scale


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
    return [(rng.normal(size=6),), (_random_lines(rng, 5),), (rng.normal(size=(2, 4, 6)),)]


def _cases_is_plucker(rng):
    cases = []
    for _ in range(6):
        cases.append((_random_lines(rng, 1)[0] * 10.0 ** rng.uniform(-5, 5),))
        cases.append((rng.normal(size=6) * 10.0 ** rng.uniform(-5, 5),))
    return cases


def _cases_reciprocal_product(rng):
    cases = [(rng.normal(size=6), rng.normal(size=6)) for _ in range(3)]
    L = _random_lines(rng, 2)
    cases.append((L[0], L[0]))
    cases.append((_random_lines(rng, 5), _random_lines(rng, 5)))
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
    return [(rng.normal(size=(3, 4)),), (_camera(rng),)]


def _cases_project_line(rng):
    M = _camera(rng)
    C = np.linalg.svd(M)[2][-1]
    through = _wedge(C, _h(rng.normal(size=3)))
    return [(M, _random_lines(rng, 1)[0]), (M, _random_lines(rng, 6)), (rng.normal(size=(3, 4)), _random_lines(rng, 3)),
            (M, np.vstack([_random_lines(rng, 2), through]))]                 # ValueError


def _cases_line_design_matrix(rng):
    return [(rng.normal(size=(1, 6)), rng.normal(size=(1, 3))),
            (rng.normal(size=(5, 6)), rng.normal(size=(5, 3))),
            ]


def _cases_estimate_line_matrix(rng):
    cases = []
    for n in (9, 14, 30):
        M = _camera(rng)
        X, Y = rng.uniform(-1, 1, (2, n, 3))
        L = _wedge(_h(X), _h(Y))
        l = np.cross(_h(X) @ M.T, _h(Y) @ M.T) * rng.uniform(0.2, 5, (n, 1)) * rng.choice([-1.0, 1.0], (n, 1))
        cases.append((L, l))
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



# ------------------------------------------------------------------ contract tables (fixed cases)
# Drawn in every grading run before the random cases (autograder.checks.Contract), so the verdict
# on each documented sentence does not depend on the run's seed. Built once from fixed seeds.
_FIX = np.random.default_rng(20505)


def _klein(L):
    return L[0] * L[5] - L[1] * L[4] + L[2] * L[3]


def _with_klein_ratio(L0, v, target):
    """L0 + t v with Klein(L) = target * |L|^2 exactly (up to rounding): a line tilted off the quadric."""
    # Klein(L0 + t v) - target |L0 + t v|^2 is quadratic in t; take its root of smallest magnitude.
    def q(t):
        L = L0 + t * v
        return _klein(L) - target * (L @ L)
    c0, c1, c2 = q(0.0), (q(1.0) - q(-1.0)) / 2, (q(1.0) + q(-1.0)) / 2 - q(0.0)
    roots = np.roots([c2, c1, c0])
    t = float(roots[np.argmin(np.abs(roots))].real)
    return L0 + t * v


_L_unit = _random_lines(_FIX, 1)[0]
_L_unit = _L_unit / np.linalg.norm(_L_unit)
_v_off = _FIX.normal(size=6)
_L_in = _with_klein_ratio(_L_unit, _v_off, 0.5e-9)       # |Klein| = 0.5e-9 |L|^2: a line for tol 1e-9
_L_out = _with_klein_ratio(_L_unit, _v_off, 2e-9)        # |Klein| = 2e-9 |L|^2: not a line for tol 1e-9
_L_inexact = _random_lines(_FIX, 1)[0]                    # a line whose Klein form rounds to ~1e-16, not 0


def _coplanar_pair(ratio):
    """Two lines with |(L1|L2)| = ratio * |L1| |L2|: L2 = a line through a point of L1, tilted."""
    P, Q, S = _h(_FIX.normal(size=(3, 3)))
    L1 = _wedge(P, Q)[0]
    L2 = _wedge(P, S)[0]                                  # coplanar: (L1|L2) = 0
    w = _FIX.normal(size=6)
    J = np.fliplr(np.diag([1.0, -1.0, 1.0, 1.0, -1.0, 1.0]))
    g = J @ L1                                            # (L1 | x) = g . x
    # L2 + t w, then fix (L1 | L2 + t w) = ratio |L1| |L2 + t w| by a few fixed-point steps
    t = 0.0
    for _ in range(50):
        t = ratio * np.linalg.norm(L1) * np.linalg.norm(L2 + t * w) / (g @ w)
    return L1, L2 + t * w


_CP_IN = _coplanar_pair(0.5e-9)
_CP_OUT = _coplanar_pair(2e-9)

_M_FIX = _camera(_FIX)


def _line_data(X, Y, M=_M_FIX):
    return _wedge(_h(X), _h(Y)), np.cross(_h(X) @ M.T, _h(Y) @ M.T)


def _near_star(ratio, n=12):
    """n lines through points within eps of one point, eps tuned so that s_17 / s_1 ~ ratio."""
    rng = np.random.default_rng(5012)
    star, Y, D = rng.uniform(-1, 1, 3), rng.uniform(-1, 1, (n, 3)), rng.normal(size=(n, 3))

    def s_ratio(eps):
        L, l = _line_data(star + eps * D, Y)
        A = np.vstack([np.kron(np.array([[0, -li[2], li[1]], [li[2], 0, -li[0]], [-li[1], li[0], 0]]), Li[None])
                       for Li, li in zip(L, l)])
        s = np.linalg.svd(A, compute_uv=False)
        return s[16] / s[0]
    eps = 1e-4 * ratio / s_ratio(1e-4)                    # s_17 / s_1 is linear in eps here
    return _line_data(star + eps * D, Y)


_STAR_IN = _near_star(3e-10)                              # s_17 = 3e-10 s_1: determined, no error
_STAR_OUT = _near_star(3e-11)                             # s_17 = 3e-11 s_1: degenerate, ValueError
_X9, _Y9 = np.random.default_rng(5009).uniform(-1, 1, (2, 9, 3))
_X8, _Y8 = np.random.default_rng(5008).uniform(-1, 1, (2, 8, 3))

_M_RANK2 = np.array([[1.0, 0, 0, 0], [0, 1, 0, 0], [1, 1, 0, 0]])
_M_RAND = _camera(np.random.default_rng(5013))
_M_RAND = _M_RAND / np.linalg.norm(_M_RAND)


def _near_rank2(eps):
    # the second-smallest singular value of the 20x12 system is ~0.9 eps times the largest
    return _M_tilde(_M_RANK2 / np.linalg.norm(_M_RANK2) + eps * _M_RAND)


E6 = np.eye(6)
E4 = np.eye(4)
_a4, _b4 = np.array([1.0, 2.0, 3.0, 1.0]), np.array([-2.0, 0.5, 4.0, 2.0])

CONTRACTS = {
    "exterior_product": [
        Contract("a, b of shape (4,) give the six minors (a1 b2 - a2 b1, ..., a3 b4 - a4 b3)", (_a4, _b4)),
        Contract("pairs 12, 13, 14, 23, 24, 34 in this order (basis vectors e2, e4)", (E4[1], E4[3])),
        Contract("any nonzero scale; last coordinate 0 = a point at infinity", (np.array([0.0, 1, -2, 0]), 3.0 * _b4)),
        Contract("leading axes are broadcast: (4,) with (N, 4) gives (N, 6)", (_a4, _FIX.normal(size=(5, 4)))),
        Contract("a batch (2, 3, 4) with (2, 3, 4) gives (2, 3, 6)", (_FIX.normal(size=(2, 3, 4)), _FIX.normal(size=(2, 3, 4)))),
        Contract("the zero vector when a and b are proportional", (_b4, -2.5 * _b4)),
        Contract("ValueError if the last axis of a does not have length 4", (np.ones(3), _b4)),
        Contract("ValueError if the last axis of b does not have length 4", (_a4, np.ones(3))),
        Contract("ValueError if the last axis of b does not have length 4 (batch)", (np.ones((2, 4)), np.ones((2, 5)))),
        Contract("ValueError if the last axis of b does not have length 4, even where it would broadcast (b of shape (1,))",
                 (_a4, np.array([2.0]))),
        Contract("ValueError if the last axis of b does not have length 4, even where it would broadcast (b of shape (3, 1))",
                 (np.ones((3, 4)), np.ones((3, 1)))),
        Contract("ValueError if the last axis of a does not have length 4, even where it would broadcast (a of shape (3, 1))",
                 (np.ones((3, 1)), np.ones((3, 4)))),
    ],
    "direction_moment": [
        Contract("d = -(D3, D5, D6), m = (D4, -D2, D1) for one line (6,)", (np.arange(1.0, 7.0),)),
        Contract("shape (..., 6) gives two arrays (..., 3)", (_FIX.normal(size=(2, 3, 6)),)),
        Contract("ValueError if the last axis does not have length 6", (np.ones(5),)),
        Contract("ValueError if the last axis does not have length 6 (batch (3, 7))", (np.ones((3, 7)),)),
    ],
    "is_plucker": [
        Contract("True for a line: Klein residual 0.5e-9 |L|^2 is within the default relative tol 1e-9", (_L_in,)),
        Contract("False off the quadric: Klein residual 2e-9 |L|^2 exceeds the default relative tol 1e-9", (_L_out,)),
        Contract("the relative tol 1e-9 does not depend on the scale of L: 1e3 * (residual 0.5e-9 |L|^2) is a line", (1e3 * _L_in,)),
        Contract("the relative tol 1e-9 does not depend on the scale of L: 1e-3 * (residual 2e-9 |L|^2) is not a line", (1e-3 * _L_out,)),
        Contract("relative tol 1e-9: a rounded line scaled by 1e6 is still a line", (1e6 * _L_inexact,)),
        Contract("relative tol 1e-9: a non-line scaled by 1e-6 is still not a line", (1e-6 * (E6[0] + E6[5]),)),
        Contract("an explicit tol is used: residual 2e-9 |L|^2 is a line for tol = 1e-8", (_L_out, 1e-8)),
        Contract("D1 D6 breaks the constraint", (E6[0] + E6[5],)),
        Contract("D2 D5 enters with a minus sign", (E6[1] + E6[4],)),
        Contract("D3 D4 breaks the constraint", (E6[2] + E6[3],)),
        Contract("non-complementary pairs satisfy it", (E6[1] + E6[2],)),
        Contract("False for the zero vector", (np.zeros(6),)),
    ],
    "reciprocal_product": [
        Contract("(e2 | e5) = -1: the (13)(24) term has a minus sign", (E6[1], E6[4])),
        Contract("(e3 | e4) = +1", (E6[3], E6[2])),
        Contract("(e1 | e6) = +1", (E6[0], E6[5])),
        Contract("equals det(a, b, c, d) for a ^ b and c ^ d", (_wedge(_a4, _b4)[0], _wedge(E4[2] + E4[3], E4[0] - E4[1])[0])),
        Contract("a float for two 6-vectors, an array (...) for batches", (_FIX.normal(size=(4, 6)), _FIX.normal(size=(4, 6)))),
    ],
    "are_coplanar": [
        Contract("coplanar when |(L1|L2)| <= tol |L1| |L2| with the default tol 1e-9 (ratio 0.5e-9)", _CP_IN),
        Contract("not coplanar when |(L1|L2)| > tol |L1| |L2| with the default tol 1e-9 (ratio 2e-9)", _CP_OUT),
        Contract("the relative tol 1e-9 does not depend on the scales: 1e3 and 1e-3 times the ratio-0.5e-9 pair", (1e3 * _CP_IN[0], 1e-3 * _CP_IN[1])),
        Contract("the relative tol 1e-9 does not depend on the scales: 1e-3 times the ratio-2e-9 pair", (1e-3 * _CP_OUT[0], 1e-3 * _CP_OUT[1])),
        Contract("an explicit tol is used (ratio 2e-9 with tol 1e-8)", (_CP_OUT[0], _CP_OUT[1], 1e-8)),
        Contract("ValueError if L1 is the zero vector", (np.zeros(6), _CP_IN[1])),
        Contract("ValueError if L2 is the zero vector", (_CP_IN[0], np.zeros(6))),
    ],
    "intersect_line_plane": [
        Contract("the x-axis meets the plane x = 2 at (2, 0, 0)", (_wedge(E4[3], E4[0] + E4[3])[0], np.array([1.0, 0, 0, -2.0]))),
        Contract("a line parallel to the plane gives a point at infinity (last coordinate 0)",
                 (_wedge(E4[3], E4[0] + E4[3])[0], np.array([0.0, 0, 1, -1.0]))),
        Contract("ValueError if the line lies in the plane", (_wedge(E4[3], E4[0] + E4[3])[0], np.array([0.0, 0, 1, 0.0]))),
        Contract("ValueError if an input is zero (line)", (np.zeros(6), np.array([1.0, 0, 0, -2.0]))),
        Contract("ValueError if an input is zero (plane)", (_wedge(E4[3], E4[0] + E4[3])[0], np.zeros(4))),
    ],
    "plane_meet": [
        Contract("z = 0 and y = 0 meet in the x-axis (primal coordinates, not the dual p ^ q)",
                 (np.array([0.0, 0, 1, 0]), np.array([0.0, 1, 0, 0]))),
        Contract("distinct parallel planes give a line at infinity", (np.array([0.0, 0, 1, 0]), np.array([0.0, 0, 1, -1.0]))),
        Contract("ValueError if the planes coincide", (np.array([0.0, 0, 1, -1.0]), np.array([0.0, 0, -2.0, 2.0]))),
        Contract("ValueError if one plane is zero", (np.zeros(4), np.array([0.0, 1, 0, 0]))),
    ],
    "line_distance": [
        Contract("x-axis and a y-parallel line at z = 2 are 2 apart", (_wedge(E4[3], E4[0] + E4[3])[0], _wedge([0.0, 0, 2, 1], [0.0, 1, 2, 1])[0])),
        Contract("any scales and signs", (-7.0 * _wedge(E4[3], E4[0] + E4[3])[0], 0.01 * _wedge([0.0, 0, 2, 1], [0.0, 1, 2, 1])[0])),
        Contract("parallel lines (|u1 x u2| <= tol): the parallel formula", (_wedge(E4[3], E4[0] + E4[3])[0], _wedge([0.0, 3, 0, 1], [5.0, 3, 0, 1])[0])),
        Contract("antiparallel lines: orient the second like the first", (_wedge(E4[3], E4[0] + E4[3])[0], -2.0 * _wedge([0.0, 3, 0, 1], [5.0, 3, 0, 1])[0])),
        Contract("0 for intersecting lines", (_wedge(E4[3], E4[0] + E4[3])[0], _wedge(E4[3], np.ones(4))[0])),
        Contract("ValueError if L2 is at infinity (zero direction)", (_wedge(E4[3], E4[0] + E4[3])[0], E6[3])),
        Contract("ValueError if L1 is at infinity (zero direction)", (E6[0], _wedge(E4[3], E4[0] + E4[3])[0])),
        Contract("ValueError if L1 is at infinity: |d| = 1e-12 |m| <= tol |m| (not exactly zero)",
                 (E6[0] + 1e-12 * E6[2], _wedge(E4[3], E4[0] + E4[3])[0])),
        Contract("ValueError if L2 is at infinity: |d| = 1e-12 |m| <= tol |m| (not exactly zero)",
                 (_wedge(E4[3], E4[0] + E4[3])[0], E6[3] + 1e-12 * E6[5])),
        Contract("ValueError if an input is zero", (np.zeros(6), _wedge(E4[3], E4[0] + E4[3])[0])),
    ],
    "line_projection_matrix": [
        Contract("rows m2 ^ m3, m3 ^ m1, m1 ^ m2 for [I | 0]", (np.hstack([np.eye(3), np.zeros((3, 1))]),)),
        Contract("same scale and signs as (6.3.12) for a camera K [R | t]", (_M_FIX,)),
        Contract("ValueError if M is not 3x4 (3x3)", (np.eye(3),)),
        Contract("ValueError if M is not 3x4 (4x3)", (np.ones((4, 3)),)),
    ],
    "project_line": [
        Contract("one line (6,) gives one image line (3,)", (_M_FIX, _random_lines(_FIX, 1)[0])),
        Contract("a batch (N, 6) gives (N, 3)", (_M_FIX, _random_lines(_FIX, 5))),
        Contract("ValueError if a line passes through the optical centre",
                 (_M_FIX, _wedge(np.linalg.svd(_M_FIX)[2][-1], _h(_FIX.normal(size=3)))[0])),
        Contract("ValueError if any line of a batch passes through the optical centre",
                 (_M_FIX, np.vstack([_random_lines(_FIX, 2), _wedge(np.linalg.svd(_M_FIX)[2][-1], _h(_FIX.normal(size=3)))]))),
    ],
    "line_design_matrix": [
        Contract("one correspondence gives 3 rows, 18 columns: kron(skew(l_i), L_i^T)", (_FIX.normal(size=(1, 6)), _FIX.normal(size=(1, 3)))),
        Contract("rows 3i..3i+2 for line i (n = 4)", (_FIX.normal(size=(4, 6)), _FIX.normal(size=(4, 3)))),
        Contract("ValueError if L and l do not hold the same number of lines", (_FIX.normal(size=(4, 6)), _FIX.normal(size=(3, 3)))),
        Contract("ValueError if L and l do not hold the same number of lines (10 vs 9)", (_FIX.normal(size=(10, 6)), _FIX.normal(size=(9, 3)))),
    ],
    "estimate_line_matrix": [
        Contract("n = 9 lines, the minimum, are accepted", _line_data(_X9, _Y9)),
        Contract("ValueError if n < 9 (n = 8)", _line_data(_X8, _Y8)),
        Contract("any scale and sign per image line", (_line_data(_X9, _Y9)[0], _line_data(_X9, _Y9)[1] * np.array([-3.0, 2, 0.5, -1, 1e-3, 7, -0.2, 1e3, 1])[:, None])),
        Contract("not degenerate when s_17 = 3e-10 s_1, above the stated 1e-10 s_1 (no error)", _STAR_IN),
        Contract("ValueError when s_17 = 3e-11 s_1 < 1e-10 s_1 (numerically degenerate, rank 17 all the same)", _STAR_OUT),
        Contract("the ratio s_17 < 1e-10 s_1 is relative: inputs scaled by 1e-3 and 1e-6 with s_17 = 3e-10 s_1 give no error",
                 (1e-3 * _STAR_IN[0], 1e-6 * _STAR_IN[1])),
        Contract("the ratio s_17 < 1e-10 s_1 is relative: inputs scaled by 1e3 with s_17 = 3e-11 s_1 raise ValueError",
                 (1e3 * _STAR_OUT[0], 1e3 * _STAR_OUT[1])),
        Contract("ValueError for 12 lines through one point (s_17 ~ 0 < 1e-10 s_1)",
                 _line_data(np.tile([0.2, 0.1, 0.3], (12, 1)), np.random.default_rng(5014).uniform(-1, 1, (12, 3)))),
    ],
    "recover_camera": [
        Contract("M with unit norm and det(M[:, :3]) > 0 from M~ of any negative scale", (-250.0 * _M_tilde(_M_FIX),)),
        Contract("centre at the world origin (c4 = 0)", (_M_tilde(_camera(np.random.default_rng(5015), centre=np.zeros(3))),)),
        Contract("ValueError if Mt is zero", (np.zeros((3, 6)),)),
        Contract("ValueError if Mt is not 3x6", (np.ones((3, 4)),)),
        Contract("ValueError when the second-smallest singular value is below 1e-10 times the largest: a rank-2 M",
                 (_M_tilde(_M_RANK2),)),
        Contract("ValueError when the second-smallest singular value is ~1e-11, below 1e-10 times the largest (M~ scaled by 1e6)",
                 (1e6 * _near_rank2(1.1e-11),)),
        Contract("no error when the second-smallest singular value is ~1e-7, above 1e-10 times the largest (M~ scaled by 1e-6)",
                 (1e-6 * _near_rank2(1.1e-7),)),
    ],
}

CHECKS = [
    Check(grade_id="test_exterior_product", function="exterior_product",
          cases=_cases_exterior_product, compare=allclose(rtol=1e-9, atol=1e-12),
          contracts=CONTRACTS["exterior_product"]),
    Check(grade_id="test_direction_moment", function="direction_moment",
          cases=_cases_direction_moment, compare=allclose(rtol=1e-9, atol=1e-12),
          contracts=CONTRACTS["direction_moment"]),
    Check(grade_id="test_is_plucker", function="is_plucker",
          cases=_cases_is_plucker, compare=equal(),
          contracts=CONTRACTS["is_plucker"]),
    Check(grade_id="test_reciprocal_product", function="reciprocal_product",
          cases=_cases_reciprocal_product, compare=allclose(rtol=1e-9, atol=1e-11),
          contracts=CONTRACTS["reciprocal_product"]),
    Check(grade_id="test_are_coplanar", function="are_coplanar",
          cases=_cases_are_coplanar, compare=equal(),
          contracts=CONTRACTS["are_coplanar"]),
    Check(grade_id="test_intersect_line_plane", function="intersect_line_plane",
          cases=_cases_intersect_line_plane, compare=up_to_scale(atol=1e-8),
          contracts=CONTRACTS["intersect_line_plane"]),
    Check(grade_id="test_plane_meet", function="plane_meet",
          cases=_cases_plane_meet, compare=up_to_scale(atol=1e-8),
          contracts=CONTRACTS["plane_meet"]),
    Check(grade_id="test_line_distance", function="line_distance",
          cases=_cases_line_distance, compare=allclose(rtol=1e-7, atol=1e-9),
          contracts=CONTRACTS["line_distance"]),
    Check(grade_id="test_line_projection_matrix", function="line_projection_matrix",
          cases=_cases_line_projection_matrix, compare=allclose(rtol=1e-9, atol=1e-9),
          contracts=CONTRACTS["line_projection_matrix"]),
    Check(grade_id="test_project_line", function="project_line",
          cases=_cases_project_line, compare=custom(_rows_up_to_scale(1e-8)),
          contracts=CONTRACTS["project_line"]),
    Check(grade_id="test_line_design_matrix", function="line_design_matrix",
          cases=_cases_line_design_matrix, compare=allclose(rtol=1e-9, atol=1e-12),
          contracts=CONTRACTS["line_design_matrix"]),
    Check(grade_id="test_estimate_line_matrix", function="estimate_line_matrix",
          cases=_cases_estimate_line_matrix, compare=up_to_scale(atol=1e-7),
          contracts=CONTRACTS["estimate_line_matrix"]),
    Check(grade_id="test_recover_camera", function="recover_camera",
          cases=_cases_recover_camera, compare=allclose(rtol=0, atol=1e-7),
          contracts=CONTRACTS["recover_camera"]),
]


# ------------------------------------------------ derivations (graded symbolically) and quick checks
# A derivation's answer is a sympy object; it crosses the wire as an expression tree and is compared
# with the reference's in the grader's process (autograder.symbolic), as a function of the symbols
# the exercise names. A quick check has one case (no arguments) and one right answer.
_POINTS = ("A_x", "A_y", "A_z", "B_x", "B_y", "B_z")
_PLANES = tuple("p%d" % k for k in range(1, 5)) + tuple("q%d" % k for k in range(1, 5))

CHECKS += [
    Check(grade_id="test_derive_line_point_direction", function="derive_line_point_direction",
          cases=lambda rng: [()], compare=symbolic(symbols=("A_x", "A_y", "A_z", "d_x", "d_y", "d_z"))),
    Check(grade_id="test_derive_origin_distance", function="derive_origin_distance",
          cases=lambda rng: [()], compare=symbolic(symbols=_POINTS)),
    Check(grade_id="test_derive_plane_meet", function="derive_plane_meet",
          cases=lambda rng: [()], compare=symbolic(symbols=_PLANES)),
    Check(grade_id="test_quick_rescale", function="quick_rescale",
          cases=lambda rng: [()], compare=equal()),
    Check(grade_id="test_quick_line_dof", function="quick_line_dof",
          cases=lambda rng: [()], compare=equal()),
    Check(grade_id="test_quick_two_walls", function="quick_two_walls",
          cases=lambda rng: [()], compare=equal()),
]
