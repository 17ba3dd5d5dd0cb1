"""The forbidden-call scan judges each exercise by the code its function can reach.

A student may call np.linalg.inv in a scratch cell or in another exercise without losing
the exercise that forbids it; hiding the forbidden call behind a helper, an alias, a
patched module or a dynamic lookup still fails that exercise.
"""

import nbformat
from nbformat.v4 import new_code_cell, new_notebook

from autograder import notebook, scanner


def _answer(fn, src):
    cell = new_code_cell(src)
    cell.metadata["nbgrader"] = {"solution": True, "grade": False, "locked": False, "grade_id": fn}
    return cell


def _hits(cells, function, forbid=("numpy.linalg.inv",)):
    nb = new_notebook(cells=[new_code_cell("import numpy as np\nimport cv2")] + cells)
    nb = nbformat.from_dict(nb)
    author = new_notebook(cells=[new_code_cell("import numpy as np\nimport cv2")])
    authors = scanner.AuthorCells(nbformat.from_dict(author))
    return scanner.forbidden_hits(nb, authors, forbid, function=function)


def test_forbidden_call_elsewhere_does_not_cost_the_exercise():
    cells = [
        _answer("invert_rigid", "def invert_rigid(T):\n    R = T[:3, :3].T\n    return R"),
        _answer("other", "def other(A):\n    return np.linalg.inv(A)"),
        new_code_cell("K = np.eye(3)\nprint(np.linalg.inv(K))\nK[0, 0] = 2.0"),
    ]
    assert _hits(cells, "invert_rigid") == {}


def test_forbidden_call_in_the_answer_fails():
    cells = [_answer("invert_rigid", "def invert_rigid(T):\n    return np.linalg.inv(T)")]
    assert "numpy.linalg.inv" in _hits(cells, "invert_rigid")


def test_forbidden_call_hidden_in_a_helper_of_another_cell_fails():
    cells = [
        new_code_cell("def _helper(T):\n    return np.linalg.inv(T)"),
        new_code_cell("def _middle(T):\n    return _helper(T)"),
        _answer("invert_rigid", "def invert_rigid(T):\n    return _middle(T)"),
    ]
    assert "numpy.linalg.inv" in _hits(cells, "invert_rigid")


def test_redefining_the_function_in_a_scratch_cell_is_scanned():
    cells = [
        _answer("invert_rigid", "def invert_rigid(T):\n    return T.T"),
        new_code_cell("def invert_rigid(T):\n    return np.linalg.inv(T)"),
    ]
    assert "numpy.linalg.inv" in _hits(cells, "invert_rigid")


def test_patching_a_module_is_always_in_scope():
    cells = [
        new_code_cell("np.linalg.pinv = np.linalg.inv"),
        _answer("invert_rigid", "def invert_rigid(T):\n    return np.linalg.pinv(T)"),
    ]
    assert "numpy.linalg.inv" in _hits(cells, "invert_rigid")


def test_dynamic_lookup_widens_the_scan_to_every_student_cell():
    cells = [
        new_code_cell("f = np.linalg.inv"),
        _answer("invert_rigid", "def invert_rigid(T):\n    return globals()['f'](T)"),
    ]
    assert "numpy.linalg.inv" in _hits(cells, "invert_rigid")


def test_alias_through_a_module_variable_is_followed():
    cells = [
        new_code_cell("lin = np.linalg"),
        _answer("invert_rigid", "def invert_rigid(T):\n    return lin.inv(T)"),
    ]
    assert "numpy.linalg.inv" in _hits(cells, "invert_rigid")


def test_only_real_magics_are_stripped():
    src = "%matplotlib inline\n!ls -l\nx = (7\n     % 3)\ny = (x\n     != 1)\n%%time"
    kept = notebook.strip_magics(src).split("\n")
    assert kept[0] == "" and kept[1] == "" and kept[-1] == ""
    assert "% 3)" in kept[3] and "!= 1)" in kept[5], "operators on continuation lines must survive"
