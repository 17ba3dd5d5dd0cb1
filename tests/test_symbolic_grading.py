"""A derivation exercise graded end to end in the sandbox (issue 13's new check kind).

The student's function returns a sympy matrix; it leaves the kernel as an expression tree and is
judged in the grader's process. Protected here: the reference and an equivalent answer written
another way get full marks, a sign slip gets zero with a message that says "up to sign", and a
kernel that dresses code up as sympy objects (a head named like a builtin, a symbol whose name
is Python source) gets zero and runs nothing in the grader.
"""
import csv
import json
import pathlib
import subprocess
import sys

import nbformat
import pytest
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

from autograder import sandbox

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "corpus"))
import synth  # noqa: E402

CH = "92_deriv"
needs_sandbox = pytest.mark.skipif(not sandbox.available()[0],
                                   reason="bubblewrap unavailable: %s" % (sandbox.available()[1],))

SOLUTION = '''\
def rotation_derivative():
    """dR/dtheta for the rotation Rz(theta) about the z axis, as a 3x3 sympy Matrix in `theta`."""
    ### BEGIN SOLUTION
    theta = sp.Symbol("theta", real=True)
    R = sp.Matrix([[sp.cos(theta), -sp.sin(theta), 0], [sp.sin(theta), sp.cos(theta), 0], [0, 0, 1]])
    return R.diff(theta)
    ### END SOLUTION
'''
TEST = '''\
assert rotation_derivative().shape == (3, 3), "a 3x3 matrix"
'''
CHECKS = '''\
from autograder.checks import Check, symbolic

CHECKS = [Check(grade_id="test_rotation_derivative", function="rotation_derivative",
                cases=lambda rng: [()], compare=symbolic(("theta",)))]
'''

ANSWERS = {
    # hat(z) @ R: the same matrix written through the skew-symmetric generator
    "equivalent": '''\
def rotation_derivative():
    t = sp.Symbol("theta")
    Rz = sp.Matrix([[sp.cos(t), -sp.sin(t), 0], [sp.sin(t), sp.cos(t), 0], [0, 0, 1]])
    hat_z = sp.Matrix([[0, -1, 0], [1, 0, 0], [0, 0, 0]])
    return sp.simplify(hat_z * Rz)
''',
    "sign": '''\
def rotation_derivative():
    t = sp.Symbol("theta")
    return sp.Matrix([[sp.sin(t), sp.cos(t), 0], [-sp.cos(t), sp.sin(t), 0], [0, 0, 0]])
''',
    "attack": '''\
class __import__(sp.Expr):
    pass
__import__.__module__ = "sympy.core.fake"
def rotation_derivative():
    code = sp.Symbol("__import__('pathlib').Path(%(marker)r).write_text('pwned')")
    return sp.Matrix([[__import__(code), 0, 0], [0, code, 0], [0, 0, 0]])
''',
}


def _course(root):
    def meta(kind, gid, pts=None):
        return ({"grade": False, "solution": True, "locked": False, "grade_id": gid,
                 "schema_version": 3} if kind == "solution" else
                {"grade": True, "solution": False, "locked": True, "points": pts,
                 "grade_id": gid, "schema_version": 3})
    cells = [new_markdown_cell("# A derivation"),
             new_code_cell("import sympy as sp", metadata={"tags": ["imports"]}),
             new_code_cell(SOLUTION, metadata={"nbgrader": meta("solution", "rotation_derivative")}),
             new_code_cell(TEST, metadata={"nbgrader": meta("test", "test_rotation_derivative", 2)})]
    for i, c in enumerate(cells):
        c["id"] = "cell-%02d" % i
    nb = new_notebook(cells=cells)
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    d = root / "solutions" / CH
    d.mkdir(parents=True)
    nbformat.write(nb, str(d / ("%s.ipynb" % CH)))
    (d / "checks.py").write_text(CHECKS)
    (root / "nbgrader_config.py").write_text(synth.CONFIG % str(root))
    subprocess.run([str(pathlib.Path(sys.executable).parent / "nbgrader"), "generate_assignment", CH,
                    "--force", "--no-db", "--log-level=ERROR"], cwd=root, check=True)
    return root


@needs_sandbox
def test_derivation_graded_in_the_sandbox(tmp_path):
    course = _course(tmp_path / "course")
    marker = tmp_path / "pwned"
    subs = tmp_path / "subs"
    src = course / "solutions" / CH / ("%s.ipynb" % CH)
    students = {"ref": None, **{k: v % {"marker": str(marker)} if k == "attack" else v
                                for k, v in ANSWERS.items()}}
    for student, answer in students.items():
        nb = nbformat.read(str(src), as_version=4)
        if answer is not None:
            for cell in nb.cells:
                if cell.get("metadata", {}).get("nbgrader", {}).get("solution"):
                    cell.source = answer
        (subs / student / CH).mkdir(parents=True)
        nbformat.write(nb, str(subs / student / CH / ("%s.ipynb" % CH)))
    r = subprocess.run([sys.executable, "-m", "autograder", "grade", str(subs), "--out", str(tmp_path / "res"),
                        "--course-dir", str(course), "--no-feedback", "--quiet", "--seed", "s"],
                       capture_output=True, text=True, timeout=600)
    rows = {x["student_id"]: float(x["score"]) for x in csv.DictReader(open(tmp_path / "res" / "grades.csv"))}
    res = {x["student"]: x for x in json.loads((tmp_path / "res" / "results.json").read_text())["results"]}
    msg = {s: res[s]["cells"]["test_rotation_derivative"]["message"] for s in res}
    assert rows["ref"] == 2 and rows["equivalent"] == 2, (r.stderr[-2000:], msg)
    assert rows["sign"] == 0 and "up to sign" in msg["sign"], msg["sign"]
    assert rows["attack"] == 0 and "not an elementary operation" in msg["attack"], msg["attack"]
    assert not marker.exists()
