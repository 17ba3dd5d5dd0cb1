"""Answer variants for chapter 03 (tests/variants/README.md).

SLOPPY: each breaks one sentence of its docstring's contract while looking plausible (most pass the
visible tests); its check must fail under every seed. HONEST: each graded function written again from
its docstring, another way than the reference; each must pass under every seed and the notebook's demos
must run with all of them in place.
"""

SLOPPY = [
    ("intrinsics_from_skew_angle: rejects angles near 0 and pi that are in (0, pi)", '''
def intrinsics_from_skew_angle(alpha, beta, theta, u0, v0):
    if not (1e-3 < theta < np.pi - 1e-3):
        raise ValueError("theta out of range")
    return np.array([[alpha, -alpha / np.tan(theta), u0], [0.0, beta / np.sin(theta), v0], [0.0, 0.0, 1.0]])
'''),
    ("project: depth from the sign of P[2, 2] instead of sign(det P[:, :3])", '''
def project(P, X):
    P = np.asarray(P, float)
    X = np.asarray(X, float).reshape(-1, 3)
    x = np.column_stack([X, np.ones(len(X))]) @ P.T
    depth = np.sign(P[2, 2]) * x[:, 2]
    if np.any(depth <= 0):
        raise ValueError("behind the camera")
    return x[:, :2] / x[:, 2:3]
'''),
    ("project: points behind the camera returned (only w == 0 raises), the old contract", '''
def project(P, X):
    P = np.asarray(P, float)
    X = np.asarray(X, float).reshape(-1, 3)
    x = np.column_stack([X, np.ones(len(X))]) @ P.T
    if np.any(x[:, 2] == 0):
        raise ValueError("on the principal plane")
    return x[:, :2] / x[:, 2:3]
'''),
    ("optical_centre: tests the determinant instead of the stated singular-value ratio", '''
def optical_centre(P):
    P = np.asarray(P, float)
    if abs(np.linalg.det(P[:, :3])) < 1e-12:
        raise ValueError("singular")
    _, _, Vt = np.linalg.svd(P)
    return Vt[-1][:3] / Vt[-1][3]
'''),
    ("dlt_system: does not check that uv has two columns", '''
def dlt_system(X, uv):
    X = np.asarray(X, float)
    uv = np.asarray(uv, float)
    if X.ndim != 2 or X.shape[1] != 3 or len(uv) != len(X):
        raise ValueError("bad shapes")
    n = len(X)
    Xh = np.column_stack([X, np.ones(n)])
    A = np.zeros((2 * n, 12))
    A[0::2, 0:4] = Xh
    A[0::2, 8:12] = -uv[:, 0:1] * Xh
    A[1::2, 4:8] = Xh
    A[1::2, 8:12] = -uv[:, 1:2] * Xh
    return A
'''),
    ("hartley_normalisation: absolute instead of the stated relative 1e-12 (1 + |c|) threshold", '''
def hartley_normalisation(points):
    p = np.asarray(points, float)
    n, d = p.shape
    c = p.mean(axis=0)
    m = np.linalg.norm(p - c, axis=1).mean()
    if m < 1e-12:
        raise ValueError("coincident")
    s = np.sqrt(d) / m
    T = np.eye(d + 1)
    T[:d, :d] *= s
    T[:d, d] = -s * c
    return s * (p - c), T
'''),
    ("dlt_nullity: ignores its rtol argument", '''
def dlt_nullity(X, uv, rtol=1e-8):
    s = np.linalg.svd(dlt_system(hartley_normalisation(X)[0], hartley_normalisation(uv)[0]), compute_uv=False)
    return int(12 - np.sum(s > 1e-8 * s[0]))
'''),
    ("calibrate_dlt: no plane-plus-one-point test (returns the rank-one L for noisy pixels)", '''
def calibrate_dlt(X, uv, normalise=True):
    X = np.asarray(X, float)
    uv = np.asarray(uv, float)
    if len(X) < 6 or dlt_nullity(X, uv) > 1:
        raise ValueError("degenerate")
    (Xn, T3), (un, T2) = (hartley_normalisation(X), hartley_normalisation(uv)) if normalise else ((X, np.eye(4)), (uv, np.eye(3)))
    P = np.linalg.solve(T2, np.linalg.svd(dlt_system(Xn, un))[2][-1].reshape(3, 4) @ T3)
    P /= np.linalg.norm(P)
    return -P if np.linalg.det(P[:, :3]) < 0 else P
'''),
    ("calibrate_dlt: refuses exactly 6 points (n >= 6 is enough)", '''
def calibrate_dlt(X, uv, normalise=True):
    X = np.asarray(X, float)
    uv = np.asarray(uv, float)
    if len(X) <= 6 or dlt_nullity(X, uv) > 1:
        raise ValueError("degenerate")
    Xh = np.column_stack([hartley_normalisation(X)[0], np.ones(len(X))])
    for i in range(len(X)):
        s = np.linalg.svd(np.delete(Xh, i, axis=0), compute_uv=False)
        if s[3] <= 1e-8 * s[0]:
            raise ValueError("plane plus one point")
    (Xn, T3), (un, T2) = (hartley_normalisation(X), hartley_normalisation(uv)) if normalise else ((X, np.eye(4)), (uv, np.eye(3)))
    P = np.linalg.solve(T2, np.linalg.svd(dlt_system(Xn, un))[2][-1].reshape(3, 4) @ T3)
    P /= np.linalg.norm(P)
    return -P if np.linalg.det(P[:, :3]) < 0 else P
'''),
    ("calibrate_dlt: plane test on the raw coordinates with an absolute threshold", '''
def calibrate_dlt(X, uv, normalise=True):
    X = np.asarray(X, float)
    uv = np.asarray(uv, float)
    if len(X) < 6 or dlt_nullity(X, uv) > 1:
        raise ValueError("degenerate")
    Xh = np.column_stack([X, np.ones(len(X))])
    for i in range(len(X)):
        if np.linalg.svd(np.delete(Xh, i, axis=0), compute_uv=False)[3] <= 1e-8:
            raise ValueError("plane plus one point")
    (Xn, T3), (un, T2) = (hartley_normalisation(X), hartley_normalisation(uv)) if normalise else ((X, np.eye(4)), (uv, np.eye(3)))
    P = np.linalg.solve(T2, np.linalg.svd(dlt_system(Xn, un))[2][-1].reshape(3, 4) @ T3)
    P /= np.linalg.norm(P)
    return -P if np.linalg.det(P[:, :3]) < 0 else P
'''),
    ("calibrate_dlt_m34: only the nullity test (a plane plus one point slips through)", '''
def calibrate_dlt_m34(X, uv):
    X = np.asarray(X, float)
    uv = np.asarray(uv, float)
    if len(X) < 6 or dlt_nullity(X, uv) > 1:
        raise ValueError("degenerate")
    A = dlt_system(X, uv)
    return np.append(np.linalg.lstsq(A[:, :11], -A[:, 11], rcond=None)[0], 1.0).reshape(3, 4)
'''),
    ("decompose_rq: singularity by the determinant", '''
def decompose_rq(P):
    P = np.asarray(P, float)
    A = P[:, :3]
    if abs(np.linalg.det(A)) < 1e-12:
        raise ValueError("singular")
    if np.linalg.det(A) < 0:
        P, A = -P, -A
    K, R = scipy.linalg.rq(A)
    D = np.diag(np.sign(np.diag(K)))
    K, R = K @ D, D @ R
    s = K[2, 2]
    return K / s, R, np.linalg.solve(K / s, P[:, 3] / s)
'''),
    ("decompose_closed_form: singularity by the determinant", '''
def decompose_closed_form(P):
    P = np.asarray(P, float)
    A, b = P[:, :3], P[:, 3]
    if abs(np.linalg.det(A)) < 1e-12:
        raise ValueError("singular")
    a1, a2, a3 = A
    rho = np.sign(np.linalg.det(A)) / np.linalg.norm(a3)
    r3 = rho * a3
    u0, v0 = rho ** 2 * (a1 @ a3), rho ** 2 * (a2 @ a3)
    c13, c23 = np.cross(a1, a3), np.cross(a2, a3)
    theta = float(np.arccos(np.clip(-(c13 @ c23) / (np.linalg.norm(c13) * np.linalg.norm(c23)), -1, 1)))
    alpha, beta = rho ** 2 * np.linalg.norm(c13) * np.sin(theta), rho ** 2 * np.linalg.norm(c23) * np.sin(theta)
    r1 = c23 / np.linalg.norm(c23)
    R = np.vstack([r1, np.cross(r3, r1), r3])
    K = np.array([[alpha, -alpha / np.tan(theta), u0], [0.0, beta / np.sin(theta), v0], [0.0, 0.0, 1.0]])
    return float(alpha), float(beta), theta, float(u0), float(v0), R, np.linalg.solve(K, rho * b)
'''),
    ("homography_dlt: tests the rank instead of the stated 1e-8 singular-value ratio", '''
def homography_dlt(xy, uv):
    xy = np.asarray(xy, float)
    uv = np.asarray(uv, float)
    if xy.ndim != 2 or xy.shape[1] != 2 or uv.shape != xy.shape or len(xy) < 4:
        raise ValueError("bad input")
    (xn, Tx), (b, Tu) = hartley_normalisation(xy), hartley_normalisation(uv)
    a = np.column_stack([xn, np.ones(len(xn))])
    M = np.zeros((2 * len(a), 9))
    M[0::2, 0:3], M[0::2, 6:9] = a, -b[:, 0:1] * a
    M[1::2, 3:6], M[1::2, 6:9] = a, -b[:, 1:2] * a
    if np.linalg.matrix_rank(M) < 8:
        raise ValueError("degenerate")
    H = np.linalg.solve(Tu, np.linalg.svd(M)[2][-1].reshape(3, 3) @ Tx)
    H /= np.linalg.norm(H)
    return -H if H[2, 2] < 0 else H
'''),
    ("calibrate_line: tests the rank instead of the stated 1e-8 singular-value ratio", '''
def calibrate_line(x, u):
    x = np.asarray(x, float).ravel()
    u = np.asarray(u, float).ravel()
    if len(x) < 3 or len(u) != len(x):
        raise ValueError("need three marks")
    (a, Tx), (b, Tu) = hartley_normalisation(x[:, None]), hartley_normalisation(u[:, None])
    a, b = a[:, 0], b[:, 0]
    M = np.column_stack([a, np.ones_like(a), -b * a, -b])
    if np.linalg.matrix_rank(M) < 3:
        raise ValueError("degenerate")
    H = np.linalg.solve(Tu, np.linalg.svd(M)[2][-1].reshape(2, 2) @ Tx)
    return H / np.linalg.norm(H)
'''),
    ("backproject_ray: no singularity test (LinAlgError, not ValueError, for an affine camera)", '''
def backproject_ray(P, uv):
    P = np.asarray(P, float)
    uv = np.asarray(uv, float).reshape(-1, 2)
    A = P[:, :3]
    C = np.linalg.solve(A, -P[:, 3])
    D = np.linalg.solve(A, np.column_stack([uv, np.ones(len(uv))]).T).T * np.sign(np.linalg.det(A))
    return C, D / np.linalg.norm(D, axis=1, keepdims=True)
'''),
    ("backproject_to_plane: absolute thresholds instead of the stated ones relative to |n|", '''
def backproject_to_plane(P, uv, plane):
    plane = np.asarray(plane, float)
    n, d0 = plane[:3], plane[3]
    C, D = backproject_ray(P, uv)
    num, den = -(n @ C + d0), D @ n
    if abs(num) <= 1e-12 or np.any(np.abs(den) <= 1e-12):
        raise ValueError("degenerate")
    return C + (num / den)[:, None] * D
'''),
    ("derive_textbook_angle: theta interpolated in gamma / alpha (right at gamma = 0 and gamma = alpha only)", '''
def derive_textbook_angle():
    a, g, bz = sp.Symbol("alpha", positive=True), sp.Symbol("gamma", real=True), sp.Symbol("beta_Z", positive=True)
    theta = sp.pi / 2 + sp.pi / 4 * g / a
    return sp.Matrix([theta, bz * a / sp.sqrt(a**2 + g**2)])
'''),
]

HONEST = [
    ("intrinsics_from_skew_angle: cos/sin, built entry by entry", '''
def intrinsics_from_skew_angle(alpha, beta, theta, u0, v0):
    if theta <= 0 or theta >= np.pi:
        raise ValueError("theta must be in (0, pi) radians")
    K = np.eye(3)
    K[0, 0] = alpha
    K[0, 1] = -alpha * np.cos(theta) / np.sin(theta)
    K[0, 2] = u0
    K[1, 1] = beta / np.sin(theta)
    K[1, 2] = v0
    return K
'''),
    ("projection_matrix: einsum over K and the 3x4 block", '''
def projection_matrix(K, R, t):
    Rt = np.concatenate([np.asarray(R, float), np.asarray(t, float).reshape(3, 1)], axis=1)
    return np.einsum("ij,jk->ik", np.asarray(K, float), Rt)
'''),
    ("project: a loop over points, the sign of det from slogdet", '''
def project(P, X):
    P = np.asarray(P, float)
    X = np.atleast_2d(np.asarray(X, float))
    sgn = np.linalg.slogdet(P[:, :3])[0]
    out = np.empty((len(X), 2))
    for i, Xi in enumerate(X):
        h = P[:, :3] @ Xi + P[:, 3]
        if sgn * h[2] <= 0:
            raise ValueError("point %d is not in front of the camera" % i)
        out[i] = h[:2] / h[2]
    return out
'''),
    ("optical_centre: -A^-1 b, singularity from the condition number (the same singular-value ratio)", '''
def optical_centre(P):
    P = np.asarray(P, float)
    A = P[:, :3]
    s = np.linalg.svd(A, compute_uv=False)
    if s[2] <= 1e-12 * s[0]:
        raise ValueError("singular left block")
    return np.linalg.solve(A, -P[:, 3])
'''),
    ("dlt_system: built row by row", '''
def dlt_system(X, uv):
    X = np.asarray(X, float)
    uv = np.asarray(uv, float)
    if X.ndim != 2 or uv.ndim != 2 or X.shape[1] != 3 or uv.shape[1] != 2 or len(X) != len(uv):
        raise ValueError("X must be (n, 3) and uv (n, 2)")
    rows = []
    for (x, y, z), (u, v) in zip(X, uv):
        p = np.array([x, y, z, 1.0])
        rows.append(np.concatenate([p, np.zeros(4), -u * p]))
        rows.append(np.concatenate([np.zeros(4), p, -v * p]))
    return np.array(rows).reshape(-1, 12)
'''),
    ("hartley_normalisation: sums, T built as a product of a scaling and a shift", '''
def hartley_normalisation(points):
    p = np.asarray(points, float)
    n, d = p.shape
    c = p.sum(axis=0) / n
    dist = np.sqrt(((p - c) ** 2).sum(axis=1)).sum() / n
    if dist <= 1e-12 * (1.0 + np.sqrt(c @ c)):
        raise ValueError("the points coincide")
    s = np.sqrt(d) / dist
    shift = np.eye(d + 1)
    shift[:d, d] = -c
    scale = np.diag(np.r_[np.full(d, s), 1.0])
    T = scale @ shift
    return (p - c) * s, T
'''),
    ("dlt_nullity: normalisation through T, the count of the small ones plus the missing ones", '''
def dlt_nullity(X, uv, rtol=1e-8):
    X = np.asarray(X, float)
    uv = np.asarray(uv, float)
    T3, T2 = hartley_normalisation(X)[1], hartley_normalisation(uv)[1]
    Xn = (np.column_stack([X, np.ones(len(X))]) @ T3.T)[:, :3]
    un = (np.column_stack([uv, np.ones(len(uv))]) @ T2.T)[:, :2]
    s = np.linalg.svd(dlt_system(Xn, un), compute_uv=False)
    return int(np.count_nonzero(s <= rtol * s.max()) + (12 - len(s)))
'''),
    ("calibrate_dlt: the plane test by a loop, the SVD on a stacked system", '''
def calibrate_dlt(X, uv, normalise=True):
    X = np.asarray(X, float)
    uv = np.asarray(uv, float)
    n = len(X)
    if n < 6:
        raise ValueError("at least 6 points")
    if dlt_nullity(X, uv) > 1:
        raise ValueError("more than one null vector")
    Xn_all = hartley_normalisation(X)[0]
    for i in range(n):
        keep = [j for j in range(n) if j != i]
        s = np.linalg.svd(np.column_stack([Xn_all[keep], np.ones(n - 1)]), compute_uv=False)
        if s[-1] <= 1e-8 * s[0]:
            raise ValueError("a plane plus one point")
    T3 = hartley_normalisation(X)[1] if normalise else np.eye(4)
    T2 = hartley_normalisation(uv)[1] if normalise else np.eye(3)
    Xn = (np.column_stack([X, np.ones(n)]) @ T3.T)[:, :3]
    un = (np.column_stack([uv, np.ones(n)]) @ T2.T)[:, :2]
    m = np.linalg.svd(dlt_system(Xn, un))[2][-1]
    P = np.linalg.inv(T2) @ m.reshape(3, 4) @ T3
    P = P / np.sqrt((P ** 2).sum())
    return P * np.sign(np.linalg.det(P[:, :3]))
'''),
    ("calibrate_dlt_m34: the inhomogeneous system written out, the checks of calibrate_dlt", '''
def calibrate_dlt_m34(X, uv):
    X = np.asarray(X, float)
    uv = np.asarray(uv, float)
    calibrate_dlt(X, uv)
    n = len(X)
    A = np.zeros((2 * n, 11))
    b = np.zeros(2 * n)
    for i in range(n):
        p = np.r_[X[i], 1.0]
        A[2 * i] = np.r_[p, np.zeros(4), -uv[i, 0] * X[i]]
        A[2 * i + 1] = np.r_[np.zeros(4), p, -uv[i, 1] * X[i]]
        b[2 * i], b[2 * i + 1] = uv[i]
    return np.r_[np.linalg.lstsq(A, b, rcond=None)[0], 1.0].reshape(3, 4)
'''),
    ("decompose_rq: RQ from numpy's QR of the row-reversed transpose", '''
def decompose_rq(P):
    P = np.asarray(P, float)
    A = P[:, :3]
    s = np.linalg.svd(A, compute_uv=False)
    if s[-1] <= 1e-12 * s[0]:
        raise ValueError("singular")
    if np.linalg.det(A) < 0:
        P = -P
        A = P[:, :3]
    J = np.eye(3)[::-1]
    Q, U = np.linalg.qr((J @ A).T)
    K = J @ U.T @ J
    R = J @ Q.T
    D = np.diag(np.sign(np.diag(K)))
    K, R = K @ D, D @ R
    lam = K[2, 2]
    K = K / lam
    return K, R, np.linalg.solve(K, P[:, 3]) / lam
'''),
    ("decompose_closed_form: theta from atan2 of the cross and dot products", '''
def decompose_closed_form(P):
    P = np.asarray(P, float)
    A, b = P[:, :3], P[:, 3]
    s = np.linalg.svd(A, compute_uv=False)
    if s[-1] <= 1e-12 * s[0]:
        raise ValueError("singular")
    a1, a2, a3 = A
    eps = 1.0 if np.linalg.det(A) > 0 else -1.0
    rho = eps / np.sqrt(a3 @ a3)
    c13, c23 = np.cross(a1, a3), np.cross(a2, a3)
    theta = float(np.arctan2(np.linalg.norm(np.cross(c13, c23)), -(c13 @ c23)))
    alpha = rho * rho * np.linalg.norm(c13) * np.sin(theta)
    beta = rho * rho * np.linalg.norm(c23) * np.sin(theta)
    u0, v0 = rho * rho * (a1 @ a3), rho * rho * (a2 @ a3)
    r3 = rho * a3
    r1 = c23 / np.linalg.norm(c23)
    r2 = np.cross(r3, r1)
    K = np.array([[alpha, -alpha * np.cos(theta) / np.sin(theta), u0], [0.0, beta / np.sin(theta), v0], [0.0, 0.0, 1.0]])
    return float(alpha), float(beta), theta, float(u0), float(v0), np.array([r1, r2, r3]), np.linalg.solve(K, rho * b)
'''),
    ("homography_dlt: the system built point by point, normalisation through T", '''
def homography_dlt(xy, uv):
    xy = np.asarray(xy, float)
    uv = np.asarray(uv, float)
    if xy.ndim != 2 or xy.shape != uv.shape or xy.shape[1] != 2 or len(xy) < 4:
        raise ValueError("need n >= 4 pairs of (n, 2) points")
    Tx, Tu = hartley_normalisation(xy)[1], hartley_normalisation(uv)[1]
    rows = []
    for p, q in zip(xy, uv):
        a = Tx @ np.r_[p, 1.0]
        b = Tu @ np.r_[q, 1.0]
        rows.append(np.r_[a, np.zeros(3), -b[0] * a])
        rows.append(np.r_[np.zeros(3), a, -b[1] * a])
    s, Vt = np.linalg.svd(np.array(rows))[1:]
    s = np.r_[s, np.zeros(9 - len(s))]
    if s[7] <= 1e-8 * s[0]:
        raise ValueError("degenerate")
    H = np.linalg.inv(Tu) @ Vt[-1].reshape(3, 3) @ Tx
    H = H / np.linalg.norm(H)
    return H * (1.0 if H[2, 2] >= 0 else -1.0)
'''),
    ("calibrate_line: normalisation by T, rows one by one", '''
def calibrate_line(x, u):
    x = np.asarray(x, float).reshape(-1)
    u = np.asarray(u, float).reshape(-1)
    if x.size < 3 or x.size != u.size:
        raise ValueError("need three marks or more")
    Tx, Tu = hartley_normalisation(x.reshape(-1, 1))[1], hartley_normalisation(u.reshape(-1, 1))[1]
    M = []
    for xi, ui in zip(x, u):
        a = Tx[0, 0] * xi + Tx[0, 1]
        b = Tu[0, 0] * ui + Tu[0, 1]
        M.append([a, 1.0, -b * a, -b])
    _, s, Vt = np.linalg.svd(np.array(M))
    s = np.r_[s, np.zeros(4 - len(s))]
    if s[2] <= 1e-8 * s[0]:
        raise ValueError("fewer than three distinct marks")
    H = np.linalg.inv(Tu) @ Vt[-1].reshape(2, 2) @ Tx
    return H / np.linalg.norm(H)
'''),
    ("backproject_ray: the inverse of A once, the centre as -A^-1 b", '''
def backproject_ray(P, uv):
    P = np.asarray(P, float)
    A = P[:, :3]
    s = np.linalg.svd(A, compute_uv=False)
    if s[-1] <= 1e-12 * s[0]:
        raise ValueError("singular")
    Ai = np.linalg.inv(A)
    C = -Ai @ P[:, 3]
    pix = np.column_stack([np.asarray(uv, float).reshape(-1, 2), np.ones(len(np.asarray(uv).reshape(-1, 2)))])
    D = np.einsum("ij,nj->ni", Ai, pix) * np.linalg.slogdet(A)[0]
    return C, D / np.sqrt((D ** 2).sum(axis=1))[:, None]
'''),
    ("backproject_to_plane: a loop over pixels", '''
def backproject_to_plane(P, uv, plane):
    n = np.asarray(plane[:3], float)
    d0 = float(plane[3])
    C, D = backproject_ray(P, uv)
    nn = np.linalg.norm(n)
    if abs(n @ C + d0) <= 1e-12 * nn * (1.0 + np.linalg.norm(C)):
        raise ValueError("the centre is on the plane")
    out = []
    for d in D:
        if abs(n @ d) <= 1e-12 * nn:
            raise ValueError("a ray is parallel to the plane")
        out.append(C - (n @ C + d0) / (n @ d) * d)
    return np.array(out).reshape(-1, 3)
'''),
    ("derive_textbook_angle: theta = pi/2 + atan(gamma/alpha), beta from the second row unsimplified", '''
def derive_textbook_angle():
    a, g, bz = sp.Symbol("alpha", positive=True), sp.Symbol("gamma", real=True), sp.Symbol("beta_Z", positive=True)
    theta = sp.pi / 2 + sp.atan(g / a)          # cot(pi/2 + u) = -tan(u) = -gamma / alpha, and it stays in (0, pi)
    return sp.Matrix([theta, bz * sp.sin(theta)])
'''),
    ("derive_optical_centre: LU solve of A C = -b", '''
def derive_optical_centre():
    A = sp.Matrix(3, 3, sp.symbols("a11:14 a21:24 a31:34", real=True))
    b = sp.Matrix(sp.symbols("b1:4", real=True))
    return A.LUsolve(-b)
'''),
    ("quick_degrees: decided by calling the chapter's own function", '''
def quick_degrees():
    try:
        intrinsics_from_skew_angle(800.0, 780.0, 90.0, 320.0, 240.0)
    except ValueError:
        return "c"
    return "a"
'''),
    ("quick_behind_camera: computed from the camera", '''
def quick_behind_camera():
    x = np.array([[500.0, 0.0, 320.0], [0.0, 500.0, 240.0], [0.0, 0.0, 1.0]]) @ np.array([0.5, 0.0, -1.0])
    return float(x[0] / x[2])
'''),
    ("quick_point_at_infinity: the letter written out", '''
def quick_point_at_infinity():
    return "abcd"[1]
'''),
    ("quick_coplanar_nullity: one camera plus one plane vector per row", '''
def quick_coplanar_nullity():
    return 1 + 3
'''),
]
