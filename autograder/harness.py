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
def __ag_proxy(dep, mark, budget, counts):
    # stands in for an earlier exercise function: the grader computes the reference value
    # in its own process; only plain data crosses the kernel's stdin channel
    import builtins
    w = __ag_wire
    def proxy(*args, **kwargs):
        if budget[0] <= 0:
            raise RuntimeError("too many calls to the reference %s in one check" % dep)
        budget[0] -= 1
        counts[dep] = counts.get(dep, 0) + 1
        reply = input(mark + "PROXY" + w["dumps"]([dep, list(args), dict(kwargs)]))
        out = w["loads"](reply)
        if "value" in out:
            return out["value"]
        exc = {"ValueError": ValueError, "TypeError": TypeError, "ZeroDivisionError": ZeroDivisionError,
               "IndexError": IndexError, "KeyError": KeyError, "ArithmeticError": ArithmeticError}
        kind = str(out.get("raise", "RuntimeError"))
        if kind.endswith("LinAlgError"):
            import numpy.linalg
            raise numpy.linalg.LinAlgError(out.get("msg", ""))
        raise exc.get(kind.rsplit(".", 1)[-1], RuntimeError)(out.get("msg", ""))
    proxy.__name__ = proxy.__qualname__ = dep
    return proxy


def __ag_call(name, text, mark, forbid=(), proxies=(), cap=0):
    import sys, io, contextlib
    sys.settrace(None)
    sys.setprofile(None)
    w = __ag_wire
    f = globals().get(name)
    counts, bound = {}, {}
    if proxies and callable(f) and isinstance(getattr(f, "__globals__", None), dict):
        budget = [cap]
        for dep in proxies:
            if dep != name:
                bound[dep] = f.__globals__.get(dep, __ag_wire)
                f.__globals__[dep] = __ag_proxy(dep, mark, budget, counts)
    if f is None:
        out = {"status": "missing"}
    elif not callable(f):
        out = {"status": "not-callable", "type": type(f).__name__}
    else:
        results = []
        cases = w["loads"](text)
        guard = __ag_trip["Guard"](forbid, name) if forbid else None
        fired, unarmed = [], []
        import time as _time
        spent = 0.0
        try:
            if guard is not None:
                t0 = _time.process_time()
                guard.__enter__()
                guard.held(f)
                spent += _time.process_time() - t0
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
                t0 = _time.process_time()
                guard.__exit__(None, None, None)
                spent += _time.process_time() - t0
                fired, unarmed = list(guard.fired), list(guard.unarmed)
            for dep, old in bound.items():
                if old is __ag_wire:
                    f.__globals__.pop(dep, None)
                else:
                    f.__globals__[dep] = old
        out = {"status": "ok", "results": results}
        if proxies:
            out["proxied"] = {str(k): int(v) for k, v in counts.items()}
        if guard is not None:
            out["forbidden"] = [str(x)[:300] for x in fired[:20]]
            out["unarmed"] = [str(x)[:200] for x in unarmed[:20]]
            out["guard_seconds"] = float(spent)
    line = mark + w["_json"].dumps(w["encode"](out), separators=(",", ":"), allow_nan=False) + mark
    sys.stdout.write(line + "\n")
    sys.stdout.flush()
'''


def kernel_source():
    """The kernel-side code (wire format, tripwire, ``__ag_call``) sent with the first check.

    :func:`autograder.job.run_locally` executes this same text in-process, so the contract
    tests exercise the caller that students' functions meet in the kernel.
    """
    return _PRELUDE % {"src": WIRE_SRC, "trip": TRIPWIRE_SRC} + _CALL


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
