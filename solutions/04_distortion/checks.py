"""Trusted checks of chapter 04 (radial and tangential lens distortion).

One check per autograded test cell. The grader calls the reference (the solution notebook) and
the student's function on the same seeded cases. Inputs are built here with plain numpy only
(no answers): seeded cameras, poses, point sets and distortion coefficients, including strong
distortion where OpenCV's fixed point diverges (``undistort_newton`` must still converge) and
points beyond a barrel lens's fold (it must return NaN and ``ok = False`` there). Where the
reference raises ``ValueError`` (bad coefficient count, point behind the camera, fewer than 8 or
coplanar points, inseparable k1/k2, empty image) the student's function must raise it too.
"""
import numpy as np

from autograder.checks import Check, Contract, allclose, custom, equal, short, symbolic, up_to_sign

FORBID_CV = ("cv2.projectPoints", "cv2.undistortPoints", "cv2.initUndistortRectifyMap",
             "cv2.undistort", "cv2.undistortImagePoints", "cv2.calibrateCamera")


# ----------------------------------------------------------------- plain helpers (no answers)
def _rotation(rng):
    Q, R = np.linalg.qr(rng.normal(size=(3, 3)))
    Q = Q * np.sign(np.diag(R))
    return Q if np.linalg.det(Q) > 0 else -Q


def _look_at(eye, target):
    """World-to-camera R, t of a camera at eye looking at target.

    Image "up" is world +z, or world -y when the camera looks (nearly) along the z axis.
    """
    eye, target = np.asarray(eye, float), np.asarray(target, float)
    f = target - eye
    f /= np.linalg.norm(f)
    right = np.cross(f, [0.0, 0.0, 1.0])
    if np.linalg.norm(right) < 0.3:
        right = np.cross(f, [0.0, -1.0, 0.0])
    right /= np.linalg.norm(right)
    down = np.cross(f, right)
    R = np.stack([right, down, f])
    return R, -R @ eye


def _K(rng, skew=True):
    return np.array([[rng.uniform(600, 950), rng.normal(0, 1.5) if skew else 0.0, rng.uniform(280, 360)],
                     [0.0, rng.uniform(600, 950), rng.uniform(200, 280)],
                     [0.0, 0.0, 1.0]])


def _dist(rng, scale=(0.25, 0.08, 0.004, 0.004, 0.02)):
    return rng.normal(scale=scale)


def _project(X, R, t, K, k1=0.0, k2=0.0):
    """Radial-only projection used to build Tsai / Zhang inputs (independent of the answers)."""
    Xc = X @ R.T + t
    x, y = Xc[:, 0] / Xc[:, 2], Xc[:, 1] / Xc[:, 2]
    L = 1 + (x * x + y * y) * (k1 + k2 * (x * x + y * y))
    return np.column_stack([K[0, 0] * x * L + K[0, 1] * y * L + K[0, 2], K[1, 1] * y * L + K[1, 2]])


def _tsai_scene(rng, n):
    X = rng.uniform(-1, 1, size=(n, 3))
    eye = rng.normal(size=3)
    eye = 5.5 * eye / np.linalg.norm(eye)
    R, t = _look_at(eye, rng.normal(scale=0.3, size=3))
    return X, R, t


# ----------------------------------------------------------------------------- cases
def _cases_distort(rng):
    cases = []
    for n in (1, 6, 40):
        xy = rng.uniform(-0.9, 0.9, size=(n, 2))
        d = _dist(rng)
        cases += [(xy, d), (xy, d[:4].tolist())]
    cases.append((np.zeros((3, 2)), [0.4, 0.2, 0.05, -0.05, 0.3]))
    cases.append((rng.uniform(-1, 1, (4, 2)), [0.0, 0.0, 0.02, 0.0]))          # p1 alone
    cases.append((rng.uniform(-1, 1, (4, 2)), [0.0, 0.0, 0.0, 0.02]))          # p2 alone
    cases.append((rng.uniform(-1, 1, (3, 2)), [0.1, 0.2, 0.3]))                # ValueError
    return cases


def _cases_jacobian(rng):
    cases = []
    for n in (1, 8, 30):
        xy = rng.uniform(-1.0, 1.0, size=(n, 2))
        d = _dist(rng, (0.3, 0.1, 0.02, 0.02, 0.05))
        cases += [(xy, d), (xy, d[:4])]
    cases.append((rng.uniform(-1, 1, (5, 2)), [0.0, 0.0, 0.03, -0.02]))
    cases.append((rng.uniform(-1, 1, (2, 2)), [0.1] * 6))                      # ValueError
    return cases


def _cases_fixed_point(rng):
    cases = []
    for n, its in ((1, 5), (15, 0), (20, 1), (30, 5), (25, 12)):
        d = _dist(rng)
        xyd = rng.uniform(-0.6, 0.6, size=(n, 2))
        cases.append((xyd, d, its))
    cases.append((rng.uniform(-0.5, 0.5, (10, 2)), _dist(rng)[:4]))           # default iterations
    # OpenCV's guard L < 0: points go back to x_d (two iterations keep the values tame)
    cases.append((np.array([[0.9, 0.3], [0.2, 0.1], [-0.8, 0.7]]), [-1.0, 0.0, 0.0, 0.0], 2))
    cases.append((np.array([[1.6, 0.9]]), [0.9, 0.0, 0.0, 0.0], 3))            # not converged: reproduce it
    cases.append((rng.uniform(-0.5, 0.5, (4, 2)), _dist(rng), -1))            # ValueError
    cases.append((rng.uniform(-0.5, 0.5, (4, 2)), _dist(rng), 2.5))           # ValueError
    return cases


def _distort_plain(xy, d):
    k1, k2, p1, p2, k3 = (list(d) + [0.0])[:5]
    x, y = xy[:, 0], xy[:, 1]
    r2 = x * x + y * y
    L = 1 + k1 * r2 + k2 * r2 ** 2 + k3 * r2 ** 3
    return np.column_stack([x * L + 2 * p1 * x * y + p2 * (r2 + 2 * x * x),
                            y * L + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y])


def _cases_newton(rng):
    cases = []
    for d, lim, n in (([-0.3, 0.1, 0.003, -0.002, 0.01], 0.6, 30),    # moderate
                      ([0.8, 0.0, 0.0, 0.0], 1.2, 30),                 # strong pincushion: fixed point diverges
                      ([1.5, 0.0, 0.0, 0.0], 1.0, 20),
                      ([0.6, 0.2, 0.01, -0.01, 0.0], 1.1, 30),         # strong, with decentring
                      ([-0.25, 0.05, 0.002, 0.001, 0.0], 0.8, 30)):
        xy = rng.uniform(-lim, lim, size=(n, 2))
        cases.append((_distort_plain(xy, d), d))
    # barrel k1 < 0: distorted radii above 2/3 r* have no preimage (kept 5 % away from the limit)
    for k1 in (-0.3, -0.45):
        rd_max = (2.0 / 3.0) / np.sqrt(-3.0 * k1)
        rad = np.concatenate([rng.uniform(0.0, 0.95, 12), rng.uniform(1.05, 1.6, 12)]) * rd_max
        ang = rng.uniform(0, 2 * np.pi, 24)
        cases.append((np.column_stack([rad * np.cos(ang), rad * np.sin(ang)]), [k1, 0.0, 0.0, 0.0, 0.0]))
    cases.append((np.zeros((2, 2)), [0.3, 0.1, 0.0, 0.0]))                   # already converged at start
    return cases


def _cases_project(rng):
    cases = []
    for n in (1, 10, 50):
        R = _rotation(rng)
        t = np.array([rng.normal(0, 0.3), rng.normal(0, 0.3), rng.uniform(5, 9)])
        cases.append((rng.uniform(-1.5, 1.5, size=(n, 3)), R, t, _K(rng), _dist(rng)))
    cases.append((rng.uniform(-1, 1, (5, 3)), np.eye(3), np.array([0.0, 0.0, 6.0]), _K(rng), _dist(rng)[:4]))
    cases.append((np.array([[0.0, 0.0, 1.0], [0.0, 0.0, -9.0]]), np.eye(3), np.array([0.0, 0.0, 2.0]),
                  _K(rng), _dist(rng)))                                          # ValueError: behind
    return cases


def _cases_rac_matrix(rng):
    cases = []
    for n in (1, 8, 30):
        cases.append((rng.normal(size=(n, 3)), rng.uniform(0, 640, (n, 2)), rng.uniform(200, 400, 2)))
    cases.append((rng.normal(size=(5, 3)), rng.uniform(0, 640, (4, 2)), [320.0, 240.0]))  # ValueError
    return cases


def _cases_solve_rac(rng):
    cases = []
    for n in (8, 15, 60):
        X, R, t = _tsai_scene(rng, n)
        K = _K(rng)
        cases.append((X, _project(X, R, t, K, rng.normal(0, 0.2), rng.normal(0, 0.05)), K[:2, 2]))
    X, R, t = _tsai_scene(rng, 20)
    X[:, 2] = 0.0
    K = _K(rng)
    cases.append((X, _project(X, R, t, K), K[:2, 2]))                           # coplanar: ValueError
    X, R, t = _tsai_scene(rng, 7)
    cases.append((X, _project(X, R, t, K), K[:2, 2]))                           # 7 points: ValueError
    return cases


def _cases_tsai(rng):
    cases = []
    for n in (8, 25, 60):
        X, R, t = _tsai_scene(rng, n)
        K = _K(rng)
        cases.append((X, _project(X, R, t, K), K[:2, 2]))
    X, R, t = _tsai_scene(rng, 40)
    K = _K(rng)
    cases.append((X, _project(X, R, t, K, -0.2, 0.05), K[:2, 2]))               # distorted: biased but defined
    X, R, t = _tsai_scene(rng, 20)
    X[:, 1] = 0.3
    cases.append((X, _project(X, R, t, K), K[:2, 2]))                           # coplanar: ValueError
    return cases


def _cases_zhang_k(rng):
    grid = np.array([[0.5 * i - 2.25, 0.5 * j - 1.75, 0.0] for j in range(8) for i in range(10)])
    cases = []
    for V in (1, 2, 4):
        K = _K(rng)
        poses = [_look_at(rng.normal(size=3) + [0.0, 0.0, -6.0], rng.normal(scale=0.2, size=3)) for _ in range(V)]
        Rs = np.array([p[0] for p in poses])
        ts = np.array([p[1] for p in poses])
        k1, k2 = rng.normal(scale=[0.2, 0.1])
        obs = np.array([_project(grid, R, t, K, k1, k2) for R, t in poses])
        if V == 2:
            obs = obs + rng.normal(scale=0.3, size=obs.shape)
        cases.append((grid, obs, K, Rs, ts))
    ring = np.column_stack([np.cos(np.linspace(0, 6, 12)), np.sin(np.linspace(0, 6, 12)), np.zeros(12)])
    K = _K(rng)
    R1, t1 = np.eye(3)[None], np.array([[0.0, 0.0, 5.0]])
    cases.append((ring, _project(ring, R1[0], t1[0], K, 0.1)[None], K, R1, t1))   # one radius: ValueError
    cases.append((grid, np.zeros((2, 80, 2)), K, np.array([np.eye(3)] * 3), np.zeros((3, 3)) + [0, 0, 5.0]))  # ValueError
    return cases


def _cases_map(rng):
    cases = []
    for w, h in ((64, 48), (101, 37), (20, 20)):
        K = np.array([[rng.uniform(80, 120), rng.normal(0, 1), w / 2 + rng.normal()],
                      [0.0, rng.uniform(80, 120), h / 2 + rng.normal()], [0.0, 0.0, 1.0]])
        K_new = np.array([[rng.uniform(70, 110), 0.0, w / 2], [0.0, rng.uniform(70, 110), h / 2], [0.0, 0.0, 1.0]])
        d = _dist(rng, (0.2, 0.05, 0.003, 0.003, 0.01))
        cases += [(K, d, (w, h)), (K, d, (w, h), K_new)]
    cases.append((np.eye(3), [0.1, 0, 0, 0], (0, 10)))                         # ValueError
    return cases


def _tsai_compare(expected, got, args):
    """R, t_x, t_y and the ratios alpha/beta, gamma/beta are exact even with radial distortion;
    beta and t_z are exact on distortion-free data and, on distorted data, within 5 % of the
    reference (the second step is a least-squares fit that ignores distortion)."""
    if not isinstance(got, (tuple, list)) or len(got) != 3:
        return False, "expected the tuple (K, R, t), got %s" % short(got)
    Ke, Re, te = (np.asarray(v, float) for v in expected)
    try:
        Kg, Rg, tg = (np.asarray(v, float) for v in got)
    except (TypeError, ValueError):
        return False, "K, R, t must be numeric arrays, got %s" % short(got)
    if Kg.shape != (3, 3) or Rg.shape != (3, 3) or tg.shape != (3,):
        return False, "expected shapes (3, 3), (3, 3), (3,), got %s, %s, %s" % (Kg.shape, Rg.shape, tg.shape)
    if not np.all(np.isfinite(Kg)) or not np.all(np.isfinite(Rg)) or not np.all(np.isfinite(tg)):
        return False, "non-finite values in (K, R, t)"
    if not np.allclose(Rg, Re, atol=1e-7):
        return False, "wrong rotation: expected %s, got %s" % (short(Re), short(Rg))
    if not np.allclose(tg[:2], te[:2], rtol=1e-6, atol=1e-7):
        return False, "wrong t_x, t_y: expected %s, got %s" % (short(te[:2]), short(tg[:2]))
    ratios = lambda K: np.array([K[0, 0] / K[1, 1], K[0, 1] / K[1, 1], K[0, 2], K[1, 2], K[1, 0], K[2, 0], K[2, 1], K[2, 2]])
    if not np.allclose(ratios(Kg), ratios(Ke), rtol=1e-7, atol=1e-9):
        return False, "wrong aspect/skew ratios or layout of K: expected %s, got %s" % (short(Ke), short(Kg))
    X, uv = np.asarray(args[0], float), np.asarray(args[1], float)
    Xc = X @ Re.T + te
    pinhole = (Xc[:, :2] / Xc[:, 2:3]) @ Ke[:2, :2].T + Ke[:2, 2]
    exact = np.abs(pinhole - uv).max() < 1e-6
    rtol = 1e-7 if exact else 5e-2
    if not (np.isclose(Kg[1, 1], Ke[1, 1], rtol=rtol) and np.isclose(tg[2], te[2], rtol=rtol)):
        return False, "wrong beta or t_z (second step): expected beta %.6g, t_z %.6g, got %.6g, %.6g" % (
            Ke[1, 1], te[2], Kg[1, 1], tg[2])
    return True, ""


def _zhang_system(args):
    X, obs, K, Rs, ts = (np.asarray(a, float) for a in args)
    X = X.reshape(-1, 3)
    rows, rhs = [], []
    for o, R, t in zip(obs.reshape(-1, len(X), 2), Rs.reshape(-1, 3, 3), ts.reshape(-1, 3)):
        Xc = X @ R.T + t
        xy = Xc[:, :2] / Xc[:, 2:3]
        off = xy @ K[:2, :2].T
        rr = np.sum(xy * xy, axis=1)
        for j in range(2):
            rows.append(np.column_stack([off[:, j] * rr, off[:, j] * rr * rr]))
            rhs.append(o[:, j] - off[:, j] - K[j, 2])
    return np.vstack(rows), np.concatenate(rhs)


def _zhang_compare(expected, got, args):
    """Equal to the reference's (k1, k2); or, where D is nearly rank-deficient (just inside the 1e-10 threshold, the
    answer is then fixed only to round-off divided by s_2/s_1), a least-squares solution as good as the reference's."""
    ok, msg = allclose(rtol=1e-7, atol=1e-8)(expected, got, args)
    if ok:
        return True, ""
    g = np.asarray(got, float)
    if g.shape != (2,) or not np.all(np.isfinite(g)):
        return False, msg
    D, d = _zhang_system(args)
    s = np.linalg.svd(D, compute_uv=False)
    if s[-1] > 1e-6 * s[0]:
        return False, msg                      # well conditioned: the value itself is the contract
    r_e, r_g = np.linalg.norm(D @ np.asarray(expected, float) - d), np.linalg.norm(D @ g - d)
    if r_g <= r_e * (1 + 1e-6) + 1e-9 * np.linalg.norm(d):
        return True, ""
    return False, msg + " (and its residual %.3g exceeds the least-squares one %.3g)" % (r_g, r_e)


def _NO_ARGS(rng):
    """A derivation or a quick check takes no arguments: one case."""
    return [()]


CHECKS = [
    Check(grade_id="test_distort_normalized", function="distort_normalized", cases=_cases_distort,
          compare=allclose(rtol=1e-10, atol=1e-12), forbid=FORBID_CV),
    Check(grade_id="test_distortion_jacobian", function="distortion_jacobian", cases=_cases_jacobian,
          compare=allclose(rtol=1e-10, atol=1e-12), forbid=FORBID_CV),
    Check(grade_id="test_undistort_fixed_point", function="undistort_fixed_point", cases=_cases_fixed_point,
          compare=allclose(rtol=1e-9, atol=1e-11), forbid=FORBID_CV),
    Check(grade_id="test_undistort_newton", function="undistort_newton", cases=_cases_newton,
          compare=allclose(rtol=0, atol=1e-9), forbid=FORBID_CV),
    Check(grade_id="test_project_points", function="project_points", cases=_cases_project,
          compare=allclose(rtol=1e-10, atol=1e-8), forbid=FORBID_CV),
    Check(grade_id="test_radial_alignment_matrix", function="radial_alignment_matrix", cases=_cases_rac_matrix,
          compare=allclose(rtol=1e-10, atol=1e-10)),
    Check(grade_id="test_solve_radial_alignment", function="solve_radial_alignment", cases=_cases_solve_rac,
          compare=up_to_sign(atol=1e-7)),
    Check(grade_id="test_tsai_calibrate", function="tsai_calibrate", cases=_cases_tsai,
          compare=custom(_tsai_compare), forbid=("cv2.calibrateCamera",)),
    Check(grade_id="test_zhang_linear_k", function="zhang_linear_k", cases=_cases_zhang_k,
          compare=custom(_zhang_compare), forbid=("cv2.calibrateCamera",)),
    Check(grade_id="test_undistort_rectify_map", function="undistort_rectify_map", cases=_cases_map,
          compare=allclose(rtol=0, atol=1e-3), forbid=FORBID_CV),
    # derivations (issue 13): one case, no arguments; judged from the expression tree (autograder.symbolic)
    Check(grade_id="test_derive_coefficient_jacobian", function="derive_coefficient_jacobian", cases=_NO_ARGS,
          compare=symbolic(("x", "y", "k1", "k2", "p1", "p2"))),
    Check(grade_id="test_derive_inverse_series", function="derive_inverse_series", cases=_NO_ARGS,
          compare=symbolic(("r_d", "k1", "k2"), assumptions={"r_d": {"positive": True}})),
    # quick checks: a choice, no arguments
    Check(grade_id="test_quick_barrel_direction", function="quick_barrel_direction", cases=_NO_ARGS, compare=equal()),
    Check(grade_id="test_quick_preimage", function="quick_preimage", cases=_NO_ARGS, compare=equal()),
    Check(grade_id="test_quick_opencv_behind", function="quick_opencv_behind", cases=_NO_ARGS, compare=equal()),
]


# ----------------------------------------------------------------- contract tables (fixed cases, every run)
# One fixed case per contract sentence of each docstring, drawn in every grading run before the random ones.
# Near a stated threshold: one case just inside and one just outside (a factor of 10 each way), found here by
# bisection on a fixed configuration, also for a rescaled input where an absolute test would differ.
_FIX = np.random.default_rng(40400)
_XY6 = _FIX.uniform(-0.7, 0.7, (6, 2))
_D5 = np.array([-0.28, 0.09, 0.002, -0.003, 0.02])
_K0 = np.array([[800.0, 2.5, 320.0], [0.0, 780.0, 240.0], [0.0, 0.0, 1.0]])
_R0, _t0 = _look_at([1.0, -0.5, -6.0], [0.0, 0.0, 0.0])


def _bad_dists(sentence):
    return [(sentence + " (%d coefficients)" % len(d), d) for d in ([0.1, 0.2, 0.3], [0.1, 0.0, 0.0, 0.0, 0.0, 0.0], [0.1])]


def _rac_scene(eps, scale=1.0, n=12):
    """n points on the plane z = 0 moved off it by eps * a fixed pattern (world scaled by scale), exact pixels."""
    X = np.column_stack([_FIX_RAC[:n, :2], eps * np.cos(np.arange(n) * 2.3)]) * scale
    R, t = _look_at(np.array([3.0, -2.0, 4.5]) * scale, [0.0, 0.0, 0.0])
    return X, _project(X, R, t, _K_RAC), _K_RAC[:2, 2].copy()


_FIX_RAC = _FIX.uniform(-1.0, 1.0, (20, 3))
_K_RAC = np.array([[820.0, 1.0, 330.0], [0.0, 800.0, 250.0], [0.0, 0.0, 1.0]])


def _rac_ratio(eps, scale=1.0, which=6):
    X, uv, pp = _rac_scene(eps, scale)
    Pm = np.column_stack([X, np.ones(len(X))])
    off = uv - pp
    s = np.linalg.svd(np.hstack([off[:, 1:2] * Pm, -off[:, 0:1] * Pm]), compute_uv=False)
    return s[which] / s[0]


def _outside(threshold, s21):
    """Just below the threshold and above threshold * s2/s1: tells 'ratio to s1' from 'ratio to s2'."""
    return threshold * max(0.7, (1.0 + s21) / 2.0)


def _bisect(ratio, target, lo=1e-16, hi=1.0):
    for _ in range(90):
        mid = np.sqrt(lo * hi)
        lo, hi = (mid, hi) if ratio(mid) < target else (lo, mid)
    return hi


_GRID = np.array([[0.5 * i - 2.25, 0.5 * j - 1.75, 0.0] for j in range(8) for i in range(10)])


def _ring(eps, scale=1.0):
    """12 points on a circle of radius 1 whose radii vary by eps: k1, k2 separable only through eps."""
    a = np.linspace(0.0, 6.0, 12)
    rad = 1.0 + eps * np.cos(3.0 * a)
    X = np.column_stack([rad * np.cos(a), rad * np.sin(a), np.zeros(12)]) * scale
    K = np.array([[700.0, 0.5, 320.0], [0.0, 690.0, 240.0], [0.0, 0.0, 1.0]])
    R, t = np.eye(3), np.array([0.0, 0.0, 5.0]) * scale
    return X, _project(X, R, t, K, 0.1, 0.02)[None], K, R[None], t[None]


def _ring_ratio(eps):
    X, _, K, R, t = _ring(eps)
    xy = X[:, :2] / 5.0
    off = xy @ K[:2, :2].T
    rr = np.sum(xy * xy, axis=1)
    D = np.vstack([np.column_stack([off[:, j] * rr, off[:, j] * rr * rr]) for j in range(2)])
    s = np.linalg.svd(D, compute_uv=False)
    return s[-1] / s[0]


_RAC_IN = _bisect(_rac_ratio, 1.4e-9)
_RAC_OUT = _bisect(_rac_ratio, _outside(1e-9, _rac_ratio(_RAC_IN, 1.0, 1)))
_RAC_IN3 = _bisect(lambda e: _rac_ratio(e, 1e-3), 1.4e-9)
_RAC_OUT3 = _bisect(lambda e: _rac_ratio(e, 1e-3), _outside(1e-9, _rac_ratio(_RAC_IN3, 1e-3, 1)))
_RING_IN, _RING_OUT = _bisect(_ring_ratio, 1.4e-10), _bisect(_ring_ratio, 0.7e-10)


def _tsai_small():
    """A camera in normalised image units (alpha, beta < 1) close to a small target (t_z < 1)."""
    X = 0.1 * _FIX_RAC[:20]
    R, t = _look_at([0.45, -0.35, 0.5], [0.01, 0.02, 0.0])
    K = np.array([[0.6, 0.001, 0.02], [0.0, 0.5, 0.01], [0.0, 0.0, 1.0]])
    return X, _project(X, R, t, K), K[:2, 2].copy()


def _tsai_case(n, behind=False, plane=False, k=(0.0, 0.0)):
    X = _FIX_RAC[:n].copy()
    if plane:
        X[:, 1] = 0.3
    R, t = _look_at([4.0, -3.0, 2.5], [0.3, 0.2, 0.1])
    if behind:
        t = -t - 2.0 * (R @ X.mean(axis=0))       # every point at negative depth
    return X, _project(X, R, t, _K_RAC, *k), _K_RAC[:2, 2].copy()


def _zhang_views(V, k=(-0.2, 0.1)):
    poses = [_look_at(np.array([0.5 * i, -0.3 * i, -6.0]), [0.0, 0.0, 0.0]) for i in range(V)]
    Rs = np.array([p[0] for p in poses])
    ts = np.array([p[1] for p in poses])
    return Rs, ts, np.array([_project(_GRID, R, t, _K0, *k) for R, t in poses])


_ZR, _ZT, _ZOBS = _zhang_views(2)

CONTRACTS = {
    "distort_normalized": [
        Contract("5 coefficients (k1, k2, p1, p2, k3), OpenCV's order", (_XY6, _D5)),
        Contract("4 coefficients: k3 = 0", (_XY6, _D5[:4])),
        Contract("k3 multiplies r^6", (_XY6, [0.0, 0.0, 0.0, 0.0, 0.3])),
        Contract("p1 alone: 2 p1 x y and p1 (r^2 + 2 y^2)", (_XY6, [0.0, 0.0, 0.02, 0.0])),
        Contract("p2 alone: p2 (r^2 + 2 x^2) and 2 p2 x y", (_XY6, [0.0, 0.0, 0.0, 0.02])),
        Contract("(N, 2) for one point", (_XY6[:1], _D5)),
    ] + [Contract(*c) for c in ((sen, (_XY6, d)) for sen, d in _bad_dists("Raises ValueError if dist does not have 4 or 5 entries"))],
    "distortion_jacobian": [
        Contract("J[i, a, b] = d(x_d, y_d)[a] / d(x, y)[b], 5 coefficients", (_XY6, _D5)),
        Contract("4 coefficients", (_XY6, _D5[:4])),
        Contract("tangential terms only", (_XY6, [0.0, 0.0, 0.03, -0.02])),
        Contract("k3 only", (_XY6, [0.0, 0.0, 0.0, 0.0, 0.4])),
    ] + [Contract(*c) for c in ((sen, (_XY6, d)) for sen, d in _bad_dists("Raises ValueError if dist does not have 4 or 5 entries"))],
    "undistort_fixed_point": [
        Contract("iterations = 0 returns the input", (_XY6, _D5, 0)),
        Contract("one iteration, from x_d, both coordinates from the old x, y", (_XY6, _D5, 1)),
        Contract("OpenCV's default: 5 iterations", (_XY6 * 0.8, _D5)),
        Contract("4 coefficients", (_XY6 * 0.8, _D5[:4], 5)),
        Contract("guard L < 0 at the second step: back to x_d and stop iterating that point", (np.array([[0.9, 0.3], [0.2, 0.1]]), [-1.0, 0.0, 0.0, 0.0], 3)),
        Contract("not converged: the iterate after the given count (2-cycle)", (np.array([[1.6, 0.9]]), [0.9, 0.0, 0.0, 0.0], 6)),
        Contract("Raises ValueError for a negative iteration count", (_XY6, _D5, -1)),
        Contract("Raises ValueError for a non-integer iteration count", (_XY6, _D5, 2.5)),
    ] + [Contract(*c) for c in ((sen, (_XY6, d, 5)) for sen, d in _bad_dists("Raises ValueError for a bad dist length"))],
    "undistort_newton": [
        Contract("converged points: distort(xy) = x_d, ok True", (_distort_plain(_XY6, _D5), _D5)),
        Contract("strong pincushion: converges where the fixed point diverges", (_distort_plain(_XY6 * 1.6, [0.8, 0, 0, 0]), [0.8, 0.0, 0.0, 0.0])),
        Contract("beyond the fold of a barrel lens: NaN and ok False", (np.array([[0.2, 0.1], [0.9, 0.0], [0.0, -0.75]]), [-0.4, 0.0, 0.0, 0.0])),
        Contract("|det J| < 1e-14 at the start (the fold itself): failed, NaN", (np.array([[2.0 / 3.0, 0.0], [0.2, 0.1]]), [-1.0 / 3.0, 0.0, 0.0, 0.0])),
        Contract("a point already converged at the start (||F|| <= tol) is ok", (np.zeros((2, 2)), [0.3, 0.1, 0.0, 0.0])),
        Contract("max_iter = 0: only points converged at the start are ok", (np.array([[0.5, 0.3], [0.0, 0.0]]), [0.8, 0.0, 0.0, 0.0], 1e-12, 0)),
        Contract("max_iter: not converged within 2 iterations: ok False, NaN", (np.array([[1.5, 0.9]]), [0.8, 0.0, 0.0, 0.0], 1e-12, 2)),
        Contract("tol: converged when ||F|| <= tol (tol = 1e-4 stops early)", (np.array([[1.5, 0.9], [0.3, -0.2]]), [0.8, 0.0, 0.0, 0.0], 1e-4, 50)),
    ] + [Contract(*c) for c in ((sen, (_XY6, d)) for sen, d in _bad_dists("Raises ValueError if dist does not have 4 or 5 entries"))],
    "project_points": [
        Contract("pixels with the full K, skew multiplying y_d", (_FIX_RAC[:6], _R0, _t0, _K0, _D5)),
        Contract("4 coefficients", (_FIX_RAC[:6], _R0, _t0, _K0, _D5[:4])),
        Contract("depths between 0 and 1 are in front", (np.array([[0.1, 0.05, 0.5], [1e-9, 0.0, 1e-9]]), np.eye(3), np.zeros(3), _K0, [0.01, 0.0, 0.0, 0.0])),
        Contract("Raises ValueError if a point has Z_c <= 0: Z_c = 0 exactly (never NaN)", (np.array([[0.0, 0.0, 1.0], [0.3, 0.1, 0.0]]), np.eye(3), np.zeros(3), _K0, _D5)),
        Contract("Raises ValueError if a point has Z_c <= 0: Z_c = 0 at the optical centre", (np.zeros((1, 3)), np.eye(3), np.zeros(3), _K0, _D5)),
        Contract("Raises ValueError if a point has Z_c <= 0: behind the camera", (np.array([[0.0, 0.0, 1.0], [0.0, 0.0, -1e-9]]), np.eye(3), np.zeros(3), _K0, _D5)),
        Contract("Raises ValueError if a point has Z_c <= 0: behind, with R and t", (np.array([[0.0, 0.0, -9.0]]), np.eye(3), np.array([0.0, 0.0, 2.0]), _K0, _D5)),
    ] + [Contract(*c) for c in ((sen, (_FIX_RAC[:6], _R0, _t0, _K0, d)) for sen, d in _bad_dists("Raises ValueError if dist does not have 4 or 5 entries"))],
    "radial_alignment_matrix": [
        Contract("row i: ((v_i - v0) P_i, -(u_i - u0) P_i)", (np.array([[1.0, 2.0, 3.0]]), np.array([[330.0, 260.0]]), [320.0, 240.0])),
        Contract("several points", (_FIX_RAC[:5], _FIX.uniform(0, 640, (5, 2)), [300.0, 250.0])),
        Contract("Raises ValueError if X_world and uv do not have the same number of points", (_FIX_RAC[:5], _FIX.uniform(0, 640, (4, 2)), [320.0, 240.0])),
    ],
    "solve_radial_alignment": [
        Contract("unit n, exactly 8 points", _tsai_case(8, k=(-0.2, 0.05))),
        Contract("Raises ValueError if N < 8", _tsai_case(7)),
        Contract("Raises ValueError for coplanar points (s_7 <= 1e-9 s_1)", _tsai_case(15, plane=True)),
        Contract("points nearly coplanar: s_7 = 1.4e-9 s_1, above 1e-9 s_1, unique", _rac_scene(_RAC_IN)),
        Contract("s_7 just below 1e-9 s_1 (above 1e-9 s_2): raises ValueError", _rac_scene(_RAC_OUT)),
        Contract("world in km (x 1e-3): s_7 = 1.4e-9 s_1, above 1e-9 s_1, unique", _rac_scene(_RAC_IN3, 1e-3)),
        Contract("world in km (x 1e-3): s_7 just below 1e-9 s_1, raises", _rac_scene(_RAC_OUT3, 1e-3)),
    ],
    "tsai_calibrate": [
        Contract("exact camera from distortion-free data, 8 points", _tsai_case(8)),
        Contract("radial distortion: R, t_x, t_y and the ratios exact", _tsai_case(30, k=(-0.3, 0.1))),
        Contract("ValueError from solve_radial_alignment: coplanar", _tsai_case(15, plane=True)),
        Contract("ValueError from solve_radial_alignment: 7 points", _tsai_case(7)),
        Contract("Raises ValueError if no camera with beta > 0 and t_z > 0 fits (points behind)", _tsai_case(20, behind=True)),
        Contract("beta > 0 and t_z > 0, not > 1: a camera in normalised units, 0.7 from the target", _tsai_small()),
    ],
    "zhang_linear_k": [
        Contract("(k1, k2) from one view", (_GRID, _ZOBS[:1], _K0, _ZR[:1], _ZT[:1])),
        Contract("two views, full K with skew", (_GRID, _ZOBS, _K0, _ZR, _ZT)),
        Contract("model in mm (X and t x 1e3): the same k", (1e3 * _GRID, _ZOBS, _K0, _ZR, 1e3 * _ZT)),
        Contract("Raises ValueError on inconsistent view counts", (_GRID, _ZOBS, _K0, _ZR[:1], _ZT)),
        Contract("Raises ValueError for points behind a camera (second view)", (_GRID, _ZOBS, _K0, _ZR, _ZT * [[1.0], [-1.0]])),
        Contract("Raises ValueError for points behind a camera: Z_c = 0 exactly", (_GRID, _ZOBS[:1], _K0, np.eye(3)[None], np.zeros((1, 3)))),
        Contract("Raises ValueError for inseparable k1, k2: every point at one radius", _ring(0.0)),
        Contract("radii spread: smallest singular value 1.4e-10 of the largest, above 1e-10, accepted", _ring(_RING_IN)),
        Contract("radii spread: smallest singular value 0.7e-10 of the largest, at most 1e-10, raises", _ring(_RING_OUT)),
        Contract("points in front at depths between 0 and 1", (_GRID * 0.1, _ZOBS[:1], _K0, np.eye(3)[None], np.array([[0.05, -0.02, 0.6]]))),
        Contract("1e-10 ratio, model in mm (x 1e3): accepted", _ring(_RING_IN, 1e3)),
        Contract("1e-10 ratio, model in mm (x 1e3): raises", _ring(_RING_OUT, 1e3)),
    ],
    "undistort_rectify_map": [
        Contract("K_new = None means K; (height, width) float32 maps", (_K0 / [[10.0], [10.0], [1.0]] + [[0, 0, 0], [0, 0, 0], [0, 0, 0.0]], _D5, (40, 30))),
        Contract("K_new given, with skew: inverted in full", (np.array([[90.0, 0.5, 20.0], [0.0, 95.0, 14.0], [0.0, 0.0, 1.0]]), _D5, (41, 29),
                                                           np.array([[80.0, 1.0, 21.0], [0.0, 85.0, 15.0], [0.0, 0.0, 1.0]]))),
        Contract("image_size is (width, height): a 1-pixel-high image", (np.array([[90.0, 0.0, 20.0], [0.0, 95.0, 0.0], [0.0, 0.0, 1.0]]), _D5, (40, 1))),
        Contract("Raises ValueError if width is not positive", (np.eye(3), [0.1, 0, 0, 0], (0, 10))),
        Contract("Raises ValueError if height is not positive", (np.eye(3), [0.1, 0, 0, 0], (10, -2))),
        Contract("Raises ValueError if height is not positive: height 0", (np.eye(3), [0.1, 0, 0, 0], (10, 0))),
        Contract("a 1-pixel-wide image is valid", (np.array([[90.0, 0.0, 0.0], [0.0, 95.0, 14.0], [0.0, 0.0, 1.0]]), _D5, (1, 30))),
    ] + [Contract(*c) for c in ((sen, (np.eye(3), d, (8, 6))) for sen, d in _bad_dists("Raises ValueError if dist does not have 4 or 5 entries"))],
}

# flipping r1, r2, t_x, t_y negates A_u and A_v, hence beta, exactly: a second negative beta needs beta = 0 exactly
UNREACHED_BRANCHES = {
    "tsai_calibrate": "the loop ends without `break` only if beta <= 0 after the sign flip, which negates beta "
                      "exactly: that needs beta = 0 to the last bit, which no data produce",
}

CHECKS = [Check(c.grade_id, c.function, c.cases, c.compare, c.forbid, CONTRACTS.get(c.function, ())) for c in CHECKS]
