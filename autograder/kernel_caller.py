"""The kernel-side caller: this file's source is what the grader sends into the student's kernel.

Untrusted side.  :func:`autograder.harness.kernel_source` sends this text verbatim after a
prelude that binds ``__ag_wire`` (the wire format, :mod:`autograder.wire`) and ``__ag_trip``
(the run-time guard, :mod:`autograder.tripwire`) as dicts in the notebook's namespace; the
functions below look them up there.  :func:`autograder.harness.run_locally` executes the very
same text in-process, so the contract tests exercise the caller that students' functions meet.

Standard library only, no ``from __future__`` import (the text runs after the prelude in one
cell), and nothing the grader trusts: what comes back is one marked line of plain data that
the grader parses strictly.
"""


def __ag_proxy(dep, mark, budget, counts):
    # stands in for an earlier exercise function: the grader computes the reference value
    # in its own process; only plain data crosses the kernel's stdin channel
    w = globals()["__ag_wire"]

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
    import contextlib
    import io
    import sys
    sys.settrace(None)
    sys.setprofile(None)
    import time as _time
    w = globals()["__ag_wire"]
    f = globals().get(name)
    counts, bound = {}, {}
    if proxies and callable(f) and isinstance(getattr(f, "__globals__", None), dict):
        budget = [cap]
        for dep in proxies:
            if dep != name:
                bound[dep] = f.__globals__.get(dep, w)
                f.__globals__[dep] = __ag_proxy(dep, mark, budget, counts)
    if f is None:
        out = {"status": "missing"}
    elif not callable(f):
        out = {"status": "not-callable", "type": type(f).__name__}
    else:
        results = []
        cases = w["loads"](text)
        guard = globals()["__ag_trip"]["Guard"](forbid, name) if forbid else None
        fired, unarmed = [], []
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
                    # SystemExit and the like are the function's outcome too, judged like any raise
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
                if old is w:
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
