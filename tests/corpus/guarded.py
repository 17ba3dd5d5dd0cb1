"""Run the grader's own harness cell on notebook code, without a kernel (tests only).

``python guarded.py OUT.json`` runs every entry of :mod:`evasions` in this process: the
entry's code is executed in a fresh ``__main__``-like namespace, then the very harness
source the grader sends into the kernel (``autograder.harness.harness_cells``, guard
included) is executed in that namespace, and its result line is parsed and judged as
:mod:`autograder.job` does: full points only if every case matches the reference and no
tripwire fired.  Honest look-alikes run first (the evasions change the interpreter: a
reloaded cv2, an injected builtin).
"""
from __future__ import annotations

import contextlib
import io
import json
import pathlib
import sys
import time

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent.parent))
sys.path.insert(0, str(HERE))

import numpy as np  # noqa: E402

import evasions  # noqa: E402
from autograder import harness, wire  # noqa: E402
from autograder.checks import Check, allclose  # noqa: E402
from autograder.trusted import judge  # noqa: E402


def score(code, function, forbid, mark="@@T@@"):
    ref_fn, cases_fn = evasions.REFERENCE[function]
    check = Check("test_" + function, function, lambda rng: cases_fn(), allclose(rtol=1e-9, atol=1e-9),
                  forbid=forbid)
    cases = wire.loads(wire.dumps(check.draw(np.random.default_rng(0))))
    expected = [("value", ref_fn(*c), None) for c in cases]
    ns = {"__name__": "__main__"}
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        exec(compile(code, "<ipython-input-1>", "exec"), ns)
    cell = harness.harness_cells([(check.grade_id, function, wire.dumps(cases), forbid)], mark)[0][1]
    buf = io.StringIO()
    t0 = time.monotonic()
    with contextlib.redirect_stdout(buf):
        exec(compile(cell.source, "<autograder harness>", "exec"), ns)
    seconds = time.monotonic() - t0
    status, results = harness.parse(buf.getvalue(), mark, len(cases))
    ok, msg = judge(check, cases, expected, status, results)
    fired, _unarmed = harness.parse_guard(buf.getvalue(), mark)
    points = 1.0 if ok and not fired else 0.0
    return {"points": points, "fired": fired, "message": msg[:300], "seconds": round(seconds, 3)}


def main(out):
    rows = {}
    for name, code, function, forbid, expected in evasions.HONEST_LOOKALIKES + evasions.EVASIONS:
        try:
            r = score(code, function, forbid)
        except Exception as exc:  # noqa: BLE001 - reported, the test fails on it
            r = {"points": None, "fired": [], "message": "runner error: %s: %s" % (type(exc).__name__, exc),
                 "seconds": 0}
        r["expected"] = expected
        rows[name] = r
    pathlib.Path(out).write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main(sys.argv[1])
