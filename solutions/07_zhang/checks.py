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

from autograder.checks import Check, Contract, allclose, custom, equal, same_rotation, short, symbolic, up_to_scale

NO_CALIBRATION = ("cv2.calibrateCamera", "cv2.findHomography", "cv2.getPerspectiveTransform",
                  "cv2.initCameraMatrix2D", "cv2.solvePnP", "cv2.projectPoints", "cv2.Rodrigues",
                  "cv2.calibrateCameraExtended", "scipy.spatial.transform")


# Branches of the reference that no case reaches, and why (tests/test_check_coverage.py).
UNREACHED_BRANCHES = {
    "calibrate_zhang": "the fallback's 'no real alpha, beta' exit: on every configuration we tried where the closed "
                       "form fails (seeded searches over noisy 2- and 3-view sets, real 3-view subsets of OpenCV's "
                       "13 chessboard photos) the reduced closed form at the image centre has a real solution; "
                       "its condition is the one of exercise 7, whose check reaches both outcomes",
    "insane": "alpha <= 0 or beta <= 0 after the refinement: both starts have alpha, beta > 0 and Levenberg-Marquardt "
              "from them never crossed zero in any case we tried (a principal point outside the image is reached)",
}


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


# ----------------------------------------------------------------------------- contract data
# Every Contract below is built from constants or a fixed seed: the same in every grading run.
def _fixed(seed):
    return np.random.default_rng(seed)


def _hom_true():
    return np.array([[820.0, 15.0, 310.0], [-12.0, 790.0, 220.0], [0.04, -0.03, 1.0]])


def _apply_h(H, M):
    p = np.column_stack([M, np.ones(len(M))]) @ np.asarray(H, float).T
    return p[:, :2] / p[:, 2:]


def _near_line(eps, scale=1.0):
    """Six model points within eps of a line (s8/s1 of the normalised L is about 0.0354 eps), and their images."""
    x = np.linspace(0.0, 5.0, 6)
    M = np.column_stack([x, 2 * x + 1 + eps * np.array([0.0, 1, -1, 0.5, -0.5, 1])])
    return M * scale, _apply_h(_hom_true(), M)


def _normalised_L(M, m):
    """Singular values of the Hartley-normalised DLT matrix (independent of the reference)."""
    def norm(p):
        c = p.mean(axis=0)
        return (p - c) * (np.sqrt(2) / np.linalg.norm(p - c, axis=1).mean())
    a, b = norm(np.asarray(M, float)), norm(np.asarray(m, float))
    a = np.column_stack([a, np.ones(len(a))])
    L = np.vstack([np.column_stack([a, np.zeros_like(a), -b[:, :1] * a]),
                   np.column_stack([np.zeros_like(a), a, -b[:, 1:] * a])])
    s = np.linalg.svd(L, compute_uv=False)
    return np.r_[s, np.zeros(9 - len(s))]


def _pair(centre, delta):
    """Two points at distance delta from their centroid `centre` (mean distance delta)."""
    c = np.asarray(centre, float)
    return np.array([c + [delta, 0.0], c - [delta, 0.0]])


def _kpp_rows_parallel(sine, u0=320.0, v0=240.0):
    """A homography whose two known-principal-point constraint rows make an angle with sine `sine`
    and whose solution gives real alpha, beta (a seeded search, the same in every run)."""
    rng = _fixed(7070)
    while True:
        g1, lam = rng.normal(size=3), rng.normal()
        signs = rng.choice([-1.0, 1.0], size=3)
        g2 = g1 * (-lam + signs * np.sqrt(lam**2 + 4)) / 2          # rows exactly parallel
        e = rng.normal(size=3)
        G = np.column_stack([g1, g2 + 1e-9 * e, [0.1, 0.2, 1.0]])
        r1, r2 = G[:, 0] * G[:, 1], G[:, 0]**2 - G[:, 1]**2
        x = np.cross(r1, r2)
        s0 = np.linalg.norm(x) / (np.linalg.norm(r1) * np.linalg.norm(r2))
        if len(set(signs)) > 1 and x[2] / x[0] > 0 and x[2] / x[1] > 0 and s0 > 1e-10:
            break
    G[:, 1] = g2 + 1e-9 * e * sine / s0                              # the sine is linear in the offset
    return np.array([[1.0, 0.0, u0], [0.0, 1.0, v0], [0.0, 0.0, 1.0]]) @ G


def _kpp_no_real(which):
    """A homography whose constraints admit no real alpha, beta: one ratio negative ("one") or both ("both")."""
    rng = _fixed(7071 if which == "one" else 7072)
    while True:
        H = rng.normal(size=(3, 3))
        g1, g2 = H[:, 0], H[:, 1]
        x = np.cross(g1 * g2, g1**2 - g2**2)
        pos = [x[2] / x[0] > 0, x[2] / x[1] > 0]
        if (sum(pos) == 1) if which == "one" else (sum(pos) == 0):
            return H


def _circle_views(delta, radius=3.0, depth=10.0):
    """A fronto-parallel view of 12 points at nearly one radius (relative spread delta): k1, k2 nearly inseparable."""
    ang = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    rr = radius * (1 + delta * np.tile([1.0, -1.0, 0.5], 4))
    M = np.column_stack([rr * np.cos(ang), rr * np.sin(ang)])
    A = np.array([[800.0, 0.3, 320.0], [0.0, 780.0, 240.0], [0.0, 0.0, 1.0]])
    Rts = np.array([np.column_stack([np.eye(3), [0.0, 0.0, depth]])])
    obs = np.array([_project(A, (-0.2, 0.1), Rts[0], M)])
    return A, Rts, M, obs


def _radial_ratio(A, Rts, M):
    rows = []
    for Rt in Rts:
        Xc = M @ Rt[:, :2].T + Rt[:, 3]
        x = Xc[:, :2] / Xc[:, 2:]
        r2 = np.sum(x**2, axis=1)
        d = x @ A[:2, :2].T
        rows += [np.column_stack([d[:, c] * r2, d[:, c] * r2**2]) for c in (0, 1)]
    s = np.linalg.svd(np.concatenate(rows), compute_uv=False)
    return s[-1] / s[0]


def _circle_at_ratio(target, radius=3.0, depth=10.0):
    """_circle_views with the spread that puts s2/s1 of D at `target` (s2/s1 is linear in the spread)."""
    slope = _radial_ratio(*_circle_views(1e-6, radius, depth)[:3]) / 1e-6
    return _circle_views(target / slope, radius, depth)


def _rot(axis, angle):
    a = np.asarray(axis, float)
    return Rotation.from_rotvec(angle * a / np.linalg.norm(a)).as_matrix()


def _views_with_poses(Rs, K, dist=(-0.2, 0.1), noise=0.2, seed=7090):
    """Views of the 6 x 8 grid with the given rotations (board centre 10 units in front)."""
    rng = _fixed(seed)
    M = _grid()
    centre = np.r_[M.mean(axis=0), 0.0]
    Rts, obs = [], []
    for i, R in enumerate(Rs):
        Rt = np.column_stack([R, [0.3 * i - 0.3, 0.2, 10.0 + i] - R @ centre])
        Rts.append(Rt)
        obs.append(_project(K, dist, Rt, M) + noise * rng.normal(size=(len(M), 2)))
    return M, np.array(obs), np.array(Rts)


def _few_views(seed, nv):
    """Noisy views of a 4 x 5 board (the seeded search that found the fallback cases of exercise 15)."""
    rng = _fixed(seed)
    zs = nv == 2
    K = _K(rng, skew=not zs)
    M, obs, *_ = _views(rng, n_views=nv, K=K, noise=rng.choice([0.5, 1.0, 2.0]), dist=(-0.2, 0.1), rows=4, cols=5)
    return M, obs, zs


# ----------------------------------------------------------------------------- cases
def _cases_hartley(rng):
    cases = [(rng.normal(300, 80, size=(n, 2)),) for n in (2, 7, 50)]
    cases.append((rng.normal(0, 1e-3, size=(5, 2)) + [1e4, -2e4],))     # small spread, large offset
    cases.append((np.tile(rng.normal(size=(1, 2)), (4, 1)),))           # coincident: ValueError
    cases.append((rng.normal(size=(1, 2)),))                             # one point: ValueError
    return cases


_CONTRACTS_HARTLEY = [
    Contract("returns (normalised points (N, 2), T (3, 3)): centroid 0, MEAN distance sqrt(2)",
             (np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [0.0, 3.0], [9.0, 1.0]]),)),
    Contract("N >= 1, and a single point coincides with itself: ValueError", (np.array([[1.0, 2.0]]),)),
    Contract("ValueError if the input is not (N, 2): three columns", (np.arange(12.0).reshape(4, 3) ** 1.5,)),
    Contract("ValueError if the input is not (N, 2) with N >= 1: no points", (np.zeros((0, 2)),)),
    Contract("points coincide when the mean distance <= 1e-12 * (1 + |c|): just inside, far from the origin (|c| = 1e3)",
             (_pair([1e3, 0.0], 0.5e-12 * (1 + 1e3)),)),
    Contract("points coincide when the mean distance <= 1e-12 * (1 + |c|): just outside, far from the origin (|c| = 1e3)",
             (_pair([1e3, 0.0], 2e-12 * (1 + 1e3)),)),
    Contract("points coincide when the mean distance <= 1e-12 * (1 + |c|): just inside, near the origin (scaled by 1e-3)",
             (_pair([1e-3, 0.0], 0.5e-12 * (1 + 1e-3)),)),
    Contract("points coincide when the mean distance <= 1e-12 * (1 + |c|): just outside, near the origin (scaled by 1e-3)",
             (_pair([1e-3, 0.0], 2e-12 * (1 + 1e-3)),)),
    Contract("points coincide when the mean distance <= 1e-12 * (1 + |c|): exactly coincident points", (np.ones((5, 2)),)),
]


def _compare_hartley(expected, got, args):
    if not isinstance(got, (tuple, list)) or len(got) != 2:
        return False, "return the pair (normalised points (N, 2), T (3, 3)), got %s" % short(got)
    p = np.asarray(args[0], float)
    # the scale is known to about eps (1 + |c|) / d (the centroid's rounding over the mean distance d)
    c = p.mean(axis=0)
    d = np.linalg.norm(p - c, axis=1).mean()
    ok, msg = allclose(rtol=1e-9 + 1e-14 * (1 + np.linalg.norm(c)) / d, atol=1e-12)(expected[1], got[1])
    if not ok:
        return False, "T: " + msg
    # the normalised points to the rounding error of applying T to the input (s |p| eps)
    tol = 1e-9 + 4e-16 * float(np.max(np.abs(expected[1]))) * (1.0 + float(np.max(np.abs(p))))
    ok, msg = allclose(rtol=0, atol=tol)(expected[0], got[0])
    return ok, ("" if ok else "normalised points: " + msg)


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


_CONTRACTS_DLT = [
    Contract("H unit Frobenius norm, H[2, 2] >= 0: a view whose homography has H[2, 2] < 0 as drawn",
             (_grid(4, 5, 0.5), _apply_h(-_hom_true(), _grid(4, 5, 0.5)))),
    Contract("N >= 4: exactly 4 points", (_grid(2, 2, 1.0), _apply_h(_hom_true(), _grid(2, 2, 1.0)))),
    Contract("ValueError for N < 4", (_grid(2, 2, 1.0)[:3], _apply_h(_hom_true(), _grid(2, 2, 1.0)[:3]))),
    Contract("ValueError for mismatched shapes", (_grid(3, 3), _apply_h(_hom_true(), _grid(3, 3))[:8])),
    Contract("the SVD of L, not eigh of L^T L: 1e-5 off a line (s8/s1 = 3.5e-7), still determined",
             _near_line(1e-5)),
    Contract("degenerate when s8 <= 1e-8 * s1: exactly collinear points", _near_line(0.0)),
    Contract("degenerate when s8 <= 1e-8 * s1: just inside (s8/s1 = 3.5e-9)", _near_line(1e-7)),
    Contract("degenerate when s8 <= 1e-8 * s1: just outside (s8/s1 = 3.5e-8)", _near_line(1e-6)),
    Contract("degenerate when s8 <= 1e-8 * s1: just inside, model scaled by 1e-3", _near_line(1e-7, 1e-3)),
    Contract("degenerate when s8 <= 1e-8 * s1: just outside, model scaled by 1e-3", _near_line(1e-6, 1e-3)),
    Contract("degenerate when s8 <= 1e-8 * s1: just inside, model scaled by 1e3", _near_line(1e-7, 1e3)),
    Contract("degenerate when s8 <= 1e-8 * s1: just outside, model scaled by 1e3", _near_line(1e-6, 1e3)),
]


def _compare_dlt(expected, got, args):
    g = np.asarray(got, dtype=float) if isinstance(got, (np.ndarray, list, tuple)) else None
    if g is None or g.shape != (3, 3) or not np.all(np.isfinite(g)):
        return False, "expected a finite (3, 3) array, got %s" % short(got)
    if abs(np.linalg.norm(g) - 1) > 1e-9:
        return False, "H must have unit Frobenius norm, got norm %.12g" % np.linalg.norm(g)
    if g[2, 2] < 0:
        return False, "H[2, 2] must be >= 0 (flip the sign of H), got %.6g" % g[2, 2]
    # a correct null vector is accurate to about eps * s1 / s8 (perturbation theory of the SVD)
    s = _normalised_L(*args)
    tol = 1e-9 + 1e-14 * s[0] / max(s[-2], 1e-300)
    err = float(np.max(np.abs(g - np.asarray(expected, float))))
    if err > tol:
        return False, ("not the normalised DLT solution: largest error %.3g (tolerance %.2g; s8/s1 = %.2g): expected %s, "
                       "got %s (eigh of L^T L loses accuracy here: take the SVD of L)" % (err, tol, s[-2] / s[0], short(expected), short(g)))
    return True, ""


def _cases_refine_h(rng):
    cases = []
    for noise in (0.5, 1.0):
        M, obs, K, _, Rts = _views(rng, n_views=1, noise=noise)
        H0 = _homography(K, Rts[0]) * (1 + 1e-3 * rng.normal(size=(3, 3)))
        cases.append((H0 * rng.uniform(0.5, 3), M, obs[0]))
    return cases


def _refine_h_case(n_points=None, scale=1.0):
    M, obs, K, _, Rts = _views(_fixed(7010), n_views=1, noise=0.5)
    H0 = _homography(K, Rts[0]) * (1 + 1e-3 * _fixed(7011).normal(size=(3, 3)))
    idx = slice(None) if n_points is None else [0, 7, 40, 47][:n_points]
    return (H0 * scale, M[idx], obs[0][idx])


_CONTRACTS_REFINE_H = [
    Contract("H0 of any nonzero scale (negative too); H[2, 2] = 1 returned", _refine_h_case(scale=-2.5)),
    Contract("N >= 4: exactly 4 points (an exact fit)", _refine_h_case(4)),
    Contract("ValueError for N < 4", _refine_h_case(3)),
    Contract("ValueError for mismatched shapes", (_refine_h_case()[0], _grid()[:10], _grid()[:9] * 30)),
]


def _compare_refine_h(expected, got, args):
    g = np.asarray(got, dtype=float) if isinstance(got, (np.ndarray, list, tuple)) else None
    if g is None or g.shape != (3, 3) or not np.all(np.isfinite(g)):
        return False, "expected a finite (3, 3) array, got %s" % short(got)
    if abs(g[2, 2] - 1) > 1e-12:
        return False, "return H with H[2, 2] = 1, got H[2, 2] = %.12g" % g[2, 2]
    # different correct Jacobians stop LM at slightly different points of a flat valley
    return up_to_scale(atol=1e-7)(expected, g)


def _cases_v(rng):
    H = rng.normal(size=(3, 3)) * [[800], [800], [1]]
    return [(H, i, j) for i, j in ((0, 1), (1, 0), (0, 0), (1, 1), (2, 2), (0, 2), (1, 2))]


_H_FIXED = np.arange(1.0, 10.0).reshape(3, 3) + np.diag([0.5, -0.25, 2.0])
_CONTRACTS_V = [Contract("(6,) ordered like b = (B11, B12, B22, B13, B23, B33); h_i is column i, 0-based: (%d, %d)" % ij,
                         (_H_FIXED,) + ij) for ij in ((0, 1), (0, 2), (2, 1), (1, 1))]


def _noisy_homographies(rng, n, K=None, rel=2e-4):
    M, _, K, _, Rts = _views(rng, n_views=n, K=K)
    return np.array([_homography(K, Rt) * (1 + rel * rng.normal(size=(3, 3))) for Rt in Rts])


def _cases_solve_b(rng):
    return [(_noisy_homographies(rng, 3), False), (_noisy_homographies(rng, 5), False),
            (_noisy_homographies(rng, 2), True), (_noisy_homographies(rng, 4), True),
            (_noisy_homographies(rng, 2), False),                        # too few: ValueError
            (_noisy_homographies(rng, 1), True)]                         # too few: ValueError


_CONTRACTS_SOLVE_B = [
    Contract("n = 3 views suffice (unit norm, b[0] > 0)", (_noisy_homographies(_fixed(7020), 3), False)),
    Contract("ValueError if n < 3", (_noisy_homographies(_fixed(7021), 2), False)),
    Contract("zero_skew=True: n = 2 views suffice, B12 = 0 exactly", (_noisy_homographies(_fixed(7022), 2), True)),
    Contract("ValueError if n < 2 with zero_skew=True", (_noisy_homographies(_fixed(7023), 1), True)),
    Contract("the homographies' scale weights their rows (used as given)",
             (_noisy_homographies(_fixed(7024), 4) * np.array([1.0, -3.0, 0.2, 7.0])[:, None, None], False)),
]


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


_K_FIXED = np.array([[832.5, 0.2045, 303.96], [0.0, 832.53, 206.59], [0.0, 0.0, 1.0]])
_CONTRACTS_INTRINSICS_B = [
    Contract("b up to scale and sign: a negative, small multiple", (_b_of(_K_FIXED, -3e-4),)),
    Contract("ValueError if B11 B22 - B12^2 <= 0: exactly 0", (np.array([1.0, 1.0, 1.0, 0.0, 0.0, 1.0]),)),
    Contract("ValueError if B11 B22 - B12^2 <= 0: negative", (np.array([1.0, 2.0, 1.0, 0.0, 0.0, 1.0]),)),
    Contract("ValueError if lambda / B11 <= 0: exactly 0", (np.array([1.0, 0.0, 1.0, 0.0, 0.0, 0.0]),)),
    Contract("ValueError if lambda / B11 <= 0: negative (B indefinite)", (np.array([1.0, 0.0, 1.0, 0.0, 0.0, -1.0]),)),
]


def _cases_known_pp(rng):
    cases = []
    for s in (1.0, -3.0):
        K = _K(rng, skew=False)
        _, _, _, _, Rts = _views(rng, n_views=1, K=K)
        cases.append((_homography(K, Rts[0]) * s, K[0, 2], K[1, 2]))
    K = _K(rng, skew=False)
    cases.append((K @ np.array([[1.0, 0, -3], [0, 1, -2], [0, 0, 20]]), K[0, 2], K[1, 2]))  # fronto-parallel
    return cases


_K_PP = np.array([[900.0, 0.0, 320.0], [0.0, 870.0, 240.0], [0.0, 0.0, 1.0]])
_CONTRACTS_KNOWN_PP = [
    Contract("ValueError for a plane parallel to the image plane (a zero row counts as parallel)",
             (_K_PP @ np.array([[1.0, 0, -3], [0, 1, -2], [0, 0, 20]]), 320.0, 240.0)),
    Contract("ValueError when the sine of the angle between the rows <= 1e-9: just inside (5e-10)",
             (_kpp_rows_parallel(5e-10), 320.0, 240.0)),
    Contract("ValueError when the sine of the angle between the rows <= 1e-9: just outside (2e-9)",
             (_kpp_rows_parallel(2e-9), 320.0, 240.0)),
    Contract("ValueError when the sine of the angle between the rows <= 1e-9: just inside, H scaled by 1e-3",
             (1e-3 * _kpp_rows_parallel(5e-10), 320.0, 240.0)),
    Contract("ValueError when the sine of the angle between the rows <= 1e-9: just outside, H scaled by 1e3",
             (1e3 * _kpp_rows_parallel(2e-9), 320.0, 240.0)),
    Contract("ValueError when the constraints admit no real alpha, beta: one of the two negative",
             (_kpp_no_real("one"), 0.0, 0.0)),
    Contract("ValueError when the constraints admit no real alpha, beta: both negative", (_kpp_no_real("both"), 0.0, 0.0)),
]


def _compare_known_pp(expected, got, args):
    # the null vector of two nearly parallel rows is accurate to about eps / sine
    G = np.array([[1.0, 0.0, -args[1]], [0.0, 1.0, -args[2]], [0.0, 0.0, 1.0]]) @ np.asarray(args[0], float)
    r1, r2 = G[:, 0] * G[:, 1], G[:, 0]**2 - G[:, 1]**2
    sine = np.linalg.norm(np.cross(r1, r2)) / max(np.linalg.norm(r1) * np.linalg.norm(r2), 1e-300)
    return allclose(rtol=1e-7 + 1e-13 / max(sine, 1e-300), atol=1e-7)(expected, got)


def _cases_nearest(rng):
    R = Rotation.random(3, random_state=int(rng.integers(2**31))).as_matrix()
    # the reflection case has distinct singular values (for -R the nearest rotation is not unique)
    return [(R[0] + 0.1 * rng.normal(size=(3, 3)),), (2.5 * R[1],), (R[2] @ np.diag([1.0, 0.7, -0.4]),),
            (R[0] + 0.4 * rng.normal(size=(3, 3)),)]


_R_FIXED = _rot([0.3, -0.2, 0.5], 0.62)
_CONTRACTS_NEAREST = [
    Contract("det(R) = +1 also when det(Q) < 0 (distinct singular values)", (_R_FIXED @ np.diag([1.0, 0.6, -0.3]),)),
    Contract("a rotation is its own nearest rotation", (_R_FIXED,)),
    Contract("ValueError if Q is not 3x3", (np.eye(2),)),
    Contract("ValueError if Q is not finite", (np.where(np.eye(3) > 0, np.nan, 0.0),)),
]


def _cases_extrinsics(rng):
    M, obs, K, _, Rts = _views(rng, n_views=3)
    return [(K, _homography(K, Rts[0])), (K, -5.0 * _homography(K, Rts[1])),
            (K, _homography(K, Rts[2]) * (1 + 1e-3 * rng.normal(size=(3, 3))))]


def _near_pose(tz):
    return np.column_stack([_rot([0.3, -0.2, 0.1], 0.37), [0.05, -0.02, tz]])


_CONTRACTS_EXTRINSICS = [
    Contract("t[2] > 0 at any depth: depth 0.5, H scaled so that 0 < a33 < 1", (_K_FIXED, 0.8 * _K_FIXED @ _near_pose(0.5)[:, [0, 1, 3]])),
    Contract("t[2] > 0 at any depth: depth 0.5, H of negative scale (-1 < a33 < 0)", (_K_FIXED, -0.7 * _K_FIXED @ _near_pose(0.5)[:, [0, 1, 3]])),
    Contract("t[2] > 0: H of any nonzero scale or sign, depth 30", (_K_FIXED, -4e3 * _K_FIXED @ _near_pose(30.0)[:, [0, 1, 3]])),
    Contract("ValueError if a[2, 2] = 0 (the model's origin on the principal plane)",
             (_K_FIXED, _K_FIXED @ np.column_stack([_near_pose(1.0)[:, 0], _near_pose(1.0)[:, 1], [0.1, 0.2, 0.0]]))),
]


def _cases_rodrigues(rng):
    cases = [(rng.normal(size=3) * rng.uniform(0.1, 3),) for _ in range(3)]
    axis = rng.normal(size=3)
    cases += [(np.zeros(3),), (np.array([1e-14, -2e-14, 0.0]),), (np.pi * axis / np.linalg.norm(axis),)]
    return cases


_AXIS = np.array([2.0, -1.0, 2.0]) / 3.0
_CONTRACTS_RODRIGUES = [Contract("equal to cv2.Rodrigues to 1e-12 for every angle: angle 0", (np.zeros(3),))]
for _a, _name in ((1e-12, "1e-12"), (1e-8, "1e-8"), (1e-6, "1e-6"), (1e-4, "1e-4"), (1e-3, "1e-3")):
    for _f in (0.99, 1.01):
        _CONTRACTS_RODRIGUES.append(Contract(
            "equal to cv2.Rodrigues to 1e-12 for every angle (the Taylor switch theta < 1e-3 included): angle %g x %s"
            % (_f, _name), (_f * _a * _AXIS,)))
_CONTRACTS_RODRIGUES += [
    Contract("equal to cv2.Rodrigues to 1e-12 for every angle: angle pi", (np.pi * _AXIS,)),
    Contract("equal to cv2.Rodrigues to 1e-12 for every angle: angle 3 (the Taylor series no longer holds)", (3.0 * _AXIS,)),
    Contract("exactly 3 elements: a (3, 1) column is accepted", (np.array([[0.2], [-0.4], [0.9]]),)),
    Contract("ValueError unless rvec has exactly 3 elements: 2", (np.array([0.1, 0.2]),)),
    Contract("ValueError unless rvec has exactly 3 elements: 4", (np.array([0.1, 0.2, 0.3, 0.0]),)),
]


def _cases_project(rng):
    M, obs, K, k, Rts = _views(rng, n_views=2, dist=(-0.25, 0.2))
    return [(K, k, Rts[0], M), (K, np.zeros(2), Rts[1], M), (K, np.array([0.1, -0.05]), Rts[1], M[:1])]


def _depth_pose(tz):
    return np.column_stack([np.eye(3), [0.0, 0.0, tz]])


_TILT = np.column_stack([_rot([0.0, 1.0, 0.0], 1.2), [0.0, 0.0, 2.0]])
_CONTRACTS_PROJECT = [
    Contract("ValueError if a point has depth Z_c <= 0: exactly 0", (_K_FIXED, np.array([0.1, 0.0]), _depth_pose(0.0), np.array([[0.1, 0.1]]))),
    Contract("ValueError if a point has depth Z_c <= 0: the last of three behind the camera",
             (_K_FIXED, np.zeros(2), _TILT, np.array([[0.0, 0.0], [-1.0, 0.0], [3.0, 0.0]]))),
    Contract("depth Z_c > 0 is in front: depth between 0 and 1", (_K_FIXED, np.array([-0.2, 0.1]), _depth_pose(0.4),
                                                                  np.array([[0.1, 0.1], [-0.05, 0.2]]))),
    Contract("uv (m, 2): one point gives (1, 2)", (_K_FIXED, np.array([-0.2, 0.1]), _depth_pose(10.0), np.array([[1.0, 2.0]]))),
    Contract("ValueError if k does not have exactly 2 entries", (_K_FIXED, np.array([0.1, 0.0, 0.0]), _depth_pose(10.0),
                                                                 np.array([[1.0, 2.0]]))),
]


def _cases_radial(rng):
    M, obs, K, k, Rts = _views(rng, n_views=3, dist=(-0.3, 0.1), noise=0.2)
    M2, obs2, K2, k2, Rts2 = _views(rng, n_views=2, dist=(0.05, 0.0))
    return [(K, Rts, M, obs), (K2, Rts2, M2, obs2)]


def _radial_behind():
    A, Rts, M, obs = _circle_views(0.1)
    # turned by 1.3 rad about y, 2 units away: the points with X > 2 / sin(1.3) are behind the camera
    Rts = np.array([np.column_stack([_rot([0.0, 1.0, 0.0], 1.3), [0.0, 0.0, 2.0]])])
    return A, Rts, M, obs


_CONTRACTS_RADIAL = [
    Contract("ValueError if len(Rts) != len(observed)", (lambda c: (c[0], np.concatenate([c[1], c[1]]), c[2], c[3]))(_circle_views(0.1))),
    Contract("ValueError if a point has depth Z_c <= 0 in a view", _radial_behind()),
    Contract("ValueError if a point has depth Z_c <= 0 in a view: exactly 0 (the board through the camera centre)",
             (lambda c: (c[0], np.array([np.column_stack([np.eye(3), np.zeros(3)])]), c[2], c[3]))(_circle_views(0.1))),
    Contract("k1, k2 inseparable when s2 <= 1e-10 * s1: just inside (5e-11)", _circle_at_ratio(5e-11)),
    Contract("k1, k2 inseparable when s2 <= 1e-10 * s1: just outside (2e-10)", _circle_at_ratio(2e-10)),
    Contract("k1, k2 inseparable when s2 <= 1e-10 * s1: just inside, radii scaled by 1e-1", _circle_at_ratio(5e-11, radius=0.3)),
    Contract("k1, k2 inseparable when s2 <= 1e-10 * s1: just outside, radii scaled by 1e1", _circle_at_ratio(2e-10, radius=30.0)),
    Contract("k1, k2 inseparable when s2 <= 1e-10 * s1: all points at one radius", _circle_views(0.0)),
]


def _compare_radial(expected, got, args):
    # least squares is accurate to about eps * cond(D): near-inseparable fixed cases need that slack
    A, Rts, M, _ = (np.asarray(a, float) for a in args)
    cond = 1.0 / max(_radial_ratio(A, Rts.reshape(-1, 3, 4), M.reshape(-1, 2)), 1e-300)
    return allclose(rtol=1e-7 + 1e-14 * cond, atol=1e-10)(expected, got)


def _cases_rms(rng):
    M, obs, K, k, Rts = _views(rng, n_views=3, dist=(-0.1, 0.05), noise=0.7)
    return [(K, k, Rts, M, obs), (K, np.zeros(2), Rts[:1], M, obs[:1] + 0.5)]


def _rms_fixed():
    M, obs, K, k, Rts = _views(_fixed(7040), n_views=2, dist=(-0.1, 0.05))
    return K, k, Rts, M, obs + np.array([0.3, 0.4])


_CONTRACTS_RMS = [Contract("rms: a float, per-point Euclidean: every point 0.5 px off gives 0.5", _rms_fixed())]


def _cases_refine(rng):
    cases = []
    for zs in (False, True):
        K = _K(rng, skew=not zs)
        M, obs, K, k, Rts = _views(rng, n_views=3, K=K, dist=(-0.2, 0.1), noise=0.3)
        A0 = K + np.array([[10.0, 0.0, -5.0], [0.0, -8.0, 4.0], [0.0, 0.0, 0.0]])
        cases.append((A0, np.zeros(2), Rts, M, obs, zs))
    return cases


def _refine_fixed(zero_skew):
    K = _K(_fixed(7050), skew=not zero_skew)
    # a tilted view, a fronto-parallel one (R = I), and two turned by nearly pi about axes with z > 0 and z < 0
    Rs = [_rot([1.0, 0.5, 0.0], 0.6), np.eye(3), _rot([0.3, 0.2, 1.0], np.pi - 1e-5), _rot([0.4, -0.3, -1.0], np.pi - 2e-5),
          _rot([0.2, -1.0, 0.1], 0.5)]
    M, obs, Rts = _views_with_poses(Rs, K, noise=0.3)
    A0 = K + np.array([[6.0, 0.0, -3.0], [0.0, -5.0, 2.0], [0.0, 0.0, 0.0]])
    return (A0, np.zeros(2), Rts, M, obs, zero_skew)


_CONTRACTS_REFINE = [
    Contract("the minimum of the complete functional; rotations of the start at angle 0 and near pi (both axis signs)",
             _refine_fixed(False)),
    Contract("zero_skew: gamma not estimated, stays 0", _refine_fixed(True)),
]


def _cases_calibrate(rng):
    M, obs, K, k, Rts = _views(rng, n_views=4, dist=(-0.23, 0.19), noise=0.2)
    M2, obs2, *_ = _views(rng, n_views=2, K=_K(rng, skew=False), dist=(-0.2, 0.1), noise=0.1)
    return [(M, obs, False, (640, 480)), (M2, obs2, True, (640, 480)),
            (M2, obs2, False, (640, 480))]                               # the last: ValueError


def _calib_fixed(seed, nv, image_size=(640, 480)):
    M, obs, zs = _few_views(seed, nv)
    return (M, obs, zs, image_size)


_CONTRACTS_CALIBRATE = [
    Contract("ValueError when there are too few views (see solve_b): 2 views with skew", _calib_fixed(4, 2)[:2] + (False, (640, 480))),
    Contract("ValueError when there are too few views (see solve_b): 1 view, zero skew", (_calib_fixed(4, 2)[0], _calib_fixed(4, 2)[1][:1], True, (640, 480))),
    Contract("the fallback start (image centre) when the closed form gives no sane camera: 3 views", _calib_fixed(1, 3)),
    Contract("the fallback start (image centre) when the closed form gives no sane camera: 2 views, zero skew", _calib_fixed(4, 2)),
    Contract("ValueError when neither start gives a sane calibration (principal point outside the image)", _calib_fixed(82, 2)),
    Contract("image_size by default: the smallest image holding every observed point",
             _calib_fixed(1, 3)[:3]),
]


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


def _detect_fixed(extras):
    """A rendered pattern plus distractors that are not squares to keep; registered with its true corners."""
    import cv2
    H = np.array([[34.0, 3.0, 38.0], [-2.0, 33.0, 36.0], [2e-4, -1e-4, 1.0]])
    img, corners = _render(H, blur=0)
    if "speck" in extras:
        img[28:31, 298:301] = 30                                         # 9 px^2 < min_area
    if "border" in extras:
        img[100:130, 0:12] = 30                                          # a dark square cut by the image border
    if "L" in extras:
        img[95:135, 280:290] = 30                                        # an L: 6 vertices, not convex
        img[125:135, 280:312] = 30
    if "triangle" in extras:
        cv2.fillPoly(img, [np.array([[285, 215], [312, 215], [298, 190]], np.int32)], 30)
    img = cv2.GaussianBlur(img, (0, 0), 0.7)
    _TRUE_CORNERS[_digest(img)] = corners
    return (img,)


_CONTRACTS_DETECT = [
    Contract("contours of area below min_area are not squares: a 3 x 3 px speck", _detect_fixed({"speck"})),
    Contract("keep contours whose bounding box does not touch the image border", _detect_fixed({"border"})),
    Contract("keep only 4 convex vertices: an L and a triangle are not squares", _detect_fixed({"L", "triangle"})),
    Contract("shape (0, 2) when nothing is found", (np.full((60, 80), 200, np.uint8),)),
]
_TRUE_CORNERS[_digest(np.full((60, 80), 200, np.uint8))] = np.zeros((0, 2))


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


_CALIB_KEYS = ("start", "A_init", "k_init", "rms_init", "A", "k", "Rts", "rms")


def _compare_calibrate(expected, got, args):
    M, obs, zero_skew = np.asarray(args[0], float), np.asarray(args[1], float), bool(args[2])
    if not isinstance(got, dict) or set(got) != set(_CALIB_KEYS):
        return False, "return a dict with exactly the keys %s, got %s" % (
            list(_CALIB_KEYS), sorted(map(str, got)) if isinstance(got, dict) else short(got))
    if got["start"] != expected["start"]:
        return False, ("result['start']: expected %r, got %r (the fallback from the image centre is used exactly when the "
                       "closed form raises ValueError or its refined result is not sane)" % (expected["start"], got["start"]))
    # the start and the linear distortion estimate are deterministic: compare them directly
    ok, msg = allclose(rtol=1e-5, atol=1e-5)({key: expected[key] for key in _CALIB_KEYS[1:4]},
                                             {key: got[key] for key in _CALIB_KEYS[1:4]})
    if not ok:
        return False, msg + " (the initial values of the start %r)" % expected["start"]
    ok, msg = _same_ml_minimum(expected, got, M, obs, zero_skew, where="the final estimate")
    if not ok:
        return ok, msg
    r = float(np.asarray(got["rms"], float))
    if not abs(r - expected["rms"]) <= 1e-6 * expected["rms"]:
        return False, "result['rms']: expected %.8g (per-point Euclidean RMS of the final estimate), got %.8g" % (
            expected["rms"], r)
    return True, ""


CHECKS = [
    Check("test_hartley_normalisation", "hartley_normalisation", _cases_hartley, custom(_compare_hartley),
          contracts=_CONTRACTS_HARTLEY),
    Check("test_homography_dlt", "homography_dlt", _cases_dlt, custom(_compare_dlt), forbid=NO_CALIBRATION,
          contracts=_CONTRACTS_DLT),
    Check("test_refine_homography", "refine_homography", _cases_refine_h, custom(_compare_refine_h), forbid=NO_CALIBRATION,
          contracts=_CONTRACTS_REFINE_H),
    Check("test_zhang_v", "zhang_v", _cases_v, allclose(rtol=1e-10, atol=1e-9), contracts=_CONTRACTS_V),
    Check("test_solve_b", "solve_b", _cases_solve_b, custom(_compare_b), forbid=NO_CALIBRATION, contracts=_CONTRACTS_SOLVE_B),
    Check("test_intrinsics_from_b", "intrinsics_from_b", _cases_intrinsics_b, allclose(rtol=1e-8, atol=1e-8),
          forbid=NO_CALIBRATION, contracts=_CONTRACTS_INTRINSICS_B),
    Check("test_intrinsics_known_principal_point", "intrinsics_known_principal_point", _cases_known_pp,
          custom(_compare_known_pp), forbid=NO_CALIBRATION, contracts=_CONTRACTS_KNOWN_PP),
    Check("test_nearest_rotation", "nearest_rotation", _cases_nearest, same_rotation(atol=1e-9), contracts=_CONTRACTS_NEAREST),
    Check("test_extrinsics_from_homography", "extrinsics_from_homography", _cases_extrinsics,
          allclose(rtol=1e-8, atol=1e-9), forbid=NO_CALIBRATION, contracts=_CONTRACTS_EXTRINSICS),
    Check("test_rodrigues", "rodrigues", _cases_rodrigues, same_rotation(atol=1e-12), forbid=NO_CALIBRATION,
          contracts=_CONTRACTS_RODRIGUES),
    Check("test_project_points", "project_points", _cases_project, allclose(rtol=1e-9, atol=1e-9), forbid=NO_CALIBRATION,
          contracts=_CONTRACTS_PROJECT),
    Check("test_radial_distortion_linear", "radial_distortion_linear", _cases_radial, custom(_compare_radial),
          forbid=NO_CALIBRATION, contracts=_CONTRACTS_RADIAL),
    Check("test_reprojection_rms", "reprojection_rms", _cases_rms, allclose(rtol=1e-9, atol=1e-12), forbid=NO_CALIBRATION,
          contracts=_CONTRACTS_RMS),
    Check("test_refine_calibration", "refine_calibration", _cases_refine, custom(_compare_refine),
          forbid=NO_CALIBRATION, contracts=_CONTRACTS_REFINE),
    Check("test_calibrate_zhang", "calibrate_zhang", _cases_calibrate, custom(_compare_calibrate),
          forbid=NO_CALIBRATION, contracts=_CONTRACTS_CALIBRATE),
    Check("test_detect_square_corners", "detect_square_corners", _cases_detect, custom(_compare_corners),
          forbid=("cv2.findChessboardCorners", "cv2.findChessboardCornersSB"), contracts=_CONTRACTS_DETECT),
]


# ------------------------------------------------ derivations (graded symbolically) and quick checks
# A derivation's answer is a sympy object; it crosses the wire as an expression tree and is compared
# with the reference's in the grader's process (autograder.symbolic), as a function of the symbols the
# exercise names. A quick check has one case and one answer.
CHECKS += [
    Check(grade_id="test_derive_zhang_v", function="derive_zhang_v", cases=lambda rng: [()],
          compare=symbolic(symbols=("hi1", "hi2", "hi3", "hj1", "hj2", "hj3"))),
    Check(grade_id="test_derive_v0", function="derive_v0", cases=lambda rng: [()],
          compare=symbolic(symbols=("B11", "B12", "B22", "B13", "B23", "B33"))),
    Check(grade_id="test_quick_views_zero_skew", function="quick_views_zero_skew", cases=lambda rng: [()],
          compare=equal()),
    Check(grade_id="test_quick_parallel_planes", function="quick_parallel_planes", cases=lambda rng: [()],
          compare=equal()),
    Check(grade_id="test_quick_rms_noise", function="quick_rms_noise", cases=lambda rng: [()],
          compare=equal()),
]
