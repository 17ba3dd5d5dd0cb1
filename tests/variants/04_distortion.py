"""Answer variants for chapter 04 (tests/variants/README.md).

SLOPPY: each breaks one sentence of its docstring's contract (the planted mistakes of issue 18 among them:
a NaN for Z_c = 0, no behind-camera test in zhang_linear_k, six coefficients accepted); its check must fail
under every seed. HONEST: every graded function written again from its docstring, another way; each must
pass under every seed, and the notebook's demos must run with all of them in place.
"""

SLOPPY = [
    ("distort_normalized: accepts 6 coefficients (only too few raise)", '''
def distort_normalized(xy, dist):
    d = np.asarray(dist, dtype=float).ravel()
    if d.size < 4:
        raise ValueError("need at least (k1, k2, p1, p2)")
    k1, k2, p1, p2 = d[:4]
    k3 = d[4] if d.size > 4 else 0.0
    xy = np.asarray(xy, dtype=float).reshape(-1, 2)
    x, y = xy[:, 0], xy[:, 1]
    r2 = x * x + y * y
    L = 1.0 + k1 * r2 + k2 * r2 ** 2 + k3 * r2 ** 3
    return np.column_stack([x * L + 2 * p1 * x * y + p2 * (r2 + 2 * x * x), y * L + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y])
'''),
    ("distortion_jacobian: accepts any length >= 4", '''
def distortion_jacobian(xy, dist):
    d = np.asarray(dist, dtype=float).ravel()
    if d.size < 4:
        raise ValueError("need at least (k1, k2, p1, p2)")
    k1, k2, p1, p2 = d[:4]
    k3 = d[4] if d.size > 4 else 0.0
    xy = np.asarray(xy, dtype=float).reshape(-1, 2)
    x, y = xy[:, 0], xy[:, 1]
    r2 = x * x + y * y
    L = 1.0 + k1 * r2 + k2 * r2 ** 2 + k3 * r2 ** 3
    dL = k1 + 2 * k2 * r2 + 3 * k3 * r2 ** 2
    J = np.empty((len(x), 2, 2))
    J[:, 0, 0] = L + 2 * x * x * dL + 2 * p1 * y + 6 * p2 * x
    J[:, 0, 1] = J[:, 1, 0] = 2 * x * y * dL + 2 * p1 * x + 2 * p2 * y
    J[:, 1, 1] = L + 2 * y * y * dL + 6 * p1 * y + 2 * p2 * x
    return J
'''),
    ("undistort_fixed_point: the guard resets the point but keeps iterating it", '''
def undistort_fixed_point(xy_distorted, dist, iterations=5):
    d = np.asarray(dist, dtype=float).ravel()
    if d.size not in (4, 5):
        raise ValueError("bad dist")
    if int(iterations) != iterations or iterations < 0:
        raise ValueError("bad iteration count")
    k1, k2, p1, p2 = d[:4]
    k3 = d[4] if d.size == 5 else 0.0
    x0, y0 = np.asarray(xy_distorted, dtype=float).reshape(-1, 2).T
    x, y = x0.copy(), y0.copy()
    for _ in range(int(iterations)):
        r2 = x * x + y * y
        L = 1 + r2 * (k1 + r2 * (k2 + r2 * k3))
        x, y = np.where(L < 0, x0, x), np.where(L < 0, y0, y)
        r2 = x * x + y * y
        L = 1 + r2 * (k1 + r2 * (k2 + r2 * k3))
        dx = 2 * p1 * x * y + p2 * (r2 + 2 * x * x)
        dy = p1 * (r2 + 2 * y * y) + 2 * p2 * x * y
        x, y = (x0 - dx) / L, (y0 - dy) / L
    return np.column_stack([x, y])
'''),
    ("undistort_newton: ignores max_iter (iterates until converged)", '''
def undistort_newton(xy_distorted, dist, tol=1e-12, max_iter=50):
    d = np.asarray(dist, dtype=float).ravel()
    if d.size not in (4, 5):
        raise ValueError("bad dist")
    target = np.asarray(xy_distorted, dtype=float).reshape(-1, 2)
    out = np.full(target.shape, np.nan)
    ok = np.zeros(len(target), dtype=bool)
    for i, xd in enumerate(target):
        x = xd.copy()
        F = distort_normalized(x[None], d)[0] - xd
        for _ in range(200):
            if np.linalg.norm(F) <= tol:
                break
            J = distortion_jacobian(x[None], d)[0]
            if abs(np.linalg.det(J)) < 1e-14:
                break
            step = -np.linalg.solve(J, F)
            t = 1.0
            for _ in range(31):
                trial = x + t * step
                Ft = distort_normalized(trial[None], d)[0] - xd
                Jt = distortion_jacobian(trial[None], d)[0]
                r2 = trial @ trial
                Lt = 1 + r2 * (d[0] + r2 * (d[1] + r2 * (d[4] if d.size == 5 else 0.0)))
                if np.linalg.norm(Ft) < np.linalg.norm(F) and Lt > 0 and np.linalg.det(Jt) > 0:
                    x, F = trial, Ft
                    break
                t *= 0.5
            else:
                break
        if np.linalg.norm(F) <= tol:
            out[i], ok[i] = x, True
    return out, ok
'''),
    ("project_points: Z_c = 0 returns inf/NaN instead of raising", '''
def project_points(X_world, R, t, K, dist):
    Xc = np.asarray(X_world, dtype=float).reshape(-1, 3) @ np.asarray(R, float).T + np.asarray(t, float)
    if np.any(Xc[:, 2] < 0):
        raise ValueError("behind the camera")
    with np.errstate(divide="ignore", invalid="ignore"):
        xy = Xc[:, :2] / Xc[:, 2:3]
    K = np.asarray(K, float)
    return distort_normalized(xy, dist) @ K[:2, :2].T + K[:2, 2]
'''),
    ("solve_radial_alignment: tests the rank instead of the stated s_7 <= 1e-9 s_1", '''
def solve_radial_alignment(X_world, uv, principal_point):
    Q = radial_alignment_matrix(X_world, uv, principal_point)
    if Q.shape[0] < 8 or np.linalg.matrix_rank(Q) < 7:
        raise ValueError("degenerate")
    return np.linalg.svd(Q)[2][-1]
'''),
    ("tsai_calibrate: no test that t_z > 0 (points behind the camera accepted)", '''
def tsai_calibrate(X_world, uv, principal_point):
    X = np.asarray(X_world, dtype=float).reshape(-1, 3)
    uv = np.asarray(uv, dtype=float).reshape(-1, 2)
    pp = np.asarray(principal_point, dtype=float).reshape(2)
    n = solve_radial_alignment(X, uv, pp)
    a1, b1, a2, b2 = n[:3], n[3], n[4:7], n[7]
    lb = np.linalg.norm(a2)
    r2 = a2 / lb
    lg = a1 @ r2
    w = a1 - lg * r2
    la = np.linalg.norm(w)
    r1 = w / la
    ty = b2 / lb
    tx = (b1 - lg * ty) / la
    off = uv - pp
    for _ in range(2):
        r3 = np.cross(r1, r2)
        A = np.vstack([np.column_stack([la / lb * (X @ r1 + tx) + lg / lb * (X @ r2 + ty), -off[:, 0]]),
                       np.column_stack([X @ r2 + ty, -off[:, 1]])])
        (beta, tz), *_ = np.linalg.lstsq(A, np.concatenate([off[:, 0] * (X @ r3), off[:, 1] * (X @ r3)]), rcond=None)
        if beta > 0:
            break
        r1, r2, tx, ty = -r1, -r2, -tx, -ty
    K = np.array([[la / lb * beta, lg / lb * beta, pp[0]], [0.0, beta, pp[1]], [0.0, 0.0, 1.0]])
    return K, np.vstack([r1, r2, np.cross(r1, r2)]), np.array([tx, ty, tz])
'''),
    ("zhang_linear_k: no behind-camera test", '''
def zhang_linear_k(X_model, uv_observed, K, rotations, translations):
    X = np.asarray(X_model, dtype=float).reshape(-1, 3)
    uv = np.asarray(uv_observed, dtype=float).reshape(-1, X.shape[0], 2)
    Rs = np.asarray(rotations, dtype=float).reshape(-1, 3, 3)
    ts = np.asarray(translations, dtype=float).reshape(-1, 3)
    K = np.asarray(K, dtype=float)
    if not (len(uv) == len(Rs) == len(ts)):
        raise ValueError("one pose per view")
    rows, rhs = [], []
    for obs, R, t in zip(uv, Rs, ts):
        Xc = X @ R.T + t
        xy = Xc[:, :2] / Xc[:, 2:3]
        ideal = xy @ K[:2, :2].T + K[:2, 2]
        off = ideal - K[:2, 2]
        rr = np.sum(xy * xy, axis=1)
        for j in range(2):
            rows.append(np.column_stack([off[:, j] * rr, off[:, j] * rr * rr]))
            rhs.append(obs[:, j] - ideal[:, j])
    D, d = np.vstack(rows), np.concatenate(rhs)
    s = np.linalg.svd(D, compute_uv=False)
    if s[-1] <= 1e-10 * s[0]:
        raise ValueError("inseparable")
    return np.linalg.lstsq(D, d, rcond=None)[0]
'''),
    ("undistort_rectify_map: inverts only the diagonal of K_new (drops its skew)", '''
def undistort_rectify_map(K, dist, image_size, K_new=None):
    K = np.asarray(K, dtype=float)
    Kn = K if K_new is None else np.asarray(K_new, dtype=float)
    w, h = (int(s) for s in image_size)
    if w <= 0 or h <= 0:
        raise ValueError("size")
    v, u = np.mgrid[0:h, 0:w].astype(float)
    xy = np.column_stack([(u.ravel() - Kn[0, 2]) / Kn[0, 0], (v.ravel() - Kn[1, 2]) / Kn[1, 1]])
    src = distort_normalized(xy, dist) @ K[:2, :2].T + K[:2, 2]
    return src[:, 0].reshape(h, w).astype(np.float32), src[:, 1].reshape(h, w).astype(np.float32)
'''),
    ("derive_inverse_series: the r_d^5 coefficient linearised in k1 (right at k1 = -0.2 only)", '''
def derive_inverse_series():
    r_d = sp.Symbol("r_d", positive=True)
    k1, k2 = sp.symbols("k1 k2", real=True)
    return r_d - k1 * r_d**3 + (-sp.Rational(3, 5) * k1 - k2) * r_d**5
'''),
]

HONEST = [
    ("distort_normalized: Horner-free powers, the tangential field as the gradient of its potential", '''
def distort_normalized(xy, dist):
    d = [float(c) for c in np.ravel(dist)]
    if len(d) not in (4, 5):
        raise ValueError("dist must have 4 or 5 entries")
    k1, k2, p1, p2, k3 = (d + [0.0])[:5]
    p = np.atleast_2d(np.asarray(xy, dtype=float))
    x, y = p[:, 0], p[:, 1]
    r2 = x ** 2 + y ** 2
    radial = 1 + k1 * r2 + k2 * r2 ** 2 + k3 * r2 ** 3
    # grad of psi = p1 (x^2 y + y^3) + p2 (x^3 + x y^2)
    gx = p1 * 2 * x * y + p2 * (3 * x ** 2 + y ** 2)
    gy = p1 * (x ** 2 + 3 * y ** 2) + p2 * 2 * x * y
    return np.stack([x * radial + gx, y * radial + gy], axis=1)
'''),
    ("distortion_jacobian: L I + 2 L' x x^T plus the Hessian of the tangential potential, by einsum", '''
def distortion_jacobian(xy, dist):
    d = [float(c) for c in np.ravel(dist)]
    if len(d) not in (4, 5):
        raise ValueError("dist must have 4 or 5 entries")
    k1, k2, p1, p2, k3 = (d + [0.0])[:5]
    p = np.atleast_2d(np.asarray(xy, dtype=float))
    x, y = p[:, 0], p[:, 1]
    r2 = np.einsum("ni,ni->n", p, p)
    L = 1 + k1 * r2 + k2 * r2 ** 2 + k3 * r2 ** 3
    dL = k1 + 2 * k2 * r2 + 3 * k3 * r2 ** 2
    J = L[:, None, None] * np.eye(2) + 2 * dL[:, None, None] * np.einsum("ni,nj->nij", p, p)
    hess = np.empty_like(J)
    hess[:, 0, 0] = 2 * p1 * y + 6 * p2 * x
    hess[:, 0, 1] = hess[:, 1, 0] = 2 * p1 * x + 2 * p2 * y
    hess[:, 1, 1] = 6 * p1 * y + 2 * p2 * x
    return J + hess
'''),
    ("undistort_fixed_point: a loop over points, each iterated on its own", '''
def undistort_fixed_point(xy_distorted, dist, iterations=5):
    d = [float(c) for c in np.ravel(dist)]
    if len(d) not in (4, 5):
        raise ValueError("dist must have 4 or 5 entries")
    if isinstance(iterations, bool) or iterations != int(iterations) or iterations < 0:
        raise ValueError("iterations must be a non-negative integer")
    k1, k2, p1, p2, k3 = (d + [0.0])[:5]
    pts = np.atleast_2d(np.asarray(xy_distorted, dtype=float))
    out = pts.copy()
    for i, (xd, yd) in enumerate(pts):
        x, y = xd, yd
        for _ in range(int(iterations)):
            r2 = x * x + y * y
            L = 1 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2
            if L < 0:
                x, y = xd, yd
                break
            x, y = (xd - 2 * p1 * x * y - p2 * (r2 + 2 * x * x)) / L, (yd - p1 * (r2 + 2 * y * y) - 2 * p2 * x * y) / L
        out[i] = x, y
    return out
'''),
    ("undistort_newton: one point at a time, the same damped Newton", '''
def undistort_newton(xy_distorted, dist, tol=1e-12, max_iter=50):
    d = [float(c) for c in np.ravel(dist)]
    if len(d) not in (4, 5):
        raise ValueError("dist must have 4 or 5 entries")
    k1, k2, k3 = d[0], d[1], (d + [0.0])[4]
    def valid(q):
        r2 = q @ q
        J = distortion_jacobian(q[None], d)[0]
        return 1 + k1 * r2 + k2 * r2 ** 2 + k3 * r2 ** 3 > 0 and np.linalg.det(J) > 0
    target = np.atleast_2d(np.asarray(xy_distorted, dtype=float))
    out = np.full(target.shape, np.nan)
    ok = np.zeros(len(target), dtype=bool)
    for i, xd in enumerate(target):
        x = xd.copy()
        F = distort_normalized(x[None], d)[0] - xd
        conv = np.linalg.norm(F) <= tol
        failed = False
        it = 0
        while not conv and not failed and it < max_iter:
            it += 1
            J = distortion_jacobian(x[None], d)[0]
            if abs(np.linalg.det(J)) < 1e-14:
                failed = True
                break
            step = -np.linalg.solve(J, F)
            for h in range(31):
                trial = x + 0.5 ** h * step
                Ft = distort_normalized(trial[None], d)[0] - xd
                if np.linalg.norm(Ft) < np.linalg.norm(F) and valid(trial):
                    x, F = trial, Ft
                    break
            else:
                failed = True
            conv = np.linalg.norm(F) <= tol
        if conv and not failed and valid(x):
            out[i], ok[i] = x, True
    return out, ok
'''),
    ("project_points: einsum for the rotation, the skew applied by hand", '''
def project_points(X_world, R, t, K, dist):
    Xc = np.einsum("ij,nj->ni", np.asarray(R, float), np.atleast_2d(np.asarray(X_world, float))) + np.asarray(t, float)
    for i, z in enumerate(Xc[:, 2]):
        if not z > 0:
            raise ValueError("point %d has Z_c = %g <= 0" % (i, z))
    xd = distort_normalized(Xc[:, :2] / Xc[:, 2:], dist)
    K = np.asarray(K, float)
    return np.column_stack([K[0, 0] * xd[:, 0] + K[0, 1] * xd[:, 1] + K[0, 2], K[1, 1] * xd[:, 1] + K[1, 2]])
'''),
    ("radial_alignment_matrix: rows one by one", '''
def radial_alignment_matrix(X_world, uv, principal_point):
    X = np.atleast_2d(np.asarray(X_world, float))
    uv = np.atleast_2d(np.asarray(uv, float))
    if len(X) != len(uv):
        raise ValueError("X_world and uv must have the same length")
    u0, v0 = np.asarray(principal_point, float)
    rows = [np.r_[(v - v0) * np.r_[P, 1.0], -(u - u0) * np.r_[P, 1.0]] for P, (u, v) in zip(X, uv)]
    return np.array(rows).reshape(-1, 8)
'''),
    ("solve_radial_alignment: the same SVD, the ratio from the sorted singular values", '''
def solve_radial_alignment(X_world, uv, principal_point):
    Q = radial_alignment_matrix(X_world, uv, principal_point)
    if len(Q) < 8:
        raise ValueError("need 8 points")
    U, s, Vt = np.linalg.svd(Q, full_matrices=False)
    if s[6] / s[0] <= 1e-9:
        raise ValueError("not unique")
    n = Vt[7]
    return n / np.linalg.norm(n)
'''),
    ("tsai_calibrate: Gram-Schmidt of the two halves of n, the 2-unknown fit with normal-free lstsq", '''
def tsai_calibrate(X_world, uv, principal_point):
    X = np.atleast_2d(np.asarray(X_world, float))
    uv = np.atleast_2d(np.asarray(uv, float))
    pp = np.asarray(principal_point, float)
    n = solve_radial_alignment(X, uv, pp)
    du, dv = (uv - pp).T
    def second_step(sign):
        a1, b1, a2, b2 = sign * n[:3], sign * n[3], sign * n[4:7], sign * n[7]
        lb = np.sqrt(a2 @ a2)
        r2 = a2 / lb
        lg = a1 @ r2
        w = a1 - lg * r2
        la = np.sqrt(w @ w)
        r1 = w / la
        ty, tx = b2 / lb, (b1 - lg * b2 / lb) / la
        r3 = np.cross(r1, r2)
        z = X @ r3
        cu = (la * (X @ r1 + tx) + lg * (X @ r2 + ty)) / lb
        cv = X @ r2 + ty
        A = np.concatenate([np.stack([cu, -du], axis=1), np.stack([cv, -dv], axis=1)])
        beta, tz = np.linalg.lstsq(A, np.concatenate([du * z, dv * z]), rcond=None)[0]
        return la / lb, lg / lb, r1, r2, r3, tx, ty, beta, tz
    ra, rg, r1, r2, r3, tx, ty, beta, tz = second_step(1.0)
    if beta <= 0:
        ra, rg, r1, r2, r3, tx, ty, beta, tz = second_step(-1.0)
    if beta <= 0 or tz <= 0:
        raise ValueError("no camera in front with a positive focal length")
    K = np.array([[ra * beta, rg * beta, pp[0]], [0.0, beta, pp[1]], [0.0, 0.0, 1.0]])
    return K, np.array([r1, r2, r3]), np.array([tx, ty, tz])
'''),
    ("zhang_linear_k: all views at once by einsum", '''
def zhang_linear_k(X_model, uv_observed, K, rotations, translations):
    X = np.atleast_2d(np.asarray(X_model, float))
    obs = np.asarray(uv_observed, float).reshape(-1, len(X), 2)
    Rs = np.asarray(rotations, float).reshape(-1, 3, 3)
    ts = np.asarray(translations, float).reshape(-1, 3)
    if not (obs.shape[0] == Rs.shape[0] == ts.shape[0]):
        raise ValueError("one pose per view")
    K = np.asarray(K, float)
    Xc = np.einsum("vij,nj->vni", Rs, X) + ts[:, None, :]
    if np.any(Xc[..., 2] <= 0):
        raise ValueError("a point is behind a camera")
    xy = Xc[..., :2] / Xc[..., 2:]
    off = np.einsum("ij,vnj->vni", K[:2, :2], xy)
    ideal = off + K[:2, 2]
    r2 = np.sum(xy ** 2, axis=-1)
    # rows ordered view by view, u rows then v rows, as in the docstring's sum (the order does not change lstsq)
    D = np.concatenate([np.stack([off[v, :, j] * r2[v], off[v, :, j] * r2[v] ** 2], axis=1)
                        for v in range(len(Rs)) for j in range(2)])
    rhs = np.concatenate([obs[v, :, j] - ideal[v, :, j] for v in range(len(Rs)) for j in range(2)])
    s = np.linalg.svd(D, compute_uv=False)
    if s.min() <= 1e-10 * s.max():
        raise ValueError("k1 and k2 cannot be separated")
    return np.linalg.lstsq(D, rhs, rcond=None)[0]
'''),
    ("undistort_rectify_map: meshgrid and the inverse of K_new", '''
def undistort_rectify_map(K, dist, image_size, K_new=None):
    K = np.asarray(K, float)
    Kn = K if K_new is None else np.asarray(K_new, float)
    width, height = int(image_size[0]), int(image_size[1])
    if width < 1 or height < 1:
        raise ValueError("width and height must be positive")
    u, v = np.meshgrid(np.arange(width, dtype=float), np.arange(height, dtype=float))
    rays = np.stack([u, v, np.ones_like(u)], axis=-1).reshape(-1, 3) @ np.linalg.inv(Kn).T
    src = distort_normalized(rays[:, :2] / rays[:, 2:], dist)
    mx = K[0, 0] * src[:, 0] + K[0, 1] * src[:, 1] + K[0, 2]
    my = K[1, 1] * src[:, 1] + K[1, 2]
    return mx.reshape(height, width).astype(np.float32), my.reshape(height, width).astype(np.float32)
'''),
    ("derive_coefficient_jacobian: each entry differentiated by hand from the radial and tangential parts", '''
def derive_coefficient_jacobian():
    x, y, k1, k2, p1, p2 = sp.symbols("x y k1 k2 p1 p2", real=True)
    r2 = x * x + y * y
    radial = [x * r2, x * r2 * r2], [y * r2, y * r2 * r2]
    return sp.Matrix([[radial[0][0], radial[0][1], 2 * x * y, r2 + 2 * x * x],
                      [radial[1][0], radial[1][1], r2 + 2 * y * y, 2 * x * y]])
'''),
    ("derive_inverse_series: three truncated fixed-point iterations r <- r_d / L(r^2)", '''
def derive_inverse_series():
    r_d = sp.Symbol("r_d", positive=True)
    k1, k2 = sp.symbols("k1 k2", real=True)
    r = r_d
    for _ in range(3):
        r = sp.series(r_d / (1 + k1 * r**2 + k2 * r**4), r_d, 0, 7).removeO()
    return sp.expand(r)
'''),
    ("quick_barrel_direction: decided from the model", '''
def quick_barrel_direction():
    xy = np.array([0.6, 0.45])
    return "a" if np.hypot(*(xy * (1 - 0.2 * (xy @ xy)))) < np.hypot(*xy) else "b"
'''),
    ("quick_preimage: the largest reachable distorted radius", '''
def quick_preimage():
    r_star = 1.0 / np.sqrt(0.9)
    return "c" if 0.8 > r_star * (1 - 0.3 * r_star**2) else "b"
'''),
    ("quick_opencv_behind: the letter", '''
def quick_opencv_behind():
    return "b"
'''),
]
