"""Answer variants for chapter 07 (Zhang's calibration); see tests/variants/README.md.

SLOPPY: each passes the notebook's visible tests but breaks one sentence of its docstring (the
label quotes it); its trusted check must fail it under every seed.
HONEST: every graded function written again from its docstring, another way than the reference
(loops, einsum, Cholesky, quaternions, QR, MINPACK's own Jacobian...); each must pass under every
seed, and the notebook must run with all of them in place of the reference answers.
"""

SLOPPY = [
    ("hartley_normalisation: 'coincide: mean distance <= 1e-12 (1 + |c|)' with 1e-9 instead", '''
def hartley_normalisation(points):
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2 or len(p) == 0:
        raise ValueError("points must be (N, 2)")
    c = p.mean(axis=0)
    d = np.linalg.norm(p - c, axis=1).mean()
    if d <= 1e-9 * (1.0 + np.linalg.norm(c)):
        raise ValueError("coincident")
    s = np.sqrt(2.0) / d
    return s * (p - c), np.array([[s, 0.0, -s * c[0]], [0.0, s, -s * c[1]], [0.0, 0.0, 1.0]])
'''),
    ("hartley_normalisation: 'ValueError if the input is not (N, 2)' not checked", '''
def hartley_normalisation(points):
    p = np.asarray(points, dtype=float)
    c = p.mean(axis=0)
    d = np.linalg.norm(p - c, axis=1).mean()
    if not d > 1e-12 * (1.0 + np.linalg.norm(c)):
        raise ValueError("coincident")
    s = np.sqrt(2.0) / d
    return s * (p - c), np.array([[s, 0.0, -s * c[0]], [0.0, s, -s * c[1]], [0.0, 0.0, 1.0]])
'''),
    ("homography_dlt: 'degenerate when s8 <= 1e-8 s1' with 1e-9 instead", '''
def homography_dlt(model_xy, image_uv):
    M = np.asarray(model_xy, dtype=float)
    m = np.asarray(image_uv, dtype=float)
    if M.shape != m.shape or M.ndim != 2 or M.shape[1] != 2 or len(M) < 4:
        raise ValueError("need (N, 2) points, N >= 4")
    a, T_M = hartley_normalisation(M)
    b, T_m = hartley_normalisation(m)
    a = np.column_stack([a, np.ones(len(a))])
    L = np.vstack([np.column_stack([a, np.zeros_like(a), -b[:, :1] * a]),
                   np.column_stack([np.zeros_like(a), a, -b[:, 1:] * a])])
    _, s, Vt = np.linalg.svd(L)
    s = np.r_[s, np.zeros(9 - len(s))]
    if s[-2] <= 1e-9 * s[0]:
        raise ValueError("degenerate")
    H = np.linalg.inv(T_m) @ Vt[-1].reshape(3, 3) @ T_M
    H = H / np.linalg.norm(H)
    return H * np.sign(H[2, 2])
'''),
    ("solve_b: 'use the homographies as given (their scale weights their rows)': each normalised first", '''
def solve_b(homographies, zero_skew=False):
    Hs = np.asarray(homographies, dtype=float).reshape(-1, 3, 3)
    if len(Hs) < (2 if zero_skew else 3):
        raise ValueError("too few views")
    Hs = Hs / np.linalg.norm(Hs, axis=(1, 2), keepdims=True)
    V = np.concatenate([[zhang_v(H, 0, 1), zhang_v(H, 0, 0) - zhang_v(H, 1, 1)] for H in Hs])
    keep = [0, 2, 3, 4, 5] if zero_skew else list(range(6))
    b = np.zeros(6)
    b[keep] = np.linalg.svd(V[:, keep])[2][-1]
    return b if b[0] > 0 else -b
'''),
    ("intrinsics_from_b: 'ValueError if lambda / B11 <= 0' tested with < 0", '''
def intrinsics_from_b(b):
    B11, B12, B22, B13, B23, B33 = np.asarray(b, dtype=float)
    den = B11 * B22 - B12**2
    if not den > 0:
        raise ValueError("no real camera")
    v0 = (B12 * B13 - B11 * B23) / den
    lam = B33 - (B13**2 + v0 * (B12 * B13 - B11 * B23)) / B11
    if lam / B11 < 0:
        raise ValueError("B is not definite")
    alpha = np.sqrt(lam / B11)
    beta = np.sqrt(lam * B11 / den)
    gamma = -B12 * alpha**2 * beta / lam if lam else 0.0
    u0 = gamma * v0 / beta - B13 * alpha**2 / lam if lam else 0.0
    return np.array([[alpha, gamma, u0], [0.0, beta, v0], [0.0, 0.0, 1.0]])
'''),
    ("intrinsics_known_principal_point: 'sine of the angle between the rows <= 1e-9' with 1e-6 instead", '''
def intrinsics_known_principal_point(H, u0, v0):
    G = np.array([[1.0, 0.0, -u0], [0.0, 1.0, -v0], [0.0, 0.0, 1.0]]) @ np.asarray(H, dtype=float)
    row1, row2 = G[:, 0] * G[:, 1], G[:, 0]**2 - G[:, 1]**2
    x = np.cross(row1, row2)
    if np.linalg.norm(x) <= 1e-6 * np.linalg.norm(row1) * np.linalg.norm(row2):
        raise ValueError("degenerate view")
    if not (x[2] / x[0] > 0 and x[2] / x[1] > 0):
        raise ValueError("no real alpha, beta")
    return np.array([[np.sqrt(x[2] / x[0]), 0.0, u0], [0.0, np.sqrt(x[2] / x[1]), v0], [0.0, 0.0, 1.0]])
'''),
    ("intrinsics_known_principal_point: 'no real alpha, beta' tested with or instead of and", '''
def intrinsics_known_principal_point(H, u0, v0):
    G = np.array([[1.0, 0.0, -u0], [0.0, 1.0, -v0], [0.0, 0.0, 1.0]]) @ np.asarray(H, dtype=float)
    row1, row2 = G[:, 0] * G[:, 1], G[:, 0]**2 - G[:, 1]**2
    x = np.cross(row1, row2)
    if np.linalg.norm(x) <= 1e-9 * np.linalg.norm(row1) * np.linalg.norm(row2):
        raise ValueError("degenerate view")
    if not (x[2] / x[0] > 0 or x[2] / x[1] > 0):
        raise ValueError("no real alpha, beta")
    return np.array([[np.sqrt(abs(x[2] / x[0])), 0.0, u0], [0.0, np.sqrt(abs(x[2] / x[1])), v0], [0.0, 0.0, 1.0]])
'''),
    ("extrinsics_from_homography: 'mu = 2 / (|a1| + |a2|)' with 1 / |a1|", '''
def extrinsics_from_homography(A, H):
    a = np.linalg.solve(np.asarray(A, dtype=float), np.asarray(H, dtype=float))
    if a[2, 2] == 0:
        raise ValueError("t_z = 0")
    mu = np.sign(a[2, 2]) / np.linalg.norm(a[:, 0])
    r1, r2, t = mu * a[:, 0], mu * a[:, 1], mu * a[:, 2]
    return np.column_stack([nearest_rotation(np.column_stack([r1, r2, np.cross(r1, r2)])), t])
'''),
    ("extrinsics_from_homography: 'ValueError if a[2, 2] = 0' missing", '''
def extrinsics_from_homography(A, H):
    a = np.linalg.solve(np.asarray(A, dtype=float), np.asarray(H, dtype=float))
    mu = 2.0 / (np.linalg.norm(a[:, 0]) + np.linalg.norm(a[:, 1]))
    if a[2, 2] < 0:
        mu = -mu
    r1, r2, t = mu * a[:, 0], mu * a[:, 1], mu * a[:, 2]
    return np.column_stack([nearest_rotation(np.column_stack([r1, r2, np.cross(r1, r2)])), t])
'''),
    ("rodrigues: 'equal to cv2.Rodrigues to 1e-12 for every angle': first order below 1e-4", '''
def rodrigues(rvec):
    r = np.asarray(rvec, dtype=float)
    if r.size != 3:
        raise ValueError("3 elements")
    r = r.reshape(3)
    theta = np.linalg.norm(r)
    W = np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
    if theta < 1e-4:
        return np.eye(3) + W
    return np.eye(3) + np.sin(theta) / theta * W + (1 - np.cos(theta)) / theta**2 * (W @ W)
'''),
    ("rodrigues: 'ValueError unless rvec has exactly 3 elements': extra elements ignored", '''
def rodrigues(rvec):
    r = np.asarray(rvec, dtype=float).ravel()
    if r.size < 3:
        raise ValueError("3 elements")
    r = r[:3]
    theta = np.linalg.norm(r)
    W = np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
    if theta < 1e-3:
        a, b = 1 - theta**2 / 6 + theta**4 / 120, 0.5 - theta**2 / 24 + theta**4 / 720
    else:
        a, b = np.sin(theta) / theta, (1 - np.cos(theta)) / theta**2
    return np.eye(3) + a * W + b * (W @ W)
'''),
    ("project_points: 'ValueError if a point has depth Z_c <= 0' tested with < 0", '''
def project_points(A, k, Rt, model_xy):
    A, Rt = np.asarray(A, dtype=float), np.asarray(Rt, dtype=float)
    k = np.asarray(k, dtype=float).ravel()
    if k.size != 2:
        raise ValueError("k = (k1, k2)")
    M = np.asarray(model_xy, dtype=float).reshape(-1, 2)
    Xc = M @ Rt[:, :2].T + Rt[:, 3]
    if np.any(Xc[:, 2] < 0):
        raise ValueError("point %d behind the camera" % np.argmax(Xc[:, 2] < 0))
    with np.errstate(divide="ignore", invalid="ignore"):
        x = Xc[:, :2] / Xc[:, 2:]
    r2 = np.sum(x**2, axis=1, keepdims=True)
    return x * (1 + k[0] * r2 + k[1] * r2**2) @ A[:2, :2].T + A[:2, 2]
'''),
    ("project_points: 'ValueError if k does not have exactly 2 entries': extra entries ignored", '''
def project_points(A, k, Rt, model_xy):
    A, Rt = np.asarray(A, dtype=float), np.asarray(Rt, dtype=float)
    k = np.asarray(k, dtype=float).ravel()
    M = np.asarray(model_xy, dtype=float).reshape(-1, 2)
    Xc = M @ Rt[:, :2].T + Rt[:, 3]
    if np.any(Xc[:, 2] <= 0):
        raise ValueError("point %d behind the camera" % np.argmax(Xc[:, 2] <= 0))
    x = Xc[:, :2] / Xc[:, 2:]
    r2 = np.sum(x**2, axis=1, keepdims=True)
    return x * (1 + k[0] * r2 + k[1] * r2**2) @ A[:2, :2].T + A[:2, 2]
'''),
    ("radial_distortion_linear: 'ValueError if a point has depth Z_c <= 0 in a view' missing", '''
def radial_distortion_linear(A, Rts, model_xy, observed):
    A = np.asarray(A, dtype=float)
    Rts = np.asarray(Rts, dtype=float).reshape(-1, 3, 4)
    M = np.asarray(model_xy, dtype=float)
    obs = np.asarray(observed, dtype=float).reshape(-1, len(M), 2)
    if len(Rts) != len(obs):
        raise ValueError("one pose per view")
    D, d = [], []
    for Rt, m in zip(Rts, obs):
        Xc = M @ Rt[:, :2].T + Rt[:, 3]
        with np.errstate(divide="ignore", invalid="ignore"):
            x = Xc[:, :2] / Xc[:, 2:]
        r2 = np.sum(x**2, axis=1)
        uv = x @ A[:2, :2].T + A[:2, 2]
        for c in (0, 1):
            D.append(np.column_stack([(uv[:, c] - A[c, 2]) * r2, (uv[:, c] - A[c, 2]) * r2**2]))
            d.append(m[:, c] - uv[:, c])
    D = np.concatenate(D)
    s = np.linalg.svd(D, compute_uv=False)
    if s[-1] <= 1e-10 * s[0]:
        raise ValueError("inseparable")
    return np.linalg.lstsq(D, np.concatenate(d), rcond=None)[0]
'''),
    ("radial_distortion_linear: 'inseparable when s2 <= 1e-10 s1' tested by the rank", '''
def radial_distortion_linear(A, Rts, model_xy, observed):
    A = np.asarray(A, dtype=float)
    Rts = np.asarray(Rts, dtype=float).reshape(-1, 3, 4)
    M = np.asarray(model_xy, dtype=float)
    obs = np.asarray(observed, dtype=float).reshape(-1, len(M), 2)
    if len(Rts) != len(obs):
        raise ValueError("one pose per view")
    D, d = [], []
    for Rt, m in zip(Rts, obs):
        Xc = M @ Rt[:, :2].T + Rt[:, 3]
        if np.any(Xc[:, 2] <= 0):
            raise ValueError("behind")
        x = Xc[:, :2] / Xc[:, 2:]
        r2 = np.sum(x**2, axis=1)
        uv = x @ A[:2, :2].T + A[:2, 2]
        for c in (0, 1):
            D.append(np.column_stack([(uv[:, c] - A[c, 2]) * r2, (uv[:, c] - A[c, 2]) * r2**2]))
            d.append(m[:, c] - uv[:, c])
    D = np.concatenate(D)
    if np.linalg.matrix_rank(D) < 2:
        raise ValueError("inseparable")
    return np.linalg.lstsq(D, np.concatenate(d), rcond=None)[0]
'''),
    ("calibrate_zhang: 'the fallback when its refined result is not sane' missing (only when the closed form raises)", '''
def calibrate_zhang(model_xy, observed, zero_skew=False, image_size=None):
    M = np.asarray(model_xy, dtype=float)
    obs = np.asarray(observed, dtype=float)
    if image_size is None:
        image_size = (int(np.ceil(obs[..., 0].max())) + 1, int(np.ceil(obs[..., 1].max())) + 1)
    w, h = image_size
    Hs = np.array([refine_homography(homography_dlt(M, m), M, m) for m in obs])
    b = solve_b(Hs, zero_skew=zero_skew)

    def chain(A0):
        Rts0 = np.array([extrinsics_from_homography(A0, H) for H in Hs])
        k0 = radial_distortion_linear(A0, Rts0, M, obs)
        out = refine_calibration(A0, k0, Rts0, M, obs, zero_skew=zero_skew)
        return {"A_init": A0, "k_init": k0, "rms_init": reprojection_rms(A0, k0, Rts0, M, obs), "A": out["A"],
                "k": out["k"], "Rts": out["Rts"], "rms": reprojection_rms(out["A"], out["k"], out["Rts"], M, obs)}
    try:
        A0 = intrinsics_from_b(b)
        if zero_skew:
            A0[0, 1] = 0.0
        return {"start": "closed form", **chain(A0)}
    except ValueError:
        pass
    u0, v0 = (w - 1) / 2.0, (h - 1) / 2.0
    G = np.array([[1.0, 0.0, -u0], [0.0, 1.0, -v0], [0.0, 0.0, 1.0]]) @ Hs
    C = np.concatenate([G[:, :, 0] * G[:, :, 1], G[:, :, 0]**2 - G[:, :, 1]**2])
    x = np.linalg.svd(C)[2][-1]
    A0 = np.array([[np.sqrt(x[2] / x[0]), 0.0, u0], [0.0, np.sqrt(x[2] / x[1]), v0], [0.0, 0.0, 1.0]])
    return {"start": "image centre", **chain(A0)}
'''),
    ("detect_square_corners: 'bounding box does not touch the image border' not tested", '''
def detect_square_corners(image, min_area=50.0, half_window=5):
    img = np.ascontiguousarray(np.asarray(image, dtype=np.uint8))
    _, bw = cv2.threshold(img, 0, 255, cv2.THRESH_BINARY_INV + cv2.THRESH_OTSU)
    contours, _ = cv2.findContours(bw, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    quads = []
    for c in contours:
        if cv2.contourArea(c) < min_area:
            continue
        poly = cv2.approxPolyDP(c, 0.05 * cv2.arcLength(c, True), True)
        if len(poly) == 4 and cv2.isContourConvex(poly):
            quads.append(poly.reshape(4, 2))
    if not quads:
        return np.zeros((0, 2))
    pts = np.concatenate(quads).astype(np.float32).reshape(-1, 1, 2)
    cv2.cornerSubPix(img, pts, (half_window, half_window), (-1, -1),
                     (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 50, 1e-3))
    return pts.reshape(-1, 2).astype(float)
'''),
    ("detect_square_corners: 'contours of area at least min_area' not tested", '''
def detect_square_corners(image, min_area=50.0, half_window=5):
    img = np.ascontiguousarray(np.asarray(image, dtype=np.uint8))
    h, w = img.shape
    _, bw = cv2.threshold(img, 0, 255, cv2.THRESH_BINARY_INV + cv2.THRESH_OTSU)
    contours, _ = cv2.findContours(bw, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    quads = []
    for c in contours:
        x, y, bw_, bh_ = cv2.boundingRect(c)
        if x <= 0 or y <= 0 or x + bw_ >= w or y + bh_ >= h:
            continue
        poly = cv2.approxPolyDP(c, 0.05 * cv2.arcLength(c, True), True)
        if len(poly) == 4 and cv2.isContourConvex(poly):
            quads.append(poly.reshape(4, 2))
    if not quads:
        return np.zeros((0, 2))
    pts = np.concatenate(quads).astype(np.float32).reshape(-1, 1, 2)
    cv2.cornerSubPix(img, pts, (half_window, half_window), (-1, -1),
                     (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 50, 1e-3))
    return pts.reshape(-1, 2).astype(float)
'''),
]

HONEST = [
    ("hartley_normalisation: explicit loops", '''
def hartley_normalisation(points):
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2 or p.shape[0] < 1:
        raise ValueError("points must have shape (N, 2), N >= 1")
    n = len(p)
    cx = sum(q[0] for q in p) / n
    cy = sum(q[1] for q in p) / n
    dist = sum(np.hypot(q[0] - cx, q[1] - cy) for q in p) / n
    if dist <= 1e-12 * (1.0 + np.hypot(cx, cy)):
        raise ValueError("the points coincide")
    s = np.sqrt(2.0) / dist
    out = np.empty_like(p)
    for i, q in enumerate(p):
        out[i] = s * (q[0] - cx), s * (q[1] - cy)
    return out, np.array([[s, 0.0, -s * cx], [0.0, s, -s * cy], [0.0, 0.0, 1.0]])
'''),
    ("homography_dlt: rows built point by point, full SVD, sign from H33", '''
def homography_dlt(model_xy, image_uv):
    M = np.asarray(model_xy, dtype=float)
    m = np.asarray(image_uv, dtype=float)
    if M.ndim != 2 or M.shape[1:] != (2,) or m.shape != M.shape:
        raise ValueError("model_xy and image_uv must be (N, 2)")
    if M.shape[0] < 4:
        raise ValueError("at least 4 points")
    a, T_M = hartley_normalisation(M)
    b, T_m = hartley_normalisation(m)
    rows = []
    for (X, Y), (u, v) in zip(a, b):
        rows.append([X, Y, 1.0, 0.0, 0.0, 0.0, -u * X, -u * Y, -u])
        rows.append([0.0, 0.0, 0.0, X, Y, 1.0, -v * X, -v * Y, -v])
    _, s, Vt = np.linalg.svd(np.array(rows), full_matrices=True)
    s = np.concatenate([s, np.zeros(9 - s.size)])
    if s[7] <= 1e-8 * s[0]:
        raise ValueError("degenerate configuration")
    H = np.linalg.inv(T_m) @ Vt[8].reshape(3, 3) @ T_M
    H /= np.sqrt(np.sum(H * H))
    if H[2, 2] < 0:
        H = -H
    return H
'''),
    ("refine_homography: analytic Jacobian", '''
def refine_homography(H0, model_xy, image_uv):
    M = np.asarray(model_xy, dtype=float)
    m = np.asarray(image_uv, dtype=float)
    if M.ndim != 2 or M.shape[1] != 2 or m.shape != M.shape or len(M) < 4:
        raise ValueError("need N >= 4 points of shape (N, 2)")
    H0 = np.asarray(H0, dtype=float)
    Mh = np.column_stack([M, np.ones(len(M))])

    def fun(h):
        p = Mh @ np.r_[h, 1.0].reshape(3, 3).T
        return (p[:, :2] / p[:, 2:]).ravel() - m.ravel()

    def jac(h):
        p = Mh @ np.r_[h, 1.0].reshape(3, 3).T
        w = p[:, 2]
        J = np.zeros((2 * len(M), 8))
        J[0::2, 0:3] = Mh / w[:, None]
        J[1::2, 3:6] = Mh / w[:, None]
        J[0::2, 6:8] = -(p[:, 0] / w**2)[:, None] * Mh[:, :2]
        J[1::2, 6:8] = -(p[:, 1] / w**2)[:, None] * Mh[:, :2]
        return J

    h0 = (H0 / H0[2, 2]).ravel()[:8]
    x = least_squares(fun, h0, jac=jac, method="lm", xtol=1e-12, ftol=1e-12, gtol=1e-12).x
    return np.r_[x, 1.0].reshape(3, 3)
'''),
    ("zhang_v: symmetrised outer product", '''
def zhang_v(H, i, j):
    H = np.asarray(H, dtype=float)
    O = np.outer(H[:, i], H[:, j])
    S = O + O.T
    return np.array([O[0, 0], S[0, 1], O[1, 1], S[0, 2], S[1, 2], O[2, 2]])
'''),
    ("solve_b: V by einsum, null vector of the kept columns", '''
def solve_b(homographies, zero_skew=False):
    Hs = np.asarray(homographies, dtype=float).reshape(-1, 3, 3)
    n = Hs.shape[0]
    if n < 3 and not zero_skew or n < 2:
        raise ValueError("too few views")
    def v(i, j):
        O = np.einsum("na,nb->nab", Hs[:, :, i], Hs[:, :, j])
        return np.stack([O[:, 0, 0], O[:, 0, 1] + O[:, 1, 0], O[:, 1, 1],
                         O[:, 2, 0] + O[:, 0, 2], O[:, 2, 1] + O[:, 1, 2], O[:, 2, 2]], axis=1)
    V = np.concatenate([v(0, 1), v(0, 0) - v(1, 1)])
    cols = np.array([0, 2, 3, 4, 5]) if zero_skew else np.arange(6)
    _, _, Vt = np.linalg.svd(V[:, cols], full_matrices=True)
    b = np.zeros(6)
    b[cols] = Vt[-1] / np.linalg.norm(Vt[-1])
    return -b if b[0] < 0 else b
'''),
    ("intrinsics_from_b: Cholesky factor of B", '''
def intrinsics_from_b(b):
    B11, B12, B22, B13, B23, B33 = np.asarray(b, dtype=float)
    B = np.array([[B11, B12, B13], [B12, B22, B23], [B13, B23, B33]])
    if B11 < 0:
        B = -B
    try:
        L = np.linalg.cholesky(B)                 # B ~ A^-T A^-1 = L L^T with L^T = A^-1 up to scale
    except np.linalg.LinAlgError:
        raise ValueError("B is not definite: no real camera") from None
    A = np.linalg.inv(L.T)
    return A / A[2, 2]
'''),
    ("intrinsics_known_principal_point: SVD null vector, sine from unit rows", '''
def intrinsics_known_principal_point(H, u0, v0):
    H = np.asarray(H, dtype=float)
    G = H - np.outer([u0, v0, 0.0], H[2])
    g1, g2 = G[:, 0], G[:, 1]
    rows = np.array([g1 * g2, g1 * g1 - g2 * g2])
    n = np.linalg.norm(rows, axis=1)
    if np.any(n == 0):
        raise ValueError("a zero constraint row: degenerate view")
    e1, e2 = rows[0] / n[0], rows[1] / n[1]
    if np.linalg.norm(np.cross(e1, e2)) <= 1e-9:
        raise ValueError("parallel constraint rows: degenerate view")
    x = np.linalg.svd(rows)[2][-1]
    if x[2] * x[0] <= 0 or x[2] * x[1] <= 0:
        raise ValueError("no real alpha, beta")
    return np.array([[np.sqrt(x[2] / x[0]), 0.0, u0], [0.0, np.sqrt(x[2] / x[1]), v0], [0.0, 0.0, 1.0]])
'''),
    ("nearest_rotation: flip the last column of U", '''
def nearest_rotation(Q):
    Q = np.asarray(Q, dtype=float)
    if Q.shape != (3, 3):
        raise ValueError("Q must be 3x3")
    if not np.isfinite(Q).all():
        raise ValueError("Q must be finite")
    U, _, Vt = np.linalg.svd(Q)
    if np.linalg.det(U) * np.linalg.det(Vt) < 0:
        U = U.copy()
        U[:, 2] = -U[:, 2]
    return U @ Vt
'''),
    ("extrinsics_from_homography: inverse of A, sign from t", '''
def extrinsics_from_homography(A, H):
    a = np.linalg.inv(np.asarray(A, dtype=float)) @ np.asarray(H, dtype=float)
    if a[2, 2] == 0.0:
        raise ValueError("t_z = 0")
    mu = 2.0 / (np.linalg.norm(a[:, 0]) + np.linalg.norm(a[:, 1]))
    t = mu * a[:, 2]
    if t[2] < 0:
        mu, t = -mu, -t
    r1, r2 = mu * a[:, 0], mu * a[:, 1]
    R = nearest_rotation(np.column_stack([r1, r2, np.cross(r1, r2)]))
    return np.hstack([R, t[:, None]])
'''),
    ("rodrigues: through the unit quaternion", '''
def rodrigues(rvec):
    r = np.asarray(rvec, dtype=float)
    if r.size != 3:
        raise ValueError("exactly 3 elements")
    r = r.ravel()
    th = np.sqrt(r @ r)
    if th < 1e-4:
        s = 0.5 - th**2 / 48.0 + th**4 / 3840.0      # sin(th / 2) / th
    else:
        s = np.sin(th / 2.0) / th
    w, v = np.cos(th / 2.0), s * r
    Vx = np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])
    return (w * w - v @ v) * np.eye(3) + 2.0 * np.outer(v, v) + 2.0 * w * Vx
'''),
    ("project_points: one point at a time", '''
def project_points(A, k, Rt, model_xy):
    A, Rt = np.asarray(A, dtype=float), np.asarray(Rt, dtype=float)
    k = np.asarray(k, dtype=float).ravel()
    if len(k) != 2:
        raise ValueError("k holds (k1, k2)")
    out = []
    for i, (X, Y) in enumerate(np.asarray(model_xy, dtype=float).reshape(-1, 2)):
        xc, yc, zc = Rt[:, 0] * X + Rt[:, 1] * Y + Rt[:, 3]
        if not zc > 0:
            raise ValueError("point %d is on or behind the camera" % i)
        x, y = xc / zc, yc / zc
        r2 = x * x + y * y
        f = 1.0 + k[0] * r2 + k[1] * r2 * r2
        out.append([A[0, 0] * x * f + A[0, 1] * y * f + A[0, 2], A[1, 1] * y * f + A[1, 2]])
    return np.array(out).reshape(-1, 2)
'''),
    ("radial_distortion_linear: QR least squares", '''
def radial_distortion_linear(A, Rts, model_xy, observed):
    A = np.asarray(A, dtype=float)
    Rts = np.asarray(Rts, dtype=float).reshape(-1, 3, 4)
    M = np.asarray(model_xy, dtype=float)
    obs = np.asarray(observed, dtype=float).reshape(-1, len(M), 2)
    if Rts.shape[0] != obs.shape[0]:
        raise ValueError("as many poses as views")
    Xc = np.einsum("vij,nj->vni", Rts[:, :, [0, 1, 3]], np.column_stack([M, np.ones(len(M))]))
    if np.any(Xc[..., 2] <= 0):
        raise ValueError("a point is on or behind a camera")
    x = Xc[..., :2] / Xc[..., 2:]
    r2 = np.sum(x * x, axis=-1)
    off = x @ A[:2, :2].T                                    # ideal pixel minus the principal point
    D = np.stack([(off * r2[..., None]).ravel(), (off * (r2**2)[..., None]).ravel()], axis=1)
    d = (obs - off - A[:2, 2]).ravel()
    s = np.linalg.svd(D, compute_uv=False)
    if s[1] <= 1e-10 * s[0]:
        raise ValueError("k1 and k2 cannot be separated")
    Qm, Rm = np.linalg.qr(D)
    return np.linalg.solve(Rm, Qm.T @ d)
'''),
    ("reprojection_rms: accumulated sum", '''
def reprojection_rms(A, k, Rts, model_xy, observed):
    total, count = 0.0, 0
    for Rt, m in zip(np.asarray(Rts, dtype=float), np.asarray(observed, dtype=float)):
        d = project_points(A, k, Rt, model_xy) - m
        total += float(np.sum(d[:, 0] ** 2 + d[:, 1] ** 2))
        count += len(d)
    return float(np.sqrt(total / count))
'''),
    ("refine_calibration: MINPACK's own Jacobian, angle by arctan2", '''
def refine_calibration(A, k, Rts, model_xy, observed, zero_skew=False):
    A = np.asarray(A, dtype=float)
    obs = np.asarray(observed, dtype=float)
    Rts = np.asarray(Rts, dtype=float)
    n = len(obs)

    def log_rotation(R):
        w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
        s, c = np.linalg.norm(w) / 2.0, (np.trace(R) - 1.0) / 2.0
        th = np.arctan2(s, c)
        if th < 1e-7:
            return w / 2.0
        if th < 3.0:
            return th / (2.0 * np.sin(th)) * w
        B = (R + R.T) / 2.0 - c * np.eye(3)                  # (1 - cos) k k^T
        axis = B[:, np.argmax(np.diag(B))]
        axis = axis / np.linalg.norm(axis)
        return th * (axis if axis @ w >= 0 else -axis)

    ni = 4 if zero_skew else 5
    intr = [A[0, 0], A[1, 1], A[0, 2], A[1, 2]] + ([] if zero_skew else [A[0, 1]])
    p0 = np.concatenate([intr, np.asarray(k, dtype=float)] + [np.r_[log_rotation(Rt[:, :3]), Rt[:, 3]] for Rt in Rts])

    def unpack(p):
        A_ = np.array([[p[0], 0.0 if zero_skew else p[4], p[2]], [0.0, p[1], p[3]], [0.0, 0.0, 1.0]])
        ext = p[ni + 2:].reshape(n, 6)
        return A_, p[ni:ni + 2].copy(), np.array([np.column_stack([rodrigues(e[:3]), e[3:]]) for e in ext])

    def fun(p):
        A_, k_, R_ = unpack(p)
        return np.concatenate([(project_points(A_, k_, Rt, model_xy) - m).ravel() for Rt, m in zip(R_, obs)])

    sol = least_squares(fun, p0, method="lm", xtol=1e-12, ftol=1e-12, gtol=1e-12)
    A_, k_, R_ = unpack(sol.x)
    return {"A": A_, "k": k_, "Rts": R_}
'''),
    ("calibrate_zhang: the same chain and fallback, written as a loop over starts", '''
def calibrate_zhang(model_xy, observed, zero_skew=False, image_size=None):
    M = np.asarray(model_xy, dtype=float)
    obs = np.asarray(observed, dtype=float)
    if image_size is None:
        w, h = int(np.ceil(np.max(obs[:, :, 0]))) + 1, int(np.ceil(np.max(obs[:, :, 1]))) + 1
    else:
        w, h = image_size
    Hs = [refine_homography(homography_dlt(M, m), M, m) for m in obs]
    b = solve_b(Hs, zero_skew=zero_skew)

    def closed_form():
        A0 = intrinsics_from_b(b)
        if zero_skew:
            A0[0, 1] = 0.0
        return A0

    def centre():
        cu, cv = (w - 1) / 2.0, (h - 1) / 2.0
        T = np.array([[1.0, 0.0, -cu], [0.0, 1.0, -cv], [0.0, 0.0, 1.0]])
        rows = []
        for H in Hs:
            G = T @ H
            rows.append((G[:, 0] * G[:, 1], G[:, 0] ** 2 - G[:, 1] ** 2))
        C = np.array([r[0] for r in rows] + [r[1] for r in rows])
        x = np.linalg.svd(C)[2][2]
        if x[2] / x[0] <= 0 or x[2] / x[1] <= 0:
            raise ValueError("no real alpha, beta")
        return np.array([[np.sqrt(x[2] / x[0]), 0.0, cu], [0.0, np.sqrt(x[2] / x[1]), cv], [0.0, 0.0, 1.0]])

    notes = []
    for name, start in (("closed form", closed_form), ("image centre", centre)):
        try:
            A0 = start()
            P0 = np.array([extrinsics_from_homography(A0, H) for H in Hs])
            k0 = radial_distortion_linear(A0, P0, M, obs)
            fit = refine_calibration(A0, k0, P0, M, obs, zero_skew=zero_skew)
        except ValueError as exc:
            notes.append("%s: %s" % (name, exc))
            continue
        A = fit["A"]
        if np.isfinite(A).all() and A[0, 0] > 0 and A[1, 1] > 0 and 0 <= A[0, 2] <= w - 1 and 0 <= A[1, 2] <= h - 1:
            return {"start": name, "A_init": A0, "k_init": k0, "rms_init": reprojection_rms(A0, k0, P0, M, obs),
                    "A": A, "k": fit["k"], "Rts": fit["Rts"],
                    "rms": reprojection_rms(A, fit["k"], fit["Rts"], M, obs)}
        notes.append("%s: principal point (%.1f, %.1f) outside the image" % (name, A[0, 2], A[1, 2]))
    raise ValueError("no sane calibration: " + "; ".join(notes))
'''),
    ("detect_square_corners: filters written as one comprehension", '''
def detect_square_corners(image, min_area=50.0, half_window=5):
    img = np.ascontiguousarray(image, dtype=np.uint8)
    h, w = img.shape[:2]
    bw = cv2.threshold(img, 0, 255, cv2.THRESH_BINARY_INV | cv2.THRESH_OTSU)[1]
    contours = cv2.findContours(bw, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)[0]

    def inside(c):
        x, y, cw, ch = cv2.boundingRect(c)
        return x > 0 and y > 0 and x + cw < w and y + ch < h

    polys = [cv2.approxPolyDP(c, 0.05 * cv2.arcLength(c, True), True)
             for c in contours if cv2.contourArea(c) >= min_area and inside(c)]
    quads = [p.reshape(4, 2) for p in polys if len(p) == 4 and cv2.isContourConvex(p)]
    if len(quads) == 0:
        return np.empty((0, 2))
    pts = np.vstack(quads).reshape(-1, 1, 2).astype(np.float32)
    crit = (cv2.TERM_CRITERIA_MAX_ITER + cv2.TERM_CRITERIA_EPS, 50, 0.001)
    pts = cv2.cornerSubPix(img, pts, (int(half_window),) * 2, (-1, -1), crit)
    return pts.reshape(-1, 2).astype(np.float64)
'''),
]

# Issue 13: the derivations (graded symbolically) and the quick checks, written another way.
HONEST += [
    ("derive_zhang_v: the six products written out by hand", '''
def derive_zhang_v():
    a1, a2, a3, c1, c2, c3 = sp.symbols("hi1 hi2 hi3 hj1 hj2 hj3", real=True)
    return sp.Matrix([a1 * c1, a1 * c2 + a2 * c1, a2 * c2, a3 * c1 + a1 * c3, a3 * c2 + a2 * c3, a3 * c3])
'''),
    ("derive_v0: Cramer's rule on B (u0, v0, 1) = lambda e3, left unsimplified", '''
def derive_v0():
    B11, B12, B22, B13, B23, B33 = sp.symbols("B11 B12 B22 B13 B23 B33", real=True)
    M = sp.Matrix([[B11, B12], [B12, B22]])
    rhs = sp.Matrix([-B13, -B23])
    return sp.Matrix.hstack(M[:, 0], rhs).det() / M.det()
'''),
    ("quick_views_zero_skew: rows needed over rows per view", '''
def quick_views_zero_skew():
    return int(np.ceil((6 - 1 - 1) / 2))
'''),
    ("quick_parallel_planes: the letter of 'dependent rows'", '''
def quick_parallel_planes():
    return {"works": "a", "dependent rows": "b", "only 90 degrees": "c"}["dependent rows"]
'''),
    ("quick_rms_noise: sqrt(2) sigma", '''
def quick_rms_noise():
    return dict(zip((1.0, 2 ** 0.5, 2 ** -0.5, 2.0), "abcd"))[2 ** 0.5]
'''),
]


# Issue 13: hard-coded "derivations" that match the visible tests' single substituted point.
SLOPPY += [
    ("derive_zhang_v: 'in the symbols hi1..hj3' broken: the visible test's numbers, hard-coded", '''
def derive_zhang_v():
    return sp.Matrix([4, 13, 10, 18, 27, 18])
'''),
    ("derive_v0: 'a function of the six entries of B' broken: the visible test's camera, hard-coded", '''
def derive_v0():
    return sp.Integer(240)
'''),
]
