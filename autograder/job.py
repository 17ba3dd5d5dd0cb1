"""Grade one (student, chapter) submission: runs in a worker process.

Everything returned is plain data (a dict), so the main process can write the
gradebook, the state file and the reports; workers write only their own
autograded notebook and a scratch directory they delete.
"""
from __future__ import annotations

import copy
import hashlib
import os
import pathlib
import secrets
import shutil
import tempfile
import time
import traceback

import nbformat
import numpy as np

from . import harness, notebook, reference, sandbox, wire
from .records import CellStatus, CheckErrorKind, Event, EventKind, Status, add_event

WEAK_TEST = "the notebook's own test passed but the trusted check failed"
MAX_EXTRA_FILES = 50
MAX_KERNEL_RESTARTS = 2
MAX_EXTRA_BYTES = 50 * 1024 * 1024

_SLOT = {"uid": sandbox.BASE_UID}


def set_slot(slot: int):
    _SLOT["uid"] = sandbox.BASE_UID + int(slot)


def derive_seed(run_seed: str, *parts: str) -> int:
    h = hashlib.sha256(("\x1f".join((run_seed,) + tuple(parts))).encode()).digest()
    return int.from_bytes(h[:16], "little")


def _exc_name(t):
    mod = t.__module__
    if mod == "__main__" or mod.startswith("reference_"):
        mod = "<notebook>"
    return mod + "." + t.__qualname__


def expected_results(check, ref, seed):
    """(cases wire text, list of expected outcomes) for one check and seed."""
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
            expected.append(("raise", _exc_name(type(exc)), str(exc)))
            continue
        expected.append(("value", wire.loads(wire.dumps(value)), None))
    return text, wire.loads(text), expected


def _describe_args(args):
    from .checks import short
    return ", ".join(short(a, 80) for a in args)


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
            raised = [("<notebook>." + n[len("__main__."):]) if n.startswith("__main__.") else n
                      for n in got.get("raised", [])]
            if "raised" in got and value in raised:
                continue
            if "raised" in got:
                return False, "%s: expected %s to be raised, got %s: %s" % (
                    where, value.split(".")[-1], raised[0].split(".")[-1] if raised else "?", got.get("msg", ""))
            return False, "%s: expected %s to be raised (degenerate input), but the function returned" % (
                where, value.split(".")[-1])
        if "raised" in got:
            names = got["raised"]
            return False, "%s: raised %s: %s" % (where, names[0].split(".")[-1] if names else "?", got.get("msg", ""))
        if "unencodable" in got:
            return False, "%s: returned a value that is not plain data (%s)" % (where, got["unencodable"])
        ok, msg = check.compare(value, got["value"], args)
        if not ok:
            return False, "%s: %s" % (where, msg)
    return True, "passed on %d inputs drawn for this grading run" % len(cases)


def _files_for(sub_dir: pathlib.Path, nb_name: str, home: str, chapter: str):
    """Copy-in list of the submission folder's regular files (no symlinks), capped."""
    files, notes, total = [], [], 0
    for p in sorted(sub_dir.iterdir()):
        if p.name == nb_name or p.name.startswith("."):
            continue
        if p.is_symlink() or not p.is_file():
            if p.is_symlink():
                notes.append("ignored symlink %s in the submission folder" % p.name)
            continue
        size = p.stat().st_size
        if len(files) >= MAX_EXTRA_FILES or total + size > MAX_EXTRA_BYTES:
            notes.append("ignored %s (too many or too large files in the submission folder)" % p.name)
            continue
        total += size
        files.append((str(p), "%s/%s/%s" % (home, chapter, p.name)))
    return files, notes


def grade_one(spec: dict) -> dict:
    """Grade one submission; never raises (a failure is a result with a status)."""
    t0 = time.monotonic()
    res = {"student": spec["student"], "chapter": spec["chapter"], "status": Status.GRADED,
           "reason": "", "cells": {}, "anomalies": [], "events": [], "run_events": [], "notes": [],
           "score": 0.0, "max_score": 0.0, "tampering": [], "weak_tests": [], "sha256": spec.get("sha256", "")}
    try:
        _grade(spec, res)
    except notebook.Ungradeable as exc:
        res["status"] = Status.UNGRADEABLE
        res["reason"] = str(exc)
    except Exception as exc:  # noqa: BLE001  - a grader fault must not stop the class
        res["status"] = Status.ERROR
        res["reason"] = "grader error: %s: %s" % (type(exc).__name__, exc)
        res["traceback"] = traceback.format_exc()[-3000:]
    res["seconds"] = round(time.monotonic() - t0, 3)
    if res["status"] != Status.GRADED:
        res["score"] = 0.0
    return res


def _grade(spec, res):
    chapter, student = spec["chapter"], spec["student"]
    sdir = pathlib.Path(spec["solutions_dir"])
    limits = sandbox.Limits(**spec["limits"])
    src_nb = nbformat.read(str(sdir / chapter / ("%s.ipynb" % chapter)), as_version=4)
    grade_cells = [c for c in src_nb.cells if notebook.nb_meta(c).get("grade")
                   and not notebook.nb_meta(c).get("solution")]
    res["max_score"] = float(sum(float(notebook.nb_meta(c).get("points", 0) or 0) for c in grade_cells))
    # written answers (graded and solution cells) are graded by hand in the formgrader
    res["manual_max"] = float(sum(float(notebook.nb_meta(c).get("points", 0) or 0) for c in src_nb.cells
                                  if notebook.nb_meta(c).get("grade") and notebook.nb_meta(c).get("solution")))
    for c in grade_cells:
        m = notebook.nb_meta(c)
        res["cells"][m["grade_id"]] = {"points": 0.0, "max_points": float(m.get("points", 0) or 0),
                                       "trusted": False, "own_test": None, "message": "", "function": None}
    checks = {c.grade_id: c for c in reference.load_checks(chapter, sdir)}
    ref = reference.load(chapter, sdir)

    sub_path = pathlib.Path(spec["notebook"])
    sub_nb, notes = notebook.read_submission(sub_path)
    res["notes"] += notes
    release = pathlib.Path(spec.get("release_dir") or "") / chapter / ("%s.ipynb" % chapter)
    rel_nb = nbformat.read(str(release), as_version=4) if release.is_file() else None
    nb, anomalies = notebook.restore(sub_nb, src_nb, rel_nb)
    res["anomalies"] = [a.text for a in anomalies]
    res["anomaly_records"] = [a.as_dict() for a in anomalies]
    authors = [src_nb] + ([rel_nb] if rel_nb is not None else [])
    author_src = notebook.author_sources(*authors)

    calls, per_check = [], {}
    for gid, cell in res["cells"].items():
        check = checks.get(gid)
        if check is None:
            cell["message"] = "no trusted check is declared for %s: not autograded (tell the instructor)" % gid
            add_event(res, Event(EventKind.NO_CHECK, "no trusted check for %s" % gid))
            continue
        cell["function"] = check.function
        seed = derive_seed(spec["seed"], student, chapter, gid)
        text, cases, expected = expected_results(check, ref, seed)
        per_check[gid] = (check, cases, expected)
        calls.append((gid, check.function, text, tuple(check.forbid)))
    # the static scan is the early signal (the same scan as the student's visible test);
    # the run-time guard in the sandbox decides (see autograder.tripwire)
    for gid, (check, _c, _e) in per_check.items():
        hits = notebook.forbidden_hits(nb, author_src, check.forbid, function=check.function)
        if hits:
            res["cells"][gid]["forbidden_static"] = ["%s (%s)" % (f, ", ".join(w)) for f, w in hits.items()]

    mark = "@@AG-%s@@" % secrets.token_hex(8)
    followup, answer, proxy_runs = _dependency_proxies(spec, per_check, calls, ref, mark)
    work = pathlib.Path(tempfile.mkdtemp(prefix="ag-%s-" % chapter, dir=spec.get("scratch")))
    try:
        os.chmod(work, 0o711)
        home = "/home/student"
        files, fnotes = _files_for(sub_path.parent, sub_path.name, home, chapter)
        res["notes"] += fnotes
        if not spec.get("sandboxed", True):
            for src, _dest in files:   # unsandboxed: the kernel's cwd is the scratch folder
                shutil.copy(src, work / os.path.basename(src))
        binds = [tuple(b) for b in spec["binds"]]
        skip = set()
        for attempt in range(MAX_KERNEL_RESTARTS + 1):
            run_nb = copy.deepcopy(nb)
            proxy_runs.clear()
            run = _run(run_nb, harness.harness_cells(calls, mark), work, limits, binds, files, spec, skip=skip,
                       followup=followup, stdin=answer)
            died = run.kernel_died_at
            if died is None or attempt == MAX_KERNEL_RESTARTS:
                break
            # the kernel died in the notebook: report it, then run the notebook again in a
            # fresh kernel without the fatal cell, so the functions can still be checked
            skip.add(died)
            for event in run.events:
                add_event(res, event)
            add_event(res, Event(EventKind.NOTEBOOK_RERUN,
                                 "re-ran the notebook in a fresh kernel without cell %d" % died, died))
            res.setdefault("kernel_died", died)
        for i in sorted(skip):
            run_nb.cells[i].outputs = [nbformat.v4.new_output(
                "error", ename="KernelDied", evalue="the kernel died in this cell (it was skipped when grading)",
                traceback=["the kernel died in this cell (it was skipped when grading)"])]
        for event in run.events:
            add_event(res, event)
        # a check that killed the kernel must not cost the checks after it
        later = [gid for gid, e in run.harness_error.items() if e.kind == CheckErrorKind.KERNEL_DEAD_BEFORE]
        if later and any(e.kind == CheckErrorKind.KERNEL_DIED for e in run.harness_error.values()):
            add_event(res, Event(EventKind.CHECKS_RERUN, "the kernel died during a trusted check; %s ran in a fresh "
                                 "kernel" % ", ".join(later)))
            again = [c for c in calls if c[0] in later]
            run3 = _run(copy.deepcopy(nb), harness.harness_cells(again, mark), work, limits, binds, files, spec,
                        skip=skip, followup=followup, stdin=answer)
            for gid in later:
                for key in (gid, gid + "@ref"):
                    if key in run3.harness:
                        run.harness[key] = run3.harness.get(key)
                    run.harness_error.pop(key, None)
                    if key in run3.harness_error:
                        run.harness_error[key] = run3.harness_error[key]
    finally:
        shutil.rmtree(work, ignore_errors=True)

    # decide every graded cell
    gid_cells = {notebook.nb_meta(c).get("grade_id"): c for c in run_nb.cells if notebook.nb_meta(c).get("grade_id")}
    for gid, cell in res["cells"].items():
        nbcell = gid_cells.get(gid)
        if nbcell is not None and nbcell.cell_type == "code":
            idx = run_nb.cells.index(nbcell)
            st = run.cell_status.get(idx, CellStatus.NOT_RUN)
            cell["own_test"] = st == CellStatus.OK
        if gid not in per_check:
            continue
        check, cases, expected = per_check[gid]
        fired, unarmed = harness.parse_guard(run.harness.get(gid) or "", mark)
        if check.forbid:
            cell["guard_seconds"] = round(harness.parse_guard_seconds(run.harness.get(gid) or "", mark), 4)
        if (gid + "@ref") in run.check_seconds:
            cell["proxy_seconds"] = round(run.check_seconds[gid + "@ref"], 3)
        static = cell.get("forbidden_static", [])
        # a forbidden name the guard could not arm (not importable in the kernel) falls back
        # on the static scan
        fallback = [h for h in static if h.split(" (")[0] in unarmed]
        if fired or fallback:
            cell["forbidden"] = fired + fallback
        error = run.harness_error.get(gid) or run.harness_error.get(gid + "@ref")
        if error is not None:
            cell["check_error"] = str(error.kind)
        if gid in run.harness_error:
            ok, msg = False, run.harness_error[gid].message
        else:
            try:
                status, results = harness.parse(run.harness.get(gid), mark, len(cases))
                ok, msg = judge(check, cases, expected, status, results)
            except harness.HarnessError as exc:
                ok, msg = False, str(exc)
        if cell.get("forbidden"):
            ok, msg = False, "uses a forbidden call: %s. This exercise asks you to implement it yourself." % (
                "; ".join(cell["forbidden"]))
        elif static and ok:
            msg += " (the static scan sees %s, but the function did not call it when checked)" % "; ".join(static)
        credit = 1.0 if ok else 0.0
        if not ok and (gid + "@ref") in run.harness:
            ok2, msg2, used, fired2 = _judge_with_reference(check, cases, expected, run, gid, mark)
            if used and not fired2:
                cell["on_its_own"] = False
                cell["with_reference"] = used
                names = ", ".join("`%s`" % u for u in used)
                if ok2:
                    credit = _policy(spec)
                    cell["passes_with_reference"] = True
                    if cell.get("forbidden"):   # the forbidden call was in the dependency
                        cell["forbidden_in_dependency"] = cell.pop("forbidden")
                    msg = ("fails on its own but passes with the reference %s (%s): the mistake is in %s. "
                           "On its own: %s") % (
                        names, {1.0: "full credit", 0.0: "no credit"}.get(credit, "%g%% credit" % (100 * credit)),
                        "that function" if len(used) == 1 else "those functions", msg)
                else:
                    msg = "fails on its own, and with the reference %s too: %s" % (names, msg2)
            elif fired2:
                cell["forbidden"] = fired2
                msg = "uses a forbidden call: %s. This exercise asks you to implement it yourself." % "; ".join(fired2)
        ok = ok or bool(cell.get("passes_with_reference"))
        cell["trusted"] = bool(ok)
        cell["message"] = msg
        cell["points"] = cell["max_points"] * credit
        if cell["own_test"] and not ok and not cell.get("forbidden"):
            res["weak_tests"].append("%s: %s (%s)" % (gid, WEAK_TEST, msg[:200]))
        # annotate the autograded notebook
        if nbcell is not None and nbcell.cell_type == "code":
            nbcell.outputs.append(nbformat.v4.new_output(
                "stream", name="stdout" if ok else "stderr",
                text="\n[trusted check %s] %s: %s\n" % (
                    gid, "PASSED WITH THE REFERENCE" if cell.get("passes_with_reference")
                    else "PASSED" if ok else "FAILED", msg)))
    # whether the anomalies are tampering is decided by autograder.verdict.classify
    res["score"] = float(sum(c["points"] for c in res["cells"].values()))
    if spec.get("autograded_dir"):
        out = pathlib.Path(spec["autograded_dir"]) / student / chapter
        out.mkdir(parents=True, exist_ok=True)
        run_nb.metadata.setdefault("autograder", {})
        nbformat.write(run_nb, str(out / ("%s.ipynb" % chapter)))
        res["autograded"] = str(out / ("%s.ipynb" % chapter))


def _run(nb, hcells, work, limits, binds, files, spec, skip=(), followup=None, stdin=None):
    from .execute import Run, _execute, worker_runner
    run = Run()
    # the worker's runner keeps one event loop and has this run's kernel started already
    runner = worker_runner()
    runner.run(_execute(nb, hcells, work, limits, _SLOT["uid"], binds, files,
                        spec.get("sandboxed", True), run, skip=skip,
                        cwd="/home/student/%s" % spec["chapter"], env=spec.get("kernel_env"),
                        followup=followup, stdin=stdin, runner=runner))
    return run


PROXY_CAP = 500          # reference calls answered per proxied check
CREDIT = {"full": 1.0, "partial": 0.5, "none": 0.0}


def _policy(spec):
    """Credit of an exercise that passes only with the reference of the functions it calls."""
    v = spec.get("dependency_credit", "full")
    if isinstance(v, str) and v in CREDIT:
        return CREDIT[v]
    return min(1.0, max(0.0, float(v)))


def _dependency_proxies(spec, per_check, calls, ref, mark):
    """The followup and stdin handlers that judge each exercise on its own.

    When a check fails and an earlier exercise's check (already recorded) failed too, the
    check runs again with those earlier functions bound to proxies: each call is answered
    by the reference, computed here in the grader from the call's plain-data arguments.
    Only functions whose checks ran before are offered, so nothing a proxy reveals can
    change a recorded score; the calls answered per check are capped.
    """
    order = [c[0] for c in calls]
    texts = {c[0]: c[2] for c in calls}
    verdict, allowed, served = {}, {}, {}
    if not spec.get("proxies", True):
        return None, None, served

    def followup(key, text):
        if key.endswith("@ref") or key not in per_check:
            return None
        check, cases, expected = per_check[key]
        try:
            status, results = harness.parse(text, mark, len(cases))
            ok, _msg = judge(check, cases, expected, status, results)
        except harness.HarnessError:
            status, ok = "error", False
        fired, _u = harness.parse_guard(text, mark)
        verdict[key] = ok and not fired
        if verdict[key] or status != "ok":
            return None
        deps = []
        for g in order[:order.index(key)]:
            fn = per_check[g][0].function
            if verdict.get(g) is False and fn != check.function and fn not in deps:
                deps.append(fn)
        if not deps:
            return None
        allowed[key + "@ref"] = set(deps)
        served[key + "@ref"] = 0
        return key + "@ref", harness.proxied_cell(key, check.function, texts[key], mark, check.forbid, deps,
                                                  spec.get("proxy_cap", PROXY_CAP))

    def answer(key, prompt):
        req = harness.parse_request(prompt, mark)
        if req is None or key not in allowed or req[0] not in allowed[key]:
            return wire.dumps({"raise": "RuntimeError", "msg": "no reference is offered for this call"})
        served[key] += 1
        if served[key] > spec.get("proxy_cap", PROXY_CAP):
            return wire.dumps({"raise": "RuntimeError", "msg": "too many calls to the reference"})
        dep, args, kwargs = req
        fn = getattr(ref, dep, None)
        if fn is None:
            return wire.dumps({"raise": "RuntimeError", "msg": "the reference has no %s" % dep})
        try:
            value = fn(*args, **kwargs)
        except Exception as exc:  # noqa: BLE001 - the reference's own error, passed on as data
            return wire.dumps({"raise": _exc_name(type(exc)), "msg": str(exc)[:300]})
        try:
            return wire.dumps({"value": value})
        except wire.WireError as exc:
            return wire.dumps({"raise": "RuntimeError", "msg": "the reference returned %s" % exc})

    return followup, answer, served


def _judge_with_reference(check, cases, expected, run, gid, mark):
    """(ok, message, dependencies actually answered by the reference, forbidden calls fired)."""
    text = run.harness.get(gid + "@ref")
    if gid + "@ref" in run.harness_error or not text:
        error = run.harness_error.get(gid + "@ref")
        return False, error.message if error is not None else "no result", [], []
    used = sorted(d for d, n in harness.parse_proxied(text, mark).items() if n > 0)
    fired, _u = harness.parse_guard(text, mark)
    try:
        status, results = harness.parse(text, mark, len(cases))
        ok, msg = judge(check, cases, expected, status, results)
    except harness.HarnessError as exc:
        ok, msg = False, str(exc)
    return ok, msg, used, fired


def _local_name(name):
    # in the kernel the notebook is ``__main__``; in-process the reference is its own module
    return "__main__." + name.split(".", 1)[1] if name.startswith("reference_") and "." in name else name


def run_locally(fn, cases, name=None, forbid=()):
    """Call ``fn`` on each case in this process through the very kernel-side caller that the
    grader sends into the student's kernel (:func:`autograder.harness.kernel_source`).

    Returns ``(status, results, fired)``: the caller's status (``ok``, ``missing``,
    ``not-callable``), its per-case results and the forbidden calls its run-time guard saw.
    For tests and tools only (``tests/test_checks.py``): student code is never run this
    way by the grader.
    """
    import contextlib
    import io
    import sys

    name = name or getattr(fn, "__name__", "f")
    mark = "@@AG-%s@@" % secrets.token_hex(8)
    namespace = {"__name__": "__main__", name: fn}
    exec(compile(harness.kernel_source(), "<autograder harness>", "exec"), namespace)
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
    status, results = harness.parse(text, mark, len(cases))
    if status == "ok":
        for r in results:
            if "raised" in r:
                r["raised"] = [_local_name(n) for n in r["raised"]]
    fired, _unarmed = harness.parse_guard(text, mark)
    return status, results, fired


def check_against(check, ref, fn, seed=0):
    """Judge ``fn`` against the reference on the check's cases for ``seed``: (ok, message).

    As in the grader: the function is called by the kernel-side caller under the check's
    run-time guard, and a forbidden call fails the check.
    """
    _text, cases, expected = expected_results(check, ref, seed)
    status, results, fired = run_locally(fn, cases, check.function, check.forbid)
    ok, msg = judge(check, cases, expected, status, results)
    if fired:
        return False, "uses a forbidden call: %s" % "; ".join(fired)
    return ok, msg
