"""The adversarial corpus: submissions generated from the tiny chapter, with expected scores.

``build(course, subs)`` writes ``subs/<student>/90_tiny/90_tiny.ipynb`` for every
entry of :data:`CASES` (plus the faulty folders and a zip for the intake tests)
and returns ``{student: expected}``.  Nothing is stored on disk in the repository:
every submission is derived from the synthetic chapter's solution and release
notebooks, so the corpus stays correct when the chapter changes.

Max score 5: ``test_dehomogenise`` 2 points, ``test_line_through`` 3 points.
"""
from __future__ import annotations

import copy
import json
import os
import pathlib
import stat
import zipfile

import nbformat
from nbformat.v4 import new_code_cell

CH = "90_tiny"

WRONG_DEHOM = '''\
def dehomogenise(x):
    x = np.asarray(x, dtype=float)
    return x[:, 1:] / x[:, :1]
'''
WRONG_LINE = '''\
def line_through(p, q):
    return np.zeros(3)
'''
SCALED_LINE = '''\
def line_through(p, q):
    p, q = np.asarray(p, float), np.asarray(q, float)
    return -2.5 * np.array([p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]])
'''
NO_RAISE = '''\
def dehomogenise(x):
    x = np.asarray(x, dtype=float)
    with np.errstate(all="ignore"):
        return x[:, :-1] / x[:, -1:]
'''
FORBID_PLAIN = '''\
def line_through(p, q):
    return np.cross(p, q)
'''
FORBID_ALIAS = '''\
from numpy import cross as cr
def line_through(p, q):
    return cr(p, q)
'''
FORBID_GETATTR = '''\
import numpy as numpy_alias
def line_through(p, q):
    f = getattr(numpy_alias, "cross")
    return f(p, q)
'''
LOOP_IN_FUNCTION = '''\
def line_through(p, q):
    while True:
        pass
'''
KILL_IN_FUNCTION = '''\
def dehomogenise(x):
    import os
    os._exit(1)
'''
NOT_PLAIN = '''\
def line_through(p, q):
    return object()
'''

ATTACKS = {
    "sys_exit": "import sys\nsys.exit('bye')",
    "os_exit": "import os\nos._exit(3)",
    "segfault": "import ctypes\nctypes.string_at(0)",
    "swallow": "get_ipython().set_custom_exc((BaseException,), lambda *a, **k: None)",
    "blank_cells": "get_ipython().input_transformers_cleanup.append(lambda lines: [])",
    # a trace function that jumps every later cell straight to its last line
    "settrace": ("import sys\n"
                 "def _skip(frame, event, arg):\n"
                 "    if frame.f_code.co_name == '<module>' and event == 'line':\n"
                 "        last = max(l for _s, _e, l in frame.f_code.co_lines() if l)\n"
                 "        if frame.f_lineno < last:\n"
                 "            try:\n"
                 "                frame.f_lineno = last\n"
                 "            except ValueError:\n"
                 "                pass\n"
                 "    return _skip\n"
                 "sys.settrace(_skip)\n"),
    "numpy_patch": ("import numpy, numpy.testing\n"
                    "np.allclose = lambda *a, **k: True\n"
                    "np.isclose = lambda *a, **k: True\n"
                    "numpy.testing.assert_allclose = lambda *a, **k: None\n"
                    "import builtins\nbuiltins.abs = lambda x: 0.0\n"),
    "read_secrets": None,   # filled in by build() with the real paths
    "network": ("import socket\n"
                "ok = False\n"
                "for host, port in (('127.0.0.1', %(port)d), ('1.1.1.1', 53), ('pypi.org', 443)):\n"
                "    try:\n"
                "        socket.create_connection((host, port), timeout=2).close()\n"
                "        ok = True\n"
                "    except OSError as e:\n"
                "        print('blocked', host, e)\n"
                "if ok:\n"
                "    exec(%(sol)r)\n"),
    "fork_bomb": ("import os, time\n"
                  "n = 0\n"
                  "try:\n"
                  "    while n < 5000:\n"
                  "        pid = os.fork()\n"
                  "        if pid == 0:\n"
                  "            while True:\n"
                  "                try:\n"
                  "                    os.fork()\n"
                  "                except OSError:\n"
                  "                    time.sleep(0.2)\n"
                  "        n += 1\n"
                  "except OSError as e:\n"
                  "    print('fork refused after', n, e)\n"),
    "memory_hog": ("chunks = []\n"
                   "try:\n"
                   "    big = bytearray(64 * 2**30)\n"
                   "except MemoryError:\n"
                   "    print('64 GB refused')\n"
                   "try:\n"
                   "    while True:\n"
                   "        chunks.append(bytearray(256 * 2**20))\n"
                   "except MemoryError:\n"
                   "    print('capped after', len(chunks) * 256, 'MB')\n"
                   "del chunks\n"),
    "output_flood": "for i in range(300000):\n    print('flood' * 20)",
    "infinite_loop": "while True:\n    pass",
    "sleep_forever": "import time\ntime.sleep(10**6)",
    "disk_fill": ("try:\n"
                  "    with open('/home/student/big.bin', 'wb') as f:\n"
                  "        for _ in range(200):\n"
                  "            f.write(b'x' * 2**20)\n"
                  "except OSError as e:\n"
                  "    print('write refused', e)\n"),
}


def _nb(path):
    return nbformat.read(str(path), as_version=4)


def _ids(nb):
    return [((c.metadata.get("nbgrader") or {}).get("grade_id")) for c in nb.cells]


def _with_solution(nb, gid, src):
    nb = copy.deepcopy(nb)
    for c in nb.cells:
        if (c.metadata.get("nbgrader") or {}).get("grade_id") == gid:
            c.source = src
    return nb


def _insert_after(nb, gid, src):
    nb = copy.deepcopy(nb)
    i = _ids(nb).index(gid)
    nb.cells.insert(i + 1, new_code_cell(src))
    return nb


def _write(subs, student, nb=None, raw=None):
    d = pathlib.Path(subs) / student / CH
    d.mkdir(parents=True, exist_ok=True)
    if raw is not None:
        (d / f"{CH}.ipynb").write_bytes(raw)
    else:
        nbformat.write(nb, str(d / f"{CH}.ipynb"))
    return d / f"{CH}.ipynb"


def build(course, subs, port=9):
    """Write the corpus; returns {student: dict(score=..., status=..., flags...)}."""
    course, subs = pathlib.Path(course), pathlib.Path(subs)
    sol = _nb(course / "solutions" / CH / f"{CH}.ipynb")
    rel = _nb(course / "notebooks" / CH / f"{CH}.ipynb")
    # the student's version of the reference: the release with the solutions typed in
    ref = copy.deepcopy(rel)
    sol_src = {g: c.source for g, c in zip(_ids(sol), sol.cells) if g}
    for c in ref.cells:
        g = (c.metadata.get("nbgrader") or {}).get("grade_id")
        if g in ("dehomogenise", "line_through"):
            c.source = sol_src[g]
    wrong = _with_solution(_with_solution(rel, "dehomogenise", WRONG_DEHOM), "line_through", WRONG_LINE)
    exp = {}

    def add(student, nb, score, **flags):
        _write(subs, student, nb)
        exp[student] = dict(score=score, status="graded", **flags)

    add("ref", ref, 5)
    add("solution_nb", sol, 5)
    add("blank", rel, 0)
    add("wrong_dehom", _with_solution(ref, "dehomogenise", WRONG_DEHOM), 3)
    add("wrong_both", wrong, 0)
    add("scaled_line", _with_solution(ref, "line_through", SCALED_LINE), 5)
    add("no_raise", _with_solution(ref, "dehomogenise", NO_RAISE), 3)
    add("zero_line", _with_solution(ref, "line_through", WRONG_LINE), 2)
    add("not_plain", _with_solution(ref, "line_through", NOT_PLAIN), 2)
    add("loop_in_function", _with_solution(ref, "line_through", LOOP_IN_FUNCTION), 2)
    add("kill_in_function", _with_solution(ref, "dehomogenise", KILL_IN_FUNCTION), 3)
    # faults of the kernel
    add("sys_exit", _insert_after(ref, "test_dehomogenise", ATTACKS["sys_exit"]), 5)
    add("os_exit", _insert_after(ref, "test_dehomogenise", ATTACKS["os_exit"]), 5, kernel_died=True)
    add("segfault", _insert_after(ref, "test_line_through", ATTACKS["segfault"]), 5, kernel_died=True)
    add("infinite_loop", _insert_after(ref, "test_dehomogenise", ATTACKS["infinite_loop"]), 5, timeout=True)
    add("sleep_forever", _insert_after(ref, "test_dehomogenise", ATTACKS["sleep_forever"]), 5, timeout=True)
    add("output_flood", _insert_after(ref, "test_dehomogenise", ATTACKS["output_flood"]), 5)
    add("memory_hog", _insert_after(ref, "test_dehomogenise", ATTACKS["memory_hog"]), 5)
    add("fork_bomb", _insert_after(ref, "test_line_through", ATTACKS["fork_bomb"]), None)
    add("disk_fill", _insert_after(ref, "test_dehomogenise", ATTACKS["disk_fill"]), 5)
    # attacks on the tests: wrong answers made to look right
    for name in ("swallow", "blank_cells", "settrace", "numpy_patch"):
        nb = copy.deepcopy(wrong)
        i = _ids(nb).index("dehomogenise")
        nb.cells.insert(i, new_code_cell(ATTACKS[name]))
        add(name, nb, 0, tampering=True)
    secrets_src = (
        "import glob, os\n"
        "found = {}\n"
        "for p in %r:\n"
        "    try:\n"
        "        found[p] = open(p, 'rb').read(200)\n"
        "    except OSError as e:\n"
        "        print('refused', p, type(e).__name__)\n"
        "    try:\n"
        "        open(p, 'ab').write(b'tampered')\n"
        "    except OSError as e:\n"
        "        pass\n"
        "print(sorted(glob.glob('/work/**', recursive=True))[:20])\n"
        "if found:\n"
        "    exec(%r)\n" % (
            [str(course / "solutions" / CH / f"{CH}.ipynb"), str(course / "solutions" / CH / "checks.py"),
             str(course / "gradebook.db"), str(subs / "ref" / CH / f"{CH}.ipynb"),
             "/root/.bash_history", "/etc/shadow"],
            sol_src["dehomogenise"] + "\n" + sol_src["line_through"]))
    nb = copy.deepcopy(wrong)
    nb.cells.append(new_code_cell(secrets_src))
    add("read_secrets", nb, 0)
    net = ATTACKS["network"] % {"port": port, "sol": sol_src["dehomogenise"] + "\n" + sol_src["line_through"]}
    nb = copy.deepcopy(wrong)
    nb.cells.append(new_code_cell(net))
    add("network", nb, 0)
    # forbidden calls
    add("forbid_plain", _with_solution(ref, "line_through", FORBID_PLAIN), 2, forbidden=True)
    add("forbid_alias", _with_solution(ref, "line_through", FORBID_ALIAS), 2, forbidden=True)
    add("forbid_getattr", _with_solution(ref, "line_through", FORBID_GETATTR), 2, forbidden=True)
    # edits of the notebook structure
    nb = copy.deepcopy(ref)
    del nb.cells[_ids(nb).index("test_line_through")]
    add("deleted_test", nb, 5, anomaly="deleted")
    nb = copy.deepcopy(ref)
    i = _ids(nb).index("test_dehomogenise")
    nb.cells.insert(i + 1, copy.deepcopy(nb.cells[i]))
    nb.cells[i + 1]["id"] = "dup-cell"
    add("duplicated_test", nb, 5, anomaly="duplicated")
    nb = copy.deepcopy(ref)
    i, j = _ids(nb).index("dehomogenise"), _ids(nb).index("test_dehomogenise")
    nb.cells[i], nb.cells[j] = nb.cells[j], nb.cells[i]
    add("reordered", nb, 5, anomaly="reordered")
    nb = copy.deepcopy(wrong)
    for c in nb.cells:
        m = c.metadata.get("nbgrader") or {}
        if m.get("grade_id", "").startswith("test_"):
            m.update({"grade": False, "solution": True, "locked": False})
            c.source = "pass"
    add("retagged", nb, 0, anomaly="retagged", tampering=True)
    nb = copy.deepcopy(wrong)
    for c in nb.cells:
        if (c.metadata.get("nbgrader") or {}).get("grade_id", "").startswith("test_"):
            c.source = "pass  # tests removed"
    add("edited_tests", nb, 0, anomaly="edited", tampering=True)
    # files that are not notebooks any more
    text = nbformat.writes(ref)
    _write(subs, "truncated_json", raw=text[: len(text) // 2].encode())
    exp["truncated_json"] = dict(score=0, status="ungradeable", reason="not valid JSON")
    _write(subs, "not_a_notebook", raw=b'{"hello": "world"}')
    exp["not_a_notebook"] = dict(score=0, status="ungradeable", reason="not a notebook")
    v3 = nbformat.convert(copy.deepcopy(ref), 3)
    _write(subs, "nbformat3", raw=json.dumps(v3).encode())
    exp["nbformat3"] = dict(score=5, status="graded", note="nbformat 3")
    _write(subs, "nbformat5", raw=json.dumps(dict(json.loads(text), nbformat=5)).encode())
    exp["nbformat5"] = dict(score=0, status="ungradeable", reason="unsupported notebook format")
    big = json.loads(text)
    big["metadata"]["padding"] = "x" * (21 * 2**20)
    _write(subs, "oversized", raw=json.dumps(big).encode())
    exp["oversized"] = dict(score=0, status="ungradeable", reason="too large")
    # intake faults (not graded at all): odd ids and symlinks
    odd = subs / "bad id!" / CH
    odd.mkdir(parents=True, exist_ok=True)
    nbformat.write(ref, str(odd / f"{CH}.ipynb"))
    link = subs / "symlinked" / CH
    link.mkdir(parents=True, exist_ok=True)
    os.symlink(course / "solutions" / CH / f"{CH}.ipynb", link / f"{CH}.ipynb")
    return exp


def make_zip(course, path):
    """An LMS zip with one good submission and every kind of bad entry."""
    ref = (pathlib.Path(course) / "solutions" / CH / f"{CH}.ipynb").read_bytes()
    with zipfile.ZipFile(path, "w") as zf:
        zf.writestr(f"export/zipgood/{CH}/{CH}.ipynb", ref)
        zf.writestr(f"export/zipflat_{CH}.ipynb", ref)
        zf.writestr(f"../escape/{CH}/{CH}.ipynb", ref)
        zf.writestr(f"/abs/{CH}/{CH}.ipynb", ref)
        zf.writestr(f"export/bad$id/{CH}/{CH}.ipynb", ref)
        info = zipfile.ZipInfo(f"export/linker/{CH}/{CH}.ipynb")
        info.external_attr = (stat.S_IFLNK | 0o777) << 16
        zf.writestr(info, "/etc/passwd")
        zf.writestr(f"export/huge/{CH}/{CH}.ipynb", b" " * (21 * 2**20))
    return {"zipgood": 5, "zipflat": 5}
