"""A small synthetic chapter whose later exercises call earlier ones (for the dependency proxies).

``make_course(root)`` writes ``root/solutions/91_chain`` and releases it, like
:func:`synth.make_course`.  Points: to_homogeneous 1, from_homogeneous 1,
transform_points 2, line_through 2 (max 6); ``transform_points`` calls both earlier
functions, ``line_through`` calls ``to_homogeneous`` and may not use ``numpy.cross``.
"""
from __future__ import annotations

import pathlib
import subprocess
import sys

import nbformat
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

from synth import CONFIG, _meta

CHAPTER = "91_chain"

SOL = {
    "to_homogeneous": '''\
def to_homogeneous(X):
    """(N, d) points -> (N, d+1) with a last coordinate 1."""
    ### BEGIN SOLUTION
    X = np.asarray(X, dtype=float)
    return np.hstack([X, np.ones((X.shape[0], 1))])
    ### END SOLUTION
''',
    "from_homogeneous": '''\
def from_homogeneous(X):
    """(N, d+1) -> (N, d); ValueError for a point at infinity."""
    ### BEGIN SOLUTION
    X = np.asarray(X, dtype=float)
    if np.any(X[:, -1] == 0):
        raise ValueError("point at infinity")
    return X[:, :-1] / X[:, -1:]
    ### END SOLUTION
''',
    "transform_points": '''\
def transform_points(T, X):
    """Apply the (d+1, d+1) homogeneous transform T to the (N, d) points X."""
    ### BEGIN SOLUTION
    return from_homogeneous(to_homogeneous(X) @ np.asarray(T, dtype=float).T)
    ### END SOLUTION
''',
    "line_through": '''\
def line_through(p, q):
    """Homogeneous line (3,) through two Euclidean 2D points p, q (2,); no np.cross."""
    ### BEGIN SOLUTION
    a, b = to_homogeneous(np.array([p, q], dtype=float))
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])
    ### END SOLUTION
''',
}

TESTS = {
    "to_homogeneous": "assert to_homogeneous(np.zeros((2, 3))).shape == (2, 4)\n",
    "from_homogeneous": "assert np.allclose(from_homogeneous(np.array([[2.0, 4.0, 2.0]])), [[1.0, 2.0]])\n",
    "transform_points": "assert np.allclose(transform_points(np.eye(3), np.ones((2, 2))), 1)\n",
    "line_through": "_l = line_through([0.0, 0.0], [1.0, 0.0])\nassert abs(_l[0]) < 1e-12 and abs(_l[2]) < 1e-12\n",
}
POINTS = {"to_homogeneous": 1, "from_homogeneous": 1, "transform_points": 2, "line_through": 2}

CHECKS = '''\
import numpy as np
from autograder.checks import Check, allclose, up_to_scale


def _pts(rng):
    return [(rng.normal(size=(n, 2)),) for n in (1, 5)]


def _hom(rng):
    X = rng.normal(size=(4, 3)) + [0, 0, 3]
    bad = X.copy()
    bad[2, 2] = 0.0
    return [(X,), (bad,)]


def _transform(rng):
    out = []
    for n in (1, 6):
        T = np.eye(3)
        T[:2, :2] = rng.normal(size=(2, 2))
        T[:2, 2] = rng.normal(size=2)
        out.append((T, rng.normal(size=(n, 2))))
    return out


def _line(rng):
    return [(rng.normal(size=2), rng.normal(size=2)) for _ in range(3)]


CHECKS = [
    Check("test_to_homogeneous", "to_homogeneous", _pts, allclose(rtol=1e-12, atol=1e-12)),
    Check("test_from_homogeneous", "from_homogeneous", _hom, allclose(rtol=1e-12, atol=1e-12)),
    Check("test_transform_points", "transform_points", _transform, allclose(rtol=1e-9, atol=1e-12)),
    Check("test_line_through", "line_through", _line, up_to_scale(atol=1e-9), forbid=("numpy.cross",)),
]
'''


def source_notebook():
    cells = [new_markdown_cell("# Chain chapter\nLater exercises call earlier ones."),
             new_code_cell("import numpy as np", metadata={"tags": ["imports"]})]
    for fn, src in SOL.items():
        cells.append(new_markdown_cell("## %s" % fn))
        cells.append(new_code_cell(src, metadata={"nbgrader": _meta("solution", fn)}))
        cells.append(new_code_cell(TESTS[fn], metadata={"nbgrader": _meta("test", "test_" + fn, POINTS[fn])}))
    for i, c in enumerate(cells):
        c["id"] = "chain-%02d" % i
    nb = new_notebook(cells=cells)
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    return nb


def make_course(root) -> pathlib.Path:
    root = pathlib.Path(root)
    d = root / "solutions" / CHAPTER
    d.mkdir(parents=True, exist_ok=True)
    nbformat.write(source_notebook(), str(d / f"{CHAPTER}.ipynb"))
    (d / "checks.py").write_text(CHECKS)
    if not (root / "nbgrader_config.py").exists():
        (root / "nbgrader_config.py").write_text(CONFIG % str(root))
    nbgrader = pathlib.Path(sys.executable).parent / "nbgrader"
    subprocess.run([str(nbgrader), "generate_assignment", CHAPTER, "--force", "--no-db",
                    "--log-level=ERROR"], cwd=root, check=True)
    return root


def submission(answers, base=None):
    """The release notebook of ``base`` course with ``answers`` {function: source} typed in
    (the reference for every function not given)."""
    nb = source_notebook() if base is None else nbformat.read(str(base), as_version=4)
    for c in nb.cells:
        gid = (c.metadata.get("nbgrader") or {}).get("grade_id")
        if gid in SOL:
            c.source = answers.get(gid, SOL[gid])
    return nb
