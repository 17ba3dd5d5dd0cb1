"""Answer variants of chapter 05 (see README.md): sloppy ones break one docstring sentence each
and pass the visible tests; honest ones are written another way from the docstrings."""

SLOPPY = [
    ("exterior_product: validates only a, not b (ValueError if the last axis of a or b is not 4)", '''
def exterior_product(a, b):
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    if a.shape[-1:] != (4,):
        raise ValueError("a must be a homogeneous 4-vector")
    a, b = np.broadcast_arrays(a, b)
    pairs = ((0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3))
    return np.stack([a[..., i] * b[..., j] - a[..., j] * b[..., i] for i, j in pairs], axis=-1)
'''),
    ("direction_moment: no ValueError for a last axis of length != 6", '''
def direction_moment(L):
    L = np.asarray(L, dtype=float)
    return -L[..., [2, 4, 5]], np.stack([L[..., 3], -L[..., 1], L[..., 0]], axis=-1)
'''),
    ("is_plucker: absolute instead of relative tolerance (|Klein| <= tol)", '''
def is_plucker(L, tol=1e-9):
    L = np.asarray(L, dtype=float).reshape(6)
    if not np.any(L):
        return False
    return bool(abs(L[0] * L[5] - L[1] * L[4] + L[2] * L[3]) <= tol)
'''),
    ("are_coplanar: absolute instead of relative tolerance (|(L1|L2)| <= tol)", '''
def are_coplanar(L1, L2, tol=1e-9):
    L1 = np.asarray(L1, dtype=float).reshape(6)
    L2 = np.asarray(L2, dtype=float).reshape(6)
    if not np.any(L1) or not np.any(L2):
        raise ValueError("the zero 6-vector is not a line")
    return bool(abs(reciprocal_product(L1, L2)) <= tol)
'''),
    ("line_distance: only L2 is tested for being at infinity", '''
def line_distance(L1, L2, tol=1e-9):
    d1, m1 = direction_moment(np.asarray(L1, dtype=float).reshape(6))
    d2, m2 = direction_moment(np.asarray(L2, dtype=float).reshape(6))
    n1, n2 = np.linalg.norm(d1), np.linalg.norm(d2)
    if n2 <= tol * np.linalg.norm(m2):
        raise ValueError("a line at infinity has no Euclidean distance")
    u1, mu1, u2, mu2 = d1 / n1, m1 / n1, d2 / n2, m2 / n2
    sine = np.linalg.norm(np.cross(u1, u2))
    if sine > tol:
        return float(abs(u1 @ mu2 + u2 @ mu1) / sine)
    if u1 @ u2 < 0:
        mu2 = -mu2
    return float(np.linalg.norm(np.cross(u1, mu1 - mu2)))
'''),
    ("estimate_line_matrix: tests the rank (np.linalg.matrix_rank < 17) instead of s17 < 1e-10 s1", '''
def estimate_line_matrix(L, l):
    L = np.asarray(L, dtype=float).reshape(-1, 6)
    if len(L) < 9:
        raise ValueError("at least 9 lines are needed")
    A = line_design_matrix(L, l)
    if np.linalg.matrix_rank(A) < 17:
        raise ValueError("degenerate line configuration")
    Mt = np.linalg.svd(A)[2][-1].reshape(3, 6)
    return Mt / np.linalg.norm(Mt)
'''),
    ("estimate_line_matrix: absolute threshold s17 < 1e-10 instead of s17 < 1e-10 s1", '''
def estimate_line_matrix(L, l):
    L = np.asarray(L, dtype=float).reshape(-1, 6)
    if len(L) < 9:
        raise ValueError("at least 9 lines are needed")
    _, s, Vt = np.linalg.svd(line_design_matrix(L, l))
    if s[16] < 1e-10:
        raise ValueError("degenerate line configuration")
    return Vt[-1].reshape(3, 6) / np.linalg.norm(Vt[-1])
'''),
    ("recover_camera: absolute threshold on the second-smallest singular value (not 1e-10 times the largest)", '''
def recover_camera(Mt):
    Mt = np.asarray(Mt, dtype=float)
    if Mt.shape != (3, 6):
        raise ValueError("Mt must be 3x6")
    if not np.any(Mt):
        raise ValueError("zero Mt")
    index = {pair: k for k, pair in enumerate(itertools.combinations(range(4), 2))}
    ct = lambda i, j: Mt[:, index[(i, j)]] if i < j else -Mt[:, index[(j, i)]]
    rows = []
    def eq(*terms):
        row = np.zeros(12)
        for k, v in terms:
            row[3 * k:3 * k + 3] += v
        rows.append(row)
    for i in range(4):
        for j in range(4):
            if i != j:
                eq((i, ct(i, j)))
    for i, j, k in itertools.combinations(range(4), 3):
        eq((k, ct(i, j)), (i, -ct(j, k)))
        eq((i, ct(j, k)), (j, -ct(k, i)))
    _, s, Vt = np.linalg.svd(np.array(rows))
    if s[-2] < 1e-10:
        raise ValueError("rank-deficient system")
    M = Vt[-1].reshape(4, 3).T
    if np.linalg.det(M[:, :3]) < 0:
        M = -M
    return M / np.linalg.norm(M)
'''),
    ("recover_camera: no ValueError when Mt is not 3x6 (an IndexError instead)", '''
def recover_camera(Mt):
    Mt = np.asarray(Mt, dtype=float)
    if not np.any(Mt):
        raise ValueError("zero Mt")
    index = {pair: k for k, pair in enumerate(itertools.combinations(range(4), 2))}
    ct = lambda i, j: Mt[:, index[(i, j)]] if i < j else -Mt[:, index[(j, i)]]
    rows = []
    def eq(*terms):
        row = np.zeros(12)
        for k, v in terms:
            row[3 * k:3 * k + 3] += v
        rows.append(row)
    for i in range(4):
        for j in range(4):
            if i != j:
                eq((i, ct(i, j)))
    for i, j, k in itertools.combinations(range(4), 3):
        eq((k, ct(i, j)), (i, -ct(j, k)))
        eq((i, ct(j, k)), (j, -ct(k, i)))
    _, s, Vt = np.linalg.svd(np.array(rows))
    if s[-2] < 1e-10 * s[0]:
        raise ValueError("rank-deficient system")
    M = Vt[-1].reshape(4, 3).T
    if np.linalg.det(M[:, :3]) < 0:
        M = -M
    return M / np.linalg.norm(M)
'''),
]

HONEST = [
    ("exterior_product: antisymmetrised outer product, upper triangle", '''
def exterior_product(a, b):
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    if np.ndim(a) == 0 or np.ndim(b) == 0 or a.shape[-1] != 4 or b.shape[-1] != 4:
        raise ValueError("exterior_product needs homogeneous 4-vectors")
    W = a[..., :, None] * b[..., None, :]
    W = W - np.swapaxes(W, -1, -2)
    rows, cols = np.triu_indices(4, 1)           # (0,1), (0,2), (0,3), (1,2), (1,3), (2,3)
    return W[..., rows, cols]
'''),
    ("direction_moment: fancy indexing and a sign vector", '''
def direction_moment(L):
    L = np.asarray(L, dtype=float)
    if np.ndim(L) == 0 or L.shape[-1] != 6:
        raise ValueError("Plücker vectors have 6 coordinates")
    return -L[..., [2, 4, 5]], L[..., [3, 1, 0]] * np.array([1.0, -1.0, 1.0])
'''),
    ("is_plucker: the reciprocal product with itself, (L|L) = 2 Klein", '''
def is_plucker(L, tol=1e-9):
    L = np.asarray(L, dtype=float).ravel()
    J = np.fliplr(np.diag([1.0, -1.0, 1.0, 1.0, -1.0, 1.0]))
    size2 = float(np.dot(L, L))
    return bool(size2 > 0 and abs(0.5 * L @ J @ L) <= tol * size2)
'''),
    ("reciprocal_product: einsum with the form's matrix", '''
def reciprocal_product(L1, L2):
    J = np.fliplr(np.diag([1.0, -1.0, 1.0, 1.0, -1.0, 1.0]))
    value = np.einsum("...i,ij,...j->...", np.asarray(L1, dtype=float), J, np.asarray(L2, dtype=float))
    return float(value) if np.ndim(value) == 0 else value
'''),
    ("are_coplanar: explicit loop over complementary pairs", '''
def are_coplanar(L1, L2, tol=1e-9):
    P = [float(x) for x in np.ravel(L1)]
    Q = [float(x) for x in np.ravel(L2)]
    nP, nQ = sum(x * x for x in P) ** 0.5, sum(x * x for x in Q) ** 0.5
    if nP == 0 or nQ == 0:
        raise ValueError("a line cannot be the zero vector")
    value = 0.0
    for i, j, sign in ((0, 5, 1.0), (1, 4, -1.0), (2, 3, 1.0)):
        value += sign * (P[i] * Q[j] + P[j] * Q[i])
    return abs(value) <= tol * nP * nQ
'''),
    ("intersect_line_plane: Plücker matrix from the upper-triangle indices", '''
def intersect_line_plane(L, plane, tol=1e-10):
    L = np.asarray(L, dtype=float).reshape(6)
    pi = np.asarray(plane, dtype=float).reshape(4)
    U = np.zeros((4, 4))
    U[np.triu_indices(4, 1)] = L
    X = (U - U.T) @ pi
    if np.linalg.norm(X) <= tol * np.linalg.norm(L) * np.linalg.norm(pi):
        raise ValueError("the line lies in the plane")
    return X
'''),
    ("plane_meet: the dual coordinates reversed, with signs", '''
def plane_meet(p, q, tol=1e-10):
    p = np.asarray(p, dtype=float).reshape(4)
    q = np.asarray(q, dtype=float).reshape(4)
    W = np.array([p[i] * q[j] - p[j] * q[i] for i, j in itertools.combinations(range(4), 2)])
    if np.linalg.norm(W) <= tol * np.linalg.norm(p) * np.linalg.norm(q):
        raise ValueError("coincident planes")
    return W[::-1] * np.array([1.0, -1.0, 1.0, 1.0, -1.0, 1.0])
'''),
    ("line_distance: reciprocal product / |d1 x d2|, closest points to the origin when parallel", '''
def line_distance(L1, L2, tol=1e-9):
    L1 = np.asarray(L1, dtype=float).reshape(6)
    L2 = np.asarray(L2, dtype=float).reshape(6)
    d1, m1 = -L1[[2, 4, 5]], np.array([L1[3], -L1[1], L1[0]])
    d2, m2 = -L2[[2, 4, 5]], np.array([L2[3], -L2[1], L2[0]])
    n1, n2 = np.linalg.norm(d1), np.linalg.norm(d2)
    if n1 == 0 or n2 == 0 or n1 <= tol * np.linalg.norm(m1) or n2 <= tol * np.linalg.norm(m2):
        raise ValueError("a line at infinity")
    cross = np.cross(d1, d2)
    if np.linalg.norm(cross) / (n1 * n2) > tol:
        recip = L1[0] * L2[5] + L1[5] * L2[0] - L1[1] * L2[4] - L1[4] * L2[1] + L1[2] * L2[3] + L1[3] * L2[2]
        return float(abs(recip) / np.linalg.norm(cross))
    p1 = np.cross(d1, m1) / n1**2                 # the points of the lines closest to the origin
    p2 = np.cross(d2, m2) / n2**2
    u = d1 / n1
    w = p1 - p2
    return float(np.linalg.norm(w - (w @ u) * u))
'''),
    ("line_projection_matrix: columns c_i x c_j (textbook exercise 14)", '''
def line_projection_matrix(M):
    M = np.asarray(M, dtype=float)
    if M.shape != (3, 4):
        raise ValueError("M must be 3x4")
    return np.column_stack([np.cross(M[:, i], M[:, j]) for i, j in itertools.combinations(range(4), 2)])
'''),
    ("project_line: a loop over the lines", '''
def project_line(M, L, tol=1e-10):
    Mt = line_projection_matrix(M)
    L = np.asarray(L, dtype=float)
    lines = L.reshape(-1, 6)
    out = np.empty((len(lines), 3))
    size = np.sqrt(np.sum(Mt**2))
    for k, Lk in enumerate(lines):
        out[k] = Mt @ Lk
        if np.sqrt(out[k] @ out[k]) <= tol * size * np.sqrt(Lk @ Lk):
            raise ValueError("line %d passes through the optical centre" % k)
    return out.reshape(L.shape[:-1] + (3,))
'''),
    ("line_design_matrix: einsum of the cross-product matrices with the lines", '''
def line_design_matrix(L, l):
    L = np.asarray(L, dtype=float).reshape(-1, 6)
    l = np.asarray(l, dtype=float).reshape(-1, 3)
    if L.shape[0] != l.shape[0]:
        raise ValueError("one image line per 3D line")
    S = np.zeros((len(l), 3, 3))
    S[:, 0, 1], S[:, 0, 2], S[:, 1, 2] = -l[:, 2], l[:, 1], -l[:, 0]
    S = S - np.transpose(S, (0, 2, 1))
    return np.einsum("nrs,nc->nrsc", S, L).reshape(3 * len(L), 18)
'''),
    ("estimate_line_matrix: scipy's SVD of the design matrix", '''
def estimate_line_matrix(L, l):
    import scipy.linalg
    L = np.asarray(L, dtype=float).reshape(-1, 6)
    if L.shape[0] < 9:
        raise ValueError("need n >= 9 lines")
    _, s, Vt = scipy.linalg.svd(line_design_matrix(L, l))
    if not s[16] >= 1e-10 * s[0]:
        raise ValueError("degenerate configuration: s_17 < 1e-10 s_1")
    return Vt[17].reshape(3, 6) / np.linalg.norm(Vt[17])
'''),
    ("recover_camera: the equations from an antisymmetric 4x4 array of columns", '''
def recover_camera(Mt):
    Mt = np.asarray(Mt, dtype=float)
    if Mt.shape != (3, 6):
        raise ValueError("Mt must be 3x6")
    if np.abs(Mt).max() == 0:
        raise ValueError("Mt is zero")
    C = np.zeros((4, 4, 3))                       # C[i, j] = c_i x c_j
    for k, (i, j) in enumerate(itertools.combinations(range(4), 2)):
        C[i, j], C[j, i] = Mt[:, k], -Mt[:, k]
    rows = []
    for i in range(4):
        for j in range(4):
            if i != j:
                r = np.zeros((4, 3)); r[i] = C[i, j]; rows.append(r.ravel())
    for i, j, k in itertools.combinations(range(4), 3):
        r = np.zeros((4, 3)); r[k] += C[i, j]; r[i] -= C[j, k]; rows.append(r.ravel())
        r = np.zeros((4, 3)); r[i] += C[j, k]; r[j] -= C[k, i]; rows.append(r.ravel())
    _, s, Vt = np.linalg.svd(np.array(rows))
    if s[10] < 1e-10 * s[0]:
        raise ValueError("M~ does not determine M")
    M = Vt[11].reshape(4, 3).T
    M = M * np.sign(np.linalg.det(M[:, :3])) / np.linalg.norm(M)
    return M
'''),
]

# Issue 13: the derivations (graded symbolically) and the quick checks, written another way.
HONEST += [
    ("derive_line_point_direction: A ^ (A + d) with the minors written out", '''
def derive_line_point_direction():
    ax, ay, az, dx, dy, dz = sp.symbols("A_x A_y A_z d_x d_y d_z", real=True)
    bx, by, bz = ax + dx, ay + dy, az + dz
    return sp.expand(sp.Matrix([ax * by - ay * bx, ax * bz - az * bx, ax - bx,
                                ay * bz - az * by, ay - by, az - bz]))
'''),
    ("derive_origin_distance: the norm of the foot of the perpendicular, without Plücker coordinates", '''
def derive_origin_distance():
    P = sp.symbols("A_x A_y A_z B_x B_y B_z", real=True)
    A, B = sp.Matrix(P[:3]), sp.Matrix(P[3:])
    u = B - A
    H = A - (A.dot(u) / u.dot(u)) * u        # the point of the line nearest the origin
    return sp.sqrt(H.dot(H))
'''),
    ("derive_plane_meet: direction n_p x n_q and moment p4 n_q - q4 n_p, then the six coordinates", '''
def derive_plane_meet():
    p = sp.symbols("p1:5", real=True)
    q = sp.symbols("q1:5", real=True)
    n_p, n_q = sp.Matrix(p[:3]), sp.Matrix(q[:3])
    d = n_p.cross(n_q)
    m = p[3] * n_q - q[3] * n_p        # X x d for any X with n_p.X = -p4 and n_q.X = -q4
    return sp.Matrix([m[2], -m[1], -d[0], m[0], -d[1], -d[2]])
'''),
    ("quick_rescale: computed from the letters", '''
def quick_rescale():
    return "abcd"[1]
'''),
    ("quick_line_dof: two points minus two slides", '''
def quick_line_dof():
    return 3 + 3 - 1 - 1
'''),
    ("quick_two_walls: the letter of rank 3 * 5 - 1", '''
def quick_two_walls():
    return {17: "a", 14: "b", 8: "c"}[3 * 5 - 1]
'''),
]
