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
import math

import numpy as np
from scipy.spatial.transform import Rotation

from autograder.checks import Check, allclose, custom, equal, same_rotation, short

# Library calls that would answer an exercise of this chapter.
NO_ROTATION_LIBRARY = ("scipy.spatial.transform",)
NO_RODRIGUES = ("cv2.Rodrigues", "scipy.spatial.transform", "scipy.linalg.expm", "scipy.linalg.logm")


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
          cases=_cases_se3_exp, compare=allclose(rtol=0, atol=1e-10), forbid=NO_RODRIGUES),
]
