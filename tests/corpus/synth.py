"""A tiny synthetic chapter (two exercises) for the autograder tests.

``make_course(root)`` writes ``root/solutions/90_tiny/{90_tiny.ipynb,checks.py}``,
``root/nbgrader_config.py`` and releases it with nbgrader into ``root/notebooks``,
so the autograder tests never depend on a real chapter being finished.
"""
from __future__ import annotations

import pathlib
import subprocess
import sys

import nbformat
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

CHAPTER = "90_tiny"


def _meta(kind, gid, points=None):
    if kind == "solution":
        return {"grade": False, "solution": True, "locked": False, "grade_id": gid, "schema_version": 3}
    return {"grade": True, "solution": False, "locked": True, "points": points, "grade_id": gid,
            "schema_version": 3}


SOL_DEHOM = '''\
def dehomogenise(x):
    """(N, 3) homogeneous points -> (N, 2) Euclidean; ValueError for a point at infinity."""
    ### BEGIN SOLUTION
    x = np.asarray(x, dtype=float)
    if np.any(x[:, -1] == 0):
        raise ValueError("point at infinity")
    return x[:, :-1] / x[:, -1:]
    ### END SOLUTION
'''

TEST_DEHOM = '''\
assert np.allclose(dehomogenise(np.array([[2.0, 4.0, 2.0]])), [[1.0, 2.0]]), "divide by the last coordinate"
### BEGIN HIDDEN TESTS
_r = np.random.default_rng(3)
_x = _r.normal(size=(5, 3)) + [0, 0, 3]
assert np.allclose(dehomogenise(_x), _x[:, :2] / _x[:, 2:])
### END HIDDEN TESTS
'''

SOL_LINE = '''\
def line_through(p, q):
    """Homogeneous line (3,) through two homogeneous 2D points p, q (3,)."""
    ### BEGIN SOLUTION
    p, q = np.asarray(p, float), np.asarray(q, float)
    return np.array([p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]])
    ### END SOLUTION
'''

TEST_LINE = '''\
_l = line_through(np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 1.0]))
assert abs(_l[0]) < 1e-12 and abs(_l[2]) < 1e-12 and abs(_l[1]) > 0, "the x axis is y = 0"
### BEGIN HIDDEN TESTS
_r = np.random.default_rng(4)
_p, _q = _r.normal(size=3), _r.normal(size=3)
_l = line_through(_p, _q)
assert abs(_l @ _p) < 1e-9 and abs(_l @ _q) < 1e-9
### END HIDDEN TESTS
'''

CHECKS = '''\
import numpy as np
from autograder.checks import Check, allclose, up_to_scale


def _cases_dehom(rng):
    cases = [(rng.normal(size=(n, 3)) + [0, 0, 2.5],) for n in (1, 4)]
    bad = rng.normal(size=(3, 3))
    bad[1, 2] = 0.0
    cases.append((bad,))
    return cases


def _cases_line(rng):
    return [(rng.normal(size=3), rng.normal(size=3)) for _ in range(3)]


CHECKS = [
    Check(grade_id="test_dehomogenise", function="dehomogenise", cases=_cases_dehom,
          compare=allclose(rtol=1e-9, atol=1e-12)),
    Check(grade_id="test_line_through", function="line_through", cases=_cases_line,
          compare=up_to_scale(atol=1e-9), forbid=("numpy.cross",)),
]
'''


def source_notebook():
    cells = [
        new_markdown_cell("# Tiny chapter\nTwo exercises for the autograder tests."),
        new_code_cell("import numpy as np", metadata={"tags": ["imports"]}),
        new_markdown_cell("## Exercise 1\nDivide by the last coordinate."),
        new_code_cell(SOL_DEHOM, metadata={"nbgrader": _meta("solution", "dehomogenise")}),
        new_code_cell(TEST_DEHOM, metadata={"nbgrader": _meta("test", "test_dehomogenise", 2)}),
        new_markdown_cell("## Exercise 2\nThe line through two points (do not call `np.cross`)."),
        new_code_cell(SOL_LINE, metadata={"nbgrader": _meta("solution", "line_through")}),
        new_code_cell(TEST_LINE, metadata={"nbgrader": _meta("test", "test_line_through", 3)}),
        new_code_cell("print(line_through([0, 0, 1], [0, 1, 1]))", metadata={"tags": ["uses-exercises"]}),
    ]
    for i, c in enumerate(cells):
        c["id"] = "cell-%02d" % i
    nb = new_notebook(cells=cells)
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    return nb


CONFIG = '''\
c = get_config()
c.CourseDirectory.root = %r
c.CourseDirectory.source_directory = "solutions"
c.CourseDirectory.release_directory = "notebooks"
c.CourseDirectory.ignore = [".ipynb_checkpoints", "*.pyc", "__pycache__", "feedback", "checks.py"]
c.ClearSolutions.code_stub = {"python": "# YOUR CODE HERE\\nraise NotImplementedError()"}
'''

# appended to CONFIG by the tests that grade a real chapter (they link the repository's camgeo/ and data/)
CAMGEO_CONFIG = '''
c.Autograder.helper_packages = ["camgeo"]
c.Autograder.data_dirs = ["data"]
'''


def make_course(root) -> pathlib.Path:
    root = pathlib.Path(root)
    d = root / "solutions" / CHAPTER
    d.mkdir(parents=True, exist_ok=True)
    nbformat.write(source_notebook(), str(d / f"{CHAPTER}.ipynb"))
    (d / "checks.py").write_text(CHECKS)
    (root / "nbgrader_config.py").write_text(CONFIG % str(root))
    nbgrader = pathlib.Path(sys.executable).parent / "nbgrader"
    subprocess.run([str(nbgrader), "generate_assignment", CHAPTER, "--force", "--no-db",
                    "--log-level=ERROR"], cwd=root, check=True)
    return root
