"""One contract per repeated concept (issue 17; the table of decisions is stated in chapter 00).

Seven exercises recur across chapters. For every concept, each pair of reference copies (loaded
with ``autograder.reference.load``) is run on the same inputs, edge cases included: where one copy
returns, the others return the same value (after adapting the call to each copy's signature);
where one raises, the others raise the same exception type. Each copy's docstring must state the
contract (a student reads it there). Until every chapter's branch is merged, copies outside the
branch under test may disagree: the failures name the copies and the input.
"""
import ast
import itertools
import re

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from autograder import reference
from check_audit import docstrings

try:
    import cv2
except ImportError:  # pragma: no cover - the course's stack has OpenCV
    cv2 = None


def _load(chapter):
    return reference.load(chapter)


def _outcome(fn, *args):
    """('ok', value) or ('raise', exception type name); numpy's LinAlgError counts as ValueError."""
    try:
        with np.errstate(all="ignore"):
            return "ok", fn(*args)
    except ValueError:
        return "raise", "ValueError"
    except Exception as exc:  # noqa: BLE001 - any other type is a disagreement worth naming
        return "raise", type(exc).__name__


def _agree(copies, cases, compare, what):
    """Run every copy on every case; all pairs must agree. copies: {label: fn(case) -> value}."""
    problems = []
    for name, case in cases:
        results = {label: _outcome(fn, case) for label, fn in copies.items()}
        for (la, ra), (lb, rb) in itertools.combinations(results.items(), 2):
            if ra[0] != rb[0] or (ra[0] == "raise" and ra[1] != rb[1]):
                problems.append("%s, %s: %s %s but %s %s" % (what, name, la,
                                "raises %s" % ra[1] if ra[0] == "raise" else "returns",
                                lb, "raises %s" % rb[1] if rb[0] == "raise" else "returns"))
            elif ra[0] == "ok":
                bad = compare(ra[1], rb[1])
                if bad:
                    problems.append("%s, %s: %s and %s differ: %s" % (what, name, la, lb, bad))
    return problems


def _close(atol):
    def compare(a, b):
        a, b = (np.asarray(x, dtype=float) for x in (a, b))
        if a.shape != b.shape:
            return "shapes %s and %s" % (a.shape, b.shape)
        err = float(np.max(np.abs(a - b))) if a.size else 0.0
        return None if err <= atol else "largest difference %.3g (tolerance %g)" % (err, atol)
    return compare


def _doc(chapter, function):
    return re.sub(r"\s+", " ", docstrings(chapter).get(function, ""))


def _doc_problems(copies, phrases):
    """phrases: list of (description, regex); every copy's docstring must match every regex."""
    out = []
    for chapter, function in copies:
        doc = _doc(chapter, function)
        for what, rx in phrases:
            if not re.search(rx, doc, re.I):
                out.append("%s %s: the docstring does not state %s" % (chapter, function, what))
    return out


def _report(problems):
    assert not problems, "\n".join(problems)


# --------------------------------------------------------------------------- shared inputs
H_TRUE = np.array([[820.0, 15.0, 310.0], [-12.0, 790.0, 220.0], [0.04, -0.03, 1.0]])
K_TRUE = np.array([[820.0, 0.4, 315.0], [0.0, 800.0, 235.0], [0.0, 0.0, 1.0]])


def _apply_h(H, M):
    p = np.column_stack([M, np.ones(len(M))]) @ H.T
    return p[:, :2] / p[:, 2:]


def _grid(rows, cols, step=1.0):
    y, x = np.mgrid[0:rows, 0:cols]
    return np.column_stack([x.ravel(), y.ravel()]).astype(float) * step


def _near_line(eps):
    x = np.linspace(0.0, 5.0, 6)
    return np.column_stack([x, 2 * x + 1 + eps * np.array([0.0, 1, -1, 0.5, -0.5, 1])])


# --------------------------------------------------------------------------- homography
def test_homography_normalisation():
    """03 and 07 homography_dlt: unit Frobenius norm, H[2, 2] >= 0, SVD null vector, same errors."""
    rng = np.random.default_rng(1701)
    M = _grid(4, 5, 0.5)
    cases = [("noise-free grid", (M, _apply_h(H_TRUE, M))),
             ("noisy grid", (M, _apply_h(H_TRUE, M) + 0.5 * rng.normal(size=(20, 2)))),
             ("H with H[2, 2] < 0 as drawn", (M, _apply_h(-H_TRUE, M))),
             ("exactly 4 points", (M[[0, 4, 15, 19]], _apply_h(H_TRUE, M[[0, 4, 15, 19]]))),
             ("3 points", (M[:3], _apply_h(H_TRUE, M[:3]))),
             ("mismatched shapes", (M, _apply_h(H_TRUE, M)[:10])),
             ("collinear", (_near_line(0.0), _apply_h(H_TRUE, _near_line(0.0)))),
             ("1e-5 off a line (determined)", (_near_line(1e-5), _apply_h(H_TRUE, _near_line(1e-5)))),
             ("1e-9 off a line (degenerate)", (_near_line(1e-9), _apply_h(H_TRUE, _near_line(1e-9))))]
    copies = {"03": lambda c: _load("03_dlt").homography_dlt(*c),
              "07": lambda c: _load("07_zhang").homography_dlt(*c)}
    problems = _agree(copies, cases, _close(1e-7), "homography_dlt")
    for label, fn in copies.items():
        for name, case in cases:
            kind, H = _outcome(fn, case)
            if kind == "ok" and not (abs(np.linalg.norm(H) - 1) < 1e-12 and H[2, 2] >= 0):
                problems.append("homography_dlt %s, %s: not unit norm with H[2, 2] >= 0" % (label, name))
    problems += _doc_problems([("03_dlt", "homography_dlt"), ("07_zhang", "homography_dlt")],
                              [("the unit Frobenius norm", r"frobenius|\|H\|_F = 1"),
                               ("H[2, 2] >= 0", r"H\[2, ?2\] >= 0"),
                               ("the singular-value ratio of its degeneracy test", r"s\w* <=? \d(\.\d+)?e-\d+ \*? ?s")])
    _report(problems)


# --------------------------------------------------------------------------- points behind the camera
def _p_from(K, R, t):
    return K @ np.column_stack([R, t])


def _behind_cases():
    R = Rotation.from_rotvec([0.0, 1.2, 0.0]).as_matrix()
    plane = np.array([[0.1, 0.2], [-0.3, 0.1], [0.2, -0.2]])
    return [("all in front", (np.eye(3), np.array([0.0, 0.0, 5.0]), plane)),
            ("depths between 0 and 1", (np.eye(3), np.array([0.0, 0.0, 0.4]), plane)),
            ("depth exactly 0", (np.eye(3), np.array([0.0, 0.0, 0.0]), plane)),
            ("the last point behind", (R, np.array([0.0, 0.0, 2.0]), np.array([[0.0, 0.0], [-1.0, 0.0], [3.0, 0.0]])))]


def _rvec(R):
    return Rotation.from_matrix(R).as_rotvec()


def test_points_behind_the_camera():
    """03 project, 04 project_points, 06 project_params, 07 project_points: ValueError at depth <= 0."""
    K = K_TRUE
    X3 = lambda xy: np.column_stack([xy, np.zeros(len(xy))])  # noqa: E731 - planar points for 07
    copies = {
        "03 project (P)": lambda c: _load("03_dlt").project(_p_from(K, c[0], c[1]), X3(c[2])),
        "03 project (-P)": lambda c: _load("03_dlt").project(-_p_from(K, c[0], c[1]), X3(c[2])),
        "04 project_points": lambda c: _load("04_distortion").project_points(X3(c[2]), c[0], c[1], K, np.zeros(5)),
        "06 project_params": lambda c: _load("06_photogrammetry").project_params(
            np.r_[K[0, 0], K[1, 1], K[0, 1], K[0, 2], K[1, 2], _rvec(c[0]), c[1]], X3(c[2])),
        "07 project_points": lambda c: _load("07_zhang").project_points(K, np.zeros(2), np.column_stack([c[0], c[1]]),
                                                                        c[2]),
    }
    problems = _agree(copies, _behind_cases(), _close(1e-8), "projection")
    problems += _doc_problems([("03_dlt", "project"), ("04_distortion", "project_points"),
                               ("06_photogrammetry", "project_params"), ("07_zhang", "project_points")],
                              [("ValueError for a depth <= 0",
                                r"ValueError.*(<= ?0|on or behind)|(<= ?0|on or behind).*ValueError")])
    _report(problems)


# --------------------------------------------------------------------------- distorted projection
def test_distorted_projection():
    """04 project_points (master, OpenCV's order) and 07 project_points (k1, k2) agree; and equal cv2.projectPoints."""
    rng = np.random.default_rng(1702)
    R = Rotation.from_rotvec([0.3, -0.2, 0.1]).as_matrix()
    t = np.array([0.2, -0.1, 6.0])
    xy = rng.normal(size=(15, 2))
    cases = [("k = (-0.25, 0.2)", (np.array([-0.25, 0.2]), t)), ("no distortion", (np.zeros(2), t)),
             ("behind", (np.array([0.1, 0.0]), np.array([0.0, 0.0, -1.0])))]
    X3 = np.column_stack([xy, np.zeros(len(xy))])
    K = K_TRUE * [[1, 0, 1], [1, 1, 1], [1, 1, 1]]               # no skew: cv2.projectPoints ignores it
    copies = {"04": lambda c: _load("04_distortion").project_points(X3, R, c[1], K, np.r_[c[0], 0.0, 0.0, 0.0]),
              "07": lambda c: _load("07_zhang").project_points(K, c[0], np.column_stack([R, c[1]]), xy)}
    if cv2 is not None:
        copies["cv2"] = lambda c: (_ for _ in ()).throw(ValueError("behind")) if c[1][2] <= 0 else cv2.projectPoints(
            X3, _rvec(R), c[1], K, np.r_[c[0], 0.0, 0.0])[0].reshape(-1, 2)
    problems = _agree(copies, cases, _close(1e-8), "distorted projection")
    problems += _doc_problems([("04_distortion", "project_points"), ("07_zhang", "project_points")],
                              [("OpenCV's coefficient order", r"k1, k2")])
    _report(problems)


# --------------------------------------------------------------------------- Rodrigues
ANGLES = (0.0, 1e-12, 1e-8, 1e-6, 1e-4, 0.99e-3, 1e-3, 0.5, 2.0, np.pi)


def test_rodrigues():
    """02 so3_exp, 06 rodrigues, 07 rodrigues: equal to cv2.Rodrigues to 1e-12 at every angle; ValueError unless
    3 elements."""
    axis = np.array([2.0, -1.0, 2.0]) / 3.0
    cases = [("angle %g" % a, a * axis) for a in ANGLES]
    cases += [("2 elements", np.array([0.1, 0.2])), ("4 elements", np.array([0.1, 0.2, 0.3, 0.0]))]
    copies = {"02 so3_exp": lambda r: _load("02_rotations").so3_exp(r),
              "06 rodrigues": lambda r: _load("06_photogrammetry").rodrigues(r),
              "07 rodrigues": lambda r: _load("07_zhang").rodrigues(r)}
    if cv2 is not None:
        copies["cv2.Rodrigues"] = lambda r: (cv2.Rodrigues(np.asarray(r, float).reshape(3, 1))[0] if np.size(r) == 3
                                             else (_ for _ in ()).throw(ValueError("not 3 elements")))
    problems = _agree(copies, cases, _close(1e-12), "Rodrigues")
    rodrigues = [("02_rotations", "so3_exp"), ("06_photogrammetry", "rodrigues"), ("07_zhang", "rodrigues")]
    problems += _doc_problems(rodrigues,
                              [("the agreement with cv2.Rodrigues to 1e-12", r"1e-12"),
                               ("ValueError unless 3 elements", r"ValueError.*3 elements")])
    _report(problems)


# --------------------------------------------------------------------------- Hartley normalisation
def _hartley_pair(out):
    """(normalised points, T) whatever a copy returns; a copy returning T alone is adapted (and reported)."""
    return out if isinstance(out, tuple) else (None, out)


def test_hartley_normalisation():
    """03 (master) and 07: (normalised points (N, d), T); centroid 0, mean distance sqrt(d); ValueError when the
    points coincide."""
    rng = np.random.default_rng(1703)
    cases = [("random", rng.normal(300, 80, size=(7, 2))), ("two points", rng.normal(size=(2, 2))),
             ("tight cluster far away", np.array([[1e3, 0.0], [1e3 + 1e-8, 0.0], [1e3, 1e-8]])),
             ("coincident", np.ones((5, 2))),
             ("rounding noise far away", np.array([[1e3, 2.0], [1e3 + 1e-10, 2.0], [1e3, 2.0 - 1e-10]])),
             ("one point", np.array([[1.0, 2.0]]))]
    problems = []
    copies = {"03": lambda p: _hartley_pair(_load("03_dlt").hartley_normalisation(p)),
              "07": lambda p: _hartley_pair(_load("07_zhang").hartley_normalisation(p))}
    for label, fn in copies.items():
        kind, out = _outcome(fn, cases[0][1])
        if kind == "ok" and out[0] is None:
            problems.append("hartley_normalisation %s returns T alone, not (normalised points, T)" % label)
    problems += _agree(copies, cases, lambda a, b: _close(1e-9)(a[1], b[1]) or (
        None if a[0] is None or b[0] is None else _close(1e-9)(a[0], b[0])), "hartley_normalisation")
    problems += _doc_problems([("03_dlt", "hartley_normalisation"), ("07_zhang", "hartley_normalisation")],
                              [("the mean distance sqrt(d)", r"mean distance"),
                               ("ValueError when the points coincide", r"ValueError.*coincide|coincide.*ValueError")])
    _report(problems)


# --------------------------------------------------------------------------- nearest rotation
def test_nearest_rotation():
    """02 (master) and 07: SVD, R = U diag(1, 1, det(U V^T)) V^T; the same errors."""
    rng = np.random.default_rng(1704)
    R0 = Rotation.from_rotvec([0.3, -0.2, 0.5]).as_matrix()
    cases = [("noisy rotation", R0 + 0.2 * rng.normal(size=(3, 3))), ("scaled", 2.5 * R0),
             ("reflection", R0 @ np.diag([1.0, 0.6, -0.3])), ("random", rng.normal(size=(3, 3))),
             ("2x2", np.eye(2)), ("not finite", np.full((3, 3), np.nan))]
    copies = {"02": lambda Q: _load("02_rotations").nearest_rotation(Q),
              "07": lambda Q: _load("07_zhang").nearest_rotation(Q)}
    problems = _agree(copies, cases, _close(1e-10), "nearest_rotation")
    problems += _doc_problems([("02_rotations", "nearest_rotation"), ("07_zhang", "nearest_rotation")],
                              [("the determinant fix", r"det\(U ?@? ?V\^T\)|det\(U V\^T\)")])
    _report(problems)


# --------------------------------------------------------------------------- linear k
def _k_views(n=3, seed=1705):
    rng = np.random.default_rng(seed)
    M = _grid(6, 8) - [3.5, 2.5]
    Rts = []
    for _ in range(n):
        R = Rotation.from_rotvec(rng.uniform(0.3, 0.6) * np.r_[rng.normal(size=2), 0.0]).as_matrix()
        Rts.append(np.column_stack([R, [rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), 12.0]]))
    Rts = np.array(Rts)
    k = np.array([-0.3, 0.1])
    obs = np.array([_load("07_zhang").project_points(K_TRUE, k, Rt, M) for Rt in Rts])
    obs = obs + 0.2 * rng.normal(size=(n, len(M), 2))
    return M, Rts, obs


def test_linear_k():
    """04 zhang_linear_k (master) and 07 radial_distortion_linear: the same k and the same errors."""
    M, Rts, obs = _k_views()
    ang = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    Mc = np.column_stack([3 * np.cos(ang), 3 * np.sin(ang)])
    Rc = np.array([np.column_stack([np.eye(3), [0.0, 0.0, 10.0]])])
    oc = _load("07_zhang").project_points(K_TRUE, [-0.2, 0.1], Rc[0], Mc)[None]
    Rb = np.array([np.column_stack([Rotation.from_rotvec([0.0, 1.3, 0.0]).as_matrix(), [0.0, 0.0, 2.0]])])
    cases = [("three views", (M, Rts, obs)), ("one radius", (Mc, Rc, oc)), ("behind a camera", (Mc, Rb, oc)),
             ("pose count differs", (M, Rts[:2], obs))]
    copies = {"04": lambda c: _load("04_distortion").zhang_linear_k(
                  np.column_stack([c[0], np.zeros(len(c[0]))]), c[2], K_TRUE, c[1][:, :, :3], c[1][:, :, 3]),
              "07": lambda c: _load("07_zhang").radial_distortion_linear(K_TRUE, c[1], c[0], c[2])}
    problems = _agree(copies, cases, _close(1e-9), "linear k")
    problems += _doc_problems([("04_distortion", "zhang_linear_k"), ("07_zhang", "radial_distortion_linear")],
                              [("ValueError for points behind a camera", r"behind"),
                               ("the inseparability ratio s2 <= 1e-10 s1", r"1e-10")])
    _report(problems)


# --------------------------------------------------------------------------- DLT camera
def test_dlt_camera():
    """03 calibrate_dlt (master) and 06 dlt_initial_guess: the same camera and the same degeneracy errors."""
    rng = np.random.default_rng(1706)
    R = Rotation.from_rotvec([0.2, -0.3, 0.1]).as_matrix()
    t = np.array([0.1, -0.2, 8.0])
    P = K_TRUE @ np.column_stack([R, t])
    X = rng.uniform(-1, 1, size=(20, 3))
    def uv(Xw):
        x = np.column_stack([Xw, np.ones(len(Xw))]) @ P.T
        return x[:, :2] / x[:, 2:]
    plane = np.column_stack([rng.uniform(-1, 1, size=(12, 2)), np.zeros(12)])
    plane1 = np.r_[plane, [[0.2, 0.3, 0.7]]]
    cases = [("general, noise-free", (X, uv(X))), ("general, noisy", (X, uv(X) + 0.3 * rng.normal(size=(20, 2)))),
             ("5 points", (X[:5], uv(X[:5]))), ("coplanar", (plane, uv(plane))),
             ("a plane and one point, noisy", (plane1, uv(plane1) + 0.3 * rng.normal(size=(13, 2))))]

    def unit(P_):
        P_ = np.asarray(P_, float) / np.linalg.norm(P_)
        return P_ * np.sign(np.linalg.det(P_[:, :3]))
    copies = {"03": lambda c: unit(_load("03_dlt").calibrate_dlt(c[0], c[1], True)),
              "06": lambda c: unit(_load("06_photogrammetry").projection_matrix(
                  _load("06_photogrammetry").dlt_initial_guess(*c)))}
    _report(_agree(copies, cases, _close(1e-7), "DLT camera"))


# --------------------------------------------------------------------------- null vectors / degeneracy
ESTIMATORS = [("01_frames", "fit_affine_2d"), ("01_frames", "fit_plane"), ("01_frames", "fit_conic"),
              ("03_dlt", "homography_dlt"), ("03_dlt", "calibrate_dlt"), ("03_dlt", "dlt_nullity"),
              ("04_distortion", "solve_radial_alignment"), ("04_distortion", "zhang_linear_k"),
              ("05_plucker", "estimate_line_matrix"), ("07_zhang", "homography_dlt"),
              ("07_zhang", "radial_distortion_linear")]


def _calls(chapter, function):
    """Dotted names the reference copy of ``function`` calls."""
    import nbformat
    from check_audit import REPO
    nb = nbformat.read(str(REPO / "solutions" / chapter / ("%s.ipynb" % chapter)), as_version=4)
    for cell in nb.cells:
        if cell.cell_type == "code" and ("def %s(" % function) in cell.source:
            tree = ast.parse(cell.source)
            return {ast.unparse(n.func) for n in ast.walk(tree) if isinstance(n, ast.Call)}
    return set()


@pytest.mark.parametrize("chapter,function", ESTIMATORS)
def test_null_vectors_by_svd(chapter, function):
    """Every estimator: the SVD of the design matrix, never eigh of A^T A; the docstring states its ratio."""
    calls = _calls(chapter, function)
    assert calls, "%s has no %s" % (chapter, function)
    eig = sorted(c for c in calls if re.search(r"\beigh?\b|eigvalsh?", c))
    problems = ["%s %s: calls %s (the SVD of the design matrix is the rule)" % (chapter, function, ", ".join(eig))
                ] if eig else []
    doc = _doc(chapter, function)
    # the ratio as a number (1e-10), or as the tolerance argument it names ("<= rtol * the largest")
    if not re.search(r"\d(\.\d+)?e-\d+|<=? ?rtol \*", doc):
        problems.append("%s %s: the docstring states no singular-value ratio for its degeneracy test" % (
            chapter, function))
    _report(problems)
