"""Written answers graded by hand, end to end (issue 13's round trip).

A chapter with an autograded exercise and a written task: the grader scores the exercise and
leaves the written task to a person (its points are listed as ``manual_max``); manual grades
entered through nbgrader's Gradebook API add up with the autograded ones in the gradebook, in
``nbgrader export``'s CSV and, after ``python -m autograder export``, in grades.csv.
"""
import csv
import os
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

CH = "93_written"
BIN = pathlib.Path(sys.executable).parent
needs_sandbox = pytest.mark.skipif(not sandbox.available()[0],
                                   reason="bubblewrap unavailable: %s" % (sandbox.available()[1],))


def _meta(gid, points=None, kind="solution"):
    base = {"grade_id": gid, "schema_version": 3}
    if kind == "solution":
        return dict(base, grade=False, solution=True, locked=False)
    if kind == "test":
        return dict(base, grade=True, solution=False, locked=True, points=points)
    return dict(base, grade=True, solution=True, locked=False, points=points)   # written, by hand


def _course(root):
    cells = [
        new_markdown_cell("# Written work"),
        new_code_cell("import numpy as np", metadata={"tags": ["imports"]}),
        new_code_cell(synth.SOL_DEHOM, metadata={"nbgrader": _meta("dehomogenise")}),
        new_code_cell(synth.TEST_DEHOM, metadata={"nbgrader": _meta("test_dehomogenise", 2, "test")}),
        new_markdown_cell("Explain why a point with w = 0 has no Euclidean image."),
        new_markdown_cell("Model answer: it lies at infinity...\n\n**Rubric**: 2 for infinity, 1 for the direction.",
                          metadata={"nbgrader": _meta("written_infinity", 3, "written")}),
    ]
    for i, c in enumerate(cells):
        c["id"] = "cell-%02d" % i
    nb = new_notebook(cells=cells)
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    d = root / "solutions" / CH
    d.mkdir(parents=True)
    nbformat.write(nb, str(d / ("%s.ipynb" % CH)))
    (d / "checks.py").write_text(synth.CHECKS.split("\n\ndef _cases_line")[0] + '''

CHECKS = [Check(grade_id="test_dehomogenise", function="dehomogenise", cases=_cases_dehom,
                compare=allclose(rtol=1e-9, atol=1e-12))]
''')
    (root / "nbgrader_config.py").write_text(synth.CONFIG % str(root))
    subprocess.run([str(BIN / "nbgrader"), "generate_assignment", CH, "--force", "--no-db", "--log-level=ERROR"],
                   cwd=root, check=True)
    return root


def _rows(path):
    return {r["student_id"]: r for r in csv.DictReader(open(path))}


@needs_sandbox
def test_manual_grades_add_up_everywhere(tmp_path):
    course = _course(tmp_path / "course")
    rel = course / "notebooks" / CH / ("%s.ipynb" % CH)
    assert "Rubric" not in rel.read_text() and "Model answer" not in rel.read_text()
    subs = tmp_path / "submitted"
    for student, src in (("alice", course / "solutions" / CH / ("%s.ipynb" % CH)), ("bob", rel)):
        (subs / student / CH).mkdir(parents=True)
        (subs / student / CH / ("%s.ipynb" % CH)).write_bytes(src.read_bytes())
    out = tmp_path / "results"
    r = subprocess.run([sys.executable, "-m", "autograder", "grade", str(subs), "--out", str(out),
                        "--course-dir", str(course), "--quiet", "--seed", "m"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[-3000:]
    rows = _rows(out / "grades.csv")
    assert rows["alice"]["score"] == "2" and rows["alice"]["max_score"] == "2"
    assert rows["alice"]["manual_max"] == "3" and rows["bob"]["score"] == "0"

    from nbgrader.api import Gradebook
    url = "sqlite:///%s" % (course / "gradebook.db")
    with Gradebook(url) as gb:
        written = gb.find_grade("written_infinity", CH, CH, "alice")
        assert written.needs_manual_grade and written.auto_score is None
        written.manual_score = 2.5
        gb.find_grade("written_infinity", CH, CH, "bob").manual_score = 1.0
        gb.db.commit()
        alice = gb.find_submission(CH, "alice")
        assert alice.score == 4.5 and alice.max_score == 5

    csv_path = tmp_path / "export.csv"
    env = dict(os.environ, PATH=str(BIN) + os.pathsep + os.environ.get("PATH", ""))  # nbgrader runs alembic
    e = subprocess.run([str(BIN / "nbgrader"), "export", "--to", str(csv_path)], cwd=course,
                       capture_output=True, text=True, env=env)
    assert e.returncode == 0, e.stderr
    exported = _rows(csv_path)
    assert float(exported["alice"]["score"]) == 4.5 and float(exported["alice"]["max_score"]) == 5
    assert float(exported["bob"]["score"]) == 1.0

    x = subprocess.run([sys.executable, "-m", "autograder", "export", "--out", str(out), "--course-dir", str(course)],
                       capture_output=True, text=True)
    assert x.returncode == 0, x.stderr
    rows = _rows(out / "grades.csv")
    assert float(rows["alice"]["final_score"]) == 4.5 and float(rows["bob"]["final_score"]) == 1.0
    assert (out / "feedback" / "alice" / CH / ("%s.html" % CH)).is_file()
