"""Trusted checks of chapter 02 (rotation groups): one per autograded test cell.

The grader calls the reference (the solution cells of 02_rotations.ipynb) and the student's
function on the same cases and compares them here. Every case is plain data. The cases
cover the edge cases of the notebook's hidden tests: angle 0 and tiny angles, angle pi
(about a coordinate axis and about a general axis), gimbal lock (beta = +-pi/2), negative
quaternion scalar parts, reflections and non-orthogonal input.

No scipy rotation (or cv2.Rodrigues) is allowed in the student's answers of this chapter:
each check of a parameterisation exercise forbids the library calls that would answer it
(the static scan covers every answer cell of the notebook).
"""
import dataclasses
import math

import numpy as np
from scipy.spatial.transform import Rotation

from autograder.checks import Check, Contract, allclose, custom, equal, same_rotation, short, symbolic

# Library calls that would answer an exercise of this chapter.
NO_ROTATION_LIBRARY = ("scipy.spatial.transform",)
# mpmath's matrix functions would answer the exponentials too. Not the whole of mpmath or sympy: the
# run-time guard then fires on any of their code, and sympy is the chapter's own derivation tool.
NO_RODRIGUES = ("cv2.Rodrigues", "scipy.spatial.transform", "scipy.linalg.expm", "scipy.linalg.logm",
                "mpmath.expm", "mpmath.logm")


# ----------------------------------------------------------------------------- helpers
def _random_rotations(rng, n):
    """n Haar-uniform rotation matrices (independent of the reference)."""
    return [Rotation.random(random_state=int(rng.integers(2**31))).as_matrix() for _ in range(n)]


def _unit(rng):
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def _rotvec_matrix(r):
    return Rotation.from_rotvec(np.asarray(r, float)).as_matrix()


def _euler_matrix(alpha, beta, gamma):
    """R = Rz(gamma) Ry(beta) Rx(alpha), built by hand (the notes' order)."""
    ca, sa, cb, sb, cg, sg = (math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta),
                              math.cos(gamma), math.sin(gamma))
    Rx = np.array([[1, 0, 0], [0, ca, -sa], [0, sa, ca]])
    Ry = np.array([[cb, 0, sb], [0, 1, 0], [-sb, 0, cb]])
    Rz = np.array([[cg, -sg, 0], [sg, cg, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


def _wrap(a):
    """Angles wrapped to (-pi, pi]."""
    return np.pi - np.mod(np.pi - np.asarray(a, float), 2 * np.pi)


def _as_vector(got, n):
    g = np.asarray(got, dtype=float)
    if g.shape != (n,):
        return None, "expected an array of shape (%d,), got %s" % (n, short(got))
    if not np.all(np.isfinite(g)):
        return None, "got non-finite values %s" % short(g)
    return g, ""


# ------------------------------------------------------------ elementary rotations
def _cases_elementary_rotation(rng):
    cases = [("x", 0.0), ("y", np.pi), ("z", -np.pi / 2), ("x", 7.5)]
    for axis in "xyz":
        cases += [(axis, float(a)) for a in rng.uniform(-np.pi, np.pi, size=3)]
    cases.append(("w", 0.3))  # not an axis: ValueError
    return cases


def _cases_is_rotation(rng):
    R0, R1, R2, R3 = _random_rotations(rng, 4)
    reflection = R1 @ np.diag([1.0, 1.0, -1.0])
    noisy_ok = R2 + 1e-10 * rng.normal(size=(3, 3))
    noisy_bad = R3 + 1e-2 * rng.normal(size=(3, 3))
    loose = R0 + 1e-6 * rng.normal(size=(3, 3))
    nan = R0.copy()
    nan[1, 2] = np.nan
    return [
        (R0,), (np.eye(3),), (reflection,), (-np.eye(3),), (2.0 * R1,), (noisy_ok,), (noisy_bad,),
        (np.eye(3)[[1, 0, 2]],),          # a permutation with det -1
        (np.eye(3)[[1, 2, 0]],),          # a cyclic permutation: a rotation
        (R0[:2],),                        # wrong shape
        (nan,),
        (loose, 1e-3), (noisy_bad, 1e-6),
    ]


# ------------------------------------------------------------------------- Euler
def _cases_euler_to_matrix(rng):
    cases = [(0.0, 0.0, 0.0), (0.3, 0.0, 0.0), (0.0, 0.3, 0.0), (0.0, 0.0, 0.3),
             (0.2, np.pi / 2, -0.7), (1.0, -np.pi / 2, 2.0)]
    for a, b, g in zip(rng.uniform(-np.pi, np.pi, 5), rng.uniform(-np.pi / 2, np.pi / 2, 5),
                       rng.uniform(-np.pi, np.pi, 5)):
        cases.append((float(a), float(b), float(g)))
    return cases


def _cases_matrix_to_euler(rng):
    cases = [(np.eye(3),)]
    for a, b, g in zip(rng.uniform(-np.pi, np.pi, 6), rng.uniform(-1.5, 1.5, 6), rng.uniform(-np.pi, np.pi, 6)):
        cases.append((_euler_matrix(a, b, g),))
    a, g = rng.uniform(-np.pi, np.pi, 2)
    cases += [
        (_euler_matrix(a, np.pi / 2, g),),            # gimbal lock, beta = +pi/2
        (_euler_matrix(g, -np.pi / 2, a),),           # gimbal lock, beta = -pi/2
        (np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]]),),  # Ry(pi/2) exactly
        (_euler_matrix(a, np.pi / 2 - 1e-3, g),),     # close to the lock, still regular
        (_euler_matrix(0.4, 0.2, np.pi),),            # gamma = pi: the wrap of the angle range
        (np.diag([1.0, 1.0, -1.0]),),                 # a reflection: ValueError
    ]
    return cases


def _compare_euler(expected, got, args):
    g, bad = _as_vector(got, 3)
    if g is None:
        return False, bad
    R = np.asarray(args[0], float)
    err = np.max(np.abs(_euler_matrix(*g) - R))
    if err > 1e-8:
        hint = ""
        if np.max(np.abs(_euler_matrix(*g).T - R)) <= 1e-8:
            hint = " (the transpose does: signs of all three angles flipped)"
        return False, ("Rz(gamma) @ Ry(beta) @ Rx(alpha) with your angles %s does not reproduce R "
                       "(max error %.3g)%s; expected angles %s" % (short(g), err, hint, short(expected)))
    if not -np.pi / 2 - 1e-9 <= g[1] <= np.pi / 2 + 1e-9:
        return False, "beta = %.6g is outside [-pi/2, pi/2]" % g[1]
    if np.any(np.abs(g) > np.pi + 1e-9):
        return False, "angles must lie in [-pi, pi], got %s" % short(g)
    d = np.abs(_wrap(g - np.asarray(expected, float)))
    if np.max(d) > 1e-6:
        lock = abs(math.cos(float(expected[1]))) < 1e-6
        why = (" At gimbal lock the chapter's convention is alpha = 0 (all of the rotation about z goes "
               "into gamma)." if lock else "")
        return False, "valid angles but not the chapter's choice: expected %s, got %s.%s" % (
            short(np.asarray(expected)), short(g), why)
    return True, ""


# ------------------------------------------------------------------ hat and vee
def _cases_hat(rng):
    return [(rng.normal(size=3),), (np.zeros(3),), (np.array([1.0, 2.0, 3.0]),), (rng.normal(size=3) * 100,),
            (np.ones(4),)]


def _cases_vee(rng):
    def skew(w):
        return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    cases = [(skew(rng.normal(size=3)),) for _ in range(3)] + [(np.zeros((3, 3)),)]
    M = skew(rng.normal(size=3))
    M[0, 1] += 0.1
    cases.append((M,))                                  # not skew-symmetric: ValueError
    cases.append((np.eye(3),))                          # not skew-symmetric: ValueError
    return cases


# -------------------------------------------------------------------- exp and log
def _cases_so3_exp(rng):
    cases = [(np.zeros(3),), (np.array([1e-9, 0.0, 0.0]),), (np.pi * np.array([0.0, 0.0, 1.0]),),
             (np.pi * _unit(rng),), (5.0 * _unit(rng),), (1e-7 * _unit(rng),)]
    cases += [(float(rng.uniform(0.1, 3.0)) * _unit(rng),) for _ in range(5)]
    return cases


def _cases_so3_log(rng):
    cases = [(R,) for R in _random_rotations(rng, 5)]
    cases += [
        (np.eye(3),),
        (_rotvec_matrix(1e-10 * _unit(rng)),),
        (_rotvec_matrix(1e-6 * _unit(rng)),),
        (np.diag([1.0, -1.0, -1.0]),),                  # pi about x, exactly
        (np.diag([-1.0, -1.0, 1.0]),),                  # pi about z, exactly
        (_rotvec_matrix(np.pi * _unit(rng)),),          # pi about a general axis
        (_rotvec_matrix((np.pi - 1e-7) * _unit(rng)),),
        (_rotvec_matrix(3.0 * _unit(rng)),),
        (np.diag([1.0, 1.0, -1.0]),),                   # a reflection: ValueError
        (2.0 * np.eye(3),),                             # not orthogonal: ValueError
    ]
    return cases


def _compare_so3_log(expected, got, args):
    g, bad = _as_vector(got, 3)
    if g is None:
        return False, bad
    e = np.asarray(expected, float)
    theta = np.linalg.norm(g)
    if theta > np.pi + 1e-9:
        return False, "the angle |r| = %.9g exceeds pi: use the equivalent rotation about -n" % theta
    if np.allclose(g, e, rtol=1e-7, atol=1e-12):
        return True, ""
    if np.linalg.norm(e) > np.pi - 1e-6 and np.allclose(g, -e, rtol=0, atol=1e-6):
        return True, ""  # at angle pi, r and -r are the same rotation
    if np.linalg.norm(e) < 1e-5:
        return False, ("near angle 0 the result must keep its accuracy (arccos of the trace loses it; "
                       "use sin(theta) n from R - R^T): expected %s, got %s" % (_sci(e), _sci(g)))
    hint = ""
    if np.linalg.norm(e) > np.pi - 1e-3:
        hint = " (near angle pi read the axis from the symmetric part R + R^T)"
    elif np.allclose(g, -e, atol=1e-6):
        hint = " (the opposite rotation: R and R^T swapped?)"
    return False, "expected %s, got %s (max error %.3g)%s" % (short(e), short(g), np.max(np.abs(g - e)), hint)


def _sci(v):
    return "[" + ", ".join("%.4e" % x for x in np.ravel(v)) + "]"


# ---------------------------------------------------------------------- quaternions
def _random_quats(rng, n):
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def _cases_quat_multiply(rng):
    qs = _random_quats(rng, 6)
    return [(qs[0], qs[1]), (qs[2], qs[3]), (qs[4], -qs[5]), (3.0 * qs[0], 0.5 * qs[2]),
            (np.array([0.0, 1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0, 0.0])),
            (np.array([1.0, 0.0, 0.0, 0.0]), qs[3]), (rng.normal(size=4), rng.normal(size=4))]


def _cases_quat_to_matrix(rng):
    qs = _random_quats(rng, 5)
    neg = qs[0] * (-1.0 if qs[0][0] > 0 else 1.0)      # negative scalar part
    return [(qs[1],), (qs[2],), (neg,), (-neg,), (4.0 * qs[3],), (np.array([0.0, 1.0, 0.0, 0.0]),),
            (np.array([1.0, 0.0, 0.0, 0.0]),), (0.2 * qs[4],), (np.zeros(4),)]


def _cases_matrix_to_quat(rng):
    cases = [(R,) for R in _random_rotations(rng, 5)]
    cases += [
        (np.eye(3),),
        (np.diag([1.0, -1.0, -1.0]),), (np.diag([-1.0, 1.0, -1.0]),), (np.diag([-1.0, -1.0, 1.0]),),
        (_rotvec_matrix(np.pi * _unit(rng)),),
        (_rotvec_matrix((np.pi - 1e-4) * _unit(rng)),),   # w barely positive
        (_rotvec_matrix(3.0 * _unit(rng)),),               # large angle: trace near -1
        (_rotvec_matrix(1e-9 * _unit(rng)),),
        (np.diag([1.0, 1.0, -1.0]),),                       # a reflection: ValueError
    ]
    return cases


def _compare_matrix_to_quat(expected, got, args):
    g, bad = _as_vector(got, 4)
    if g is None:
        return False, bad
    e = np.asarray(expected, float)
    if abs(np.linalg.norm(g) - 1.0) > 1e-9:
        return False, "the quaternion is not unit (norm %.9g): forgot to normalise? got %s" % (
            np.linalg.norm(g), short(g))
    if g[0] < -1e-12:
        return False, "the canonical sign has w >= 0: got w = %.6g, return -q instead (got %s)" % (g[0], short(g))
    if np.allclose(g, e, rtol=0, atol=1e-9):
        return True, ""
    if abs(e[0]) < 1e-9 and np.allclose(g, -e, rtol=0, atol=1e-9):
        return True, ""  # w = 0 (angle pi): q and -q are both canonical
    hint = ""
    if np.allclose(np.roll(g, 1), e, atol=1e-9) or np.allclose(np.roll(g, 1), -e, atol=1e-9):
        hint = " (looks like scipy's (x, y, z, w) order: the chapter puts w first)"
    elif np.allclose(g * [1, -1, -1, -1], e, atol=1e-9) or np.allclose(g * [1, -1, -1, -1], -e, atol=1e-9):
        hint = " (the conjugate: the inverse rotation, R transposed?)"
    return False, "expected %s, got %s%s" % (short(e), short(g), hint)


def _cases_slerp(rng):
    q = _random_quats(rng, 6)
    t = np.linspace(0.0, 1.0, 7)
    q_far = q[1] * (-1.0 if q[0] @ q[1] > 0 else 1.0)   # negative dot product: needs the flip
    near = q[2] + 1e-9 * rng.normal(size=4)
    near /= np.linalg.norm(near)
    return [
        (q[0], q[1], t), (q[0], q_far, t), (q[2], q[3], rng.uniform(0.0, 1.0, size=5)),
        (q[2], near, t),                         # almost identical: sin(Omega) ~ 0
        (q[4], q[4], t), (q[4], -q[4], t),       # identical and opposite (same rotation)
        (2.0 * q[5], 0.5 * q[3], t),             # not unit: normalise first
        (np.array([1.0, 0, 0, 0]), np.array([0.0, 1.0, 0, 0]), np.array([0.5])),
    ]


# ------------------------------------------------------------------ nearest rotation
def _cases_nearest_rotation(rng):
    Rs = _random_rotations(rng, 4)
    cases = [(Rs[0],), (Rs[1] + 0.05 * rng.normal(size=(3, 3)),), (3.0 * Rs[2],)]
    while len(cases) < 9:
        M = rng.normal(size=(3, 3))
        s = np.linalg.svd(M, compute_uv=False)
        if s[1] - s[2] > 1e-3 and s[2] > 1e-3:   # keep the answer unique
            cases.append((M,))
    refl = Rs[3] @ np.diag([1.2, 1.0, -0.3])     # det < 0: the determinant fix matters
    cases.append((refl,))
    return cases


# ----------------------------------------------------------------------------- SE(3)
def _cases_se3_exp(rng):
    cases = [(rng.normal(size=6),) for _ in range(4)]
    cases += [(np.array([1.0, -2.0, 0.5, 0.0, 0.0, 0.0]),),            # pure translation
              (np.concatenate([rng.normal(size=3), 1e-9 * _unit(rng)]),),
              (np.concatenate([rng.normal(size=3), np.pi * _unit(rng)]),),
              (np.zeros(6),)]
    return cases



# ------------------------------------------------------------------ contract tables
# Fixed cases, drawn in every grading run before the random ones: one per sentence of the
# docstrings that states a contract, and a case on each side of every stated threshold.
def _unit_fixed(v):
    v = np.asarray(v, float)
    return v / np.linalg.norm(v)


_AXIS = _unit_fixed([2.0, -1.0, 2.0])
_R_FIXED = _rotvec_matrix([0.3, -1.2, 0.5])
_R_ROUNDED = np.round(_rotvec_matrix([0.0, 1.0, 0.7]), 6)     # |R^T R - I| = 1.4e-6: between 1e-6 and 1e-5
assert 1e-6 < np.max(np.abs(_R_ROUNDED.T @ _R_ROUNDED - np.eye(3))) < 1e-5
_EXACT_DEV = np.diag([1.0, 1.0, 1.0 + 2.0**-20])             # |R^T R - I| = 2^-19 + 2^-40, exactly


def _quat_fixed(angle, axis):
    axis = _unit_fixed(axis)
    return np.array([math.cos(angle / 2), *(math.sin(angle / 2) * axis)])


def _qmul(p, q):
    pw, pv, qw, qv = p[0], np.asarray(p[1:]), q[0], np.asarray(q[1:])
    return np.array([pw * qw - pv @ qv, *(pw * qv + qw * pv + np.cross(pv, qv))])


_Q0 = _quat_fixed(1.1, [0.3, -0.5, 0.8])
_T_GRID = np.array([0.0, 0.2, 0.5, 0.9, 1.0])

CONTRACTS = {
    "elementary_rotation": [
        Contract("active rotation about 'z', counter-clockwise: Rz(pi/2) e_x = e_y", ("z", np.pi / 2)),
        Contract("active rotation about 'x': Rx(pi/2) e_y = e_z", ("x", np.pi / 2)),
        Contract("active rotation about 'y' (sign pattern of Ry): Ry(pi/2) e_z = e_x", ("y", np.pi / 2)),
        Contract("angle in radians, any value (beyond 2 pi)", ("y", 7.5)),
        Contract("a negative angle turns clockwise", ("x", -0.4)),
        Contract("Raises ValueError if axis is not 'x', 'y' or 'z'", ("w", 0.3)),
        Contract("Raises ValueError for an upper-case axis name (only 'x', 'y', 'z')", ("Z", 0.3)),
    ],
    "is_rotation": [
        Contract("True for a rotation matrix", (_R_FIXED,)),
        Contract("True for a cyclic permutation (a rotation)", (np.eye(3)[[1, 2, 0]],)),
        Contract("False for a reflection (det < 0)", (_R_FIXED @ np.diag([1.0, 1.0, -1.0]),)),
        Contract("False for -I (det = -1)", (-np.eye(3),)),
        Contract("False for a scaled rotation", (2.0 * _R_FIXED,)),
        Contract("False for a wrong shape (3, 2)", (_R_FIXED[:, :2],)),
        Contract("False for a wrong shape (4, 4)", (np.eye(4),)),
        Contract("False for NaN entries", (np.full((3, 3), np.nan),)),
        Contract("False for infinite entries", (np.diag([1.0, np.inf, 1.0]),)),
        Contract("never raises: False for non-numeric input", ("not a matrix",)),
        Contract("accepts a nested list", (_R_FIXED.tolist(),)),
        Contract("default atol 1e-5 accepts a rotation rounded to 6 decimals (|R^T R - I| = 1.4e-6)",
                 (_R_ROUNDED,)),
        Contract("default atol 1e-5: just inside, |R^T R - I| = 9.8e-6", (np.diag([1.0, 1.0, 1.0 + 4.9e-6]),)),
        Contract("default atol 1e-5: just outside, |R^T R - I| = 1.02e-5", (np.diag([1.0, 1.0, 1.0 + 5.1e-6]),)),
        Contract("default atol 1e-5 scaled by 1e-3 (atol=1e-8): just inside", (np.diag([1.0, 1.0, 1.0 + 4.9e-9]), 1e-8)),
        Contract("default atol 1e-5 scaled by 1e-3 (atol=1e-8): just outside", (np.diag([1.0, 1.0, 1.0 + 5.1e-9]), 1e-8)),
        Contract("default atol 1e-5 scaled by 1e3 (atol=1e-2): just inside", (np.diag([1.0, 1.0, 1.0 + 4.9e-3]), 1e-2)),
        Contract("default atol 1e-5 scaled by 1e3 (atol=1e-2): just outside", (np.diag([1.0, 1.0, 1.0 + 5.1e-3]), 1e-2)),
        Contract("the bound is included: max |R^T R - I| <= atol", (_EXACT_DEV, 2.0**-19 + 2.0**-40)),
        Contract("det > 0 is required also within a loose atol", (np.diag([1.0, 1.0, -1.0]), 3.0)),
    ],
    "euler_to_matrix": [
        Contract("R = Rz(gamma) @ Ry(beta) @ Rx(alpha)", (0.1, -0.4, 0.7)),
        Contract("alpha is the roll about x", (0.3, 0.0, 0.0)),
        Contract("beta is the pitch about y", (0.0, 0.3, 0.0)),
        Contract("gamma is the yaw about z", (0.0, 0.0, 0.3)),
        Contract("angles in radians", (np.pi / 2, 0.0, 0.0)),
    ],
    "matrix_to_euler": [
        Contract("(alpha, beta, gamma) with R = Rz(gamma) Ry(beta) Rx(alpha)", (_euler_matrix(0.3, -0.6, 2.5),)),
        Contract("beta in [-pi/2, pi/2]", (_euler_matrix(0.2, 2.0, 0.1),)),
        Contract("alpha and gamma in [-pi, pi] (gamma = pi)", (_euler_matrix(0.4, 0.2, np.pi),)),
        Contract("alpha and gamma in [-pi, pi] (alpha near -pi)", (_euler_matrix(-3.1, 0.5, -2.9),)),
        Contract("gimbal lock at beta = pi/2: alpha = 0, gamma carries the rotation about z",
                 (_euler_matrix(0.3, np.pi / 2, 0.5),)),
        Contract("gimbal lock at beta = -pi/2: alpha = 0", (_euler_matrix(0.3, -np.pi / 2, 0.5),)),
        Contract("gimbal lock, cos(beta) < 1e-9: just inside (cos beta = 5e-10), alpha = 0",
                 (_euler_matrix(0.7, np.pi / 2 - 5e-10, 0.4),)),
        Contract("gimbal lock, cos(beta) < 1e-9: just outside (cos beta = 2e-9), alpha is kept",
                 (_euler_matrix(0.7, np.pi / 2 - 2e-9, 0.4),)),
        Contract("gimbal lock, cos(beta) < 1e-9: just outside at beta near -pi/2",
                 (_euler_matrix(-0.6, -np.pi / 2 + 2e-9, 1.2),)),
        Contract("Raises ValueError if R is not a rotation (a reflection)", (np.diag([1.0, -1.0, 1.0]),)),
        Contract("Raises ValueError if R is not a rotation (scaled)", (2.0 * np.eye(3),)),
    ],
    "hat": [
        Contract("[[0, -w3, w2], [w3, 0, -w1], [-w2, w1, 0]]", (np.array([1.0, 2.0, 3.0]),)),
        Contract("hat(0) is the zero matrix", (np.zeros(3),)),
        Contract("accepts an array_like (list)", ([0.5, -1.5, 2.5],)),
        Contract("Raises ValueError if w does not have shape (3,): length 4", (np.ones(4),)),
        Contract("Raises ValueError if w does not have shape (3,): shape (3, 1)", (np.ones((3, 1)),)),
        Contract("Raises ValueError if w does not have shape (3,): length 2", (np.ones(2),)),
    ],
    "vee": [
        Contract("(W[2, 1], W[0, 2], W[1, 0])", (np.array([[0.0, -2.0, -1.2], [2.0, 0.0, -0.3], [1.2, 0.3, 0.0]]),)),
        Contract("vee of the zero matrix is zero", (np.zeros((3, 3)),)),
        Contract("skew-symmetric to 1e-9: just inside, max |W + W^T| = 8e-10 is accepted",
                 (np.array([[4e-10, -2.0, -1.2], [2.0, 0.0, -0.3], [1.2, 0.3, 0.0]]),)),
        Contract("skew-symmetric to 1e-9: just outside, max |W + W^T| = 1.2e-9 raises ValueError",
                 (np.array([[6e-10, -2.0, -1.2], [2.0, 0.0, -0.3], [1.2, 0.3, 0.0]]),)),
        Contract("skew-symmetric to 1e-9 (absolute): entries scaled by 1e3, 1.2e-9 still raises",
                 (np.array([[6e-10, -2e3, -1.2e3], [2e3, 0.0, -0.3e3], [1.2e3, 0.3e3, 0.0]]),)),
        Contract("skew-symmetric to 1e-9 (absolute): entries scaled by 1e-3, 8e-10 is accepted",
                 (np.array([[4e-10, -2e-3, -1.2e-3], [2e-3, 0.0, -0.3e-3], [1.2e-3, 0.3e-3, 0.0]]),)),
        Contract("Raises ValueError if W is not skew-symmetric (identity)", (np.eye(3),)),
        Contract("Raises ValueError if W is not (3, 3)", (np.zeros((2, 2)),)),
    ],
    "so3_exp": [
        Contract("R = exp(hat(rvec)): a quarter turn about +z is Rz(pi/2) (active)", (np.array([0.0, 0.0, np.pi / 2]),)),
        Contract("the identity for rvec = 0", (np.zeros(3),)),
        Contract("equal to cv2.Rodrigues to 1e-12 at angle 1e-12", (1e-12 * _AXIS,)),
        Contract("equal to cv2.Rodrigues to 1e-12 at angle 1e-8", (1e-8 * _AXIS,)),
        Contract("Taylor coefficients below theta = 1e-6: just inside (0.999e-6)", (0.999e-6 * _AXIS,)),
        Contract("Taylor coefficients below theta = 1e-6: just outside (1.001e-6)", (1.001e-6 * _AXIS,)),
        Contract("equal to cv2.Rodrigues to 1e-12 at angle 1e-4", (1e-4 * _AXIS,)),
        Contract("equal to cv2.Rodrigues to 1e-12 at angle 0.05 (a switch far above 1e-6 would fail)", (0.05 * _AXIS,)),
        Contract("equal to cv2.Rodrigues to 1e-12 at angle pi", (np.pi * _AXIS,)),
        Contract("any angle, also theta > pi", (5.0 * _AXIS,)),
        Contract("any angle, also theta > 2 pi", ((2 * np.pi + 0.3) * _AXIS,)),
        Contract("rvec has exactly 3 elements: OpenCV's (3, 1) is accepted", (0.8 * _AXIS.reshape(3, 1),)),
        Contract("Raises ValueError if rvec does not have exactly 3 elements (4)", (np.zeros(4),)),
        Contract("Raises ValueError if rvec does not have exactly 3 elements (2)", (np.zeros(2),)),
    ],
    "so3_log": [
        Contract("theta * n with exp(hat(rvec)) = R", (_rotvec_matrix([0.2, -0.5, 0.4]),)),
        Contract("zero for the identity", (np.eye(3),)),
        Contract("accurate at tiny angles (1e-10)", (_rotvec_matrix(1e-10 * _AXIS),)),
        Contract("accurate just below the small-angle switch 1e-6", (_rotvec_matrix(0.999e-6 * _AXIS),)),
        Contract("accurate just above the small-angle switch 1e-6", (_rotvec_matrix(1.001e-6 * _AXIS),)),
        Contract("moderate angle just below pi/2 (antisymmetric part)", (_rotvec_matrix((np.pi / 2 - 1e-3) * _AXIS),)),
        Contract("angle just above pi/2 (symmetric part)", (_rotvec_matrix((np.pi / 2 + 1e-3) * _AXIS),)),
        Contract("theta in [0, pi]: a rotation by 3.0 rad", (_rotvec_matrix(3.0 * _AXIS),)),
        Contract("theta in [0, pi]: rvec of angle 4 rad comes back as 2 pi - 4 about -n", (_rotvec_matrix(4.0 * _AXIS),)),
        Contract("at theta = pi either sign of n: half turn about x", (np.diag([1.0, -1.0, -1.0]),)),
        Contract("at theta = pi either sign of n: half turn about y", (np.diag([-1.0, 1.0, -1.0]),)),
        Contract("at theta = pi either sign of n: half turn about z", (np.diag([-1.0, -1.0, 1.0]),)),
        Contract("at theta = pi either sign of n: general axis, R = 2 n n^T - I exactly symmetric (sin(theta) n = 0)",
                 (2.0 * np.outer(_AXIS, _AXIS) - np.eye(3),)),
        Contract("at theta = pi either sign of n: general axis from Rodrigues' formula", (_rotvec_matrix(np.pi * _AXIS),)),
        Contract("just below pi the sign of n is determined", (_rotvec_matrix((np.pi - 1e-7) * _AXIS),)),
        Contract("Raises ValueError if R is not a rotation (a reflection)", (np.diag([1.0, 1.0, -1.0]),)),
        Contract("Raises ValueError if R is not a rotation (not orthogonal)", (2.0 * np.eye(3),)),
    ],
    "quat_multiply": [
        Contract("Hamilton: i j = k", (np.array([0.0, 1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0, 0.0]))),
        Contract("Hamilton: j i = -k (not commutative)", (np.array([0.0, 0.0, 1.0, 0.0]), np.array([0.0, 1.0, 0.0, 0.0]))),
        Contract("Hamilton: i i = -1", (np.array([0.0, 1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0, 0.0]))),
        Contract("(p_w q_w - p.q, p_w q + q_w p + p x q), w first",
                 (np.array([0.5, 0.5, -0.5, 0.5]), np.array([0.2, 0.4, 0.4, 0.8]))),
        Contract("any quaternions, no normalisation", (np.array([2.0, -1.0, 0.5, 3.0]), np.array([-0.3, 1.5, 2.0, -1.0]))),
    ],
    "quat_to_matrix": [
        Contract("(0, R v) = q (0, v) q*: a quarter turn about +z",
                 (np.array([math.cos(np.pi / 4), 0.0, 0.0, math.sin(np.pi / 4)]),)),
        Contract("w first (w, x, y, z)", (_Q0,)),
        Contract("q and -q give the same matrix", (-_Q0,)),
        Contract("normalised first: 4 q", (4.0 * _Q0,)),
        Contract("normalised first: 1e-3 q", (1e-3 * _Q0,)),
        Contract("norm below 1e-12: just outside (norm 2e-12) is normalised and accepted", (2e-12 * _Q0,)),
        Contract("norm below 1e-12: just inside (norm 5e-13) raises ValueError", (5e-13 * _Q0,)),
        Contract("Raises ValueError for the zero quaternion (norm below 1e-12)", (np.zeros(4),)),
        Contract("Raises ValueError if q does not have shape (4,): length 3", (np.ones(3),)),
        Contract("Raises ValueError if q does not have shape (4,): length 5", (np.ones(5),)),
    ],
    "matrix_to_quat": [
        Contract("unit quaternion (w, x, y, z) of Rz(pi/2)", (_euler_matrix(0.0, 0.0, np.pi / 2),)),
        Contract("canonical sign w >= 0 (a large rotation)", (_euler_matrix(0.3, -1.0, 2.9),)),
        Contract("Shepperd, largest term 1 + tr R (small angle)", (_rotvec_matrix(1e-9 * _AXIS),)),
        Contract("Shepperd, largest term on r11 (2.8 rad about a mostly-x axis)", (_rotvec_matrix(2.8 * _unit_fixed([1.0, 0.3, -0.2])),)),
        Contract("Shepperd, largest term on r22 (2.8 rad about a mostly-y axis)", (_rotvec_matrix(2.8 * _unit_fixed([0.2, -1.0, 0.3])),)),
        Contract("Shepperd, largest term on r33 (2.8 rad about a mostly-z axis)", (_rotvec_matrix(2.8 * _unit_fixed([-0.3, 0.2, 1.0])),)),
        Contract("at w = 0 (angle pi) either sign: half turn about x", (np.diag([1.0, -1.0, -1.0]),)),
        Contract("at w = 0 (angle pi) either sign: half turn about y", (np.diag([-1.0, 1.0, -1.0]),)),
        Contract("at w = 0 (angle pi) either sign: half turn about z", (np.diag([-1.0, -1.0, 1.0]),)),
        Contract("w >= 0 just below angle pi (w barely positive)", (_rotvec_matrix((np.pi - 1e-4) * _AXIS),)),
        Contract("Raises ValueError if R is not a rotation (a reflection)", (np.diag([1.0, 1.0, -1.0]),)),
        Contract("Raises ValueError if R is not a rotation (-I)", (-np.eye(3),)),
        Contract("Raises ValueError if R is not a rotation (not orthogonal, det > 0)", (2.0 * np.eye(3),)),
    ],
    "slerp": [
        Contract("shape (n, 4); t = 0 gives q0, t = 1 gives q1; constant angular speed",
                 (_Q0, _qmul(_Q0, _quat_fixed(1.2, [0.0, 1.0, 0.0])), _T_GRID)),
        Contract("q1 is replaced by -q1 when q0 . q1 < 0 (the short way)",
                 (_Q0, -_qmul(_Q0, _quat_fixed(1.2, [0.0, 1.0, 0.0])), _T_GRID)),
        Contract("non-zero quaternions, normalised first", (3.0 * _Q0, 0.5 * _qmul(_Q0, _quat_fixed(2.0, [1.0, 1.0, 0.0])), _T_GRID)),
        Contract("a large angle between q0 and q1 (Omega near pi/2)", (_Q0, _qmul(_Q0, _quat_fixed(3.0, [0.2, 0.3, -1.0])), _T_GRID)),
        Contract("the linear blend when q0 . q1 > 1 - 1e-12: just inside (Omega = 1e-6)",
                 (_Q0, _qmul(_Q0, _quat_fixed(2e-6, [1.0, -2.0, 0.5])), _T_GRID)),
        Contract("the linear blend when q0 . q1 > 1 - 1e-12: just outside (Omega = 2e-6), the slerp formula",
                 (_Q0, _qmul(_Q0, _quat_fixed(4e-6, [1.0, -2.0, 0.5])), _T_GRID)),
        Contract("q0 = q1 (sin Omega = 0)", (_Q0, _Q0.copy(), _T_GRID)),
        Contract("q1 = -q0: the same rotation, no motion", (_Q0, -_Q0, _T_GRID)),
        Contract("t of length 1", (np.array([1.0, 0.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0, 0.0]), np.array([0.5]))),
    ],
    "nearest_rotation": [
        Contract("a rotation is its own nearest rotation", (_R_FIXED,)),
        Contract("a scaled rotation gives the rotation", (2.5 * _R_FIXED,)),
        Contract("U diag(1, 1, det(U V^T)) V^T: det(M) < 0 still gives a rotation",
                 (_R_FIXED @ np.diag([1.1, 0.9, -0.2]),)),
        Contract("U diag(1, 1, det(U V^T)) V^T: a general matrix", (np.array([[1.0, 0.4, -0.3], [0.2, 0.8, 0.5], [-0.6, 0.1, 1.3]]),)),
        Contract("not transposed (V^T as numpy returns it)", (_R_FIXED @ np.diag([1.1, 0.9, 0.7]),)),
        Contract("a rotation also for a singular M of rank 2 (det(M) = 0, det(U V^T) = +-1)",
                 (_R_FIXED @ np.diag([1.2, 0.7, 0.0]),)),
        Contract("Raises ValueError if M is not (3, 3): (2, 3)", (np.ones((2, 3)),)),
        Contract("Raises ValueError if M is not (3, 3): (4, 4)", (np.eye(4),)),
        Contract("Raises ValueError if M has a non-finite entry", (np.diag([1.0, np.nan, 1.0]),)),
    ],
    "se3_exp": [
        Contract("omega = 0 is a pure translation by rho", (np.array([1.0, 2.0, 3.0, 0.0, 0.0, 0.0]),)),
        Contract("translation V rho, rotation so3_exp(omega): a quarter screw about z",
                 (np.array([1.0, 0.0, 0.0, 0.0, 0.0, np.pi / 2]),)),
        Contract("xi = (rho, omega), translational part first", (np.array([0.5, -1.0, 2.0, 0.3, 0.2, -0.1]),)),
        Contract("Taylor coefficients below theta = 1e-6: just inside (0.999e-6)",
                 (np.r_[1.0, -2.0, 0.5, 0.999e-6 * _AXIS],)),
        Contract("Taylor coefficients below theta = 1e-6: just outside (1.001e-6)",
                 (np.r_[1.0, -2.0, 0.5, 1.001e-6 * _AXIS],)),
        Contract("within 1e-13 (1 + |rho|) of the exact matrix just above the switch (theta = 1.1e-6)",
                 (np.r_[1.0, -2.0, 0.5, 1.1e-6 * _AXIS],)),
        Contract("within 1e-13 (1 + |rho|) of the exact matrix at theta = 3e-6", (np.r_[-3.0, 1.0, 2.0, 3e-6 * _AXIS],)),
        Contract("within 1e-13 (1 + |rho|) of the exact matrix at theta = 1e-5", (np.r_[2.0, 2.0, -1.0, 1e-5 * _AXIS],)),
        Contract("within 1e-13 (1 + |rho|) of the exact matrix at theta = 1e-3", (np.r_[2.0, -1.0, 1.0, 1e-3 * _AXIS],)),
        Contract("any angle: theta = pi", (np.r_[1.0, 1.0, 1.0, np.pi * _AXIS],)),
        Contract("any angle: theta = 5", (np.r_[0.3, -0.7, 1.1, 5.0 * _AXIS],)),
        Contract("Raises ValueError if xi does not have exactly 6 elements (5)", (np.zeros(5),)),
        Contract("Raises ValueError if xi does not have exactly 6 elements (7)", (np.zeros(7),)),
    ],
}

# Every branch of the references is reached by the cases above (tests/test_check_coverage.py).
UNREACHED_BRANCHES = {}

CHECKS = [
    Check(grade_id="test_elementary_rotation", function="elementary_rotation",
          cases=_cases_elementary_rotation, compare=allclose(rtol=0, atol=1e-12),
          forbid=NO_ROTATION_LIBRARY),
    Check(grade_id="test_is_rotation", function="is_rotation",
          cases=_cases_is_rotation, compare=equal()),
    Check(grade_id="test_euler_to_matrix", function="euler_to_matrix",
          cases=_cases_euler_to_matrix, compare=allclose(rtol=0, atol=1e-12),
          forbid=NO_ROTATION_LIBRARY),
    Check(grade_id="test_matrix_to_euler", function="matrix_to_euler",
          cases=_cases_matrix_to_euler, compare=custom(_compare_euler),
          forbid=NO_ROTATION_LIBRARY),
    Check(grade_id="test_hat", function="hat", cases=_cases_hat, compare=allclose(rtol=0, atol=1e-12)),
    Check(grade_id="test_vee", function="vee", cases=_cases_vee, compare=allclose(rtol=0, atol=1e-12)),
    Check(grade_id="test_so3_exp", function="so3_exp",
          cases=_cases_so3_exp, compare=allclose(rtol=0, atol=1e-12), forbid=NO_RODRIGUES),
    Check(grade_id="test_so3_log", function="so3_log",
          cases=_cases_so3_log, compare=custom(_compare_so3_log), forbid=NO_RODRIGUES),
    Check(grade_id="test_quat_multiply", function="quat_multiply",
          cases=_cases_quat_multiply, compare=allclose(rtol=0, atol=1e-12), forbid=NO_ROTATION_LIBRARY),
    Check(grade_id="test_quat_to_matrix", function="quat_to_matrix",
          cases=_cases_quat_to_matrix, compare=allclose(rtol=0, atol=1e-12), forbid=NO_ROTATION_LIBRARY),
    Check(grade_id="test_matrix_to_quat", function="matrix_to_quat",
          cases=_cases_matrix_to_quat, compare=custom(_compare_matrix_to_quat), forbid=NO_ROTATION_LIBRARY),
    Check(grade_id="test_slerp", function="slerp",
          cases=_cases_slerp, compare=same_rotation(atol=1e-9), forbid=NO_ROTATION_LIBRARY),
    Check(grade_id="test_nearest_rotation", function="nearest_rotation",
          cases=_cases_nearest_rotation, compare=allclose(rtol=0, atol=1e-9)),
    Check(grade_id="test_se3_exp", function="se3_exp",
          cases=_cases_se3_exp, compare=allclose(rtol=1e-13, atol=1e-13), forbid=NO_RODRIGUES),
]

CHECKS = [dataclasses.replace(c, contracts=CONTRACTS[c.function]) for c in CHECKS]


# ----------------------------------------------------------------- derivations and quick checks
def _no_arguments(rng):
    """Derivations and quick checks take no input: one call, the same in every run."""
    return [()]


# A derivation's answer is a sympy object, judged symbolically (autograder.symbolic) in the one
# symbol each exercise names; a quick check's answer is a predicted letter, compared exactly.
CHECKS += [
    Check("test_derive_gimbal_lock_matrix", "derive_gimbal_lock_matrix", _no_arguments, symbolic(("phi",))),
    Check("test_derive_rotation_derivative", "derive_rotation_derivative", _no_arguments, symbolic(("theta",))),
]
CHECKS += [Check("test_%s" % name, name, _no_arguments, equal())
           for name in ("quick_gimbal_pair", "quick_rvec_degrees", "quick_scipy_quaternion")]
