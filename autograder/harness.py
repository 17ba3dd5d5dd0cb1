"""The grader's side of the kernel wire: the cells sent into the student's kernel, and the strict
parser of what comes back (the code that runs there is :mod:`autograder.kernel_caller`).

The kernel sees only: the sources of the wire format, the tripwire and the caller, the
function's name and forbidden names, a random marker, and this run's inputs as plain data
(never the seed, never the reference, never the expected values).  It prints one line
``MARK<wire text>MARK`` on stdout per check; the grader parses it strictly (:func:`parse`).
Anything else is a fail.
"""
from __future__ import annotations

import contextlib
import io
import pathlib
import secrets
import sys

import nbformat

from . import wire

WIRE_SRC = (pathlib.Path(__file__).parent / "wire.py").read_text()
TRIPWIRE_SRC = (pathlib.Path(__file__).parent / "tripwire.py").read_text()
# the caller is a real module (linted, importable); its text is what the kernel runs
CALLER_SRC = (pathlib.Path(__file__).parent / "kernel_caller.py").read_text()

_PRELUDE = r'''
__ag_wire = {}
exec(compile(%(src)r, "<autograder wire>", "exec"), __ag_wire)
__ag_trip = {"__name__": "autograder_tripwire"}
exec(compile(%(trip)r, "<autograder tripwire>", "exec"), __ag_trip)
'''


def kernel_source():
    """The kernel-side code sent with the first check: the wire format and the tripwire (as
    dicts ``__ag_wire``, ``__ag_trip``), then :mod:`autograder.kernel_caller` verbatim.

    :func:`run_locally` executes this same text in-process, so the contract tests exercise
    the caller that students' functions meet in the kernel.
    """
    return _PRELUDE % {"src": WIRE_SRC, "trip": TRIPWIRE_SRC} + CALLER_SRC


def new_mark() -> str:
    """A fresh marker for one submission's result lines (the student cannot guess it)."""
    return "@@AG-%s@@" % secrets.token_hex(8)


def harness_cells(calls, mark):
    """Code cells for a list of (grade_id, function, cases_wire_text[, forbid])."""
    cells = []
    first = True
    for call in calls:
        gid, function, text = call[:3]
        forbid = tuple(call[3]) if len(call) > 3 else ()
        src = ""
        if first:
            src = kernel_source()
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


def proxied_cell(gid, function, text, mark, forbid, proxies, cap):
    """The harness cell that checks ``function`` again with ``proxies`` bound to the reference."""
    src = "\n__ag_call(%r, %r, %r, %r, %r, %d)\n" % (function, text, mark, tuple(forbid), tuple(proxies), int(cap))
    return nbformat.v4.new_code_cell(src)


def _extra(text, mark):
    try:
        start = text.find(mark)
        end = text.find(mark, start + len(mark))
        out = wire.loads(text[start + len(mark):end])
        return out if isinstance(out, dict) else {}
    except Exception:  # noqa: BLE001 - parse() has already judged a malformed result
        return {}


def parse_guard(text, mark):
    """(fired, unarmed) lists reported by the run-time guard of one check (empty if none)."""
    out = _extra(text, mark)
    return list(out.get("forbidden", [])), list(out.get("unarmed", []))


def parse_guard_seconds(text, mark):
    """CPU seconds the kernel spent arming and disarming the guard of one check."""
    v = _extra(text, mark).get("guard_seconds", 0.0)
    return float(v) if isinstance(v, (int, float)) else 0.0


def parse_proxied(text, mark):
    """{dependency: number of calls answered by the reference} of a proxied check."""
    p = _extra(text, mark).get("proxied", {})
    return {str(k): int(v) for k, v in p.items()} if isinstance(p, dict) else {}


def parse_request(prompt, mark):
    """A proxy's request from the kernel's stdin channel: (dependency, args, kwargs) or None."""
    head = mark + "PROXY"
    if not isinstance(prompt, str) or not prompt.startswith(head):
        return None
    try:
        dep, args, kwargs = wire.loads(prompt[len(head):])
    except (wire.WireError, ValueError, TypeError):
        return None
    if not isinstance(dep, str) or not isinstance(args, list) or not isinstance(kwargs, dict):
        return None
    return dep, tuple(args), kwargs


def _local_name(name):
    # in the kernel the notebook is ``__main__``; in-process the reference is its own module
    return "__main__." + name.split(".", 1)[1] if name.startswith("reference_") and "." in name else name


def run_locally(fn, cases, name=None, forbid=()):
    """Call ``fn`` on each case in this process through the very kernel-side caller that the
    grader sends into the student's kernel (:func:`kernel_source`).

    Returns ``(status, results, fired)``: the caller's status (``ok``, ``missing``,
    ``not-callable``), its per-case results and the forbidden calls its run-time guard saw.
    For tests and tools only (``tests/test_checks.py``): student code is never run this
    way by the grader.
    """
    name = name or getattr(fn, "__name__", "f")
    mark = new_mark()
    namespace = {"__name__": "__main__", name: fn}
    exec(compile(kernel_source(), "<autograder harness>", "exec"), namespace)
    cases = list(cases)
    out = io.StringIO()
    # the caller switches tracing off, as it must in the kernel; the test process keeps its own
    trace, profile = sys.gettrace(), sys.getprofile()
    try:
        with contextlib.redirect_stdout(out):
            namespace["__ag_call"](name, wire.dumps(cases), mark, tuple(forbid))
    finally:
        sys.settrace(trace)
        sys.setprofile(profile)
    text = out.getvalue()
    status, results = parse(text, mark, len(cases))
    if status == "ok":
        for r in results:
            if "raised" in r:
                r["raised"] = [_local_name(n) for n in r["raised"]]
    fired, _unarmed = parse_guard(text, mark)
    return status, results, fired
