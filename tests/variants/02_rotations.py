"""Answer variants of chapter 02 (tests/variants/README.md).

SLOPPY: each passes the notebook's visible tests but breaks one sentence of its docstring.
HONEST: each is a correct answer written another way than the reference (another algorithm, loops,
einsum); the chapter's other functions they call are the reference's.
"""

SLOPPY = [
    ("elementary_rotation: accepts an upper-case axis name (only 'x', 'y', 'z' are allowed)", '''
def elementary_rotation(axis, angle):
    c, s = np.cos(angle), np.sin(angle)
    axis = axis.lower()
    if axis == "x":
        return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    if axis == "y":
        return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    if axis == "z":
        return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    raise ValueError(axis)
'''),
    ("is_rotation: the old default atol=1e-6 rejects a rotation rounded to 6 decimals (default 1e-5)", '''
def is_rotation(R, atol=1e-6):
    R = np.asarray(R, dtype=float)
    if R.shape != (3, 3) or not np.all(np.isfinite(R)):
        return False
    return bool(np.max(np.abs(R.T @ R - np.eye(3))) <= atol and np.linalg.det(R) > 0)
'''),
    ("is_rotation: strict < instead of the stated max |R^T R - I| <= atol", '''
def is_rotation(R, atol=1e-5):
    try:
        R = np.asarray(R, dtype=float)
    except (TypeError, ValueError):
        return False
    if R.shape != (3, 3) or not np.all(np.isfinite(R)):
        return False
    return bool(np.max(np.abs(R.T @ R - np.eye(3))) < atol and np.linalg.det(R) > 0)
'''),
    ("is_rotation: raises on non-numeric input (it must never raise)", '''
def is_rotation(R, atol=1e-5):
    R = np.asarray(R, dtype=float)
    if R.shape != (3, 3) or not np.all(np.isfinite(R)):
        return False
    return bool(np.max(np.abs(R.T @ R - np.eye(3))) <= atol and np.linalg.det(R) > 0)
'''),
    ("matrix_to_euler: gimbal lock tested with cos(beta) < 1e-6 instead of the stated 1e-9", '''
def matrix_to_euler(R):
    R = np.asarray(R, dtype=float)
    if not is_rotation(R):
        raise ValueError("not a rotation")
    cb = np.hypot(R[0, 0], R[1, 0])
    beta = np.arctan2(-R[2, 0], cb)
    if cb < 1e-6:
        return np.array([0.0, beta, np.arctan2(-R[0, 1], R[1, 1])])
    return np.array([np.arctan2(R[2, 1], R[2, 2]), beta, np.arctan2(R[1, 0], R[0, 0])])
'''),
    ("hat: accepts any array of 3 elements, (3, 1) included (the shape must be (3,))", '''
def hat(w):
    w = np.asarray(w, dtype=float)
    if w.size != 3:
        raise ValueError("w must have 3 elements")
    w = w.ravel()
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])
'''),
    ("vee: a relative tolerance 1e-9 max|W| instead of the stated absolute max |W + W^T| <= 1e-9", '''
def vee(W):
    W = np.asarray(W, dtype=float)
    if W.shape != (3, 3) or np.max(np.abs(W + W.T)) > 1e-9 * max(1.0, np.max(np.abs(W))):
        raise ValueError("not skew-symmetric")
    return np.array([W[2, 1], W[0, 2], W[1, 0]])
'''),
    ("vee: no shape check, a (2, 2) matrix raises IndexError instead of ValueError", '''
def vee(W):
    W = np.asarray(W, dtype=float)
    if np.max(np.abs(W + W.T)) > 1e-9:
        raise ValueError("not skew-symmetric")
    return np.array([W[2, 1], W[0, 2], W[1, 0]])
'''),
    ("so3_exp: insists on shape (3,) and rejects OpenCV's (3, 1) rvec (exactly 3 elements are accepted)", '''
def so3_exp(rvec):
    rvec = np.asarray(rvec, dtype=float)
    if rvec.shape != (3,):
        raise ValueError("rvec must have shape (3,)")
    K = hat(rvec)
    th = np.linalg.norm(rvec)
    if th < 1e-6:
        return np.eye(3) + (1 - th**2 / 6) * K + (0.5 - th**2 / 24) * (K @ K)
    return np.eye(3) + np.sin(th) / th * K + (1 - np.cos(th)) / th**2 * (K @ K)
'''),
    ("so3_exp: Taylor switch at 0.1 instead of the stated 1e-6 (off by 1e-9 at angle 0.05)", '''
def so3_exp(rvec):
    rvec = np.asarray(rvec, dtype=float)
    if rvec.size != 3:
        raise ValueError("rvec must have 3 elements")
    rvec = rvec.reshape(3)
    K = hat(rvec)
    th = np.linalg.norm(rvec)
    if th < 0.1:
        return np.eye(3) + (1 - th**2 / 6) * K + (0.5 - th**2 / 24) * (K @ K)
    return np.eye(3) + np.sin(th) / th * K + (1 - np.cos(th)) / th**2 * (K @ K)
'''),
    ("so3_log: near pi the axis signs come from the diagonal only (wrong for a general axis at exactly pi)", '''
def so3_log(R):
    R = np.asarray(R, dtype=float)
    if not is_rotation(R):
        raise ValueError("not a rotation")
    s = 0.5 * np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    c = 0.5 * (np.trace(R) - 1.0)
    th = np.arctan2(np.linalg.norm(s), c)
    if c > 0:
        return (1.0 + th**2 / 6.0 if th < 1e-6 else th / np.linalg.norm(s)) * s
    n = np.sqrt(np.maximum(np.diag(R) - c, 0.0) / (1.0 - c))
    n = np.where(s < 0, -n, n)
    return th * n
'''),
    ("quat_to_matrix: refuses only the exact zero quaternion (the stated threshold is norm below 1e-12)", '''
def quat_to_matrix(q):
    q = np.asarray(q, dtype=float)
    if q.shape != (4,) or not np.any(q):
        raise ValueError("not a rotation quaternion")
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
'''),
    ("matrix_to_quat: checks only det(R) > 0, so a scaled matrix is not refused (R must be a rotation)", '''
def matrix_to_quat(R):
    R = np.asarray(R, dtype=float)
    if R.shape != (3, 3) or np.linalg.det(R) <= 0:
        raise ValueError("not a rotation")
    tr = np.trace(R)
    k = int(np.argmax([tr, R[0, 0], R[1, 1], R[2, 2]]))
    if k == 0:
        w = 0.5 * np.sqrt(1 + tr)
        q = np.array([w, (R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w), (R[1, 0] - R[0, 1]) / (4 * w)])
    elif k == 1:
        x = 0.5 * np.sqrt(1 + R[0, 0] - R[1, 1] - R[2, 2])
        q = np.array([(R[2, 1] - R[1, 2]) / (4 * x), x, (R[0, 1] + R[1, 0]) / (4 * x), (R[0, 2] + R[2, 0]) / (4 * x)])
    elif k == 2:
        y = 0.5 * np.sqrt(1 - R[0, 0] + R[1, 1] - R[2, 2])
        q = np.array([(R[0, 2] - R[2, 0]) / (4 * y), (R[0, 1] + R[1, 0]) / (4 * y), y, (R[1, 2] + R[2, 1]) / (4 * y)])
    else:
        z = 0.5 * np.sqrt(1 - R[0, 0] - R[1, 1] + R[2, 2])
        q = np.array([(R[1, 0] - R[0, 1]) / (4 * z), (R[0, 2] + R[2, 0]) / (4 * z), (R[1, 2] + R[2, 1]) / (4 * z), z])
    q = q / np.linalg.norm(q)
    return -q if q[0] < 0 else q
'''),
    ("slerp: the inputs are not normalised first (only the output is)", '''
def slerp(q0, q1, t):
    q0, q1 = np.asarray(q0, dtype=float), np.asarray(q1, dtype=float)
    t = np.asarray(t, dtype=float).reshape(-1, 1)
    d = q0 @ q1
    if d < 0:
        q1, d = -q1, -d
    if d > 1 - 1e-12:
        q = (1 - t) * q0 + t * q1
    else:
        om = np.arccos(np.clip(d, -1.0, 1.0))
        q = (np.sin((1 - t) * om) * q0 + np.sin(t * om) * q1) / np.sin(om)
    return q / np.linalg.norm(q, axis=1, keepdims=True)
'''),
    ("nearest_rotation: the determinant fix uses sign(det M), which is 0 for a rank-2 M (det(U V^T) is +-1)", '''
def nearest_rotation(M):
    M = np.asarray(M, dtype=float)
    if M.shape != (3, 3) or not np.all(np.isfinite(M)):
        raise ValueError("M must be a finite 3x3 matrix")
    U, _, Vt = np.linalg.svd(M)
    return U @ np.diag([1.0, 1.0, np.sign(np.linalg.det(M))]) @ Vt
'''),
    ("se3_exp: (1 - cos theta) / theta^2 as written loses digits just above the switch (error 1e-11 > 1e-13)", '''
def se3_exp(xi):
    xi = np.asarray(xi, dtype=float)
    if xi.size != 6:
        raise ValueError("xi must have 6 elements")
    rho, omega = xi[:3], xi[3:]
    W = hat(omega)
    th = np.linalg.norm(omega)
    if th < 1e-6:
        b, c = 0.5 - th**2 / 24, 1 / 6 - th**2 / 120
    else:
        b, c = (1 - np.cos(th)) / th**2, (th - np.sin(th)) / th**3
    T = np.eye(4)
    T[:3, :3] = so3_exp(omega)
    T[:3, 3] = (np.eye(3) + b * W + c * W @ W) @ rho
    return T
'''),
    ("derive_rotation_derivative: cos(theta) [n]_x drops the sin(theta) [n]_x^2 term (right at 0 and pi only)", '''
def derive_rotation_derivative():
    theta = sp.Symbol("theta", real=True)
    K = sp.Matrix([[0, -2, 2], [2, 0, -1], [-2, 1, 0]]) / 3
    return sp.cos(theta) * K
'''),
]

HONEST = [
    ("elementary_rotation: Rodrigues' formula about the unit axis", '''
def elementary_rotation(axis, angle):
    if not isinstance(axis, str) or axis not in ("x", "y", "z"):
        raise ValueError("axis must be 'x', 'y' or 'z', got %r" % (axis,))
    e = np.zeros(3)
    e["xyz".index(axis)] = 1.0
    E = np.array([[0.0, -e[2], e[1]], [e[2], 0.0, -e[0]], [-e[1], e[0], 0.0]])
    return np.cos(angle) * np.eye(3) + np.sin(angle) * E + (1.0 - np.cos(angle)) * np.outer(e, e)
'''),
    ("is_rotation: Gram matrix by loops, determinant as a triple product", '''
def is_rotation(R, atol=1e-5):
    try:
        A = np.array(R, dtype=float)
    except Exception:
        return False
    if A.ndim != 2 or A.shape != (3, 3) or np.isnan(A).any() or np.isinf(A).any():
        return False
    worst = 0.0
    for i in range(3):
        for j in range(3):
            g = A[0, i] * A[0, j] + A[1, i] * A[1, j] + A[2, i] * A[2, j]
            worst = max(worst, abs(g - (1.0 if i == j else 0.0)))
    if worst > atol:
        return False
    return float(np.dot(np.cross(A[0], A[1]), A[2])) > 0.0
'''),
    ("euler_to_matrix: the entries written out", '''
def euler_to_matrix(alpha, beta, gamma):
    ca, sa, cb, sb, cg, sg = np.cos(alpha), np.sin(alpha), np.cos(beta), np.sin(beta), np.cos(gamma), np.sin(gamma)
    return np.array([
        [cg * cb, cg * sb * sa - sg * ca, cg * sb * ca + sg * sa],
        [sg * cb, sg * sb * sa + cg * ca, sg * sb * ca - cg * sa],
        [-sb, cb * sa, cb * ca],
    ])
'''),
    ("matrix_to_euler: beta from the last row, gamma at the lock from the second column", '''
def matrix_to_euler(R):
    if not is_rotation(R):
        raise ValueError("R is not a rotation")
    R = np.asarray(R, dtype=float)
    cos_beta = np.sqrt(R[0, 0] ** 2 + R[1, 0] ** 2)
    beta = np.arctan2(-R[2, 0], cos_beta)
    if cos_beta < 1e-9:
        return np.array([0.0, beta, np.arctan2(-R[0, 1], R[1, 1])])
    return np.array([np.arctan2(R[2, 1], R[2, 2]), beta, np.arctan2(R[1, 0], R[0, 0])])
'''),
    ("hat: columns are w x e_j", '''
def hat(w):
    w = np.asarray(w, dtype=float)
    if w.ndim != 1 or len(w) != 3:
        raise ValueError("w must have shape (3,)")
    return np.stack([np.cross(w, e) for e in np.eye(3)], axis=1)
'''),
    ("vee: from the antisymmetric part (W - W^T) / 2", '''
def vee(W):
    W = np.asarray(W, dtype=float)
    if W.shape != (3, 3):
        raise ValueError("W must be 3x3")
    if np.abs(W + W.T).max() > 1e-9:
        raise ValueError("W is not skew-symmetric")
    A = 0.5 * (W - W.T)
    return np.array([A[2, 1], A[0, 2], A[1, 0]])
'''),
    ("so3_exp: through the unit quaternion (cos theta/2, sin(theta/2)/theta r)", '''
def so3_exp(rvec):
    r = np.asarray(rvec, dtype=float)
    if r.size != 3:
        raise ValueError("rvec must have exactly 3 elements")
    r = r.reshape(3)
    th = np.sqrt(r @ r)
    k = 0.5 - th * th / 48.0 if th < 1e-6 else np.sin(th / 2) / th
    w = np.cos(th / 2)
    x, y, z = k * r
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
'''),
    ("so3_log: the axis as the null vector of R - I (SVD) past 60 degrees, the antisymmetric part below", '''
def so3_log(R):
    if not is_rotation(R):
        raise ValueError("R is not a rotation")
    R = np.asarray(R, dtype=float)
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])   # 2 sin(theta) n
    cos_t = 0.5 * (R[0, 0] + R[1, 1] + R[2, 2] - 1.0)
    sin_t = 0.5 * np.sqrt(w @ w)
    theta = np.arctan2(sin_t, cos_t)
    if cos_t >= 0.5:
        k = 0.5 * (1.0 + theta * theta / 6.0) if sin_t < 1e-8 else 0.5 * theta / sin_t
        return k * w
    n = np.linalg.svd(R - np.eye(3))[2][-1]
    if n @ w < 0:
        n = -n
    return theta * n
'''),
    ("quat_multiply: the left-multiplication matrix of p", '''
def quat_multiply(p, q):
    a, b, c, d = np.asarray(p, dtype=float)
    L = np.array([[a, -b, -c, -d], [b, a, -d, c], [c, d, a, -b], [d, -c, b, a]])
    return L @ np.asarray(q, dtype=float)
'''),
    ("quat_to_matrix: columns from the sandwich product q (0, e_i) q*", '''
def quat_to_matrix(q):
    q = np.asarray(q, dtype=float)
    if q.shape != (4,):
        raise ValueError("q must have shape (4,)")
    n = np.sqrt(np.sum(q * q))
    if n <= 1e-12:
        raise ValueError("zero quaternion")
    q = q / n
    qc = q * np.array([1.0, -1.0, -1.0, -1.0])
    cols = [quat_multiply(quat_multiply(q, np.r_[0.0, e]), qc)[1:] for e in np.eye(3)]
    return np.stack(cols, axis=1)
'''),
    ("matrix_to_quat: the dominant eigenvector of the symmetric 4x4 matrix of R (Bar-Itzhack)", '''
def matrix_to_quat(R):
    if not is_rotation(R):
        raise ValueError("R is not a rotation")
    R = np.asarray(R, dtype=float)
    r = R
    K = np.array([
        [r[0, 0] + r[1, 1] + r[2, 2], r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]],
        [r[2, 1] - r[1, 2], r[0, 0] - r[1, 1] - r[2, 2], r[0, 1] + r[1, 0], r[0, 2] + r[2, 0]],
        [r[0, 2] - r[2, 0], r[0, 1] + r[1, 0], -r[0, 0] + r[1, 1] - r[2, 2], r[1, 2] + r[2, 1]],
        [r[1, 0] - r[0, 1], r[0, 2] + r[2, 0], r[1, 2] + r[2, 1], -r[0, 0] - r[1, 1] + r[2, 2]],
    ]) / 3.0
    vals, vecs = np.linalg.eigh(K)
    q = vecs[:, np.argmax(vals)]
    q = q / np.linalg.norm(q)
    return q if q[0] >= 0 else -q
'''),
    ("slerp: rotate q0 towards the unit vector of q1 orthogonal to it, angle from atan2", '''
def slerp(q0, q1, t):
    a = np.asarray(q0, dtype=float)
    b = np.asarray(q1, dtype=float)
    a = a / np.sqrt(a @ a)
    b = b / np.sqrt(b @ b)
    if a @ b < 0:
        b = -b
    d = a @ b
    ts = np.atleast_1d(np.asarray(t, dtype=float))
    out = np.empty((len(ts), 4))
    if d > 1.0 - 1e-12:
        for i, s in enumerate(ts):
            v = (1 - s) * a + s * b
            out[i] = v / np.linalg.norm(v)
        return out
    perp = b - d * a
    omega = np.arctan2(np.linalg.norm(perp), d)
    u = perp / np.linalg.norm(perp)
    for i, s in enumerate(ts):
        out[i] = np.cos(s * omega) * a + np.sin(s * omega) * u
    return out
'''),
    ("nearest_rotation: the SVD of M^T, transposed back", '''
def nearest_rotation(M):
    A = np.array(M, dtype=float)
    if A.ndim != 2 or A.shape[0] != 3 or A.shape[1] != 3 or not np.isfinite(A).all():
        raise ValueError("M must be a finite 3x3 matrix")
    P, _, Qt = np.linalg.svd(A.T)                 # M^T = P S Qt, so M = Qt^T S P^T
    U, Vt = Qt.T, P.T
    s = 1.0 if np.linalg.det(U) * np.linalg.det(Vt) > 0 else -1.0
    return (U * np.array([1.0, 1.0, s])) @ Vt
'''),
    ("se3_exp: V summed as its power series below theta = 1, closed form (half angle) above", '''
def se3_exp(xi):
    x = np.asarray(xi, dtype=float)
    if x.size != 6:
        raise ValueError("xi must have exactly 6 elements")
    x = x.reshape(6)
    rho, om = x[:3], x[3:]
    W = hat(om)
    th = np.linalg.norm(om)
    if th < 1.0:
        V, term = np.eye(3), np.eye(3)
        for k in range(1, 30):
            term = term @ W / (k + 1)
            V = V + term
    else:
        b = 2.0 * np.sin(th / 2) ** 2 / th**2
        c = (th - np.sin(th)) / th**3
        V = np.eye(3) + b * W + c * W @ W
    T = np.eye(4)
    T[:3, :3] = so3_exp(om)
    T[:3, 3] = V @ rho
    return T
'''),
    ("derive_gimbal_lock_matrix: R does not depend on gamma, so evaluate at gamma = 0, alpha = phi", '''
def derive_gimbal_lock_matrix():
    phi = sp.Symbol("phi", real=True)
    Rx = sp.Matrix([[1, 0, 0], [0, sp.cos(phi), -sp.sin(phi)], [0, sp.sin(phi), sp.cos(phi)]])
    Ry = sp.Matrix([[sp.cos(sp.pi / 2), 0, sp.sin(sp.pi / 2)], [0, 1, 0], [-sp.sin(sp.pi / 2), 0, sp.cos(sp.pi / 2)]])
    return Ry * Rx
'''),
    ("derive_rotation_derivative: dR/dtheta = [n]_x R, with R from Rodrigues' formula", '''
def derive_rotation_derivative():
    theta = sp.Symbol("theta", real=True)
    n1, n2, n3 = sp.Rational(1, 3), sp.Rational(2, 3), sp.Rational(2, 3)
    K = sp.Matrix([[0, -n3, n2], [n3, 0, -n1], [-n2, n1, 0]])
    R = sp.eye(3) + sp.sin(theta) * K + (1 - sp.cos(theta)) * K**2
    return K * R
'''),
    ("quick_gimbal_pair: the triple that keeps alpha - gamma", '''
def quick_gimbal_pair():
    options = {"a": (0.9, 0.4), "b": (0.5, 1.0), "c": (0.3, 1.0)}
    return [k for k, (a, g) in options.items() if abs((a - g) - (0.4 - 0.9)) < 1e-12][0]
'''),
    ("quick_rvec_degrees: the plain answer", '''
def quick_rvec_degrees():
    return "b"
'''),
    ("quick_scipy_quaternion: the plain answer", '''
def quick_scipy_quaternion():
    return "b"
'''),
]
