"""The trusted side of a check, in the grader's process: seeds, expected values, judging, and the
reference's answers to the kernel's dependency proxies.

Nothing here runs in the student's kernel, and nothing from here crosses into it but plain data:
the cases as wire text (:func:`expected_results`) and the reference's values of proxied calls
(:class:`DependencyProxies`).  The seed, the reference and the expected values stay here.
"""
from __future__ import annotations

import dataclasses
import hashlib

import numpy as np

from . import harness, wire
from .checks import Check, short

CREDIT = {"full": 1.0, "partial": 0.5, "none": 0.0}


def derive_seed(run_seed: str, *parts: str) -> int:
    """The seed of one check: the run's secret seed with the student, chapter and grade id."""
    h = hashlib.sha256(("\x1f".join((run_seed,) + tuple(parts))).encode()).digest()
    return int.from_bytes(h[:16], "little")


def exception_name(t: type) -> str:
    """The dotted name of an exception class, with the notebook's own module as ``<notebook>``."""
    mod = t.__module__
    if mod == "__main__" or mod.startswith("reference_"):
        mod = "<notebook>"
    return mod + "." + t.__qualname__


def expected_results(check: Check, ref, seed: int):
    """(cases wire text, cases, expected outcomes) of one check for ``seed``.

    The cases go through the wire format and back, so the reference sees exactly the data the
    student's function will see in the kernel.
    """
    rng = np.random.default_rng(seed)
    cases = check.draw(rng)
    text = wire.dumps(cases)
    fn = getattr(ref, check.function, None)
    if fn is None:
        raise RuntimeError("the reference solution has no function %r" % check.function)
    expected = []
    for args in wire.loads(text):
        try:
            value = fn(*args)
        except Exception as exc:  # noqa: BLE001
            expected.append(("raise", exception_name(type(exc)), str(exc)))
            continue
        expected.append(("value", wire.loads(wire.dumps(value)), None))
    return text, wire.loads(text), expected


@dataclasses.dataclass(frozen=True)
class PlannedCheck:
    """One exercise's check for this submission: its cases (sent) and expected outcomes (kept)."""
    grade_id: str
    check: Check
    text: str                # the cases as wire text: what crosses into the kernel
    cases: list
    expected: list

    @classmethod
    def plan(cls, check: Check, ref, seed: int) -> PlannedCheck:
        text, cases, expected = expected_results(check, ref, seed)
        return cls(check.grade_id, check, text, cases, expected)

    @property
    def call(self) -> tuple:
        """The harness call: (grade_id, function, cases wire text, forbidden names)."""
        return self.grade_id, self.check.function, self.text, tuple(self.check.forbid)


def _describe_args(args):
    return ", ".join(short(a, 80) for a in args)


def _short_name(dotted: str) -> str:
    return dotted.split(".")[-1]


def _expected_raise(where, value, got):
    raised = [("<notebook>." + n[len("__main__."):]) if n.startswith("__main__.") else n
              for n in got.get("raised", [])]
    if "raised" in got and value in raised:
        return None
    if "raised" in got:
        return "%s: expected %s to be raised, got %s: %s" % (
            where, _short_name(value), _short_name(raised[0]) if raised else "?", got.get("msg", ""))
    return "%s: expected %s to be raised (degenerate input), but the function returned" % (
        where, _short_name(value))


def judge(check, cases, expected, status, results):
    """Compare the kernel's results with the expected ones: (ok, message)."""
    if status == "missing":
        return False, "function %s is not defined in the notebook" % check.function
    if status == "not-callable":
        return False, "%s is a %s, not a function" % (check.function, results)
    for i, (args, exp, got) in enumerate(zip(cases, expected, results)):
        where = "case %d of %d (%s)" % (i + 1, len(cases), _describe_args(args))
        kind, value, _msg = exp
        if kind == "raise":
            problem = _expected_raise(where, value, got)
            if problem is None:
                continue
            return False, problem
        if "raised" in got:
            names = got["raised"]
            return False, "%s: raised %s: %s" % (where, _short_name(names[0]) if names else "?", got.get("msg", ""))
        if "unencodable" in got:
            return False, "%s: returned a value that is not plain data (%s)" % (where, got["unencodable"])
        ok, msg = check.compare(value, got["value"], args)
        if not ok:
            return False, "%s: %s" % (where, msg)
    return True, "passed on %d inputs drawn for this grading run" % len(cases)


def judge_output(planned: PlannedCheck, text, mark):
    """(ok, message) of the kernel's output ``text`` for one check (None: no output came back)."""
    try:
        status, results = harness.parse(text, mark, len(planned.cases))
    except harness.HarnessError as exc:
        return False, str(exc)
    return judge(planned.check, planned.cases, planned.expected, status, results)


def name_undefined(planned: PlannedCheck, text, mark) -> bool:
    """Whether the kernel's output ``text`` for one check says a name was not defined: the checked
    function is missing, or calling it raised NameError (UnboundLocalError included). A syntax
    error elsewhere in the notebook leaves exactly these traces."""
    try:
        status, results = harness.parse(text, mark, len(planned.cases))
    except harness.HarnessError:
        return False
    if status == "missing":
        return True
    return status == "ok" and any("builtins.NameError" in got.get("raised", ()) for got in results)


def credit_of(value) -> float:
    """Credit of an exercise that passes only with the reference of the functions it calls."""
    if isinstance(value, str) and value in CREDIT:
        return CREDIT[value]
    return min(1.0, max(0.0, float(value)))


def check_against(check, ref, fn, seed=0):
    """Judge ``fn`` against the reference on the check's cases for ``seed``: (ok, message).

    As in the grader: the function is called by the kernel-side caller under the check's
    run-time guard (:func:`autograder.harness.run_locally`), and a forbidden call fails the check.
    """
    _text, cases, expected = expected_results(check, ref, seed)
    status, results, fired = harness.run_locally(fn, cases, check.function, check.forbid)
    ok, msg = judge(check, cases, expected, status, results)
    if fired:
        return False, "uses a forbidden call: %s" % "; ".join(fired)
    return ok, msg


# ---------------------------------------------------------------- dependency proxies
def _reply_raise(kind, msg):
    return wire.dumps({"raise": kind, "msg": msg})


def reference_reply(ref, dep, args, kwargs) -> str:
    """The wire reply to a proxied call ``dep(*args, **kwargs)``: the reference's value or its error."""
    fn = getattr(ref, dep, None)
    if fn is None:
        return _reply_raise("RuntimeError", "the reference has no %s" % dep)
    try:
        value = fn(*args, **kwargs)
    except Exception as exc:  # noqa: BLE001 - the reference's own error, passed on as data
        return _reply_raise(exception_name(type(exc)), str(exc)[:300])
    try:
        return wire.dumps({"value": value})
    except wire.WireError as exc:
        return _reply_raise("RuntimeError", "the reference returned %s" % exc)


class DependencyProxies:
    """The followup and stdin handlers that judge each exercise on its own.

    When a check fails and an earlier exercise's check (already recorded) failed too, the
    check runs again with those earlier functions bound to proxies: each call is answered
    by the reference, computed here in the grader from the call's plain-data arguments.
    Only functions whose checks ran before are offered, so nothing a proxy reveals can
    change a recorded score; the calls answered per check are capped.
    """

    def __init__(self, plan: dict[str, PlannedCheck], ref, mark: str, cap: int):
        # cap: reference calls answered per proxied check (records.Task.proxy_cap)
        self.plan, self.ref, self.mark, self.cap = plan, ref, mark, cap
        self.order = list(plan)
        self.passed: dict[str, bool] = {}     # grade id -> its own check passed (without a forbidden call)
        self.allowed: dict[str, set] = {}     # "<gid>@ref" -> dependencies offered to it
        self.served: dict[str, int] = {}      # "<gid>@ref" -> reference calls answered

    def reset(self):
        """Forget the calls answered (the notebook runs again in a fresh kernel)."""
        self.served.clear()

    def _failed_dependencies(self, key):
        function = self.plan[key].check.function
        deps = []
        for g in self.order[:self.order.index(key)]:
            fn = self.plan[g].check.function
            if self.passed.get(g) is False and fn != function and fn not in deps:
                deps.append(fn)
        return deps

    def followup(self, key, text):
        """After check ``key`` ran: the proxied re-run of it, as (key, cell), or None."""
        if key.endswith("@ref") or key not in self.plan:
            return None
        planned = self.plan[key]
        try:
            status, results = harness.parse(text, self.mark, len(planned.cases))
            ok, _msg = judge(planned.check, planned.cases, planned.expected, status, results)
        except harness.HarnessError:
            status, ok = "error", False
        fired, _u = harness.parse_guard(text, self.mark)
        self.passed[key] = ok and not fired
        if self.passed[key] or status != "ok":
            return None
        deps = self._failed_dependencies(key)
        if not deps:
            return None
        self.allowed[key + "@ref"] = set(deps)
        self.served[key + "@ref"] = 0
        return key + "@ref", harness.proxied_cell(key, planned.check.function, planned.text, self.mark,
                                                  planned.check.forbid, deps, self.cap)

    def answer(self, key, prompt):
        """The reply to one proxy's request on the kernel's stdin during cell ``key``."""
        req = harness.parse_request(prompt, self.mark)
        if req is None or key not in self.allowed or req[0] not in self.allowed[key]:
            return _reply_raise("RuntimeError", "no reference is offered for this call")
        self.served[key] += 1
        if self.served[key] > self.cap:
            return _reply_raise("RuntimeError", "too many calls to the reference")
        dep, args, kwargs = req
        return reference_reply(self.ref, dep, args, kwargs)
