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
    return H / H[2, 2]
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
