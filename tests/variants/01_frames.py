"""Answer variants of chapter 01 (tests/variants/README.md).

SLOPPY: each passes the notebook's visible tests but breaks one sentence of its docstring.
HONEST: each is a correct answer written another way than the reference; the chapter's other
functions they call are the reference's.
"""

SLOPPY = [
    ("from_homogeneous: an absolute test |w| <= 1e-12 instead of the stated |w| <= 1e-12 max|x_k|", '''
def from_homogeneous(Xh):
    Xh = np.asarray(Xh, dtype=float)
    w = Xh[..., -1:]
    if np.any(np.abs(w) <= 1e-12):
        raise ValueError("point at infinity")
    return Xh[..., :-1] / w
'''),
    ("from_homogeneous: strict < drops the bound |w| <= 1e-12 max|x_k| (equality must raise)", '''
def from_homogeneous(Xh):
    Xh = np.asarray(Xh, dtype=float)
    w = Xh[..., -1:]
    if np.any(np.abs(w) < 1e-12 * np.max(np.abs(Xh), axis=-1, keepdims=True)):
        raise ValueError("point at infinity")
    return Xh[..., :-1] / w
'''),
    ("line_through: 1e-12 max(|p|, |q|) without the 1 of the stated max(1, |p|, |q|)", '''
def line_through(p, q):
    p, q = np.asarray(p, dtype=float), np.asarray(q, dtype=float)
    if np.linalg.norm(q - p) <= 1e-12 * max(np.linalg.norm(p), np.linalg.norm(q)):
        raise ValueError("the points coincide")
    l = np.cross(np.r_[p, 1.0], np.r_[q, 1.0])
    return l / np.hypot(l[0], l[1])
'''),
    ("line_through: an absolute test |q - p| <= 1e-12 (the stated one scales with max(1, |p|, |q|))", '''
def line_through(p, q):
    p, q = np.asarray(p, dtype=float), np.asarray(q, dtype=float)
    if np.linalg.norm(q - p) <= 1e-12:
        raise ValueError("the points coincide")
    l = np.cross(np.r_[p, 1.0], np.r_[q, 1.0])
    return l / np.hypot(l[0], l[1])
'''),
    ("intersect_lines: an absolute test |l x m| <= 1e-12 instead of the stated 1e-12 |l| |m|", '''
def intersect_lines(l, m):
    x = np.cross(np.asarray(l, dtype=float), np.asarray(m, dtype=float))
    nx = np.linalg.norm(x)
    if nx <= 1e-12:
        raise ValueError("same line")
    if abs(x[2]) > 1e-12 * nx:
        return x / x[2]
    x = x / nx
    x[2] = 0.0
    return x
'''),
    ("plane_through_points: an absolute collinearity test instead of the stated 1e-12 |Q-P| |R-P|", '''
def plane_through_points(P, Q, R):
    P, Q, R = (np.asarray(V, dtype=float) for V in (P, Q, R))
    n = np.cross(Q - P, R - P)
    if np.linalg.norm(n) <= 1e-12:
        raise ValueError("collinear points")
    n = n / np.linalg.norm(n)
    return np.append(n, -n @ P)
'''),
    ("point_plane_distance: a single point gives shape (1,), not the stated float", '''
def point_plane_distance(plane, X):
    plane = np.asarray(plane, dtype=float)
    if not np.any(plane[:3]):
        raise ValueError("zero normal")
    X = np.atleast_2d(np.asarray(X, dtype=float))
    return (X @ plane[:3] + plane[3]) / np.linalg.norm(plane[:3])
'''),
    ("make_rigid: tolerance 1e-5 instead of the stated max |R^T R - I| > 1e-6", '''
def make_rigid(R, t):
    R = np.asarray(R, dtype=float)
    if R.shape != (3, 3) or np.max(np.abs(R.T @ R - np.eye(3))) > 1e-5 or np.linalg.det(R) < 0:
        raise ValueError("not a rotation")
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, np.asarray(t, dtype=float).reshape(3)
    return T
'''),
    ("invert_rigid: checks the zeros of the last row but not its 1 (the row must be (0, 0, 0, 1))", '''
def invert_rigid(T):
    T = np.asarray(T, dtype=float)
    if T.shape != (4, 4) or np.any(T[3, :3] != 0.0):
        raise ValueError("not rigid")
    return make_rigid(T[:3, :3].T, -T[:3, :3].T @ T[:3, 3])
'''),
    ("fit_euclidean_2d: an absolute test hypot(C, S) <= 1e-12 (the stated one is relative)", '''
def fit_euclidean_2d(src, dst):
    src, dst = np.asarray(src, dtype=float), np.asarray(dst, dtype=float)
    if src.ndim != 2 or src.shape[1] != 2 or src.shape != dst.shape or len(src) < 2:
        raise ValueError("bad shapes")
    a, b = src - src.mean(0), dst - dst.mean(0)
    C, S = np.sum(a * b), np.sum(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0])
    if np.hypot(C, S) <= 1e-12:
        raise ValueError("undetermined rotation")
    th = np.arctan2(S, C)
    R = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
    H = np.eye(3)
    H[:2, :2], H[:2, 2] = R, dst.mean(0) - R @ src.mean(0)
    return H
'''),
    ("fit_similarity_2d: np.linalg.matrix_rank's default tolerance instead of the stated sigma_min <= 1e-10 sigma_max", '''
def fit_similarity_2d(src, dst):
    src, dst = np.asarray(src, dtype=float), np.asarray(dst, dtype=float)
    if src.ndim != 2 or src.shape[1] != 2 or src.shape != dst.shape or len(src) < 2:
        raise ValueError("bad shapes")
    n = len(src)
    x, y = src[:, 0], src[:, 1]
    A = np.zeros((2 * n, 4))
    A[0::2] = np.c_[x, -y, np.ones(n), np.zeros(n)]
    A[1::2] = np.c_[y, x, np.zeros(n), np.ones(n)]
    if np.linalg.matrix_rank(A) < 4:
        raise ValueError("degenerate")
    a, b, tx, ty = np.linalg.lstsq(A, dst.reshape(-1), rcond=None)[0]
    return np.array([[a, -b, tx], [b, a, ty], [0.0, 0.0, 1.0]])
'''),
    ("fit_affine_2d: sigma_min <= 1e-12 sigma_max instead of the stated 1e-10", '''
def fit_affine_2d(src, dst):
    src, dst = np.asarray(src, dtype=float), np.asarray(dst, dtype=float)
    if src.ndim != 2 or src.shape[1] != 2 or src.shape != dst.shape or len(src) < 3:
        raise ValueError("bad shapes")
    A = np.c_[src, np.ones(len(src))]
    sv = np.linalg.svd(A, compute_uv=False)
    if sv[-1] <= 1e-12 * sv[0]:
        raise ValueError("collinear")
    H = np.eye(3)
    H[:2] = np.linalg.lstsq(A, dst, rcond=None)[0].T
    return H
'''),
    ("fit_plane: an absolute test sigma_2 <= 1e-10 instead of the stated sigma_2 <= 1e-10 sigma_1", '''
def fit_plane(X):
    X = np.asarray(X, dtype=float)
    if X.ndim != 2 or X.shape[1] != 3 or len(X) < 3:
        raise ValueError("need N >= 3 points")
    c = X.mean(axis=0)
    _, sv, Vt = np.linalg.svd(X - c)
    if sv[1] <= 1e-10:
        raise ValueError("collinear")
    return np.append(Vt[-1], -Vt[-1] @ c)
'''),
    ("fit_conic: sigma_5 <= 1e-12 sigma_1 instead of the stated 1e-10", '''
def fit_conic(x):
    x = np.asarray(x, dtype=float)
    if x.ndim != 2 or x.shape[1] != 2 or len(x) < 5:
        raise ValueError("need N >= 5 points")
    u, v = x[:, 0], x[:, 1]
    D = np.c_[u * u, u * v, v * v, u, v, np.ones(len(x))]
    _, sv, Vt = np.linalg.svd(D)
    if sv[4] <= 1e-12 * sv[0]:
        raise ValueError("not unique")
    return Vt[-1]
'''),
]

HONEST = [
    ("to_homogeneous: fill an array of ones", '''
def to_homogeneous(X):
    X = np.asarray(X, dtype=float)
    out = np.ones(X.shape[:-1] + (X.shape[-1] + 1,))
    out[..., :-1] = X
    return out
'''),
    ("from_homogeneous: one point at a time", '''
def from_homogeneous(Xh):
    A = np.asarray(Xh, dtype=float)
    rows = np.atleast_2d(A)
    out = np.empty((rows.shape[0], rows.shape[1] - 1))
    for i, r in enumerate(rows):
        w = r[-1]
        if abs(w) <= 1e-12 * np.abs(r).max():
            raise ValueError("point %d is at infinity" % i)
        out[i] = r[:-1] / w
    return out if A.ndim == 2 else out[0]
'''),
    ("line_through: the left normal of q - p and c = -n . p", '''
def line_through(p, q):
    p = np.asarray(p, dtype=float)
    q = np.asarray(q, dtype=float)
    d = q - p
    if np.sqrt(d @ d) <= 1e-12 * max(1.0, np.sqrt(p @ p), np.sqrt(q @ q)):
        raise ValueError("the two points coincide")
    n = np.array([-d[1], d[0]]) / np.sqrt(d @ d)
    return np.array([n[0], n[1], -(n @ p)])
'''),
    ("intersect_lines: Cramer's rule, the direction (b, -a) for parallel lines", '''
def intersect_lines(l, m):
    a1, b1, c1 = np.asarray(l, dtype=float)
    a2, b2, c2 = np.asarray(m, dtype=float)
    cross = np.array([b1 * c2 - c1 * b2, c1 * a2 - a1 * c2, a1 * b2 - b1 * a2])
    size = np.sqrt(cross @ cross)
    if size <= 1e-12 * np.sqrt(a1**2 + b1**2 + c1**2) * np.sqrt(a2**2 + b2**2 + c2**2):
        raise ValueError("the lines coincide")
    det = cross[2]
    if abs(det) > 1e-12 * size:
        return np.array([cross[0] / det, cross[1] / det, 1.0])
    d = np.array([b1, -a1])
    d = d / np.linalg.norm(d)
    return np.array([d[0], d[1], 0.0])
'''),
    ("plane_through_points: the cross product by components", '''
def plane_through_points(P, Q, R):
    P, Q, R = (np.asarray(V, dtype=float) for V in (P, Q, R))
    u, v = Q - P, R - P
    n = np.array([u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]])
    if np.linalg.norm(n) <= 1e-12 * np.linalg.norm(u) * np.linalg.norm(v):
        raise ValueError("collinear points")
    n = n / np.linalg.norm(n)
    return np.array([n[0], n[1], n[2], -np.dot(n, P)])
'''),
    ("point_plane_distance: einsum over the rows", '''
def point_plane_distance(plane, X):
    a, b, c, e = np.asarray(plane, dtype=float)
    s = np.sqrt(a * a + b * b + c * c)
    if s == 0.0:
        raise ValueError("the plane has no normal")
    X = np.asarray(X, dtype=float)
    d = (np.einsum("...i,i->...", X, np.array([a, b, c])) + e) / s
    return float(d) if X.ndim == 1 else d
'''),
    ("make_rigid: np.block", '''
def make_rigid(R, t):
    R = np.asarray(R, dtype=float)
    if R.shape != (3, 3):
        raise ValueError("R must be 3x3")
    if np.abs(R.T @ R - np.eye(3)).max() > 1e-6 or np.linalg.det(R) < 0:
        raise ValueError("R is not a rotation")
    t = np.asarray(t, dtype=float).reshape(3, 1)
    return np.block([[R, t], [np.zeros((1, 3)), np.ones((1, 1))]])
'''),
    ("invert_rigid: einsum for -R^T t", '''
def invert_rigid(T):
    T = np.asarray(T, dtype=float)
    if T.shape != (4, 4) or np.abs(T[3] - np.array([0.0, 0.0, 0.0, 1.0])).max() > 1e-12:
        raise ValueError("not a rigid transformation")
    Rt = T[:3, :3].T
    return make_rigid(Rt, -np.einsum("ij,j->i", Rt, T[:3, 3]))
'''),
    ("transform_points: einsum, then from_homogeneous", '''
def transform_points(T, X):
    T = np.asarray(T, dtype=float)
    X = np.asarray(X, dtype=float)
    Xh = np.c_[X, np.ones(len(X))]
    return from_homogeneous(np.einsum("ij,nj->ni", T, Xh))
'''),
    ("express_displacement: the similarity transform written as a solve", '''
def express_displacement(D_A, T_AB):
    T_AB = np.asarray(T_AB, dtype=float)
    invert_rigid(T_AB)                      # the rigidity check of the docstring
    return np.linalg.solve(T_AB, np.asarray(D_A, dtype=float) @ T_AB)
'''),
    ("fit_euclidean_2d: Kabsch (SVD of the 2x2 cross-covariance with the determinant fix)", '''
def fit_euclidean_2d(src, dst):
    src = np.asarray(src, dtype=float)
    dst = np.asarray(dst, dtype=float)
    if src.ndim != 2 or dst.ndim != 2 or src.shape != dst.shape or src.shape[1] != 2 or src.shape[0] < 2:
        raise ValueError("need two (N, 2) arrays with N >= 2")
    a = src - src.mean(axis=0)
    b = dst - dst.mean(axis=0)
    C = np.einsum("ni,ni->", a, b)
    S = np.sum(a[:, 0] * b[:, 1]) - np.sum(a[:, 1] * b[:, 0])
    if np.sqrt(C * C + S * S) <= 1e-12 * np.sqrt(np.sum(a**2) * np.sum(b**2)):
        raise ValueError("the rotation is undetermined")
    U, _, Vt = np.linalg.svd(b.T @ a)
    R = U @ np.diag([1.0, np.linalg.det(U @ Vt)]) @ Vt
    H = np.eye(3)
    H[:2, :2] = R
    H[:2, 2] = dst.mean(axis=0) - R @ src.mean(axis=0)
    return H
'''),
    ("fit_similarity_2d: the closed form on centred points (the design matrix only for the degeneracy test)", '''
def fit_similarity_2d(src, dst):
    src = np.asarray(src, dtype=float)
    dst = np.asarray(dst, dtype=float)
    if src.ndim != 2 or src.shape[1] != 2 or dst.shape != src.shape or len(src) < 2:
        raise ValueError("need two (N, 2) arrays with N >= 2")
    rows = []
    for (x, y) in src:
        rows += [[x, -y, 1.0, 0.0], [y, x, 0.0, 1.0]]
    sv = np.linalg.svd(np.array(rows), compute_uv=False)
    if sv.min() <= 1e-10 * sv.max():
        raise ValueError("degenerate configuration")
    ms, md = src.mean(axis=0), dst.mean(axis=0)
    a_, b_ = src - ms, dst - md
    q = np.sum(a_ * a_)
    a = np.sum(a_ * b_) / q
    b = np.sum(a_[:, 0] * b_[:, 1] - a_[:, 1] * b_[:, 0]) / q
    sR = np.array([[a, -b], [b, a]])
    t = md - sR @ ms
    return np.array([[a, -b, t[0]], [b, a, t[1]], [0.0, 0.0, 1.0]])
'''),
    ("fit_affine_2d: QR of the design matrix", '''
def fit_affine_2d(src, dst):
    src = np.asarray(src, dtype=float)
    dst = np.asarray(dst, dtype=float)
    if src.ndim != 2 or src.shape[1] != 2 or dst.shape != src.shape or len(src) < 3:
        raise ValueError("need two (N, 2) arrays with N >= 3")
    A = np.column_stack([src[:, 0], src[:, 1], np.ones(len(src))])
    sv = np.linalg.svd(A, compute_uv=False)
    if sv[-1] <= 1e-10 * sv[0]:
        raise ValueError("collinear source points")
    Q, R = np.linalg.qr(A)
    M = np.linalg.solve(R, Q.T @ dst)
    return np.vstack([M.T, [0.0, 0.0, 1.0]])
'''),
    ("fit_plane: the left singular vectors of the transposed centred data", '''
def fit_plane(X):
    X = np.asarray(X, dtype=float)
    if X.ndim != 2 or X.shape[1] != 3 or X.shape[0] < 3:
        raise ValueError("need an (N, 3) array with N >= 3")
    c = X.sum(axis=0) / len(X)
    U, sv, _ = np.linalg.svd((X - c).T)
    if not sv[1] > 1e-10 * sv[0]:
        raise ValueError("collinear or coincident points")
    n = U[:, 2]
    return np.r_[n, -n @ c]
'''),
    ("fit_conic: QR first, then the SVD of the small triangular factor", '''
def fit_conic(x):
    x = np.asarray(x, dtype=float)
    if x.ndim != 2 or x.shape[1] != 2 or x.shape[0] < 5:
        raise ValueError("need an (N, 2) array with N >= 5")
    D = np.stack([x[:, 0] ** 2, x[:, 0] * x[:, 1], x[:, 1] ** 2, x[:, 0], x[:, 1], np.ones(len(x))], axis=1)
    if len(x) >= 6:
        D = np.linalg.qr(D, mode="r")
    _, sv, Vt = np.linalg.svd(D)
    if sv[4] <= 1e-10 * sv[0]:
        raise ValueError("the conic is not unique")
    return Vt[5]
'''),
    ("derive_meet_point: sp.solve on the two line equations instead of the cross product", '''
def derive_meet_point():
    a1, b1, c1, a2, b2, c2 = sp.symbols("a1 b1 c1 a2 b2 c2", real=True)
    x, y = sp.symbols("x y", real=True)
    sol = sp.solve([a1 * x + b1 * y + c1, a2 * x + b2 * y + c2], [x, y], dict=True)[0]
    return sp.Matrix([sol[x], sol[y]])
'''),
    ("derive_similarity_inverse: sympy's inverse of the full 3x3 matrix, simplified", '''
def derive_similarity_inverse():
    s = sp.Symbol("s", positive=True)
    theta = sp.Symbol("theta", real=True)
    t_x, t_y = sp.symbols("t_x t_y", real=True)
    S = sp.Matrix([[s * sp.cos(theta), -s * sp.sin(theta), t_x],
                   [s * sp.sin(theta), s * sp.cos(theta), t_y], [0, 0, 1]])
    return sp.simplify(S.inv())
'''),
    ("quick_point_at_infinity: the letter of the vector whose last entry is 0", '''
def quick_point_at_infinity():
    options = {"a": (2, 4, 2), "b": (2, 4, 0), "c": (0, 0, 0)}
    return [k for k, v in options.items() if v[-1] == 0 and any(v)][0]
'''),
    ("quick_direction_translation: computed with a translation matrix", '''
def quick_direction_translation():
    T = np.eye(4)
    T[:3, 3] = (5.0, 0.0, 0.0)
    options = {"a": (6, 2, 3, 0), "b": (1, 2, 3, 0), "c": (6, 2, 3, 1)}
    got = T @ np.array([1.0, 2.0, 3.0, 0.0])
    return [k for k, v in options.items() if np.allclose(v, got)][0]
'''),
    ("quick_rotate_rows: the plain answer", '''
def quick_rotate_rows():
    return "b"
'''),
]
