"""A generated class for the similarity report (the chain chapter's four exercises).

* 25 honest students: each exercise has five answers written in structurally different
  ways (none the reference's); student (a, b) answers exercise j with variant
  (a + j*b) mod 5, so two honest students share at most one of their four answers (5 is
  prime), as short answers of a real class sometimes coincide;
* copies: an honest student's notebook with every local name renamed, independent
  statements reordered, comments and blank lines added (and one with a harmless extra
  line);
* near-copies of the reference: the solution renamed and commented, one with a statement
  moved, one with an extra check.

``make()`` returns (answers {student: {grade_id: source}}, true pairs {frozenset(a, b)}),
with ``"(reference)"`` standing for the reference solution.
"""
from __future__ import annotations

import re

V_TOH = [
    "def to_homogeneous(X):\n    X = np.asarray(X, dtype=float)\n"
    "    return np.concatenate((X, np.ones((X.shape[0], 1))), axis=1)\n",
    "def to_homogeneous(X):\n    X = np.asarray(X, dtype=float)\n    n, d = X.shape\n    out = np.ones((n, d + 1))\n"
    "    out[:, :d] = X\n    return out\n",
    "def to_homogeneous(X):\n    return np.pad(np.asarray(X, float), ((0, 0), (0, 1)), constant_values=1.0)\n",
    "def to_homogeneous(X):\n    rows = [list(r) + [1.0] for r in np.asarray(X, float)]\n"
    "    return np.array(rows, dtype=float).reshape(len(rows), -1)\n",
    "def to_homogeneous(X):\n    X = np.atleast_2d(np.asarray(X, float))\n"
    "    return np.column_stack([X, np.ones(len(X))])\n",
]
V_FROMH = [
    "def from_homogeneous(X):\n    X = np.asarray(X, float)\n    w = X[:, -1]\n    if (w == 0).any():\n"
    "        raise ValueError('a point at infinity has no Euclidean coordinates')\n    return X[:, :-1] / w[:, None]\n",
    "def from_homogeneous(X):\n    out = []\n    for row in np.asarray(X, float):\n        if row[-1] == 0:\n"
    "            raise ValueError('point at infinity')\n        out.append(row[:-1] / row[-1])\n"
    "    return np.array(out).reshape(len(out), -1)\n",
    "def from_homogeneous(X):\n    X = np.asarray(X, float)\n    scale = X[:, [-1]]\n    if not np.all(scale):\n"
    "        raise ValueError('zero scale')\n    return np.divide(X[:, :-1], scale)\n",
    "def from_homogeneous(X):\n    X = np.asarray(X, float)\n    if np.count_nonzero(X[:, -1]) < X.shape[0]:\n"
    "        raise ValueError('infinite point')\n    inv = 1.0 / X[:, -1]\n    return X[:, :-1] * inv[:, np.newaxis]\n",
    "def from_homogeneous(X):\n    X = np.asarray(X, float)\n    last = X[..., -1:]\n"
    "    bad = np.flatnonzero(last == 0)\n    if bad.size:\n        raise ValueError('rows %s are at infinity' % bad)\n"
    "    return X[..., :-1] / last\n",
]
V_TP = [
    "def transform_points(T, X):\n    T = np.asarray(T, float)\n    return from_homogeneous((T @ to_homogeneous(X).T).T)\n",
    "def transform_points(T, X):\n    T = np.asarray(T, float)\n    X = np.asarray(X, float)\n    A, b = T[:-1, :-1], T[:-1, -1]\n"
    "    num = X @ A.T + b\n    den = X @ T[-1, :-1] + T[-1, -1]\n    if np.any(den == 0):\n"
    "        raise ValueError('maps a point to infinity')\n    return num / den[:, None]\n",
    "def transform_points(T, X):\n    H = np.einsum('ij,nj->ni', np.asarray(T, float), to_homogeneous(X))\n"
    "    return from_homogeneous(H)\n",
    "def transform_points(T, X):\n    T = np.asarray(T, float)\n    res = []\n    for x in np.asarray(X, float):\n"
    "        y = T.dot(np.append(x, 1.0))\n        res.append(y[:-1] / y[-1])\n    return np.array(res).reshape(len(res), -1)\n",
    "def transform_points(T, X):\n    Xh = to_homogeneous(X)\n    Y = np.tensordot(Xh, np.asarray(T, float), axes=([1], [1]))\n"
    "    return from_homogeneous(Y)\n",
]
V_LINE = [
    "def line_through(p, q):\n    a, b = to_homogeneous(np.array([p, q], float))\n"
    "    S = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])\n    return S @ b\n",
    "def line_through(p, q):\n    (x1, y1), (x2, y2) = np.asarray(p, float), np.asarray(q, float)\n"
    "    return np.array([y1 - y2, x2 - x1, x1 * y2 - x2 * y1])\n",
    "def line_through(p, q):\n    M = to_homogeneous(np.array([p, q], float))\n    l = np.empty(3)\n"
    "    for i in range(3):\n        j, k = (i + 1) % 3, (i + 2) % 3\n        l[i] = M[0, j] * M[1, k] - M[0, k] * M[1, j]\n"
    "    return l\n",
    "def line_through(p, q):\n    M = to_homogeneous(np.array([p, q], float))\n"
    "    minors = [np.linalg.det(np.delete(M, i, axis=1)) for i in range(3)]\n"
    "    return np.array([minors[0], -minors[1], minors[2]])\n",
    "def line_through(p, q):\n    P = np.vstack([np.asarray(p, float), np.asarray(q, float)])\n"
    "    _, _, Vt = np.linalg.svd(np.hstack([P, np.ones((2, 1))]))\n    l = Vt[-1]\n"
    "    d = P[1] - P[0]\n    ref = np.array([-d[1], d[0], P[0, 0] * P[1, 1] - P[1, 0] * P[0, 1]])\n"
    "    return l * np.linalg.norm(ref) * np.sign(l @ ref)\n",
]
VARIANTS = {"to_homogeneous": V_TOH, "from_homogeneous": V_FROMH, "transform_points": V_TP, "line_through": V_LINE}
ORDER = ["to_homogeneous", "from_homogeneous", "transform_points", "line_through"]

KEEP = {"np", "float", "len", "range", "list", "ValueError", "def", "return", "for", "in", "if", "raise", "not",
        "dtype", "axis", "constant_values", "axes", "X", "T", "p", "q", "None"} | set(ORDER)


def rename(src, suffix="_k"):
    """Every local name renamed (not keywords, builtins, attributes, strings or the signature)."""
    import io
    import keyword
    import tokenize
    lines = src.splitlines(keepends=True)
    offs = [0]
    for l in lines:
        offs.append(offs[-1] + len(l))
    edits, prev = [], None
    for t in tokenize.generate_tokens(io.StringIO(src).readline):
        if t.type == tokenize.NAME and not keyword.iskeyword(t.string) and t.string not in KEEP and prev != ".":
            new = {"out": "result", "w": "weights", "res": "acc", "A": "Rmat", "b": "tvec", "a": "first",
                   "M": "mat", "l": "line", "H": "Hom"}.get(t.string, t.string + suffix)
            edits.append((offs[t.start[0] - 1] + t.start[1], offs[t.end[0] - 1] + t.end[1], new))
        prev = t.string
    for a, b, new in reversed(edits):
        src = src[:a] + new + src[b:]
    return src


def reorder_and_comment(src):
    """Independent assignment lines swapped where safe, comments and blank lines added."""
    lines = src.split("\n")
    out = [lines[0], "    # my own implementation, see the lecture notes"]
    body = lines[1:]
    # swap the first two plain assignments if neither uses the other's target
    idx = [i for i, l in enumerate(body) if re.match(r"^    \w+(, \w+)* = ", l)]
    if len(idx) >= 2:
        i, j = idx[0], idx[1]
        ti = set(re.findall(r"\w+", body[i].split("=")[0]))
        tj = set(re.findall(r"\w+", body[j].split("=")[0]))
        if not (ti & set(re.findall(r"\w+", body[j].split("=", 1)[1]))) and \
                not (tj & set(re.findall(r"\w+", body[i].split("=", 1)[1]))) and j == i + 1:
            body[i], body[j] = body[j], body[i]
    for l in body:
        out.append(l)
        if l.strip().startswith("return"):
            out.append("")
    return "\n".join(out)


REFERENCE = None  # filled by make() from chain.SOL


def honest(a, b):
    return {f: VARIANTS[f][(a + j * b) % 5] for j, f in enumerate(ORDER)}


def make():
    import chain
    sol = {f: _strip_markers(chain.SOL[f]) for f in ORDER}
    answers, true = {}, set()
    for a in range(5):
        for b in range(5):
            answers["honest_%d%d" % (a, b)] = honest(a, b)
    # copies of honest students
    for i, src in enumerate(["honest_01", "honest_12", "honest_23", "honest_34", "honest_40", "honest_22"]):
        name = "copy_of_%s" % src
        if i % 2 == 0:
            answers[name] = {f: reorder_and_comment(rename(s)) for f, s in answers[src].items()}
        else:
            answers[name] = {f: rename(s, "_x") for f, s in answers[src].items()}
        if i == 5:   # and a harmless extra line in one answer
            s = answers[name]["line_through"]
            answers[name]["line_through"] = s.replace("\n", "\n    _unused = 0\n", 1)
        true.add(frozenset((src, name)))
    # near-copies of the reference
    answers["refcopy_renamed"] = {f: rename(s) for f, s in sol.items()}
    answers["refcopy_commented"] = {f: reorder_and_comment(s) for f, s in sol.items()}
    moved = dict(sol)
    moved["from_homogeneous"] = ("def from_homogeneous(X):\n    X = np.asarray(X, dtype=float)\n"
                                 "    ratio = X[:, :-1] / np.where(X[:, -1:] == 0, 1, X[:, -1:])\n"
                                 "    if np.any(X[:, -1] == 0):\n        raise ValueError('point at infinity')\n"
                                 "    return ratio\n")
    answers["refcopy_moved"] = {f: rename(s, "_m") for f, s in moved.items()}
    extra = {f: rename(s, "_e") for f, s in sol.items()}
    extra["to_homogeneous"] = extra["to_homogeneous"].replace(
        "    return", "    assert X.ndim == 2, 'expected (N, d) points'\n    return", 1)
    answers["refcopy_extra_check"] = extra
    for s in ("refcopy_renamed", "refcopy_commented", "refcopy_moved", "refcopy_extra_check"):
        true.add(frozenset((s, "(reference)")))
    # two near-copies of the reference are near-copies of each other too
    refcopies = [s for s in answers if s.startswith("refcopy")]
    for i, x in enumerate(refcopies):
        for y in refcopies[i + 1:]:
            true.add(frozenset((x, y)))
    return answers, true, sol


def _strip_markers(src):
    return "\n".join(l for l in src.split("\n") if "### BEGIN SOLUTION" not in l and "### END SOLUTION" not in l)


def template():
    """The release's cells: signature, docstring and nbgrader's stub."""
    import chain
    out = {}
    for f, src in chain.SOL.items():
        head = src.split("### BEGIN SOLUTION")[0]
        out[f] = head + "# YOUR CODE HERE\n    raise NotImplementedError()\n"
    return out
