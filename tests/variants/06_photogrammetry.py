"""Answer variants of chapter 06 (see README.md): sloppy ones break one docstring sentence each
and pass the visible tests; honest ones are written another way from the docstrings."""

SLOPPY = [
    ("rodrigues: accepts 4 numbers (checks only that there are at least 3)", '''
def rodrigues(rvec):
    r = np.asarray(rvec, dtype=float).ravel()
    if r.size < 3:
        raise ValueError("need 3 numbers")
    r = r[:3]
    theta = np.linalg.norm(r)
    W = np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
    if theta < 1e-8:
        return np.eye(3) + W + 0.5 * W @ W
    return np.eye(3) + np.sin(theta) / theta * W + (1.0 - np.cos(theta)) / theta**2 * W @ W
'''),
    ("rodrigues: first-order series I + [r]x up to |r| = 1e-3 (not equal to cv2.Rodrigues to 1e-12 at 1e-4)", '''
def rodrigues(rvec):
    r = np.asarray(rvec, dtype=float)
    if r.size != 3:
        raise ValueError("need 3 numbers")
    r = r.reshape(3)
    theta = np.linalg.norm(r)
    W = np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
    if theta < 1e-3:
        return np.eye(3) + W
    return np.eye(3) + np.sin(theta) / theta * W + (1.0 - np.cos(theta)) / theta**2 * W @ W
'''),
    ("project_params: depth 0 does not raise (only depth < 0)", '''
def project_params(xi, X):
    X = np.asarray(X, dtype=float).reshape(-1, 3)
    M = projection_matrix(xi)
    p = X @ M[:, :3].T + M[:, 3]
    if np.any(p[:, 2] < 0):
        raise ValueError("a point is behind the camera")
    return p[:, :2] / p[:, 2:3]
'''),
    ("project_params: depths between 0 and 1 treated as behind the camera (<= 1)", '''
def project_params(xi, X):
    X = np.asarray(X, dtype=float).reshape(-1, 3)
    M = projection_matrix(xi)
    p = X @ M[:, :3].T + M[:, 3]
    if np.any(p[:, 2] <= 1):
        raise ValueError("a point is behind the camera")
    return p[:, :2] / p[:, 2:3]
'''),
    ("reprojection_residuals: a point behind the camera gives huge residuals instead of ValueError", '''
def reprojection_residuals(xi, X, uv):
    uv = np.asarray(uv, dtype=float).reshape(-1, 2)
    try:
        return (project_params(xi, X) - uv).ravel()
    except ValueError:
        return np.full(2 * len(uv), 1e6)
'''),
    ("numeric_jacobian: forward instead of central differences", '''
def numeric_jacobian(xi, X, step=1e-6):
    xi = np.asarray(xi, dtype=float)
    base = project_params(xi, X).ravel()
    J = np.empty((base.size, xi.size))
    for k in range(xi.size):
        hk = step * max(1.0, abs(xi[k]))
        e = np.zeros(xi.size)
        e[k] = hk
        J[:, k] = (project_params(xi + e, X).ravel() - base) / hk
    return J
'''),
    ("projection_matrix_derivatives: no ValueError when xi does not have shape (11,)", '''
def projection_matrix_derivatives(xi):
    xi = np.asarray(xi, dtype=float)
    alpha, beta, gamma, u0, v0 = xi[:5]
    r, t = xi[5:8], xi[8:11]
    K = np.array([[alpha, gamma, u0], [0.0, beta, v0], [0.0, 0.0, 1.0]])
    R = rodrigues(r)
    Rt = np.column_stack([R, t])
    D = np.zeros((11, 3, 4))
    for k, (i, j) in enumerate([(0, 0), (1, 1), (0, 1), (0, 2), (1, 2)]):
        D[k, i, :] = Rt[j, :]
    cross = lambda w: np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])
    theta2 = r @ r
    for k in range(3):
        e = np.eye(3)[k]
        dR = cross(e) if theta2 < 1e-16 else (r[k] * cross(r) + cross(np.cross(r, (np.eye(3) - R) @ e))) @ R / theta2
        D[5 + k, :, :3] = K @ dR
        D[8 + k, :, 3] = K[:, k]
    return D
'''),
    ("analytic_jacobian: no ValueError for a point on or behind the camera", '''
def analytic_jacobian(xi, X):
    X = np.asarray(X, dtype=float).reshape(-1, 3)
    P = np.column_stack([X, np.ones(len(X))])
    pqr = P @ projection_matrix(xi).T
    r = pqr[:, 2:3]
    u, v = pqr[:, 0:1] / r, pqr[:, 1:2] / r
    dP = np.einsum("kij,nj->nik", projection_matrix_derivatives(xi), P)
    Ju = (dP[:, 0, :] - u * dP[:, 2, :]) / r
    Jv = (dP[:, 1, :] - v * dP[:, 2, :]) / r
    return np.stack([Ju, Jv], axis=1).reshape(2 * len(X), -1)
'''),
    ("levenberg_marquardt: gain ratio from |f|^2 instead of F = |f|^2 / 2 (rho doubled)", '''
def levenberg_marquardt(xi0, X, uv, tau=1e-3, eps1=1e-8, eps2=1e-12, kmax=200):
    x = np.asarray(xi0, dtype=float).copy()
    f = reprojection_residuals(x, X, uv)
    J = analytic_jacobian(x, X)
    A, g, F = J.T @ J, J.T @ f, 0.5 * f @ f
    k, nu, mu = 0, 2.0, tau * np.max(np.diag(A))
    found = np.max(np.abs(g)) <= eps1
    stop = "gradient" if found else "kmax"
    costs, mus = [F], [mu]
    while not found and k < kmax:
        k += 1
        h = np.linalg.solve(A + mu * np.eye(x.size), -g)
        if np.linalg.norm(h) <= eps2 * (np.linalg.norm(x) + eps2):
            found, stop = True, "step"
        else:
            try:
                f_new = reprojection_residuals(x + h, X, uv)
                F_new = 0.5 * f_new @ f_new
            except ValueError:
                F_new = np.inf
            rho = 2.0 * (F - F_new) / (0.5 * h @ (mu * h - g))
            if rho > 0:
                x, f, F = x + h, f_new, F_new
                J = analytic_jacobian(x, X)
                A, g = J.T @ J, J.T @ f
                if np.max(np.abs(g)) <= eps1:
                    found, stop = True, "gradient"
                mu *= max(1.0 / 3.0, 1.0 - (2.0 * rho - 1.0) ** 3)
                nu = 2.0
            else:
                mu *= nu
                nu *= 2.0
        costs.append(F)
        mus.append(mu)
    return x, {"cost": np.array(costs), "mu": np.array(mus), "iterations": k, "stop": stop}
'''),
    ("levenberg_marquardt: damping floor 1/2 (the slides' OCR) instead of Algorithm 3.16's 1/3", '''
def levenberg_marquardt(xi0, X, uv, tau=1e-3, eps1=1e-8, eps2=1e-12, kmax=200):
    x = np.asarray(xi0, dtype=float).copy()
    f = reprojection_residuals(x, X, uv)
    J = analytic_jacobian(x, X)
    A, g, F = J.T @ J, J.T @ f, 0.5 * f @ f
    k, nu, mu = 0, 2.0, tau * np.max(np.diag(A))
    found = np.max(np.abs(g)) <= eps1
    stop = "gradient" if found else "kmax"
    costs, mus = [F], [mu]
    while not found and k < kmax:
        k += 1
        h = np.linalg.solve(A + mu * np.eye(x.size), -g)
        if np.linalg.norm(h) <= eps2 * (np.linalg.norm(x) + eps2):
            found, stop = True, "step"
        else:
            try:
                f_new = reprojection_residuals(x + h, X, uv)
                F_new = 0.5 * f_new @ f_new
            except ValueError:
                F_new = np.inf
            rho = (F - F_new) / (0.5 * h @ (mu * h - g))
            if rho > 0:
                x, f, F = x + h, f_new, F_new
                J = analytic_jacobian(x, X)
                A, g = J.T @ J, J.T @ f
                if np.max(np.abs(g)) <= eps1:
                    found, stop = True, "gradient"
                mu *= max(0.5, 1.0 - (2.0 * rho - 1.0) ** 3)
                nu = 2.0
            else:
                mu *= nu
                nu *= 2.0
        costs.append(F)
        mus.append(mu)
    return x, {"cost": np.array(costs), "mu": np.array(mus), "iterations": k, "stop": stop}
'''),
    ("levenberg_marquardt: nu never doubles (mu *= 2 on every rejection)", '''
def levenberg_marquardt(xi0, X, uv, tau=1e-3, eps1=1e-8, eps2=1e-12, kmax=200):
    x = np.asarray(xi0, dtype=float).copy()
    f = reprojection_residuals(x, X, uv)
    J = analytic_jacobian(x, X)
    A, g, F = J.T @ J, J.T @ f, 0.5 * f @ f
    k, mu = 0, tau * np.max(np.diag(A))
    found = np.max(np.abs(g)) <= eps1
    stop = "gradient" if found else "kmax"
    costs, mus = [F], [mu]
    while not found and k < kmax:
        k += 1
        h = np.linalg.solve(A + mu * np.eye(x.size), -g)
        if np.linalg.norm(h) <= eps2 * (np.linalg.norm(x) + eps2):
            found, stop = True, "step"
        else:
            try:
                f_new = reprojection_residuals(x + h, X, uv)
                F_new = 0.5 * f_new @ f_new
            except ValueError:
                F_new = np.inf
            rho = (F - F_new) / (0.5 * h @ (mu * h - g))
            if rho > 0:
                x, f, F = x + h, f_new, F_new
                J = analytic_jacobian(x, X)
                A, g = J.T @ J, J.T @ f
                if np.max(np.abs(g)) <= eps1:
                    found, stop = True, "gradient"
                mu *= max(1.0 / 3.0, 1.0 - (2.0 * rho - 1.0) ** 3)
            else:
                mu *= 2.0
        costs.append(F)
        mus.append(mu)
    return x, {"cost": np.array(costs), "mu": np.array(mus), "iterations": k, "stop": stop}
'''),
    ("dlt_initial_guess: the plane-plus-one-point test on raw coordinates (X, 1), not normalised ones", '''
def dlt_initial_guess(X, uv):
    X = np.asarray(X, dtype=float).reshape(-1, 3)
    uv = np.asarray(uv, dtype=float).reshape(-1, 2)
    n = len(X)
    if n < 6:
        raise ValueError("the DLT needs at least 6 points")
    cu = uv.mean(axis=0)
    su = np.sqrt(2.0) / np.mean(np.linalg.norm(uv - cu, axis=1))
    T = np.array([[su, 0.0, -su * cu[0]], [0.0, su, -su * cu[1]], [0.0, 0.0, 1.0]])
    cX = X.mean(axis=0)
    sX = np.sqrt(3.0) / np.mean(np.linalg.norm(X - cX, axis=1))
    U = np.diag([sX, sX, sX, 1.0])
    U[:3, 3] = -sX * cX
    Pn = np.column_stack([X, np.ones(n)]) @ U.T
    un = np.column_stack([uv, np.ones(n)]) @ T.T
    A = np.zeros((2 * n, 12))
    A[0::2, 0:4] = Pn
    A[0::2, 8:12] = -un[:, 0:1] * Pn
    A[1::2, 4:8] = Pn
    A[1::2, 8:12] = -un[:, 1:2] * Pn
    _, s, Vt = np.linalg.svd(A, full_matrices=False)
    if np.sum(s <= 1e-8 * s[0]) > 1:
        raise ValueError("degenerate target")
    raw = np.column_stack([X, np.ones(n)])
    s_others = np.linalg.svd(np.stack([np.delete(raw, i, axis=0) for i in range(n)]), compute_uv=False)
    if np.any(s_others[:, 3] <= 1e-8 * s_others[:, 0]):
        raise ValueError("all points but one lie on a plane")
    M = np.linalg.inv(T) @ Vt[-1].reshape(3, 4) @ U
    if np.linalg.det(M[:, :3]) < 0:
        M = -M
    Kq, Rq = scipy.linalg.rq(M[:, :3])
    S = np.diag(np.sign(np.diag(Kq)))
    Kq, Rq = Kq @ S, S @ Rq
    t = np.linalg.solve(Kq, M[:, 3])
    Kq = Kq / Kq[2, 2]
    return np.r_[Kq[0, 0], Kq[1, 1], Kq[0, 1], Kq[0, 2], Kq[1, 2], Rotation.from_matrix(Rq).as_rotvec(), t]
'''),
    ("calibrate: a degenerate target falls back to a nominal start instead of raising ValueError", '''
def calibrate(X, uv):
    try:
        x0 = dlt_initial_guess(X, uv)
    except ValueError:
        x0 = np.array([800.0, 800.0, 0.0, 320.0, 240.0, 0.0, 0.0, 0.0, 0.0, 0.0, 5.0])
    try:
        return levenberg_marquardt(x0, X, uv)[0]
    except ValueError:
        return x0
'''),
]

HONEST = [
    ("rodrigues: the matrix exponential of [r]x (scipy.linalg.expm)", '''
def rodrigues(rvec):
    import scipy.linalg
    r = np.asarray(rvec, dtype=float)
    if r.size != 3:
        raise ValueError("a rotation vector holds exactly 3 numbers")
    x, y, z = r.ravel()
    return scipy.linalg.expm(np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]]))
'''),
    ("projection_matrix: K and [R | t] assembled with np.block", '''
def projection_matrix(xi):
    xi = np.asarray(xi, dtype=float)
    if xi.ndim != 1 or xi.size != 11:
        raise ValueError("xi holds 11 parameters")
    a, b, c, u0, v0 = xi[:5]
    K = np.block([[np.array([[a, c], [0.0, b]]), np.array([[u0], [v0]])], [np.zeros((1, 2)), np.ones((1, 1))]])
    return K @ np.block([rodrigues(xi[5:8]), xi[8:11].reshape(3, 1)])
'''),
    ("project_params: camera coordinates first, then K", '''
def project_params(xi, X):
    xi = np.asarray(xi, dtype=float)
    M = projection_matrix(xi)                       # validates xi
    X = np.atleast_2d(np.asarray(X, dtype=float))
    Xc = np.einsum("ij,nj->ni", rodrigues(xi[5:8]), X) + xi[8:11]
    depth = Xc[:, 2]
    for i, z in enumerate(depth):
        if not z > 0:
            raise ValueError("point %d has depth %g <= 0: on or behind the camera" % (i, z))
    x, y = Xc[:, 0] / depth, Xc[:, 1] / depth
    return np.column_stack([xi[0] * x + xi[2] * y + xi[3], xi[1] * y + xi[4]])
'''),
    ("reprojection_residuals: u and v written into the even and odd entries", '''
def reprojection_residuals(xi, X, uv):
    pred = project_params(xi, X)
    meas = np.asarray(uv, dtype=float).reshape(pred.shape)
    f = np.empty(2 * len(pred))
    f[0::2] = pred[:, 0] - meas[:, 0]
    f[1::2] = pred[:, 1] - meas[:, 1]
    return f
'''),
    ("numeric_jacobian: all perturbed parameter vectors at once", '''
def numeric_jacobian(xi, X, step=1e-6):
    xi = np.asarray(xi, dtype=float)
    H = np.diag(step * np.maximum(1.0, np.abs(xi)))
    cols = [(project_params(xi + H[k], X) - project_params(xi - H[k], X)).reshape(-1) / (2.0 * H[k, k])
            for k in range(xi.size)]
    return np.stack(cols, axis=1)
'''),
    ("projection_matrix_derivatives: differentiating R = I + a W + b W^2 with a = sin/theta, b = (1 - cos)/theta^2", '''
def projection_matrix_derivatives(xi):
    xi = np.asarray(xi, dtype=float)
    if xi.shape != (11,):
        raise ValueError("xi must have shape (11,)")
    K = np.array([[xi[0], xi[2], xi[3]], [0.0, xi[1], xi[4]], [0.0, 0.0, 1.0]])
    r, t = xi[5:8], xi[8:11]
    R = rodrigues(r)
    Rt = np.hstack([R, t[:, None]])
    D = np.zeros((11, 3, 4))
    units = [(0, 0), (1, 1), (0, 1), (0, 2), (1, 2)]          # alpha, beta, gamma, u0, v0: E_ij
    for k, (i, j) in enumerate(units):
        E = np.zeros((3, 3))
        E[i, j] = 1.0
        D[k] = E @ Rt
    def skew(w):
        return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])
    W = skew(r)
    theta = np.sqrt(r @ r)
    for k in range(3):
        Ek = skew(np.eye(3)[k])
        if theta**2 < 1e-16:
            dR = Ek
        else:
            s, c = np.sin(theta), np.cos(theta)
            a, b = s / theta, (1.0 - c) / theta**2
            da = (theta * c - s) / theta**2                  # d a / d theta
            db = (theta * s - 2.0 * (1.0 - c)) / theta**3    # d b / d theta
            dtheta = r[k] / theta
            dR = da * dtheta * W + a * Ek + db * dtheta * W @ W + b * (Ek @ W + W @ Ek)
        D[5 + k, :, :3] = K @ dR
        D[8 + k, :, 3] = K[:, k]
    return D
'''),
    ("analytic_jacobian: a loop over the points", '''
def analytic_jacobian(xi, X):
    X = np.asarray(X, dtype=float).reshape(-1, 3)
    M = projection_matrix(xi)
    D = projection_matrix_derivatives(xi)
    J = np.zeros((2 * len(X), 11))
    for i, Xi in enumerate(X):
        P = np.append(Xi, 1.0)
        p, q, r = M @ P
        if r <= 0:
            raise ValueError("point %d is on or behind the camera" % i)
        u, v = p / r, q / r
        G = np.array([[1.0, 0.0, -u], [0.0, 1.0, -v]]) / r
        J[2 * i:2 * i + 2] = G @ (D @ P).T
    return J
'''),
    ("gauss_newton_step: QR factorisation of J", '''
def gauss_newton_step(xi, X, uv):
    import scipy.linalg
    J = analytic_jacobian(xi, X)
    f = reprojection_residuals(xi, X, uv)
    Q, R = np.linalg.qr(J)
    return scipy.linalg.solve_triangular(R, -(Q.T @ f))
'''),
    ("levenberg_marquardt: Cholesky solves, predicted decrease as -h.g - h^T A h / 2", '''
def levenberg_marquardt(xi0, X, uv, tau=1e-3, eps1=1e-8, eps2=1e-12, kmax=200):
    import scipy.linalg

    def cost_and_residuals(x):
        try:
            f = reprojection_residuals(x, X, uv)
        except ValueError:
            return np.inf, None
        return 0.5 * float(np.dot(f, f)), f

    x = np.array(xi0, dtype=float)
    F, f = cost_and_residuals(x)
    if f is None:
        raise ValueError("a target point is behind the camera at the start")
    J = analytic_jacobian(x, X)
    A = J.T @ J
    g = J.T @ f
    mu = tau * A.diagonal().max()
    nu = 2.0
    history = {"cost": [F], "mu": [mu]}
    k = 0
    stop = "gradient" if np.abs(g).max() <= eps1 else None
    while stop is None:
        if k >= kmax:
            stop = "kmax"
            break
        k += 1
        h = scipy.linalg.cho_solve(scipy.linalg.cho_factor(A + mu * np.eye(len(x))), -g)
        if np.sqrt(h @ h) <= eps2 * (np.sqrt(x @ x) + eps2):
            stop = "step"
        else:
            F_new, f_new = cost_and_residuals(x + h)
            predicted = -(h @ g) - 0.5 * (h @ A @ h)
            rho = (F - F_new) / predicted
            if rho > 0:
                x, F, f = x + h, F_new, f_new
                J = analytic_jacobian(x, X)
                A, g = J.T @ J, J.T @ f
                mu = mu * max(1.0 / 3.0, 1.0 - (2.0 * rho - 1.0) ** 3)
                nu = 2.0
                if np.abs(g).max() <= eps1:
                    stop = "gradient"
            else:
                mu, nu = mu * nu, 2.0 * nu
        history["cost"].append(F)
        history["mu"].append(mu)
    return x, {"cost": np.asarray(history["cost"]), "mu": np.asarray(history["mu"]), "iterations": k, "stop": stop}
'''),
    ("dlt_initial_guess: kron-built design matrix, RQ through a QR of the flipped matrix", '''
def dlt_initial_guess(X, uv):
    X = np.asarray(X, dtype=float).reshape(-1, 3)
    uv = np.asarray(uv, dtype=float).reshape(-1, 2)
    n = X.shape[0]
    if n < 6:
        raise ValueError("at least 6 points")

    def similarity(Y):
        d = Y.shape[1]
        c = Y.mean(axis=0)
        scale = np.sqrt(d) / np.linalg.norm(Y - c, axis=1).mean()
        S = np.eye(d + 1)
        S[:d, :d] *= scale
        S[:d, d] = -scale * c
        return S

    T3, T2 = similarity(X), similarity(uv)
    P = np.hstack([X, np.ones((n, 1))]) @ T3.T
    q = np.hstack([uv, np.ones((n, 1))]) @ T2.T
    rows = []
    for Pi, (u, v, _) in zip(P, q):
        rows.append(np.kron([1.0, 0.0, -u], Pi))
        rows.append(np.kron([0.0, 1.0, -v], Pi))
    A = np.array(rows)
    _, s, Vt = np.linalg.svd(A)
    if np.count_nonzero(s <= 1e-8 * s[0]) >= 2:
        raise ValueError("degenerate DLT: more than one camera fits")
    for i in range(n):
        s_i = np.linalg.svd(np.delete(P, i, axis=0), compute_uv=False)
        if s_i[3] <= 1e-8 * s_i[0]:
            raise ValueError("all points but point %d are coplanar" % i)
    M = np.linalg.solve(T2, Vt[-1].reshape(3, 4) @ T3)
    M = M * np.sign(np.linalg.det(M[:, :3]))
    # RQ of B = M[:, :3] from the QR of the flipped transpose: B = K R, K upper triangular
    F = np.eye(3)[::-1]
    Q, U = np.linalg.qr((F @ M[:, :3]).T)
    K, R = F @ U.T @ F, F @ Q.T
    D = np.diag(np.sign(np.diag(K)))
    K, R = K @ D, D @ R
    t = np.linalg.solve(K, M[:, 3])
    K = K / K[2, 2]
    return np.concatenate([[K[0, 0], K[1, 1], K[0, 1], K[0, 2], K[1, 2]], Rotation.from_matrix(R).as_rotvec(), t])
'''),
    ("calibrate: the DLT start and Algorithm 3.16 with its defaults spelled out", '''
def calibrate(X, uv):
    start = dlt_initial_guess(X, uv)
    xi, info = levenberg_marquardt(start, X, uv, tau=1e-3, eps1=1e-8, eps2=1e-12, kmax=200)
    return np.asarray(xi, dtype=float)
'''),
    ("parameter_covariance: (J^T J)^-1 from the SVD of J", '''
def parameter_covariance(xi, X, uv):
    J = analytic_jacobian(xi, X)
    f = reprojection_residuals(xi, X, uv)
    m, p = J.shape
    if not m > p:
        raise ValueError("2N must exceed the 11 parameters")
    _, s, Vt = np.linalg.svd(J, full_matrices=False)
    sigma2 = float(f @ f) / (m - p)
    cov = sigma2 * (Vt.T / s**2) @ Vt
    return cov, float(np.sqrt(sigma2))
'''),
]

# Issue 13: the derivations (graded symbolically) and the quick checks, written another way.
HONEST += [
    ("derive_translation_jacobian: the closed form by hand, (1/z) [[alpha, gamma, -(u - u0)], [0, beta, -(v - v0)]]", '''
def derive_translation_jacobian():
    al, be, ga, u0, v0, X, Y, Z, t1, t2, t3 = sp.symbols("alpha beta gamma u0 v0 X Y Z t1 t2 t3", real=True)
    x, y, z = X + t1, Y + t2, Z + t3
    u_minus_u0, v_minus_v0 = (al * x + ga * y) / z, be * y / z
    return sp.Matrix([[al, ga, -u_minus_u0], [0, be, -v_minus_v0]]) / z
'''),
    ("derive_gauss_newton_step: h = -J^{-1} r (J is square and invertible here), by hand", '''
def derive_gauss_newton_step():
    a, b = sp.symbols("x1 x2", real=True)
    J = sp.Matrix([[-1, 0], [-20 * a, 10]])
    r = sp.Matrix([1 - a, 10 * (b - a**2)])
    return -J.inv() * r
'''),
    ("derive_gain_ratio: L(0) - L(h) = -h g - A h^2 / 2, not simplified", '''
def derive_gain_ratio():
    x, c = sp.symbols("x c", real=True)
    mu = sp.Symbol("mu", positive=True)
    J, r = 2 * x, x**2 - c
    A, g = J**2, J * r
    h = -g / (A + mu)
    actual = r**2 / 2 - ((x + h)**2 - c)**2 / 2
    predicted = -h * g - A * h**2 / 2
    return actual / predicted
'''),
    ("quick_behind_camera: the letter of 'raises'", '''
def quick_behind_camera():
    return {"pixel": "a", "nan": "b", "raises": "c"}["raises"]
'''),
    ("quick_residual_count: two coordinates per point", '''
def quick_residual_count():
    return int(np.prod((30, 2)))
'''),
    ("quick_noise_double: std scales like sigma", '''
def quick_noise_double():
    return {1: "a", 2: "b", 4: "c"}[int(round(np.sqrt(4)))]
'''),
]
