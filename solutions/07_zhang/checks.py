"""Trusted checks of chapter 07 (Zhang's planar calibration): one per autograded test cell.

The grader calls the reference (the solution cells of 07_zhang.ipynb) and the student's function
on the same cases, drawn here from the grading run's seed, and compares the results. Every case
is plain data: seeded synthetic cameras (with skew), planar grids seen from several tilted poses,
projected with radial distortion and Gaussian noise, and rendered images of separate squares.
The cases cover the edge cases of the notebook's hidden tests: exactly 4 points, collinear
points, too few views, zero skew with 2 views, a fronto-parallel view, indefinite B, a reflection
handed to the nearest rotation, rotation angles 0 and pi, and a blank image.

The calibration exercises forbid OpenCV's calibration, homography, pose and projection calls and
scipy's rotations (the grader scans the answer cell and, transitively, the student's cells defining
the names it uses; see CONTRIBUTING.md).
"""
import numpy as np
from scipy.spatial.transform import Rotation

from autograder.checks import Check, allclose, custom, same_rotation, short, up_to_scale

NO_CALIBRATION = ("cv2.calibrateCamera", "cv2.findHomography", "cv2.getPerspectiveTransform",
                  "cv2.initCameraMatrix2D", "cv2.solvePnP", "cv2.projectPoints", "cv2.Rodrigues",
                  "cv2.calibrateCameraExtended", "scipy.spatial.transform")


# ----------------------------------------------------------------------------- helpers
def _K(rng, skew=True):
    g = rng.uniform(-1.0, 1.0) if skew else 0.0
    return np.array([[rng.uniform(700, 950), g, rng.uniform(290, 350)],
                     [0.0, rng.uniform(700, 950), rng.uniform(210, 270)],
                     [0.0, 0.0, 1.0]])


def _grid(rows=6, cols=8, spacing=1.0):
    y, x = np.mgrid[0:rows, 0:cols]
    return np.column_stack([x.ravel(), y.ravel()]).astype(float) * spacing


def _project(K, k, Rt, M):
    Xc = M @ Rt[:, :2].T + Rt[:, 3]
    x = Xc[:, :2] / Xc[:, 2:]
    r2 = np.sum(x**2, axis=1, keepdims=True)
    xd = x * (1 + k[0] * r2 + k[1] * r2**2)
    return xd @ K[:2, :2].T + K[:2, 2]


def _views(rng, n_views=3, noise=0.0, K=None, dist=(0.0, 0.0), rows=6, cols=8):
    """Synthetic views like the notebook's make_views: (model, observed, K, k, Rts)."""
    K = _K(rng) if K is None else np.asarray(K, float)
    M = _grid(rows, cols)
    centre = M.mean(axis=0)
    depth = K[0, 0] * max(rows, cols) / 330.0
    Rts, obs = [], []
    for _ in range(n_views):
        phi = rng.uniform(0, 2 * np.pi)
        R = (Rotation.from_rotvec(rng.uniform(0.35, 0.8) * np.array([np.cos(phi), np.sin(phi), 0.0])).as_matrix()
             @ Rotation.from_rotvec([0.0, 0.0, rng.uniform(-0.6, 0.6)]).as_matrix())
        target = np.array([rng.uniform(-0.1, 0.1) * depth, rng.uniform(-0.1, 0.1) * depth, depth * rng.uniform(0.9, 1.2)])
        Rt = np.column_stack([R, target - R @ np.r_[centre, 0.0]])
        Rts.append(Rt)
        uv = _project(K, dist, Rt, M)
        obs.append(uv + noise * rng.normal(size=uv.shape))
    return M, np.array(obs), K, np.array(dist, float), np.array(Rts)


def _homography(K, Rt):
    H = K @ Rt[:, [0, 1, 3]]
    return H / H[2, 2]


def _closed_form(b):
    """Zhang's closed form (independent of the reference), for comparing b vectors."""
    B11, B12, B22, B13, B23, B33 = np.asarray(b, float)
    den = B11 * B22 - B12**2
    v0 = (B12 * B13 - B11 * B23) / den
    lam = B33 - (B13**2 + v0 * (B12 * B13 - B11 * B23)) / B11
    alpha = np.sqrt(lam / B11)
    beta = np.sqrt(lam * B11 / den)
    gamma = -B12 * alpha**2 * beta / lam
    return np.array([alpha, beta, gamma, gamma * v0 / beta - B13 * alpha**2 / lam, v0])


def _render(H, grid=(3, 4), side=1.0, gap=0.6, shape=(240, 320), ss=8, blur=0.7):
    import cv2
    quads = []
    for i in range(grid[0]):
        for j in range(grid[1]):
            x0, y0 = (side + gap) * j, (side + gap) * i
            quads.append([[x0, y0], [x0 + side, y0], [x0 + side, y0 + side], [x0, y0 + side]])
    M = np.array(quads, float).reshape(-1, 2)
    p = np.column_stack([M, np.ones(len(M))]) @ H.T
    corners = p[:, :2] / p[:, 2:]
    hi = np.full((shape[0] * ss, shape[1] * ss), 220, np.uint8)
    for quad in corners.reshape(-1, 4, 2):
        fine = ((quad + 0.5) * ss - 0.5) * 16
        cv2.fillPoly(hi, [np.round(fine).astype(np.int32)], 30, lineType=cv2.LINE_8, shift=4)
    img = cv2.resize(hi, (shape[1], shape[0]), interpolation=cv2.INTER_AREA)
    return (cv2.GaussianBlur(img, (0, 0), blur) if blur else img), corners


# ----------------------------------------------------------------------------- cases
def _cases_hartley(rng):
    cases = [(rng.normal(300, 80, size=(n, 2)),) for n in (2, 7, 50)]
    cases.append((rng.normal(0, 1e-3, size=(5, 2)) + [1e4, -2e4],))     # small spread, large offset
    cases.append((np.tile(rng.normal(size=(1, 2)), (4, 1)),))           # coincident: ValueError
    cases.append((rng.normal(size=(1, 2)),))                             # one point: ValueError
    return cases


def _cases_dlt(rng):
    M, obs, K, _, Rts = _views(rng, n_views=2, noise=0.0)
    cases = [(M, obs[0])]
    M, obs, *_ = _views(rng, n_views=2, noise=0.8)
    cases += [(M, obs[0]), (M, obs[1])]
    idx = [0, 7, 40, 47]
    cases.append((M[idx], obs[0][idx]))                                  # exactly 4 points
    cases.append((M[:3], obs[0][:3]))                                    # 3 points: ValueError
    line = np.column_stack([np.arange(6.0), 2 * np.arange(6.0) + 1])
    cases.append((line, obs[0][:6]))                                     # collinear: ValueError
    return cases


def _cases_refine_h(rng):
    cases = []
    for noise in (0.5, 1.0):
        M, obs, K, _, Rts = _views(rng, n_views=1, noise=noise)
        H0 = _homography(K, Rts[0]) * (1 + 1e-3 * rng.normal(size=(3, 3)))
        cases.append((H0 * rng.uniform(0.5, 3), M, obs[0]))
    return cases


def _cases_v(rng):
    H = rng.normal(size=(3, 3)) * [[800], [800], [1]]
    return [(H, i, j) for i, j in ((0, 1), (1, 0), (0, 0), (1, 1), (2, 2), (0, 2), (1, 2))]


def _noisy_homographies(rng, n, K=None, rel=2e-4):
    M, _, K, _, Rts = _views(rng, n_views=n, K=K)
    return np.array([_homography(K, Rt) * (1 + rel * rng.normal(size=(3, 3))) for Rt in Rts])


def _cases_solve_b(rng):
    return [(_noisy_homographies(rng, 3), False), (_noisy_homographies(rng, 5), False),
            (_noisy_homographies(rng, 2), True), (_noisy_homographies(rng, 4), True),
            (_noisy_homographies(rng, 2), False),                        # too few: ValueError
            (_noisy_homographies(rng, 1), True)]                         # too few: ValueError


def _compare_b(expected, got, args):
    g = np.asarray(got, dtype=float)
    if g.shape != (6,) or not np.all(np.isfinite(g)):
        return False, "expected a finite array of shape (6,), got %s" % short(got)
    if abs(np.linalg.norm(g) - 1) > 1e-8:
        return False, "b must have unit norm, got norm %.6g" % np.linalg.norm(g)
    if g[0] <= 0:
        return False, "fix the sign of b so that B11 > 0, got %s" % short(g)
    if args[1] and g[1] != 0:
        return False, "zero_skew=True: B12 must be exactly 0, got %.3g" % g[1]
    e_int, g_int = _closed_form(expected), _closed_form(g)
    if not np.all(np.isfinite(g_int)) or not np.allclose(g_int, e_int, rtol=1e-5, atol=1e-5):
        return False, "b does not give the expected camera: alpha, beta, gamma, u0, v0 = %s, expected %s" % (
            short(g_int), short(e_int))
    return True, ""


def _b_of(K, scale):
    B = scale * np.linalg.inv(K).T @ np.linalg.inv(K)
    return np.array([B[0, 0], B[0, 1], B[1, 1], B[0, 2], B[1, 2], B[2, 2]])


def _cases_intrinsics_b(rng):
    cases = [(_b_of(_K(rng), s),) for s in (1.0, -2e-3, 5e2)]
    cases.append((np.array([1.0, 2.0, 1.0, 0.0, 0.0, 1.0]),))           # B11 B22 < B12^2: ValueError
    cases.append((np.array([1.0, 0.0, 1.0, 0.0, 0.0, -1.0]),))          # lambda / B11 < 0: ValueError
    return cases


def _cases_known_pp(rng):
    cases = []
    for s in (1.0, -3.0):
        K = _K(rng, skew=False)
        _, _, _, _, Rts = _views(rng, n_views=1, K=K)
        cases.append((_homography(K, Rts[0]) * s, K[0, 2], K[1, 2]))
    K = _K(rng, skew=False)
    cases.append((K @ np.array([[1.0, 0, -3], [0, 1, -2], [0, 0, 20]]), K[0, 2], K[1, 2]))  # fronto-parallel
    return cases


def _cases_nearest(rng):
    R = Rotation.random(3, random_state=int(rng.integers(2**31))).as_matrix()
    # the reflection case has distinct singular values (for -R the nearest rotation is not unique)
    return [(R[0] + 0.1 * rng.normal(size=(3, 3)),), (2.5 * R[1],), (R[2] @ np.diag([1.0, 0.7, -0.4]),),
            (R[0] + 0.4 * rng.normal(size=(3, 3)),)]


def _cases_extrinsics(rng):
    M, obs, K, _, Rts = _views(rng, n_views=3)
    return [(K, _homography(K, Rts[0])), (K, -5.0 * _homography(K, Rts[1])),
            (K, _homography(K, Rts[2]) * (1 + 1e-3 * rng.normal(size=(3, 3))))]


def _cases_rodrigues(rng):
    cases = [(rng.normal(size=3) * rng.uniform(0.1, 3),) for _ in range(3)]
    axis = rng.normal(size=3)
    cases += [(np.zeros(3),), (np.array([1e-14, -2e-14, 0.0]),), (np.pi * axis / np.linalg.norm(axis),)]
    return cases


def _cases_project(rng):
    M, obs, K, k, Rts = _views(rng, n_views=2, dist=(-0.25, 0.2))
    return [(K, k, Rts[0], M), (K, np.zeros(2), Rts[1], M), (K, np.array([0.1, -0.05]), Rts[1], M[:1])]


def _cases_radial(rng):
    M, obs, K, k, Rts = _views(rng, n_views=3, dist=(-0.3, 0.1), noise=0.2)
    M2, obs2, K2, k2, Rts2 = _views(rng, n_views=2, dist=(0.05, 0.0))
    return [(K, Rts, M, obs), (K2, Rts2, M2, obs2)]


def _cases_rms(rng):
    M, obs, K, k, Rts = _views(rng, n_views=3, dist=(-0.1, 0.05), noise=0.7)
    return [(K, k, Rts, M, obs), (K, np.zeros(2), Rts[:1], M, obs[:1] + 0.5)]


def _cases_refine(rng):
    cases = []
    for zs in (False, True):
        K = _K(rng, skew=not zs)
        M, obs, K, k, Rts = _views(rng, n_views=3, K=K, dist=(-0.2, 0.1), noise=0.3)
        A0 = K + np.array([[10.0, 0.0, -5.0], [0.0, -8.0, 4.0], [0.0, 0.0, 0.0]])
        cases.append((A0, np.zeros(2), Rts, M, obs, zs))
    return cases


def _cases_calibrate(rng):
    M, obs, K, k, Rts = _views(rng, n_views=4, dist=(-0.23, 0.19), noise=0.2)
    M2, obs2, *_ = _views(rng, n_views=2, K=_K(rng, skew=False), dist=(-0.2, 0.1), noise=0.1)
    return [(M, obs, False), (M2, obs2, True), (M2, obs2, False)]        # the last: ValueError


_TRUE_CORNERS = {}   # image digest -> the exact corners it was rendered with (grader process only)


def _digest(image):
    import hashlib
    a = np.ascontiguousarray(np.asarray(image, dtype=np.uint8))
    return hashlib.sha256(a.tobytes() + str(a.shape).encode()).hexdigest()


def _cases_detect(rng):
    cases = []
    for _ in range(2):
        H = np.array([[rng.uniform(30, 40), rng.uniform(-5, 5), rng.uniform(30, 50)],
                      [rng.uniform(-5, 5), rng.uniform(30, 40), rng.uniform(30, 50)],
                      [rng.uniform(-5e-4, 5e-4), rng.uniform(-5e-4, 5e-4), 1.0]])
        img, corners = _render(H)
        img = np.clip(img + rng.normal(0, 2, img.shape), 0, 255).astype(np.uint8)
        _TRUE_CORNERS[_digest(img)] = corners
        cases.append((img,))
    blank = np.full((60, 80), 200, np.uint8)                             # blank: no corners
    _TRUE_CORNERS[_digest(blank)] = np.zeros((0, 2))
    cases.append((blank,))
    return cases


def _compare_corners(expected, got, args):
    """Against the exact rendered corners (as the hidden tests): same count, max 0.5 px, median 0.2 px."""
    truth = _TRUE_CORNERS.get(_digest(args[0]))
    e = np.asarray(expected, dtype=float).reshape(-1, 2) if truth is None else truth
    g = np.asarray(got, dtype=float)
    if g.ndim != 2 or g.shape[1] != 2:
        return False, "expected an (N, 2) array of corners, got %s" % short(got)
    if len(g) != len(e):
        return False, "expected %d corners (4 per square), got %d" % (len(e), len(g))
    if len(e) == 0:
        return True, ""
    d = np.linalg.norm(e[:, None, :] - g[None, :, :], axis=2).min(axis=1)
    if d.max() > 0.5 or np.median(d) > 0.2:
        return False, "corners off the true ones by up to %.3g px (median %.3g): tolerances 0.5 px and 0.2 px" % (
            d.max(), np.median(d))
    return True, ""


def _ml_params(A, k, Rts, zero_skew):
    """(alpha, beta, u0, v0, [gamma], k1, k2, then r_i, t_i per view): the refinement's parameters."""
    A, Rts = np.asarray(A, float), np.asarray(Rts, float)
    intr = [A[0, 0], A[1, 1], A[0, 2], A[1, 2]] + ([] if zero_skew else [A[0, 1]])
    poses = [np.r_[Rotation.from_matrix(Rt[:, :3]).as_rotvec(), Rt[:, 3]] for Rt in Rts]
    return np.concatenate([intr, np.asarray(k, float).ravel()] + poses)


def _ml_residuals(p, M, obs, zero_skew):
    ni = 4 if zero_skew else 5
    A = np.array([[p[0], 0.0 if zero_skew else p[4], p[2]], [0.0, p[1], p[3]], [0.0, 0.0, 1.0]])
    ext = p[ni + 2:].reshape(len(obs), 6)
    return np.concatenate([(_project(A, p[ni:ni + 2], np.column_stack([Rotation.from_rotvec(e[:3]).as_matrix(), e[3:]]), M)
                            - o).ravel() for e, o in zip(ext, obs)])


def _same_ml_minimum(e, g, M, obs, zero_skew, where="result"):
    """The student's (A, k, Rts) is the reference's minimum of the complete ML functional.

    The minimum lies in a flat valley (alpha, beta, k1, k2 strongly coupled), so a solver that
    stops a little earlier (MINPACK's own forward-difference Jacobian, for instance) lands 1e-4 px
    away in alpha with the same cost to 10 digits. We therefore ask for the same cost (relative
    1e-8) and the same parameters within 1 % of their standard deviations, the first-order
    sigma^2 (J^T J)^-1 at the reference minimum: far below anything statistically meaningful, far
    above the spread of correct solvers.
    """
    if not isinstance(g, dict) or set(g) < {"A", "k", "Rts"}:
        return False, "%s: expected a dict with keys 'A', 'k', 'Rts', got %s" % (where, short(g))
    try:
        gA, gk, gR = (np.asarray(g[key], dtype=float) for key in ("A", "k", "Rts"))
    except (TypeError, ValueError):
        return False, "%s: 'A', 'k' and 'Rts' must be numeric arrays, got %s" % (where, short(g))
    n = len(obs)
    if gA.shape != (3, 3) or gk.shape != (2,) or gR.shape != (n, 3, 4):
        return False, "%s: expected shapes A (3, 3), k (2,), Rts (%d, 3, 4), got %s, %s, %s" % (
            where, n, gA.shape, gk.shape, gR.shape)
    if not (np.all(np.isfinite(gA)) and np.all(np.isfinite(gk)) and np.all(np.isfinite(gR))):
        return False, "%s: got non-finite values" % where
    if not np.allclose(gA[1:], [[0.0, gA[1, 1], gA[1, 2]], [0.0, 0.0, 1.0]], atol=1e-12):
        return False, "%s['A'] must have the form [[alpha, gamma, u0], [0, beta, v0], [0, 0, 1]], got %s" % (where, short(gA))
    if zero_skew and gA[0, 1] != 0:
        return False, "%s: zero_skew=True keeps gamma exactly 0, got gamma = %.3g" % (where, gA[0, 1])
    for i, Rt in enumerate(gR):
        R = Rt[:, :3]
        if np.max(np.abs(R.T @ R - np.eye(3))) > 1e-8 or np.linalg.det(R) < 0:
            return False, "%s['Rts'][%d]: the left 3x3 block is not a rotation: %s" % (where, i, short(R))
    pe = _ml_params(e["A"], e["k"], e["Rts"], zero_skew)
    pg = _ml_params(gA, gk, gR, zero_skew)
    fe, fg = _ml_residuals(pe, M, obs, zero_skew), _ml_residuals(pg, M, obs, zero_skew)
    ce, cg = float(fe @ fe), float(fg @ fg)
    if not cg <= ce * (1 + 1e-8) + 1e-12:
        return False, ("%s: the sum of squared pixel distances at your estimate is %.10g, above the minimum %.10g: "
                       "not converged (xtol=ftol=gtol=1e-12), or a different model (distortion on normalised "
                       "coordinates, skew, rotation vectors)" % (where, cg, ce))
    J = np.empty((len(fe), len(pe)))
    for c in range(len(pe)):
        h = 1e-6 * max(1.0, abs(pe[c]))
        d = np.zeros_like(pe)
        d[c] = h
        J[:, c] = (_ml_residuals(pe + d, M, obs, zero_skew) - _ml_residuals(pe - d, M, obs, zero_skew)) / (2 * h)
    sd = np.sqrt(np.diag(np.linalg.inv(J.T @ J)) * ce / (len(fe) - len(pe)))
    dev = np.abs(pg - pe) / (0.01 * sd + 1e-10 * np.abs(pe) + 1e-12)
    if np.all(dev <= 1):
        return True, ""
    names = ["alpha", "beta", "u0", "v0"] + ([] if zero_skew else ["gamma"]) + ["k1", "k2"]
    c = int(np.argmax(dev))
    label = names[c] if c < len(names) else "pose parameter %d of view %d" % ((c - len(names)) % 6, (c - len(names)) // 6)
    return False, "%s: %s is %.3g, the minimum has %.6g (differs by %.2g standard deviations; tolerance 0.01)" % (
        where, label, pg[c], pe[c], 0.01 * float(dev[c]))


def _compare_refine(expected, got, args):
    _A0, _k0, _Rts0, M, obs, zero_skew = args
    if isinstance(got, dict) and set(got) != {"A", "k", "Rts"}:
        return False, "return a dict with exactly the keys 'A', 'k', 'Rts', got %s" % sorted(map(str, got))
    return _same_ml_minimum(expected, got, np.asarray(M, float), np.asarray(obs, float), bool(zero_skew))


_CALIB_KEYS = ("A_init", "k_init", "rms_init", "A", "k", "Rts", "rms")


def _compare_calibrate(expected, got, args):
    M, obs, zero_skew = np.asarray(args[0], float), np.asarray(args[1], float), bool(args[2])
    if not isinstance(got, dict) or set(got) != set(_CALIB_KEYS):
        return False, "return a dict with exactly the keys %s, got %s" % (
            list(_CALIB_KEYS), sorted(map(str, got)) if isinstance(got, dict) else short(got))
    # the closed form and the linear distortion estimate are deterministic: compare them directly
    ok, msg = allclose(rtol=1e-5, atol=1e-5)({key: expected[key] for key in _CALIB_KEYS[:3]},
                                             {key: got[key] for key in _CALIB_KEYS[:3]})
    if not ok:
        return False, msg + " (the closed-form initial values)"
    ok, msg = _same_ml_minimum(expected, got, M, obs, zero_skew, where="the final estimate")
    if not ok:
        return ok, msg
    r = float(np.asarray(got["rms"], float))
    if not abs(r - expected["rms"]) <= 1e-6 * expected["rms"]:
        return False, "result['rms']: expected %.8g (per-point Euclidean RMS of the final estimate), got %.8g" % (
            expected["rms"], r)
    return True, ""


CHECKS = [
    Check("test_hartley_normalisation", "hartley_normalisation", _cases_hartley, allclose(rtol=1e-9, atol=1e-12)),
    Check("test_homography_dlt", "homography_dlt", _cases_dlt, up_to_scale(atol=1e-8), forbid=NO_CALIBRATION),
    Check("test_refine_homography", "refine_homography", _cases_refine_h, up_to_scale(atol=1e-7), forbid=NO_CALIBRATION),
    Check("test_zhang_v", "zhang_v", _cases_v, allclose(rtol=1e-10, atol=1e-9)),
    Check("test_solve_b", "solve_b", _cases_solve_b, custom(_compare_b), forbid=NO_CALIBRATION),
    Check("test_intrinsics_from_b", "intrinsics_from_b", _cases_intrinsics_b, allclose(rtol=1e-8, atol=1e-8),
          forbid=NO_CALIBRATION),
    Check("test_intrinsics_known_principal_point", "intrinsics_known_principal_point", _cases_known_pp,
          allclose(rtol=1e-7, atol=1e-7), forbid=NO_CALIBRATION),
    Check("test_nearest_rotation", "nearest_rotation", _cases_nearest, same_rotation(atol=1e-9)),
    Check("test_extrinsics_from_homography", "extrinsics_from_homography", _cases_extrinsics,
          allclose(rtol=1e-8, atol=1e-9), forbid=NO_CALIBRATION),
    Check("test_rodrigues", "rodrigues", _cases_rodrigues, same_rotation(atol=1e-10), forbid=NO_CALIBRATION),
    Check("test_project_points", "project_points", _cases_project, allclose(rtol=1e-9, atol=1e-9), forbid=NO_CALIBRATION),
    Check("test_radial_distortion_linear", "radial_distortion_linear", _cases_radial, allclose(rtol=1e-7, atol=1e-10),
          forbid=NO_CALIBRATION),
    Check("test_reprojection_rms", "reprojection_rms", _cases_rms, allclose(rtol=1e-9, atol=1e-12), forbid=NO_CALIBRATION),
    Check("test_refine_calibration", "refine_calibration", _cases_refine, custom(_compare_refine),
          forbid=NO_CALIBRATION),
    Check("test_calibrate_zhang", "calibrate_zhang", _cases_calibrate, custom(_compare_calibrate),
          forbid=NO_CALIBRATION),
    Check("test_detect_square_corners", "detect_square_corners", _cases_detect, custom(_compare_corners),
          forbid=("cv2.findChessboardCorners", "cv2.findChessboardCornersSB")),
]
