"""The code the grader sends into the student's kernel to call the student's functions.

The kernel sees only: the wire-format source, the function name, and this
run's inputs as plain data (never the seed, never the reference, never the
expected values).  It prints one line ``MARK<wire text>MARK`` on stdout; the
grader parses it strictly (:func:`parse`).  Anything else is a fail.
"""
from __future__ import annotations

import pathlib

import nbformat

from . import wire

WIRE_SRC = (pathlib.Path(__file__).parent / "wire.py").read_text()
TRIPWIRE_SRC = (pathlib.Path(__file__).parent / "tripwire.py").read_text()

_PRELUDE = r'''
__ag_wire = {}
exec(compile(%(src)r, "<autograder wire>", "exec"), __ag_wire)
__ag_trip = {"__name__": "autograder_tripwire"}
exec(compile(%(trip)r, "<autograder tripwire>", "exec"), __ag_trip)
'''

_CALL = r'''
def __ag_call(name, text, mark, forbid=()):
    import sys, io, contextlib
    sys.settrace(None)
    sys.setprofile(None)
    w = __ag_wire
    f = globals().get(name)
    if f is None:
        out = {"status": "missing"}
    elif not callable(f):
        out = {"status": "not-callable", "type": type(f).__name__}
    else:
        results = []
        cases = w["loads"](text)
        guard = __ag_trip["Guard"](forbid, name) if forbid else None
        fired, unarmed = [], []
        try:
            if guard is not None:
                guard.__enter__()
                guard.held(f)
            for args in cases:
                buf = io.StringIO()
                try:
                    with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(buf):
                        r = f(*args)
                except KeyboardInterrupt:
                    raise
                except BaseException as e:
                    results.append({"raised": [c.__module__ + "." + c.__qualname__ for c in type(e).__mro__],
                                    "msg": str(e)[:300]})
                    continue
                finally:
                    if guard is not None:
                        guard.problems()
                try:
                    w["encode"](r)
                    results.append({"value": r})
                except Exception as e:
                    results.append({"unencodable": "%s: %s" % (type(e).__name__, str(e)[:200])})
        finally:
            if guard is not None:
                guard.__exit__(None, None, None)
                fired, unarmed = list(guard.fired), list(guard.unarmed)
        out = {"status": "ok", "results": results}
        if guard is not None:
            out["forbidden"] = [str(x)[:300] for x in fired[:20]]
            out["unarmed"] = [str(x)[:200] for x in unarmed[:20]]
    line = mark + w["_json"].dumps(w["encode"](out), separators=(",", ":"), allow_nan=False) + mark
    sys.stdout.write(line + "\n")
    sys.stdout.flush()
'''


def harness_cells(calls, mark):
    """Code cells for a list of (grade_id, function, cases_wire_text[, forbid])."""
    cells = []
    first = True
    for call in calls:
        gid, function, text = call[:3]
        forbid = tuple(call[3]) if len(call) > 3 else ()
        src = ""
        if first:
            src = _PRELUDE % {"src": WIRE_SRC, "trip": TRIPWIRE_SRC} + _CALL
            first = False
        src += "\n__ag_call(%r, %r, %r, %r)\n" % (function, text, mark, forbid)
        cells.append((gid, nbformat.v4.new_code_cell(src)))
    return cells


class HarnessError(Exception):
    pass


def parse(text, mark, ncases):
    """Strictly parse the harness output; returns ('ok', results) or raises HarnessError."""
    if text is None:
        raise HarnessError("no output came back")
    start = text.find(mark)
    if start < 0:
        raise HarnessError("no result came back from the kernel")
    end = text.find(mark, start + len(mark))
    if end < 0:
        raise HarnessError("the result from the kernel was truncated")
    body = text[start + len(mark):end]
    try:
        out = wire.loads(body)
    except wire.WireError as exc:
        raise HarnessError("malformed result from the kernel (%s)" % exc) from None
    if not isinstance(out, dict) or out.get("status") not in ("ok", "missing", "not-callable"):
        raise HarnessError("malformed result from the kernel")
    if out["status"] == "missing":
        return "missing", None
    for key in ("forbidden", "unarmed"):
        v = out.get(key, [])
        if not isinstance(v, list) or not all(isinstance(x, str) for x in v):
            raise HarnessError("malformed result from the kernel (%s)" % key)
    if out["status"] == "not-callable":
        return "not-callable", str(out.get("type"))
    res = out.get("results")
    if not isinstance(res, list) or len(res) != ncases:
        raise HarnessError("expected %d results from the kernel, got %s" % (
            ncases, len(res) if isinstance(res, list) else "none"))
    for r in res:
        if not isinstance(r, dict) or len(r) not in (1, 2) or not (
                "value" in r or "unencodable" in r
                or ("raised" in r and isinstance(r["raised"], list)
                    and all(isinstance(x, str) for x in r["raised"]))):
            raise HarnessError("malformed result entry from the kernel")
    return "ok", res


def parse_guard(text, mark):
    """(fired, unarmed) lists reported by the run-time guard of one check (empty if none)."""
    try:
        start = text.find(mark)
        end = text.find(mark, start + len(mark))
        out = wire.loads(text[start + len(mark):end])
        return list(out.get("forbidden", [])), list(out.get("unarmed", []))
    except Exception:  # noqa: BLE001 - parse() has already judged a malformed result
        return [], []
