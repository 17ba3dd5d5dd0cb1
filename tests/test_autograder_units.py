"""Fast unit tests of the autograder's parts that need no sandbox: the forbidden-call scan,
the restoration of locked cells, submission reading, intake and the harness parser."""
import json
import pathlib
import sys
import types
import zipfile

import nbformat
import pytest
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

from autograder import harness, intake, notebook, scanner, trusted, wire

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent / "corpus"))
import synth  # noqa: E402


def _sol(src):
    return new_code_cell(src, metadata={"nbgrader": {"solution": True, "grade": False, "locked": False,
                                                     "grade_id": "f", "schema_version": 3}})


@pytest.mark.parametrize("src", [
    "import cv2 as c\ndef f(x):\n    return c.Rodrigues(x)",
    "from cv2 import Rodrigues as R\ndef f(x):\n    return R(x)",
    "import importlib\nm = importlib.import_module('cv2')\nm.Rodrigues(1)",
    "import sys\nsys.modules['cv2'].Rodrigues(1)",
    "exec('cv2.Rodrigues(1)')",
    "getattr(__import__('cv2'), 'Rodrigues')(1)",
    "import cv2\nrod = cv2.Rodrigues\nrod(1)",
    "import cv2\ncv2.__dict__['Rodrigues'](1)",
])
def test_scan_finds_forbidden_calls(src):
    nb = new_notebook(cells=[new_code_cell("import cv2\nimport numpy as np"), _sol(src)])
    hits = scanner.forbidden_hits(nb, scanner.AuthorCells(), ("cv2.Rodrigues",))
    assert "cv2.Rodrigues" in hits


def test_scan_spares_allowed_and_author_code():
    author = new_notebook(cells=[new_code_cell("import cv2\nR, _ = cv2.Rodrigues(rvec)")])
    author.cells[0]["id"] = "demo"
    sub = new_notebook(cells=[_sol("import cv2\ndef f(x):\n    return cv2.projectPoints(x)"),
                              new_code_cell("import cv2\nR, _ = cv2.Rodrigues(rvec)"),
                              new_code_cell("import cv2\nR, _ = cv2.Rodrigues(rvec)  # edited\nprint(R)")])
    sub.cells[2]["id"] = "demo"
    assert scanner.forbidden_hits(sub, scanner.AuthorCells(author), ("cv2.Rodrigues",)) == {}
    # a bare import is not a use; numpy aliases are canonical
    sub = new_notebook(cells=[_sol("import scipy.optimize\nimport numpy as np\n"
                                   "def f(p, q):\n    return np.cross(p, q)")])
    hits = scanner.forbidden_hits(sub, scanner.AuthorCells(), ("scipy.optimize", "numpy.cross"))
    assert list(hits) == ["numpy.cross"]


def test_restore_detects_every_edit():
    src = synth.source_notebook()
    sub = nbformat.from_dict(json.loads(json.dumps(src)))
    ids = [(c.metadata.get("nbgrader") or {}).get("grade_id") for c in sub.cells]
    sub.cells[ids.index("test_dehomogenise")].source = "pass"
    sub.cells[ids.index("test_line_through")].metadata["nbgrader"]["points"] = 100
    del sub.cells[ids.index("line_through")]
    sub.cells.append(json.loads(json.dumps(sub.cells[ids.index("test_dehomogenise")])))
    sub.cells[-1] = nbformat.from_dict(sub.cells[-1])
    nb, anomalies = notebook.restore(sub, src)
    text = " | ".join(a.text for a in anomalies)
    for word in ("edited locked cell 'test_dehomogenise'", "retagged cell 'test_line_through'",
                 "deleted cell 'line_through'", "duplicated cell 'test_dehomogenise'"):
        assert word in text, text
    got = [(c.metadata.get("nbgrader") or {}).get("grade_id") for c in nb.cells if (c.metadata.get("nbgrader") or {})]
    assert got == ["dehomogenise", "test_dehomogenise", "line_through", "test_line_through"]
    t = [c for c in nb.cells if (c.metadata.get("nbgrader") or {}).get("grade_id") == "test_line_through"][0]
    assert t.metadata["nbgrader"]["points"] == 3


def test_read_submission_faults(tmp_path):
    p = tmp_path / "nb.ipynb"
    for raw, word in ((b"{", "not valid JSON"), (b"\xff\xfe", "UTF-8"), (b"[1]", "not a notebook"),
                      (b'{"nbformat": 2, "cells": []}', "unsupported")):
        p.write_bytes(raw)
        with pytest.raises(notebook.Ungradeable, match=word):
            notebook.read_submission(p)
    nb = new_notebook(cells=[new_markdown_cell("x"), new_code_cell("1")])
    p.write_text(json.dumps(nbformat.convert(nb, 3)))
    out, notes = notebook.read_submission(p)
    assert out.nbformat == 4 and "nbformat 3" in notes[0]


def test_student_ids():
    # the intake's rule (tests/test_lms.py covers its Unicode and space mapping)
    for ok in ("alice", "s123", "a.b-c_d", "x@y.org", "é"):
        assert intake.student_id(ok) == (ok, "")
    for bad in ("", "..", "a/b", "bad id!", "-rf", ".hidden", "a" * 65):
        with pytest.raises(intake.Refused):
            intake.student_id(bad)


def test_zip_intake(tmp_path):
    z = tmp_path / "x.zip"
    with zipfile.ZipFile(z, "w") as zf:
        zf.writestr("top/alice/01_frames/01_frames.ipynb", "{}")
        zf.writestr("top/bob_01_frames.ipynb", "{}")
        zf.writestr("../evil/01_frames/01_frames.ipynb", "{}")
        zf.writestr("top/c d/01_frames/01_frames.ipynb", "{}")
        zf.writestr("top/e!/01_frames/01_frames.ipynb", "{}")
    items, layout = intake.collect(z, ["01_frames"], {"01_frames": set()}, tmp_path / "in")
    ok = {(it.student, it.chapter): it for it in items if not it.refused}
    assert set(ok) == {("alice", "01_frames"), ("bob", "01_frames"), ("c_d", "01_frames")}
    assert ok[("alice", "01_frames")].path.is_file()
    assert not (tmp_path / "evil").exists()
    text = " ".join(it.refused for it in items)
    assert "zip slip" in text and "odd student id" in text


def test_harness_parse_is_strict():
    mark = "@@M@@"
    good = mark + wire.dumps({"status": "ok", "results": [{"value": 1.0}]}) + mark
    assert harness.parse("noise" + good + "noise", mark, 1)[0] == "ok"
    for bad, word in ((None, "no output"), ("nothing", "no result"), (mark + "{", "truncated"),
                      (mark + "{bad" + mark, "malformed"),
                      (mark + wire.dumps({"status": "ok", "results": []}) + mark, "expected 1"),
                      (mark + wire.dumps({"status": "ok", "results": [{"evil": 1}]}) + mark, "malformed")):
        with pytest.raises(harness.HarnessError, match=word):
            harness.parse(bad, mark, 1)
    assert harness.parse(mark + wire.dumps({"status": "missing"}) + mark, mark, 1) == ("missing", None)


def test_name_undefined_reads_the_parsed_result_not_its_wording():
    """A missing function or a NameError (UnboundLocalError is one) is what a syntax error elsewhere
    leaves; any other failure, or output that does not parse, is not."""
    mark, planned = "@@M@@", types.SimpleNamespace(cases=[((1.0,), {})])

    def says(out):
        return trusted.name_undefined(planned, mark + wire.dumps(out) + mark, mark)

    def raised(cls):
        return {"status": "ok", "results": [{"raised": [c.__module__ + "." + c.__qualname__ for c in cls.__mro__],
                                             "msg": "name 'x' is not defined"}]}
    assert says({"status": "missing"})
    assert says(raised(NameError)) and says(raised(UnboundLocalError))
    assert not says(raised(ValueError)), "a ValueError whose message says 'is not defined' is not a NameError"
    assert not says({"status": "ok", "results": [{"value": 1.0}]})
    assert not says({"status": "not-callable", "type": "int"})
    assert not trusted.name_undefined(planned, None, mark)


def test_the_kernel_and_the_local_runner_run_the_caller_module(monkeypatch):
    import autograder.kernel_caller as kernel_caller
    module_text = pathlib.Path(kernel_caller.__file__).read_text()
    assert harness.kernel_source().endswith(module_text)
    first = harness.harness_cells([("t", "f", wire.dumps([(1,)]), ())], "@@M@@")[0][1]
    assert first.source.startswith(harness.kernel_source())

    def exits(x):
        raise SystemExit(x)
    # BaseException is the function's outcome in the kernel, and so in the local runner
    status, results, _fired = harness.run_locally(exits, [(3,)], "exits")
    assert status == "ok" and "builtins.SystemExit" in results[0]["raised"]
    # the local runner executes whatever the kernel would be sent
    monkeypatch.setattr(harness, "CALLER_SRC", module_text.replace('"msg": str(e)[:300]', '"msg": "patched"'))
    assert harness.run_locally(exits, [(3,)], "exits")[1][0]["msg"] == "patched"


def test_task_and_result_records():
    from autograder.records import ExerciseResult, Status, SubmissionResult, Task
    plan = {"student": "s", "chapter": "01_frames", "notebook": "n.ipynb", "sha256": "ab", "seed": "x:ab",
            "solutions_dir": "solutions", "release_dir": "notebooks", "limits": {}, "binds": [["/a", "/b"]],
            "kernel_env": {}, "autograded_dir": None, "sandboxed": True, "dependency_credit": "full",
            "proxies": True}
    task = Task.from_dict(plan)
    assert task.as_dict() == dict(plan, scratch=None, proxy_cap=500)
    with pytest.raises(ValueError, match="cell_timeout"):
        Task.from_dict(dict(plan, cell_timeout=3))
    cell = ExerciseResult(max_points=2.0, function="f", forbidden_in_dependency=["numpy.cross"], guard_seconds=0.0)
    assert list(cell.as_dict()) == ["points", "max_points", "trusted", "own_test", "message", "function",
                                    "guard_seconds", "forbidden_in_dependency"]
    res = SubmissionResult("s", "01_frames", sha256="ab", status=Status.UNGRADEABLE, cells={"t": cell})
    d = res.as_dict()
    assert list(d) == ["student", "chapter", "status", "reason", "cells", "anomalies", "events", "run_events",
                       "notes", "score", "max_score", "tampering", "weak_tests", "sha256"]
    assert json.loads(json.dumps(d))["status"] == "ungradeable" and d["cells"]["t"]["max_points"] == 2.0


def test_a_bad_task_is_a_grader_error_not_a_crash():
    from autograder import job
    res = job.grade_one({"student": "s", "chapter": "01_frames", "bogus": 1})
    assert res["status"] == "error" and "bogus" in res["reason"] and res["score"] == 0.0


def test_report_pages_escape_the_students_text():
    from autograder import report
    evil = "<script>alert(1)</script>"
    results = [{"student": "s1", "chapter": "01_frames", "status": "ungradeable", "reason": evil, "score": 0.0,
                "max_score": 5.0, "cells": {}}]
    md = report.class_report(results, [], {"when": "now", "jobs": 1})
    assert "- s1 / 01_frames: ungradeable (%s)" % evil in md and md.endswith("None.\n")
    page = report.md_to_html(md)
    assert evil not in page and "&lt;script&gt;" in page and page.index("<h1>Grading report</h1>") < page.index("<h2>")
