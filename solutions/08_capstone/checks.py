"""Trusted checks of chapter 08 (the capstone): one per autograded test cell.

The grader calls the reference (the solution cells of 08_capstone.ipynb) and the student's function on
the same cases and compares the results. Every case is plain data drawn here from the grading run's
seed: seeded synthetic cameras and boards (OpenCV's projection, never the student's), homographies with
planted outliers, rendered blurred edges, grids of corners, per-view errors. No case is ever a student's
photo. Each check also carries a contract table (``Contract``): one fixed case for every behaviour its
docstring states (each error and when it is raised; each stated threshold, just inside and just
outside), drawn in every run.

Forbidden calls are those the notebook's exercises name (OpenCV's homography, projection, pose and
calibration functions); the grader scans the answer cell and the student's cells it uses.
"""
import numpy as np

from autograder.checks import Check, Contract, allclose, custom, equal, same_rotation, short, symbolic, up_to_scale

NO_HOMOGRAPHY = ("cv2.findHomography", "cv2.getPerspectiveTransform")
NO_PROJECTION = ("cv2.projectPoints",)
NO_POSE = ("cv2.solvePnP", "cv2.solvePnPRansac", "cv2.solvePnPRefineLM", "cv2.solvePnPRefineVVS",
           "cv2.solvePnPGeneric", "cv2.projectPoints", "cv2.findHomography")
NO_CALIBRATION = ("cv2.calibrateCamera", "cv2.calibrateCameraExtended", "cv2.initCameraMatrix2D",
                  "cv2.findHomography", "cv2.solvePnP", "cv2.projectPoints", "cv2.aruco.calibrateCameraCharuco",
                  "cv2.aruco.calibrateCameraCharucoExtended", "cv2.calibrateCameraRO")

TRUE_K = np.array([[640.0, 0.0, 324.5], [0.0, 640.0, 236.0], [0.0, 0.0, 1.0]])
TRUE_DIST = np.array([-0.27, 0.11, 0.0012, -0.0008, -0.02])
SIZE = (640, 480)


# ----------------------------------------------------------------------------- scenes
def _rodrigues(r):
    import cv2
    return cv2.Rodrigues(np.asarray(r, float).reshape(3, 1))[0]


def _project(K, dist, rvec, tvec, X):
    import cv2
    return cv2.projectPoints(np.asarray(X, float), np.asarray(rvec, float), np.asarray(tvec, float),
                             np.asarray(K, float), np.asarray(dist, float))[0].reshape(-1, 2)


def _board(inner=(9, 6), square=20.0):
    y, x = np.mgrid[0:inner[1], 0:inner[0]]
    return np.column_stack([x.ravel(), y.ravel(), np.zeros(x.size)]) * float(square)


def _camera(rng):
    f = rng.uniform(560, 760)
    K = np.array([[f, 0.0, rng.uniform(300, 340)], [0.0, f * rng.uniform(0.99, 1.01), rng.uniform(220, 260)],
                  [0.0, 0.0, 1.0]])
    dist = np.array([rng.uniform(-0.32, -0.15), rng.uniform(0.0, 0.15), rng.uniform(-2e-3, 2e-3),
                     rng.uniform(-2e-3, 2e-3), rng.uniform(-0.05, 0.02)])
    return K, dist


def _pose(rng, K, obj, depth=(330, 450), tilt=(0.3, 0.8)):
    t_, az, spin = rng.uniform(*tilt), rng.uniform(0, 2 * np.pi), rng.uniform(-0.5, 0.5)
    R = _rodrigues(t_ * np.array([np.cos(az), np.sin(az), 0.0])) @ _rodrigues([0.0, 0.0, spin])
    uv0 = np.array([rng.uniform(240, 400), rng.uniform(180, 300), 1.0])
    ray = np.linalg.solve(K, uv0)
    t = ray * rng.uniform(*depth) - R @ obj.mean(axis=0)
    import cv2
    return cv2.Rodrigues(R)[0].ravel(), t


def _views(rng, n, K, dist, inner=(9, 6), square=20.0, noise=0.2, keep=1.0):
    obj = _board(inner, square)
    objs, imgs, rvs, tvs = [], [], [], []
    for _ in range(n):
        rv, tv = _pose(rng, K, obj)
        uv = _project(K, dist, rv, tv, obj) + noise * rng.normal(size=(len(obj), 2))
        idx = np.sort(rng.choice(len(obj), max(6, int(round(keep * len(obj)))), replace=False)) if keep < 1 else np.arange(len(obj))
        objs.append(obj[idx]); imgs.append(uv[idx]); rvs.append(rv); tvs.append(tv)
    return objs, imgs, np.array(rvs), np.array(tvs)


def _apply_h(H, M):
    p = np.column_stack([M, np.ones(len(M))]) @ np.asarray(H, float).T
    return p[:, :2] / p[:, 2:]


def _random_h(rng):
    return np.array([[rng.uniform(1.5, 2.5), rng.uniform(-0.2, 0.2), rng.uniform(20, 80)],
                     [rng.uniform(-0.2, 0.2), rng.uniform(1.5, 2.5), rng.uniform(20, 80)],
                     [rng.uniform(-3e-4, 3e-4), rng.uniform(-3e-4, 3e-4), 1.0]])


# ----------------------------------------------------------------------------- 1 ransac_iterations
def _cases_ransac_iterations(rng):
    cases = [(float(rng.uniform(0.5, 0.9999)), float(rng.uniform(0.05, 0.99)), int(rng.integers(1, 9))) for _ in range(8)]
    cases.append((float(rng.uniform(0.9, 0.999)), float(rng.uniform(1e-3, 1e-2)), 2))       # huge counts: log1p
    return cases


RANSAC_ITERATIONS_CONTRACTS = [
    Contract("N = ceil(log(1 - p) / log(1 - w**s)): p = 0.99, w = 0.5, s = 4 gives 72", (0.99, 0.5, 4)),
    Contract("1 when w = 1", (0.99, 1.0, 4)),
    Contract("an int; tiny w**s (computed with log1p)", (0.99, 1e-4, 2)),
    Contract("ValueError if p is not in (0, 1): p = 1", (1.0, 0.5, 4)),
    Contract("ValueError if p is not in (0, 1): p = 0", (0.0, 0.5, 4)),
    Contract("ValueError if w is not in (0, 1]: w = 0", (0.99, 0.0, 4)),
    Contract("ValueError if w is not in (0, 1]: w = 1.2", (0.99, 1.2, 4)),
    Contract("ValueError if s is not an integer >= 1: s = 0", (0.99, 0.5, 0)),
    Contract("ValueError if s is not an integer >= 1: s = 2.5", (0.99, 0.5, 2.5)),
    Contract("ValueError if w**s underflows to 0", (0.99, 1e-200, 4)),
]


# ----------------------------------------------------------------------------- 2 homography_dlt
def _design_ratio(M, m):
    """sigma_{-2} / sigma_max of the normalised DLT design matrix (independent of the reference)."""
    def norm(p):
        c = p.mean(axis=0)
        s = np.sqrt(2.0) / np.linalg.norm(p - c, axis=1).mean()
        return (p - c) * s
    Mn, mn = norm(M), norm(m)
    X, Y, u, v = Mn[:, 0], Mn[:, 1], mn[:, 0], mn[:, 1]
    z, o = np.zeros(len(M)), np.ones(len(M))
    L = np.concatenate([np.column_stack([X, Y, o, z, z, z, -u * X, -u * Y, -u]),
                        np.column_stack([z, z, z, X, Y, o, -v * X, -v * Y, -v])])
    sv = np.linalg.svd(L, compute_uv=False)
    return sv[-2] / sv[0]


def _near_line(target):
    """Six points whose normalised design matrix has sigma_{-2} / sigma_max = target (a flattened set)."""
    base = np.column_stack([np.arange(6.0) * 10.0, np.array([1.0, -2.0, 0.5, 2.0, -1.0, 0.3])])
    H = np.array([[1.8, 0.1, 40.0], [-0.1, 2.0, 30.0], [1e-4, -2e-4, 1.0]])

    def ratio(e):
        M = base * [1.0, e]
        return _design_ratio(M, _apply_h(H, M))
    lo, hi = 1e-12, 1.0
    for _ in range(200):                        # bisection on log(e): the ratio grows with the spread e
        mid = np.sqrt(lo * hi)
        if ratio(mid) < target:
            lo = mid
        else:
            hi = mid
    M = base * [1.0, np.sqrt(lo * hi)]
    return M, _apply_h(H, M)


def _compare_homography(expected, got, args):
    """Unit Frobenius norm with H[2, 2] >= 0 (the course's convention), then the reference's H."""
    g = np.asarray(got, dtype=float) if isinstance(got, np.ndarray) else None
    if g is None or g.shape != (3, 3):
        return False, "expected a (3, 3) array, got %s" % short(got)
    if abs(np.linalg.norm(g) - 1) > 1e-9 or g[2, 2] < -1e-12:
        return False, ("H must have unit Frobenius norm and H[2, 2] >= 0 (chapter 00's convention); got "
                       "|H|_F = %.6g, H[2, 2] = %.6g" % (np.linalg.norm(g), g[2, 2]))
    return up_to_scale(atol=1e-8)(expected, g, args)


def _cases_homography_dlt(rng):
    cases = []
    for noise in (0.0, 0.5):
        K, dist = _camera(rng)
        objs, imgs, _, _ = _views(rng, 1, K, np.zeros(5), noise=noise)
        cases.append((objs[0][:, :2], imgs[0]))
    M = rng.uniform(0, 100, (4, 2))
    cases.append((M, _apply_h(_random_h(rng), M)))                          # exactly 4 points
    return cases


_M_IN, _m_IN = _near_line(2e-8)
_M_OUT, _m_OUT = _near_line(5e-9)
_H0 = np.array([[2.0, 0.1, 50.0], [-0.1, 1.9, 40.0], [1e-4, 2e-4, 1.0]])
_SQ = np.array([[0.0, 0.0], [100.0, 0.0], [100.0, 100.0], [0.0, 100.0], [50.0, 30.0]])
HOMOGRAPHY_DLT_CONTRACTS = [
    Contract("|H|_F = 1 and H[2, 2] >= 0, exact for noise-free points", (_SQ, _apply_h(_H0, _SQ))),
    Contract("ValueError for N < 4", (_SQ[:3], _apply_h(_H0, _SQ[:3]))),
    Contract("ValueError for mismatched shapes", (_SQ, _apply_h(_H0, _SQ)[:4])),
    Contract("ValueError for coincident points", (np.ones((5, 2)), _apply_h(_H0, _SQ))),
    Contract("ValueError for points on a line", (np.column_stack([np.arange(6.0), 2 * np.arange(6.0)]),
                                                 _apply_h(_H0, np.column_stack([np.arange(6.0), 2 * np.arange(6.0)])))),
    Contract("second-smallest singular value just above 1e-8 times the largest (s8 = 2e-8 s1): a homography", (_M_IN, _m_IN)),
    Contract("second-smallest singular value just below 1e-8 times the largest (s8 = 5e-9 s1): ValueError", (_M_OUT, _m_OUT)),
]


# ----------------------------------------------------------------------------- 3 ransac_homography
def _outlier_scene(rng, n, frac, noise=0.3):
    M = rng.uniform(-100, 100, (n, 2))
    m = _apply_h(_random_h(rng), M) + noise * rng.normal(size=(n, 2))
    out = np.zeros(n, bool)
    out[rng.choice(n, int(round(frac * n)), replace=False)] = True
    m[out] += rng.uniform(15, 60, (out.sum(), 2)) * rng.choice([-1, 1], (out.sum(), 2))
    return M, m


def _cases_ransac_homography(rng):
    cases = []
    for n, frac, thr, conf in ((60, 0.3, 2.0, 0.99), (80, 0.45, 1.5, 0.995), (40, 0.1, 2.0, 0.99)):
        M, m = _outlier_scene(rng, n, frac)
        cases.append((M, m, thr, conf, int(rng.integers(1000)), 1000))
    return cases


def _ransac_count(p, w, s=4):
    q = w ** s
    return 1 if q >= 1 else int(np.ceil(np.log1p(-p) / np.log1p(-q)))


def _compare_ransac(expected, got, args):
    M, m, thr, conf, _seed, max_it = args
    if not isinstance(got, dict) or set(got) != {"H", "inliers", "iterations"}:
        return False, "return a dict with exactly the keys 'H', 'inliers', 'iterations', got %s" % short(got)
    inl = np.asarray(got["inliers"])
    if inl.dtype != bool or inl.shape != (len(M),):
        return False, "'inliers' must be a boolean array of shape (%d,), got %s" % (len(M), short(got["inliers"]))
    if not np.array_equal(inl, expected["inliers"]):
        return False, "%d points classified differently from the true inliers (threshold %.3g px on the Euclidean transfer error)" % (
            int(np.sum(inl != expected["inliers"])), thr)
    ok, msg = up_to_scale(atol=1e-8)(expected["H"], got["H"])
    if not ok:
        return False, "'H' is not the DLT refitted on the final inliers: " + msg
    gH = np.asarray(got["H"], float)
    if abs(np.linalg.norm(gH) - 1) > 1e-9 or gH[2, 2] < -1e-12:
        return False, "'H' must have unit Frobenius norm and H[2, 2] >= 0 (as homography_dlt returns it)"
    it = got["iterations"]
    if not isinstance(it, (int, np.integer)) or isinstance(it, bool):
        return False, "'iterations' must be an int, got %s" % short(it)
    need = _ransac_count(conf, inl.mean())
    if not need <= it <= max_it:
        return False, ("'iterations' = %d: with %d%% inliers the adaptive count is %d and the cap %d; the loop must run "
                       "until min(max_iterations, ransac_iterations(confidence, c / N, 4)) samples are drawn") % (
                           it, round(100 * inl.mean()), need, max_it)
    if need < max_it // 2 and it >= max_it:
        return False, "'iterations' reached the cap %d: the number of samples must adapt to the consensus found" % max_it
    return True, ""


_RM, _Rm = _outlier_scene(np.random.default_rng(8030), 50, 0.3)
_LINE = np.column_stack([np.arange(8.0), np.arange(8.0)])
RANSAC_HOMOGRAPHY_CONTRACTS = [
    Contract("the inliers and H refitted on them, adaptive iterations", (_RM, _Rm, 2.0, 0.99, 3, 1000)),
    Contract("ValueError for N < 4", (_RM[:3], _Rm[:3], 2.0, 0.99, 0, 1000)),
    Contract("ValueError for mismatched shapes", (_RM, _Rm[:-1], 2.0, 0.99, 0, 1000)),
    Contract("ValueError for threshold <= 0", (_RM, _Rm, 0.0, 0.99, 0, 1000)),
    Contract("ValueError when no sample gives a homography (all points on a line)", (_LINE, _LINE * 2.0, 2.0, 0.99, 0, 50)),
    Contract("ValueError when no sample has 4 inliers (a threshold below the precision of an exact fit)",
             (_RM, _Rm, 1e-300, 0.99, 0, 20)),
]


# ----------------------------------------------------------------------------- 4 project_points
def _cases_project_points(rng):
    cases = []
    for _ in range(2):
        K, dist = _camera(rng)
        X = rng.uniform(-60, 60, (25, 3))
        rv, tv = rng.normal(size=3) * 0.4, np.array([rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(250, 500)])
        cases.append((K, dist, rv, tv, X))
    K, dist = _camera(rng)
    K[0, 1] = rng.uniform(-2, 2)                                               # skew is applied too
    cases.append((K, dist, np.zeros(3), np.array([0.0, 0.0, 300.0]), rng.uniform(-50, 50, (5, 3))))
    return cases


_KP = np.array([[600.0, 0.0, 320.0], [0.0, 610.0, 240.0], [0.0, 0.0, 1.0]])
PROJECT_POINTS_CONTRACTS = [
    Contract("(k1, k2, p1, p2, k3) in that order, on normalised coordinates",
             (_KP, np.array([-0.2, 0.05, 0.01, -0.02, 0.1]), np.zeros(3), np.array([0.0, 0.0, 10.0]),
              np.array([[1.0, 2.0, 0.0], [-3.0, 1.0, 2.0]]))),
    Contract("any skew K[0, 1] is applied too", (np.array([[600.0, 3.0, 320.0], [0.0, 610.0, 240.0], [0.0, 0.0, 1.0]]),
                                                 np.zeros(5), np.zeros(3), np.array([0.0, 0.0, 10.0]), np.array([[1.0, 2.0, 0.0]]))),
    Contract("ValueError if a point is behind the camera (Z_c < 0)", (_KP, np.zeros(5), np.zeros(3), np.array([0.0, 0.0, -1.0]),
                                                                     np.array([[0.0, 0.0, 0.0]]))),
    Contract("ValueError if a point has Z_c = 0", (_KP, np.zeros(5), np.zeros(3), np.array([0.0, 0.0, 0.0]),
                                                  np.array([[1.0, 0.0, 0.0]]))),
    Contract("ValueError if the shapes are wrong (dist of 4 coefficients)", (_KP, np.zeros(4), np.zeros(3),
                                                                            np.array([0.0, 0.0, 10.0]), np.array([[1.0, 2.0, 0.0]]))),
]


# ----------------------------------------------------------------------------- 5 pnp_dlt
def _scene3d(rng, n, noise):
    K, _ = _camera(rng)
    X = rng.uniform(-80, 80, (n, 3)) + [0.0, 0.0, 40.0]
    rv, tv = rng.normal(size=3) * 0.5, np.array([rng.uniform(-20, 20), rng.uniform(-20, 20), rng.uniform(450, 700)])
    uv = _project(K, np.zeros(5), rv, tv, X) + noise * rng.normal(size=(n, 2))
    return X, uv, K


def _flattened(ratio):
    """12 points whose centred singular values have s3 / s1 = ratio exactly, and their pixels."""
    rng = np.random.default_rng(8050)
    P = rng.normal(size=(12, 3))
    P -= P.mean(axis=0)
    U, S, Vt = np.linalg.svd(P, full_matrices=False)
    X = (U * [1.0, 0.8, ratio]) @ Vt * 100.0 + [5.0, -3.0, 20.0]
    return X, _project(TRUE_K, np.zeros(5), [0.1, -0.2, 0.05], [0.0, 0.0, 500.0], X), TRUE_K


def _cases_pnp_dlt(rng):
    return [_scene3d(rng, 6, 0.0), _scene3d(rng, 30, 0.0), _scene3d(rng, 30, 0.5), _scene3d(rng, 15, 0.3)]


def _compare_pnp(expected, got, args):
    X = np.asarray(args[0], float)
    sv = np.linalg.svd(X - X.mean(axis=0), compute_uv=False)
    g = np.asarray(got, dtype=float) if isinstance(got, np.ndarray) or isinstance(got, (list, tuple)) else None
    if g is None or g.shape != (3, 4) or not np.all(np.isfinite(g)):
        return False, "expected a finite (3, 4) array [R | t], got %s" % short(got)
    R = g[:, :3]
    if np.max(np.abs(R.T @ R - np.eye(3))) > 1e-8 or np.linalg.det(R) < 0:
        return False, "the left 3x3 block is not a rotation (det +1): %s" % short(R)
    if sv[-1] / sv[0] < 1e-4:
        return True, ""          # nearly coplanar (the contract just above the threshold): any rotation is accepted
    ok, msg = same_rotation(atol=1e-6)(expected[:, :3], R)
    if not ok:
        return False, "R: " + msg
    return allclose(rtol=1e-6, atol=1e-6)(expected[:, 3], g[:, 3])


_XP, _uvP, _KPn = _scene3d(np.random.default_rng(8051), 8, 0.0)
PNP_DLT_CONTRACTS = [
    Contract("[R | t] with det R = +1, exact for noise-free non-coplanar points", (_XP, _uvP, _KPn)),
    Contract("ValueError for N < 6", (_XP[:5], _uvP[:5], _KPn)),
    Contract("ValueError for mismatched shapes", (_XP, _uvP[:-1], _KPn)),
    Contract("ValueError for coplanar object points", (_board((4, 3), 10.0), _project(TRUE_K, np.zeros(5), [0.1, 0.2, 0.0],
                                                                                         [0.0, 0.0, 400.0], _board((4, 3), 10.0)), TRUE_K)),
    Contract("smallest singular value of the centred points just above 1e-6 times the largest: a pose", _flattened(2e-6)),
    Contract("smallest singular value of the centred points just below 1e-6 times the largest: ValueError", _flattened(5e-7)),
]


# ----------------------------------------------------------------------------- 6 refine_pose
def _cases_refine_pose(rng):
    cases = []
    for planar in (False, True):
        K, dist = _camera(rng)
        if planar:
            objs, imgs, rvs, tvs = _views(rng, 1, K, dist, noise=0.3)
            X, uv, rv, tv = objs[0], imgs[0], rvs[0], tvs[0]
        else:
            X = rng.uniform(-80, 80, (20, 3))
            rv, tv = rng.normal(size=3) * 0.4, np.array([rng.uniform(-20, 20), rng.uniform(-20, 20), 450.0])
            uv = _project(K, dist, rv, tv, X) + 0.3 * rng.normal(size=(20, 2))
        cases.append((K, dist, rv + rng.normal(size=3) * 0.02, tv * rng.uniform(0.97, 1.03), X, uv))
    return cases


def _compare_refine_pose(expected, got, args):
    if not isinstance(got, dict) or set(got) != {"rvec", "tvec", "rms"}:
        return False, "return a dict with exactly the keys 'rvec', 'tvec', 'rms', got %s" % short(got)
    ok, msg = same_rotation(atol=1e-7)(np.asarray(expected["rvec"], float), np.asarray(got["rvec"], float))
    if not ok:
        return False, "rvec: " + msg
    ok, msg = allclose(rtol=1e-7, atol=1e-5)(expected["tvec"], got["tvec"])
    if not ok:
        return False, "tvec: " + msg
    ok, msg = allclose(rtol=1e-6, atol=1e-9)(expected["rms"], got["rms"])
    return (True, "") if ok else (False, "rms (per-point Euclidean, pixels): " + msg)


_Xr = np.random.default_rng(8060).uniform(-80, 80, (10, 3))
_uvr = _project(TRUE_K, TRUE_DIST, [0.2, -0.1, 0.05], [5.0, -5.0, 400.0], _Xr)
REFINE_POSE_CONTRACTS = [
    Contract("the minimum of the reprojection error (noise-free: the true pose)",
             (TRUE_K, TRUE_DIST, np.array([0.22, -0.12, 0.04]), np.array([8.0, -2.0, 410.0]), _Xr, _uvr)),
    Contract("ValueError for N < 3", (TRUE_K, TRUE_DIST, np.zeros(3), np.array([0.0, 0.0, 400.0]), _Xr[:2], _uvr[:2])),
    Contract("ValueError for mismatched shapes", (TRUE_K, TRUE_DIST, np.zeros(3), np.array([0.0, 0.0, 400.0]), _Xr, _uvr[:-1])),
    Contract("ValueError when the start puts a point behind the camera",
             (TRUE_K, TRUE_DIST, np.zeros(3), np.array([0.0, 0.0, -400.0]), _Xr, _uvr)),
]


# ----------------------------------------------------------------------------- 7 ar_cube
def _cases_ar_cube(rng):
    cases = []
    for _ in range(3):
        K, dist = _camera(rng)
        rv, tv = _pose(rng, K, _board())
        cases.append((K, dist, rv, tv, rng.uniform(0, 100, 2), float(rng.uniform(20, 80))))
    return cases


def _compare_ar_cube(expected, got, args):
    if not isinstance(got, dict) or set(got) != {"uv", "visible"}:
        return False, "return a dict with exactly the keys 'uv' and 'visible', got %s" % short(got)
    ok, msg = allclose(rtol=1e-9, atol=1e-8)(expected["uv"], got["uv"])
    if not ok:
        return False, "uv (corners in the docstring's order; the top at Z = -side): " + msg
    vis = np.asarray(got["visible"])
    if vis.dtype != bool or vis.shape != (6,):
        return False, "'visible' must be a boolean array of shape (6,), got %s" % short(got["visible"])
    if not np.array_equal(vis, expected["visible"]):
        return False, "visible faces (base, top, front, right, back, left): expected %s, got %s" % (
            list(map(bool, expected["visible"])), list(map(bool, vis)))
    return True, ""


_KA = np.array([[500.0, 0.0, 320.0], [0.0, 500.0, 240.0], [0.0, 0.0, 1.0]])
AR_CUBE_CONTRACTS = [
    Contract("the top at Z = -side; seen from straight above only the top is visible",
             (_KA, np.zeros(5), np.zeros(3), np.array([0.0, 0.0, 500.0]), np.array([-25.0, -25.0]), 50.0)),
    Contract("outward normals: down-right of the axis the top, front (-Y) and left (-X) faces are visible",
             (_KA, np.zeros(5), np.zeros(3), np.array([0.0, 0.0, 500.0]), np.array([60.0, 60.0]), 40.0)),
    Contract("outward normals: up-left of the axis the top, right (+X) and back (+Y) faces are visible",
             (_KA, TRUE_DIST, np.array([0.1, -0.1, 0.2]), np.array([0.0, 0.0, 500.0]), np.array([-120.0, -110.0]), 40.0)),
    Contract("ValueError if side <= 0 (side = 0)", (_KA, np.zeros(5), np.zeros(3), np.array([0.0, 0.0, 500.0]), np.zeros(2), 0.0)),
    Contract("ValueError if side <= 0 (side < 0)", (_KA, np.zeros(5), np.zeros(3), np.array([0.0, 0.0, 500.0]), np.zeros(2), -5.0)),
    Contract("ValueError if a corner is behind the camera", (_KA, np.zeros(5), np.zeros(3), np.array([0.0, 0.0, 30.0]),
                                                            np.zeros(2), 50.0)),
]


# ----------------------------------------------------------------------------- 8 blur_measure
def _edge_image(rng, shape, sigma, contrast, angle, noise):
    from scipy.special import ndtr
    v, u = np.mgrid[0:shape[0], 0:shape[1]]
    d = (u - shape[1] / 2 + rng.uniform(-3, 3)) * np.cos(angle) + (v - shape[0] / 2) * np.sin(angle)
    img = 40 + contrast * ndtr(d / sigma) + noise * rng.normal(size=shape)
    return np.clip(np.round(img), 0, 255).astype(np.uint8)


def _chess_image(rng, shape, square, sigma, noise):
    import cv2
    v, u = np.mgrid[0:shape[0], 0:shape[1]]
    img = np.where(((u // square) + (v // square)) % 2 == 0, 30.0, 220.0)
    img = cv2.GaussianBlur(img, (0, 0), sigma) + noise * rng.normal(size=shape)
    return np.clip(np.round(img), 0, 255).astype(np.uint8)


def _cases_blur_measure(rng):
    cases = [(_edge_image(rng, (50, 70), rng.uniform(0.6, 4.0), rng.uniform(40, 200), rng.uniform(0, np.pi), 2.0),)
             for _ in range(2)]
    cases += [(_chess_image(rng, (60, 80), int(rng.integers(8, 20)), rng.uniform(0.5, 3.0), 2.0),) for _ in range(2)]
    cases.append((rng.normal(100, 20, (30, 40)),))                             # float input, pure noise
    return cases


_ramp = np.tile(np.arange(12.0), (9, 1))
BLUR_MEASURE_CONTRACTS = [
    Contract("sqrt(G / (2 L)) of the binomially smoothed image, exactly as specified",
             (_edge_image(np.random.default_rng(8080), (40, 50), 1.7, 120.0, 0.4, 0.0),)),
    Contract("h, w >= 5: a 5 x 5 image is accepted", (np.arange(25.0).reshape(5, 5) ** 2 % 7,)),
    Contract("float('inf') when L = 0 but G > 0 (a pure ramp)", (_ramp,)),
    Contract("ValueError if the image is not 2-D", (np.random.default_rng(8081).normal(size=(6, 6, 3)),)),
    Contract("ValueError if the image is smaller than 5 x 5", (np.arange(24.0).reshape(4, 6) ** 2,)),
    Contract("ValueError if the image is flat (G = 0)", (np.full((10, 12), 7, np.uint8),)),
]


# ----------------------------------------------------------------------------- 9 corner_coverage
def _cases_corner_coverage(rng):
    pts = [rng.uniform(-30, 670, (int(rng.integers(0, 60)), 2)) for _ in range(4)]
    pts[0][:3, 1] = rng.uniform(-30, 510, 3)
    return [(pts, SIZE, (8, 6)), (pts[:2], SIZE, (5, 3)), ([rng.uniform(0, 100, (40, 2))], (100, 100), (7, 7))]


CORNER_COVERAGE_CONTRACTS = [
    Contract("(rows, cols) counts, cell (floor((v + 0.5) rows / h), floor((u + 0.5) cols / w))",
             ([np.array([[0.0, 0.0], [639.0, 479.0], [320.0, 10.0], [79.4, 59.4], [79.6, 59.6]])], SIZE, (8, 6))),
    Contract("the image covers [-0.5, w - 0.5): u = -0.5 inside, u = w - 0.5 outside",
             ([np.array([[-0.5, -0.5], [639.5, 10.0], [10.0, 479.5], [639.49, 479.49]])], SIZE, (8, 6))),
    Contract("corners outside the image or with a NaN coordinate are not counted; m_i may be 0",
             ([np.array([[np.nan, 10.0], [700.0, 10.0], [-3.0, 5.0]]), np.zeros((0, 2))], SIZE, (4, 3))),
    Contract("ValueError if the grid is not positive", ([np.zeros((1, 2))], SIZE, (0, 3))),
    Contract("ValueError if the image size is not positive", ([np.zeros((1, 2))], (0, 480), (8, 6))),
    Contract("ValueError if a corner array is not (m, 2)", ([np.zeros((3, 3))], SIZE, (8, 6))),
]


# ----------------------------------------------------------------------------- 10 board_tilt
def _cases_board_tilt(rng):
    return [(rng.normal(size=(6, 3)) * rng.uniform(0.2, 2.0),), (rng.normal(size=3),)]


BOARD_TILT_CONTRACTS = [
    Contract("a single (3,) vector gives a float; fronto-parallel is 0", (np.zeros(3),)),
    Contract("arccos |R[2, 2]|, radians: a tilt of 0.5 about x", (np.array([0.5, 0.0, 0.0]),)),
    Contract("whichever side faces the camera: a board rotated by pi has tilt 0", (np.array([[np.pi, 0.0, 0.0], [0.0, 0.0, 1.0]]),)),
    Contract("in [0, pi/2]: an edge-on board", (np.array([[np.pi / 2, 0.0, 0.0], [0.0, 2.0, 0.0]]),)),
]


# ----------------------------------------------------------------------------- 11 reject_outlier_views
def _cases_reject(rng):
    cases = []
    for n in (5, 18):
        r = np.abs(rng.normal(0.3, 0.04, n))
        r[rng.choice(n, 2, replace=False)] = rng.uniform(0.8, 2.0, 2)
        cases.append((r, float(rng.uniform(2.0, 4.0))))
    return cases


REJECT_OUTLIER_VIEWS_CONTRACTS = [
    Contract("keep rms <= median + k 1.4826 MAD: 6.44 just inside", (np.array([1.0, 1.0, 2.0, 2.0, 3.0, 3.0, 6.44]), 3.0)),
    Contract("keep rms <= median + k 1.4826 MAD: 6.46 just outside", (np.array([1.0, 1.0, 2.0, 2.0, 3.0, 3.0, 6.46]), 3.0)),
    Contract("robust: one large view does not hide itself", (np.array([0.21, 0.19, 0.25, 0.22, 0.18, 0.20, 1.20, 0.23]), 3.0)),
    Contract("with MAD = 0, every view above the median is rejected", (np.array([0.3, 0.3, 0.3, 0.31]), 3.0)),
    Contract("ValueError if n < 3", (np.array([0.2, 0.3]), 3.0)),
    Contract("ValueError if k <= 0", (np.array([0.2, 0.3, 0.4]), 0.0)),
    Contract("ValueError if a value is negative", (np.array([0.2, -0.3, 0.4]), 3.0)),
    Contract("ValueError if a value is not finite", (np.array([0.2, np.nan, 0.4]), 3.0)),
]


# ----------------------------------------------------------------------------- 12 calibrate_planar
def _same_calibration(expected, got, n_views, keys=("K", "dist", "rvecs", "tvecs", "rms", "per_view_rms", "std")):
    """The student's calibration is the reference's minimum: intrinsics within 2 % of their standard deviations."""
    if not isinstance(got, dict) or not set(keys) <= set(got):
        return False, "expected a dict with the keys %s, got %s" % (list(keys), short(got))
    try:
        K, d, std = (np.asarray(got[k], dtype=float) for k in ("K", "dist", "std"))
        rv, tv, pv = (np.asarray(got[k], dtype=float) for k in ("rvecs", "tvecs", "per_view_rms"))
        rms = float(got["rms"])
    except (TypeError, ValueError):
        return False, "the entries must be numeric, got %s" % short(got)
    if K.shape != (3, 3) or d.shape != (5,) or std.shape != (9,) or rv.shape != (n_views, 3) or tv.shape != (n_views, 3) \
            or pv.shape != (n_views,):
        return False, "expected shapes K (3, 3), dist (5,), std (9,), rvecs/tvecs (%d, 3), per_view_rms (%d,)" % (n_views, n_views)
    if K[0, 1] != 0 or not np.allclose(K[1:], [[0.0, K[1, 1], K[1, 2]], [0.0, 0.0, 1.0]]):
        return False, "K must be [[fx, 0, cx], [0, fy, cy], [0, 0, 1]] (zero skew), got %s" % short(K)
    pe = np.r_[expected["K"][0, 0], expected["K"][1, 1], expected["K"][0, 2], expected["K"][1, 2], expected["dist"]]
    pg = np.r_[K[0, 0], K[1, 1], K[0, 2], K[1, 2], d]
    dev = np.abs(pg - pe) / (0.02 * expected["std"] + 1e-12)
    names = ("fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3")
    if not np.all(dev <= 1):
        c = int(np.argmax(dev))
        return False, "%s = %.8g, the minimum has %.8g (%.2g of its standard deviation; tolerance 0.02)" % (
            names[c], pg[c], pe[c], 0.02 * dev[c])
    if not abs(rms - expected["rms"]) <= 1e-6 * expected["rms"] + 1e-12:
        return False, "rms = %.9g, expected %.9g (per-point Euclidean RMS at the minimum)" % (rms, expected["rms"])
    ok, msg = allclose(rtol=1e-4, atol=1e-9)(expected["per_view_rms"], pv)
    if not ok:
        return False, "per_view_rms: " + msg
    ok, msg = allclose(rtol=2e-3, atol=0)(expected["std"], std)
    if not ok:
        return False, "std (sigma^2 (J^T J)^-1 over all 9 + 6 n parameters, sigma^2 = |f|^2 / (m - p)): " + msg
    # rotation vectors compared as matrices, view by view (an (n, 3) stack with n = 3 is not a matrix)
    bad = [i for i, (a, b) in enumerate(zip(expected["rvecs"], rv)) if np.max(np.abs(_rodrigues(a) - _rodrigues(b))) > 1e-4]
    if bad:
        return False, "rvecs: view %d is a different rotation: expected %s, got %s" % (bad[0], short(expected["rvecs"][bad[0]]),
                                                                                      short(rv[bad[0]]))
    ok, msg = allclose(rtol=1e-4, atol=1e-3)(expected["tvecs"], tv)
    return (True, "") if ok else (False, "tvecs: " + msg)


def _cases_calibrate_planar(rng):
    K, dist = _camera(rng)
    objs, imgs, _, _ = _views(rng, 4, K, dist, noise=0.2)
    K2, dist2 = _camera(rng)
    objs2, imgs2, _, _ = _views(rng, 4, K2, dist2, noise=0.3, keep=0.6)
    return [(objs, imgs, SIZE), (objs2, imgs2, SIZE)]


def _compare_calibrate_planar(expected, got, args):
    return _same_calibration(expected, got, len(args[0]))


def _no_real_camera(seed):
    rng = np.random.default_rng(seed)
    obj = _board((5, 4), 10.0)
    imgs = []
    for _ in range(3):
        H = np.eye(3) + rng.normal(scale=[[0.3, 0.3, 30], [0.3, 0.3, 30], [0.003, 0.003, 0]], size=(3, 3))
        imgs.append(_apply_h(H, obj[:, :2]))
    return [obj] * 3, imgs, SIZE


_co, _ci, _, _ = _views(np.random.default_rng(8120), 3, TRUE_K, TRUE_DIST, noise=0.2)
CALIBRATE_PLANAR_CONTRACTS = [
    Contract("the minimum over all 9 + 6 n parameters, with standard deviations", (_co, _ci, SIZE)),
    Contract("ValueError for fewer than 3 views", (_co[:2], _ci[:2], SIZE)),
    Contract("ValueError for mismatched lists", (_co, _ci[:2], SIZE)),
    Contract("ValueError for a view with fewer than 4 points", (_co[:2] + [_co[2][:3]], _ci[:2] + [_ci[2][:3]], SIZE)),
    Contract("ValueError for mismatched shapes within a view", (_co[:2] + [_co[2][:, :2]], _ci, SIZE)),
    Contract("ValueError for a degenerate view (from homography_dlt)", (_co[:2] + [_co[2][:9]], _ci[:2] + [_ci[2][:9]], SIZE)),
    Contract("ValueError for no more residuals than parameters (3 views of 4 points)",
             ([o[[0, 8, 45, 53]] for o in _co], [i[[0, 8, 45, 53]] for i in _ci], SIZE)),
    Contract("ValueError when the closed form has no real camera (B11 B22 <= 0)", _no_real_camera(3)),
    Contract("ValueError when the closed form has no real camera (lambda / B11 <= 0)", _no_real_camera(2)),
    Contract("ValueError for a non-positive image size", (_co, _ci, (0, 480))),
]


# ----------------------------------------------------------------------------- 13 calibrate_charuco
def _charuco_board():
    # the corners of the course's ChArUco board (7 x 5 squares of 27 mm): row i = corner id i
    y, x = np.mgrid[1:5, 1:7]
    return np.column_stack([x.ravel(), y.ravel(), np.zeros(x.size)]) * 27.0


def _charuco_views(rng, n, K, dist, k_range=(10, 20)):
    B = _charuco_board()
    ids, corners = [], []
    for _ in range(n):
        rv, tv = _pose(rng, K, B)
        uv = _project(K, dist, rv, tv, B) + 0.2 * rng.normal(size=(len(B), 2))
        sel = rng.permutation(len(B))[:int(rng.integers(*k_range))]
        ids.append(sel); corners.append(uv[sel])
    return B, ids, corners


def _cases_calibrate_charuco(rng):
    K, dist = _camera(rng)
    B, ids, corners = _charuco_views(rng, 5, K, dist)
    ids.append(np.array([0, 1, 2, 3, 4, 5])); corners.append(corners[0][:6] + 1.0)   # one row: collinear, dropped
    ids.append(np.array([7, 8])); corners.append(corners[1][:2])                     # too few corners, dropped
    return [(B, ids, corners, SIZE, 6), (B, ids[:5], corners[:5], SIZE, int(rng.integers(6, 10)))]


def _compare_calibrate_charuco(expected, got, args):
    if not isinstance(got, dict) or "used" not in got:
        return False, "return calibrate_planar's dict plus the key 'used', got %s" % short(got)
    used = np.asarray(got["used"])
    if used.dtype != bool or not np.array_equal(used, expected["used"]):
        return False, "'used': expected %s, got %s" % (list(map(bool, expected["used"])), short(got["used"]))
    return _same_calibration(expected, got, int(np.sum(expected["used"])))


_CB, _Cids, _Ccorners = _charuco_views(np.random.default_rng(8130), 4, TRUE_K, TRUE_DIST)
CALIBRATE_CHARUCO_CONTRACTS = [
    Contract("views with at least min_corners corners, not degenerate, are used",
             (_CB, _Cids + [np.array([0, 1, 2, 3, 4, 5]), np.array([9, 10, 11])],
              _Ccorners + [_Ccorners[0][:6], _Ccorners[0][:3]], SIZE, 6)),
    Contract("ValueError if fewer than 3 views are usable", (_CB, _Cids[:2], _Ccorners[:2], SIZE, 6)),
    Contract("ValueError if min_corners < 4", (_CB, _Cids, _Ccorners, SIZE, 3)),
    Contract("ValueError if ids and corners do not match in length (lists)", (_CB, _Cids, _Ccorners[:3], SIZE, 6)),
    Contract("ValueError if ids and corners do not match in length (within a view)",
             (_CB, [_Cids[0][:-1]] + _Cids[1:], _Ccorners, SIZE, 6)),
    Contract("ValueError if an id is out of range", (_CB, [np.r_[_Cids[0][:-1], 24]] + _Cids[1:], _Ccorners, SIZE, 6)),
    Contract("ValueError if an id is repeated within a view", (_CB, [np.r_[_Cids[0][:-1], _Cids[0][0]]] + _Cids[1:],
                                                               _Ccorners, SIZE, 6)),
]


# ----------------------------------------------------------------------------- 14 predict_fx_std
def _cases_predict(rng):
    K, dist = _camera(rng)
    obj = _board((6, 4), 25.0)
    poses = [_pose(rng, K, obj) for _ in range(5)]
    rv, tv = np.array([p[0] for p in poses]), np.array([p[1] for p in poses])
    return [(K, dist, rv[:3], tv[:3], obj, rv[3:], tv[3:], float(rng.uniform(0.1, 1.0))),
            (K, dist, rv[:2], tv[:2], obj, rv[2:], tv[2:], 0.5)]


_PO = _board((6, 4), 25.0)
_prng = np.random.default_rng(8140)
_PP = [_pose(_prng, TRUE_K, _PO) for _ in range(4)]
_Prv, _Ptv = np.array([p[0] for p in _PP]), np.array([p[1] for p in _PP])
PREDICT_FX_STD_CONTRACTS = [
    Contract("sigma sqrt([(J^T J)^-1]_00), now and with each candidate",
             (TRUE_K, TRUE_DIST, _Prv[:3], _Ptv[:3], _PO, np.vstack([np.zeros(3), _Prv[3]]),
              np.vstack([[-60.0, -40.0, 400.0], _Ptv[3]]), 0.3)),
    Contract("ValueError if n < 2", (TRUE_K, TRUE_DIST, _Prv[:1], _Ptv[:1], _PO, _Prv[3:], _Ptv[3:], 0.3)),
    Contract("ValueError if sigma <= 0", (TRUE_K, TRUE_DIST, _Prv[:3], _Ptv[:3], _PO, _Prv[3:], _Ptv[3:], 0.0)),
    Contract("ValueError if the shapes are wrong (rvecs and tvecs differ in number)",
             (TRUE_K, TRUE_DIST, _Prv[:3], _Ptv[:2], _PO, _Prv[3:], _Ptv[3:], 0.3)),
    Contract("ValueError if a point is behind a camera (a candidate behind the board)",
             (TRUE_K, TRUE_DIST, _Prv[:3], _Ptv[:3], _PO, np.zeros((1, 3)), np.array([[0.0, 0.0, -100.0]]), 0.3)),
]


CHECKS = [
    Check("test_ransac_iterations", "ransac_iterations", _cases_ransac_iterations, equal(),
          contracts=RANSAC_ITERATIONS_CONTRACTS),
    Check("test_homography_dlt", "homography_dlt", _cases_homography_dlt, custom(_compare_homography), forbid=NO_HOMOGRAPHY,
          contracts=HOMOGRAPHY_DLT_CONTRACTS),
    Check("test_ransac_homography", "ransac_homography", _cases_ransac_homography, custom(_compare_ransac),
          forbid=NO_HOMOGRAPHY, contracts=RANSAC_HOMOGRAPHY_CONTRACTS),
    Check("test_project_points", "project_points", _cases_project_points, allclose(rtol=1e-9, atol=1e-8),
          forbid=NO_PROJECTION, contracts=PROJECT_POINTS_CONTRACTS),
    Check("test_pnp_dlt", "pnp_dlt", _cases_pnp_dlt, custom(_compare_pnp), forbid=NO_POSE, contracts=PNP_DLT_CONTRACTS),
    Check("test_refine_pose", "refine_pose", _cases_refine_pose, custom(_compare_refine_pose), forbid=NO_POSE,
          contracts=REFINE_POSE_CONTRACTS),
    Check("test_ar_cube", "ar_cube", _cases_ar_cube, custom(_compare_ar_cube), forbid=NO_PROJECTION,
          contracts=AR_CUBE_CONTRACTS),
    Check("test_blur_measure", "blur_measure", _cases_blur_measure, allclose(rtol=1e-9, atol=1e-12),
          contracts=BLUR_MEASURE_CONTRACTS),
    Check("test_corner_coverage", "corner_coverage", _cases_corner_coverage, equal(), contracts=CORNER_COVERAGE_CONTRACTS),
    Check("test_board_tilt", "board_tilt", _cases_board_tilt, allclose(rtol=1e-9, atol=1e-10), contracts=BOARD_TILT_CONTRACTS),
    Check("test_reject_outlier_views", "reject_outlier_views", _cases_reject, equal(),
          contracts=REJECT_OUTLIER_VIEWS_CONTRACTS),
    Check("test_calibrate_planar", "calibrate_planar", _cases_calibrate_planar, custom(_compare_calibrate_planar),
          forbid=NO_CALIBRATION, contracts=CALIBRATE_PLANAR_CONTRACTS),
    Check("test_calibrate_charuco", "calibrate_charuco", _cases_calibrate_charuco, custom(_compare_calibrate_charuco),
          forbid=NO_CALIBRATION, contracts=CALIBRATE_CHARUCO_CONTRACTS),
    Check("test_predict_fx_std", "predict_fx_std", _cases_predict, allclose(rtol=1e-4, atol=1e-9),
          forbid=NO_CALIBRATION, contracts=PREDICT_FX_STD_CONTRACTS),
]

# Branches of the reference that no fixed or random case reaches, and why.
UNREACHED_BRANCHES = {
    "ransac_homography": "the refit on the best consensus set shrinking below 4 inliers: the best set's own 4 points "
                         "are inliers of the refit whenever they were of the sample's fit",
}


# ------------------------------------------------------- the derivation and the quick checks (issue 13)
# One case each: the derivation's sympy expression is compared as a function of w and s (both
# positive, autograder.symbolic); a quick check's letter exactly. The written tasks (own_photos_report,
# written_tilt_and_focal) are graded by hand and have no entry here.
CHECKS += [
    Check(grade_id="test_derive_expected_samples", function="derive_expected_samples", cases=lambda rng: [()],
          compare=symbolic(symbols=("w", "s"), assumptions={"w": {"positive": True}, "s": {"positive": True}})),
    Check(grade_id="test_quick_ransac_samples", function="quick_ransac_samples", cases=lambda rng: [()], compare=equal()),
    Check(grade_id="test_quick_flagged_photos", function="quick_flagged_photos", cases=lambda rng: [()], compare=equal()),
    Check(grade_id="test_quick_tilt_free", function="quick_tilt_free", cases=lambda rng: [()], compare=equal()),
]
