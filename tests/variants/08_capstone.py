"""Answer variants of chapter 08 (see README.md): sloppy ones break one docstring sentence each."""

SLOPPY = [
    ("ransac_iterations: no ValueError when w**s underflows to 0", '''
def ransac_iterations(confidence, inlier_ratio, sample_size):
    p, w = float(confidence), float(inlier_ratio)
    if not 0.0 < p < 1.0 or not 0.0 < w <= 1.0 or int(sample_size) != sample_size or sample_size < 1:
        raise ValueError("bad arguments")
    q = w ** int(sample_size)
    if q == 1.0:
        return 1
    return int(np.ceil(np.log1p(-p) / np.log1p(-q)))
'''),
    ("homography_dlt: no degeneracy threshold on the second-smallest singular value", '''
def homography_dlt(model_xy, image_uv):
    M = np.asarray(model_xy, dtype=float)
    m = np.asarray(image_uv, dtype=float)
    if M.ndim != 2 or M.shape[1] != 2 or M.shape != m.shape or len(M) < 4:
        raise ValueError("bad input")
    def similarity(p):
        c = p.mean(axis=0)
        d = np.linalg.norm(p - c, axis=1).mean()
        if d == 0:
            raise ValueError("all points coincide")
        s = np.sqrt(2.0) / d
        return np.array([[s, 0.0, -s * c[0]], [0.0, s, -s * c[1]], [0.0, 0.0, 1.0]])
    TM, Tm = similarity(M), similarity(m)
    Mn = M @ TM[:2, :2].T + TM[:2, 2]
    mn = m @ Tm[:2, :2].T + Tm[:2, 2]
    X, Y, u, v = Mn[:, 0], Mn[:, 1], mn[:, 0], mn[:, 1]
    z, o = np.zeros(len(M)), np.ones(len(M))
    L = np.concatenate([np.column_stack([X, Y, o, z, z, z, -u * X, -u * Y, -u]),
                        np.column_stack([z, z, z, X, Y, o, -v * X, -v * Y, -v])])
    _, sv, Vt = np.linalg.svd(L)
    if sv[-2] < 1e-12 * sv[0]:
        raise ValueError("degenerate")
    H = np.linalg.inv(Tm) @ Vt[-1].reshape(3, 3) @ TM
    H = H / np.linalg.norm(H)
    return -H if H[2, 2] < 0 else H
'''),
    ("project_points: a point with Z_c = 0 does not raise (only Z_c < 0 does)", '''
def project_points(K, dist, rvec, tvec, X):
    K = np.asarray(K, dtype=float)
    d = np.asarray(dist, dtype=float).ravel()
    X = np.asarray(X, dtype=float)
    if K.shape != (3, 3) or d.shape != (5,) or X.ndim != 2 or X.shape[1] != 3:
        raise ValueError("shapes")
    R = cv2.Rodrigues(np.asarray(rvec, dtype=float).reshape(3, 1))[0]
    Xc = X @ R.T + np.asarray(tvec, dtype=float).ravel()
    if np.any(Xc[:, 2] < 0):
        raise ValueError("behind")
    with np.errstate(divide="ignore", invalid="ignore"):
        x, y = Xc[:, 0] / Xc[:, 2], Xc[:, 1] / Xc[:, 2]
    k1, k2, p1, p2, k3 = d
    r2 = x * x + y * y
    radial = 1 + k1 * r2 + k2 * r2**2 + k3 * r2**3
    xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x)
    yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y
    return np.column_stack([K[0, 0] * xd + K[0, 1] * yd + K[0, 2], K[1, 1] * yd + K[1, 2]])
'''),
    ("blur_measure: no binomial smoothing before the derivatives", '''
def blur_measure(image):
    I = np.asarray(image, dtype=float)
    if I.ndim != 2 or min(I.shape) < 5:
        raise ValueError("small")
    J = I[1:-1, 1:-1]
    c = J[1:-1, 1:-1]
    gx = (J[1:-1, 2:] - J[1:-1, :-2]) / 2
    gy = (J[2:, 1:-1] - J[:-2, 1:-1]) / 2
    lap = J[2:, 1:-1] + J[:-2, 1:-1] + J[1:-1, 2:] + J[1:-1, :-2] - 4 * c
    G, L = float(np.sum(gx**2 + gy**2)), float(np.sum(lap**2))
    if G == 0:
        raise ValueError("flat")
    return float("inf") if L == 0 else float(np.sqrt(G / (2 * L)))
'''),
    ("corner_coverage: the right and bottom edges u = w - 0.5, v = h - 0.5 counted as inside", '''
def corner_coverage(corners, image_size, grid=(8, 6)):
    w, h = image_size
    cols, rows = grid
    if w <= 0 or h <= 0 or cols < 1 or rows < 1:
        raise ValueError("positive")
    pts = [np.asarray(c, dtype=float).reshape(-1, 2) for c in corners]
    if any(np.size(c) and np.asarray(c).shape[-1] != 2 for c in corners):
        raise ValueError("(m, 2)")
    P = np.concatenate(pts) if pts else np.zeros((0, 2))
    u, v = P[:, 0] + 0.5, P[:, 1] + 0.5
    ok = (u >= 0) & (u <= w) & (v >= 0) & (v <= h)
    j = np.minimum(np.floor(u[ok] * cols / w).astype(int), cols - 1)
    i = np.minimum(np.floor(v[ok] * rows / h).astype(int), rows - 1)
    counts = np.zeros((rows, cols), dtype=int)
    np.add.at(counts, (i, j), 1)
    return counts
'''),
    ("reject_outlier_views: keeps rms < threshold instead of <= (all views rejected when MAD = 0)", '''
def reject_outlier_views(per_view_rms, k=3.0):
    r = np.asarray(per_view_rms, dtype=float).ravel()
    if len(r) < 3 or not k > 0 or not np.all(np.isfinite(r)) or np.any(r < 0):
        raise ValueError("bad input")
    med = np.median(r)
    return r < med + k * 1.4826 * np.median(np.abs(r - med))
'''),
]

HONEST = [
    ("ransac_iterations with math.log1p and math.ceil", '''
def ransac_iterations(confidence, inlier_ratio, sample_size):
    import math
    if not (0 < confidence < 1) or not (0 < inlier_ratio <= 1):
        raise ValueError("p in (0, 1), w in (0, 1]")
    if sample_size != int(sample_size) or sample_size < 1:
        raise ValueError("s >= 1 integer")
    q = float(inlier_ratio) ** int(sample_size)
    if q == 0.0:
        raise ValueError("underflow")
    return 1 if q == 1.0 else int(math.ceil(math.log1p(-confidence) / math.log1p(-q)))
'''),
    ("board_tilt through the normal's angle with the optical axis, einsum", '''
def board_tilt(rvecs):
    r = np.asarray(rvecs, dtype=float)
    normals = np.array([cv2.Rodrigues(v.reshape(3, 1))[0] @ [0.0, 0.0, 1.0] for v in r.reshape(-1, 3)])
    c = np.abs(np.einsum("ij,j->i", normals, [0.0, 0.0, 1.0]))
    out = np.arccos(np.minimum(c, 1.0))
    return float(out[0]) if r.ndim == 1 else out
'''),
    ("corner_coverage with a loop over the corners", '''
def corner_coverage(corners, image_size, grid=(8, 6)):
    w, h = image_size
    cols, rows = grid
    if not (w > 0 and h > 0 and cols >= 1 and rows >= 1 and int(cols) == cols and int(rows) == rows):
        raise ValueError("positive sizes")
    counts = np.zeros((int(rows), int(cols)), dtype=int)
    for c in corners:
        c = np.asarray(c, dtype=float)
        if c.size == 0:
            continue
        if c.ndim != 2 or c.shape[1] != 2:
            raise ValueError("(m, 2)")
        for u, v in c:
            if -0.5 <= u < w - 0.5 and -0.5 <= v < h - 0.5:
                counts[int((v + 0.5) * rows // h), int((u + 0.5) * cols // w)] += 1
    return counts
'''),
    ("reject_outlier_views with np.percentile", '''
def reject_outlier_views(per_view_rms, k=3.0):
    r = np.array(per_view_rms, dtype=float).reshape(-1)
    if r.size < 3:
        raise ValueError("n >= 3")
    if k <= 0:
        raise ValueError("k > 0")
    if np.isnan(r).any() or np.isinf(r).any() or (r < 0).any():
        raise ValueError("finite, >= 0")
    med = np.percentile(r, 50)
    return r <= med + k * 1.4826 * np.percentile(np.abs(r - med), 50)
'''),
    ("project_points with homogeneous K multiplication", '''
def project_points(K, dist, rvec, tvec, X):
    K = np.asarray(K, dtype=float)
    d = np.asarray(dist, dtype=float).reshape(-1)
    X = np.asarray(X, dtype=float)
    if K.shape != (3, 3) or d.size != 5 or X.ndim != 2 or X.shape[1] != 3:
        raise ValueError("K (3, 3), dist (5,), X (N, 3)")
    Xc = (cv2.Rodrigues(np.asarray(rvec, float).reshape(3, 1))[0] @ X.T).T + np.ravel(tvec)
    if (Xc[:, 2] <= 0).any():
        raise ValueError("behind the camera")
    x, y = Xc[:, 0] / Xc[:, 2], Xc[:, 1] / Xc[:, 2]
    r2 = x**2 + y**2
    radial = 1 + d[0] * r2 + d[1] * r2**2 + d[4] * r2**3
    xd = x * radial + 2 * d[2] * x * y + d[3] * (r2 + 2 * x**2)
    yd = y * radial + d[2] * (r2 + 2 * y**2) + 2 * d[3] * x * y
    p = np.column_stack([xd, yd, np.ones(len(X))]) @ K.T
    return p[:, :2] / p[:, 2:]
'''),
]

# The nine other graded functions and the three quick checks (issue 13: every graded function has an
# honest variant), each written from its docstring another way than the reference.
HONEST += [
    ("homography_dlt: rows from the cross product m x (H M) in a loop, H by solve", '''
def homography_dlt(model_xy, image_uv):
    M = np.array(model_xy, dtype=float)
    m = np.array(image_uv, dtype=float)
    if M.ndim != 2 or M.shape[1] != 2 or m.shape != M.shape:
        raise ValueError("(N, 2) and (N, 2) expected")
    if M.shape[0] < 4:
        raise ValueError("N >= 4")

    def normaliser(p):
        centre = p.sum(axis=0) / len(p)
        spread = np.mean(np.sqrt(((p - centre) ** 2).sum(axis=1)))
        if not spread > 0:
            raise ValueError("coincident points")
        k = np.sqrt(2.0) / spread
        T = np.eye(3)
        T[0, 0] = T[1, 1] = k
        T[:2, 2] = -k * centre
        return T

    TM, Tm = normaliser(M), normaliser(m)
    rows = []
    for (X, Y), (u, v) in zip(M, m):
        a = TM @ np.array([X, Y, 1.0])
        b = Tm @ np.array([u, v, 1.0])
        rows.append(np.concatenate([np.zeros(3), -b[2] * a, b[1] * a]))
        rows.append(np.concatenate([b[2] * a, np.zeros(3), -b[0] * a]))
    _, s, Vt = np.linalg.svd(np.array(rows))
    if s[-2] <= 1e-8 * s[0]:
        raise ValueError("degenerate")
    H = np.linalg.solve(Tm, Vt[-1].reshape(3, 3) @ TM)
    return np.sign(H[2, 2] or 1.0) * H / np.sqrt(np.sum(H * H))
'''),
    ("ransac_homography: samples by permutation, a counter of consensus sizes", '''
def ransac_homography(model_xy, image_uv, threshold, confidence=0.99, seed=0, max_iterations=1000):
    M = np.asarray(model_xy, dtype=float)
    m = np.asarray(image_uv, dtype=float)
    if M.ndim != 2 or M.shape[1] != 2 or m.shape != M.shape or len(M) < 4:
        raise ValueError("(N, 2) and (N, 2) with N >= 4 expected")
    if not threshold > 0:
        raise ValueError("threshold > 0")
    n = len(M)
    rng = np.random.default_rng(seed)
    Mh = np.column_stack([M, np.ones(n)])

    def consensus(H):
        p = Mh @ H.T
        e = np.full(n, np.inf)
        ok = p[:, 2] != 0
        e[ok] = np.hypot(p[ok, 0] / p[ok, 2] - m[ok, 0], p[ok, 1] / p[ok, 2] - m[ok, 1])
        return e < threshold

    best_count, best_set, budget, drawn = 0, None, int(max_iterations), 0
    while drawn < budget:
        drawn += 1
        sample = rng.permutation(n)[:4]
        try:
            H = homography_dlt(M[sample], m[sample])
        except ValueError:
            continue
        inl = consensus(H)
        if int(inl.sum()) > best_count:
            best_count, best_set = int(inl.sum()), inl
            budget = min(int(max_iterations), ransac_iterations(confidence, best_count / n, 4))
    if best_count < 4:
        raise ValueError("no sample with 4 inliers")
    final = consensus(homography_dlt(M[best_set], m[best_set]))
    if final.sum() < 4:
        raise ValueError("the consensus set shrank")
    return {"H": homography_dlt(M[final], m[final]), "inliers": final, "iterations": drawn}
'''),
    ("pnp_dlt: the design matrix row by row, the sign fixed on P before the SVD", '''
def pnp_dlt(object_xyz, image_uv, K):
    X = np.asarray(object_xyz, dtype=float)
    uv = np.asarray(image_uv, dtype=float)
    if X.ndim != 2 or X.shape[1] != 3 or uv.ndim != 2 or uv.shape != (X.shape[0], 2):
        raise ValueError("(N, 3) and (N, 2) expected")
    if X.shape[0] < 6:
        raise ValueError("N >= 6")
    c = X.mean(axis=0)
    D = X - c
    sv = np.linalg.svd(D, compute_uv=False)
    if sv[2] < 1e-6 * sv[0]:
        raise ValueError("coplanar")
    s = np.sqrt(3.0) / np.mean(np.linalg.norm(D, axis=1))
    T = np.eye(4)
    T[:3, :3] *= s
    T[:3, 3] = -s * c
    Kinv = np.linalg.inv(np.asarray(K, dtype=float))
    rows = []
    for Xi, (u, v) in zip(X, uv):
        x = Kinv @ np.array([u, v, 1.0])
        x = x / x[2]
        Xh = T @ np.append(Xi, 1.0)
        rows.append(np.concatenate([Xh, np.zeros(4), -x[0] * Xh]))
        rows.append(np.concatenate([np.zeros(4), Xh, -x[1] * Xh]))
    P = np.linalg.svd(np.array(rows))[2][-1].reshape(3, 4) @ T
    if np.linalg.det(P[:, :3]) < 0:
        P = -P
    U, S, Vt = np.linalg.svd(P[:, :3])
    return np.hstack([U @ Vt, P[:, 3:] / S.mean()])
'''),
    ("refine_pose: depths tested directly instead of catching project_points' error", '''
def refine_pose(K, dist, rvec0, tvec0, object_xyz, image_uv):
    X = np.asarray(object_xyz, dtype=float)
    uv = np.asarray(image_uv, dtype=float)
    if X.ndim != 2 or X.shape[1] != 3 or uv.shape != (X.shape[0], 2):
        raise ValueError("(N, 3) and (N, 2) expected")
    if X.shape[0] < 3:
        raise ValueError("N >= 3")
    start = np.concatenate([np.ravel(rvec0), np.ravel(tvec0)]).astype(float)
    project_points(K, dist, start[:3], start[3:], X)

    def f(q):
        R = cv2.Rodrigues(q[:3].reshape(3, 1))[0]
        if np.any(X @ R[2] + q[5] <= 0):
            return np.full(2 * len(X), 1e6)
        return (project_points(K, dist, q[:3], q[3:], X) - uv).reshape(-1)

    q = least_squares(f, start, method="lm", xtol=1e-12, ftol=1e-12, gtol=1e-12).x
    r = project_points(K, dist, q[:3], q[3:], X) - uv
    return {"rvec": q[:3], "tvec": q[3:], "rms": float(np.sqrt(np.mean(np.sum(r ** 2, axis=1))))}
'''),
    ("ar_cube: outward normals as (face centre - cube centre) in camera coordinates", '''
def ar_cube(K, dist, rvec, tvec, origin, side):
    if not side > 0:
        raise ValueError("side > 0")
    ox, oy = np.ravel(np.asarray(origin, dtype=float))
    square = [(0, 0), (1, 0), (1, 1), (0, 1)]
    corners = np.array([[ox + side * a, oy + side * b, -side * h] for h in (0, 1) for a, b in square])
    uv = project_points(K, dist, rvec, tvec, corners)
    R = cv2.Rodrigues(np.asarray(rvec, dtype=float).reshape(3, 1))[0]
    Xc = (R @ corners.T).T + np.ravel(np.asarray(tvec, dtype=float))
    middle = Xc.mean(axis=0)
    faces = ((0, 1, 2, 3), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7))
    visible = []
    for f in faces:
        centre = Xc[list(f)].mean(axis=0)
        visible.append(bool(np.dot(centre - middle, centre) < 0))
    return {"uv": uv, "visible": np.array(visible)}
'''),
    ("blur_measure with scipy.signal.convolve2d (valid mode)", '''
def blur_measure(image):
    from scipy.signal import convolve2d
    I = np.asarray(image, dtype=np.float64)
    if I.ndim != 2 or I.shape[0] < 5 or I.shape[1] < 5:
        raise ValueError("a 2-D image of at least 5 x 5")
    b = np.array([1.0, 2.0, 1.0]) / 4.0
    J = convolve2d(I, np.outer(b, b), mode="valid")
    gx = convolve2d(J, np.array([[0.5, 0.0, -0.5]]), mode="valid")[1:-1]
    gy = convolve2d(J, np.array([[0.5], [0.0], [-0.5]]), mode="valid")[:, 1:-1]
    lap = convolve2d(J, np.array([[0.0, 1.0, 0.0], [1.0, -4.0, 1.0], [0.0, 1.0, 0.0]]), mode="valid")
    G = float((gx ** 2).sum() + (gy ** 2).sum())
    L = float((lap ** 2).sum())
    if G == 0:
        raise ValueError("flat image")
    return float("inf") if L == 0 else float(np.sqrt(G / (2.0 * L)))
'''),
    ("calibrate_planar: Zhang's constraints by einsum over a basis of B, intrinsics from B = A^-T A^-1 directly, "
     "MINPACK's own finite differences", '''
def calibrate_planar(object_points, image_points, image_size):
    n = len(object_points)
    if n < 3 or n != len(image_points):
        raise ValueError("3 or more views, matched lists")
    if not (image_size[0] > 0 and image_size[1] > 0):
        raise ValueError("positive image size")
    objs, imgs = [], []
    for o, q in zip(object_points, image_points):
        o, q = np.asarray(o, dtype=float), np.asarray(q, dtype=float)
        if o.ndim != 2 or o.shape[1] != 3 or q.ndim != 2 or q.shape != (o.shape[0], 2) or o.shape[0] < 4:
            raise ValueError("(m, 3) and (m, 2), m >= 4")
        objs.append(o)
        imgs.append(q)
    Hs = [homography_dlt(o[:, :2], q) for o, q in zip(objs, imgs)]
    # b = (B11, B13, B22, B23, B33): B = sum_k b_k E_k, symmetric, zero skew
    E = np.zeros((5, 3, 3))
    for k, (i, j) in enumerate([(0, 0), (0, 2), (1, 1), (1, 2), (2, 2)]):
        E[k, i, j] = E[k, j, i] = 1.0
    rows = []
    for H in Hs:
        h1, h2 = H[:, 0], H[:, 1]
        rows.append(np.einsum("i,kij,j->k", h1, E, h2))
        rows.append(np.einsum("i,kij,j->k", h1, E, h1) - np.einsum("i,kij,j->k", h2, E, h2))
    B11, B13, B22, B23, B33 = np.linalg.svd(np.array(rows))[2][-1]
    if not B11 * B22 > 0:
        raise ValueError("no real camera")
    if B11 < 0:
        B11, B13, B22, B23, B33 = -B11, -B13, -B22, -B23, -B33
    lam = B33 - B13 ** 2 / B11 - B23 ** 2 / B22
    if not lam > 0:
        raise ValueError("no real camera")
    fx, fy, u0, v0 = np.sqrt(lam / B11), np.sqrt(lam / B22), -B13 / B11, -B23 / B22
    A = np.array([[fx, 0.0, u0], [0.0, fy, v0], [0.0, 0.0, 1.0]])
    p0 = [fx, fy, u0, v0, 0.0, 0.0, 0.0, 0.0, 0.0]
    for H in Hs:
        G = np.linalg.solve(A, H)
        mu = 2.0 / (np.linalg.norm(G[:, 0]) + np.linalg.norm(G[:, 1]))
        if mu * G[2, 2] < 0:
            mu = -mu
        r1, r2 = mu * G[:, 0], mu * G[:, 1]
        U, _, Vt = np.linalg.svd(np.column_stack([r1, r2, np.cross(r1, r2)]))
        R = U @ np.diag([1.0, 1.0, np.sign(np.linalg.det(U @ Vt))]) @ Vt
        p0 += list(cv2.Rodrigues(R)[0].ravel()) + list(mu * G[:, 2])
    p0 = np.array(p0)
    m_total = sum(len(o) for o in objs)
    if 2 * m_total <= len(p0):
        raise ValueError("no more residuals than parameters")

    def residuals(p):
        Kp = np.array([[p[0], 0.0, p[2]], [0.0, p[1], p[3]], [0.0, 0.0, 1.0]])
        out = []
        for i, (o, q) in enumerate(zip(objs, imgs)):
            e = p[9 + 6 * i: 15 + 6 * i]
            try:
                out.append((project_points(Kp, p[4:9], e[:3], e[3:], o) - q).ravel())
            except ValueError:
                out.append(np.full(2 * len(o), 1e6))
        return np.concatenate(out)

    p = least_squares(residuals, p0, method="lm", xtol=1e-12, ftol=1e-12, gtol=1e-12).x
    f = residuals(p)
    J = np.empty((len(f), len(p)))
    for c in range(len(p)):
        h = 1e-6 * max(1.0, abs(p[c]))
        d = np.zeros(len(p))
        d[c] = h
        J[:, c] = (residuals(p + d) - residuals(p - d)) / (2 * h)
    sigma2 = float(f @ f) / (len(f) - len(p))
    std = np.sqrt(sigma2 * np.diag(np.linalg.inv(J.T @ J))[:9])
    per_view, start = [], 0
    for o in objs:
        r = f[start: start + 2 * len(o)].reshape(-1, 2)
        per_view.append(np.sqrt(np.mean(np.sum(r ** 2, axis=1))))
        start += 2 * len(o)
    ext = p[9:].reshape(n, 6)
    return {"K": np.array([[p[0], 0.0, p[2]], [0.0, p[1], p[3]], [0.0, 0.0, 1.0]]), "dist": p[4:9].copy(),
            "rvecs": ext[:, :3].copy(), "tvecs": ext[:, 3:].copy(),
            "rms": float(np.sqrt(np.sum(f ** 2) / m_total)), "per_view_rms": np.array(per_view), "std": std}
'''),
    ("calibrate_charuco: ids checked with a set, views gathered in one pass", '''
def calibrate_charuco(board_corners, ids_list, corners_list, image_size, min_corners=6):
    board = np.asarray(board_corners, dtype=float)
    if not min_corners >= 4:
        raise ValueError("min_corners >= 4")
    if len(ids_list) != len(corners_list):
        raise ValueError("as many id arrays as corner arrays")
    usable = []
    for ids, pix in zip(ids_list, corners_list):
        ids = [int(k) for k in np.ravel(ids)]
        pix = np.asarray(pix, dtype=float).reshape(-1, 2)
        if len(ids) != len(pix):
            raise ValueError("ids and corners differ")
        if len(set(ids)) != len(ids) or any(k < 0 or k >= len(board) for k in ids):
            raise ValueError("bad ids")
        view = None
        if len(ids) >= min_corners:
            try:
                homography_dlt(board[ids, :2], pix)
                view = (board[ids], pix)
            except ValueError:
                pass
        usable.append(view)
    views = [v for v in usable if v is not None]
    if len(views) < 3:
        raise ValueError("fewer than 3 usable views")
    result = calibrate_planar([v[0] for v in views], [v[1] for v in views], image_size)
    result["used"] = np.array([v is not None for v in usable], dtype=bool)
    return result
'''),
    ("predict_fx_std: the whole stacked Jacobian by central differences, (J^T J)^-1 e0 by solve", '''
def predict_fx_std(K, dist, rvecs, tvecs, object_xyz, candidate_rvecs, candidate_tvecs, sigma):
    R = np.asarray(rvecs, dtype=float).reshape(-1, 3)
    T = np.asarray(tvecs, dtype=float).reshape(-1, 3)
    CR = np.asarray(candidate_rvecs, dtype=float).reshape(-1, 3)
    CT = np.asarray(candidate_tvecs, dtype=float).reshape(-1, 3)
    if len(R) < 2 or len(R) != len(T) or len(CR) != len(CT):
        raise ValueError("n >= 2 and matching shapes")
    if not sigma > 0:
        raise ValueError("sigma > 0")
    X = np.asarray(object_xyz, dtype=float)
    K = np.asarray(K, dtype=float)
    base = np.concatenate([[K[0, 0], K[1, 1], K[0, 2], K[1, 2]], np.ravel(dist)])

    def fx_std(rs, ts):
        n = len(rs)
        p = np.concatenate([base] + [np.concatenate([r, t]) for r, t in zip(rs, ts)])

        def res(q):
            Kq = np.array([[q[0], 0.0, q[2]], [0.0, q[1], q[3]], [0.0, 0.0, 1.0]])
            return np.concatenate([project_points(Kq, q[4:9], q[9 + 6 * i: 12 + 6 * i], q[12 + 6 * i: 15 + 6 * i], X).ravel()
                                   for i in range(n)])

        J = np.empty((2 * len(X) * n, len(p)))
        for c in range(len(p)):
            e = np.zeros(len(p))
            e[c] = 1e-6 * max(1.0, abs(p[c]))
            J[:, c] = (res(p + e) - res(p - e)) / (2 * e[c])
        unit = np.zeros(len(p))
        unit[0] = 1.0
        return float(sigma * np.sqrt(np.linalg.solve(J.T @ J, unit)[0]))

    current = fx_std(R, T)
    return {"current": current,
            "with_candidate": np.array([fx_std(np.vstack([R, r]), np.vstack([T, t])) for r, t in zip(CR, CT)])}
'''),
    ("quick_ransac_samples: the letter of about 70", '''
def quick_ransac_samples():
    return {2: "a", 10: "b", 70: "c", 1200: "d"}[70]
'''),
    ("quick_flagged_photos: the letter of 'blurred and a good one'", '''
def quick_flagged_photos():
    return "abcd"[1]
'''),
    ("quick_tilt_free: the letter of 'fronto-parallel'", '''
def quick_tilt_free():
    return chr(ord("a"))
'''),
]

HONEST += [
    ("derive_expected_samples: q times the derivative of the geometric series at x = 1 - q", '''
def derive_expected_samples():
    w, s = sp.Symbol("w", positive=True), sp.Symbol("s", positive=True)
    x = sp.Symbol("x")
    q = w ** s
    # sum_k k x^(k-1) = d/dx sum_k x^k = d/dx 1 / (1 - x), for |x| < 1
    return sp.simplify(q * sp.diff(1 / (1 - x), x).subs(x, 1 - q))
'''),
]
