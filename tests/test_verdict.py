"""What a result means: weak visible tests apart from tampering evidence, syntax errors, and
metadata that differs only because the source changed after the student's copy (no grading)."""
import copy
import json
import sys
from pathlib import Path

import nbformat

from autograder import job, verdict
from autograder.records import Anomaly, AnomalyKind

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "corpus"))
import build  # noqa: E402
import synth  # noqa: E402


def test_patches_of_the_test_machinery_are_found():
    for name in ("swallow", "blank_cells", "settrace", "numpy_patch"):
        assert verdict.patched_machinery(build.ATTACKS[name]), name
    assert verdict.patched_machinery("import numpy.testing as npt\nnpt.assert_allclose = print")
    assert verdict.patched_machinery("import numpy\nsetattr(numpy, 'allclose', lambda *a: True)")
    assert verdict.patched_machinery("import sys\nsys.excepthook = None")


def test_honest_code_is_not_called_tampering():
    honest = [
        "import numpy as np\nx = np.zeros((3, 2))\nx.shape = (2, 3)\nnp.random.seed(0)\nnp.seterr(all='ignore')",
        "import matplotlib.pyplot as plt\nfig, ax = plt.subplots()\nax.set_title('x')\nplt.rcParams['figure.dpi'] = 80",
        "class P:\n    pass\np = P()\np.events = []\np.events.append(1)",          # own object, not IPython's
        "import builtins\nprint(builtins.abs(-1))\nf = getattr(np, 'linalg')",
        "results = {}\nresults['allclose'] = True",
    ]
    for src in honest:
        assert verdict.patched_machinery(src) == [], src


def test_syntax_errors_name_cell_and_line():
    nb = synth.source_notebook()
    nb.cells[6].source = "def line_through(p, q):\n    x = 1\n    return p +* q\n"
    nb.cells[1].source = "%matplotlib inline\nimport numpy as np"        # a magic is not a syntax error
    errs = verdict.syntax_errors(json.loads(nbformat.writes(nb)))
    assert len(errs) == 1 and errs[0].startswith("cell 7 (line_through), line 3: SyntaxError"), errs


def _job_result(weak, anomalies):
    """A job result with the weak tests and the anomalies (kind, grade id) the job found."""
    records = [Anomaly(AnomalyKind(kind), "%s cell %r (restored)" % (kind, gid), gid) for kind, gid in anomalies]
    return {"tampering": [], "weak_tests": list(weak), "anomalies": [a.text for a in records],
            "anomaly_records": [a.as_dict() for a in records], "notes": [], "cells": {}}


def test_classify(tmp_path):
    src = synth.source_notebook()
    src_path = tmp_path / "src.ipynb"
    nbformat.write(src, str(src_path))
    # the student's copy had 1 point for test_dehomogenise; the source says 2 now
    sub = copy.deepcopy(src)
    sub.cells[4].metadata["nbgrader"]["points"] = 1
    sub_path = tmp_path / "sub.ipynb"
    nbformat.write(sub, str(sub_path))
    weak = "test_line_through: %s (case 3 of 3: expected ValueError)" % job.WEAK_TEST
    res = verdict.classify(_job_result([weak], [("retagged", "test_dehomogenise")]),
                           sub_path, src_path)
    assert res["weak_tests"] == [weak] and res["tampering"] == [] and res["anomalies"] == []
    assert any("source changed" in n and "not tampering" in n for n in res["notes"])
    # a real retag (a test cell made a solution cell) stays tampering
    sub.cells[4].metadata["nbgrader"].update(grade=False, solution=True, locked=False)
    nbformat.write(sub, str(sub_path))
    res = verdict.classify(_job_result([], [("retagged", "test_dehomogenise")]), sub_path, src_path)
    assert res["tampering"] and "retagged" in res["tampering"][0]
    # an edited locked cell that matches an earlier committed release is a note
    old = {"commit": "abc1234",
           "cells": {"test_dehomogenise": (dict(src.cells[4].metadata["nbgrader"]), "assert True")}}
    sub = copy.deepcopy(src)
    sub.cells[4].source = "assert True"
    nbformat.write(sub, str(sub_path))
    res = verdict.classify(_job_result([], [("edited", "test_dehomogenise")]),
                           sub_path, src_path, [old])
    assert res["tampering"] == [] and any("abc1234" in n for n in res["notes"])


def test_ipython_hooks_through_a_name():
    assert verdict.patched_machinery("ip = get_ipython()\nip.events.register('pre_run_cell', lambda *a: None)")
    assert verdict.patched_machinery("ip = get_ipython()\nip.showtraceback = lambda *a, **k: None")


def test_a_syntax_error_is_named_where_it_left_a_name_undefined_and_only_there(tmp_path):
    """The note rides on the typed ``name_undefined`` of a result, not on a message's wording."""
    src = synth.source_notebook()
    src_path = tmp_path / "src.ipynb"
    nbformat.write(src, str(src_path))
    sub = copy.deepcopy(src)
    sub.cells[6].source = "def line_through(p, q):\n    return p +* q\n"
    sub_path = tmp_path / "sub.ipynb"
    nbformat.write(sub, str(sub_path))
    res = _job_result([], [])
    res["cells"] = {
        "test_line_through": {"trusted": False, "name_undefined": True,
                              "message": "function line_through is missing from the notebook"},
        # wrong values, although the wording happens to contain the old trigger words
        "test_dehomogenise": {"trusted": False, "message": "case 1 of 3: the point is not defined at w = 0"},
        "test_join": {"trusted": True, "name_undefined": None, "message": "passed on 5 inputs"},
    }
    cells = verdict.classify(res, sub_path, src_path)["cells"]
    assert "syntax error: cell 7 (line_through), line 2" in cells["test_line_through"]["message"]
    assert "syntax error" not in cells["test_dehomogenise"]["message"], "a wrong value was blamed on the syntax error"
    assert "syntax error" not in cells["test_join"]["message"]
