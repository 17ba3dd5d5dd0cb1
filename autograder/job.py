"""Grade one (student, chapter) submission: runs in a worker process (a pool process or a Dask task).

:func:`grade_one` takes a :class:`~autograder.records.Task` and returns plain data (the dict form
of a :class:`~autograder.records.SubmissionResult`), so the main process can write the gradebook,
the state file and the reports; workers write only their own autograded notebook and a scratch
directory they delete.  The steps of :func:`_grade`, in order:

1. read the chapter's source notebook and declare its autograded exercises;
2. load the author's side (release, checks, reference);
3. read the submission strictly and restore its locked cells;
4. plan the checks: per-exercise seed, cases and expected values (:mod:`autograder.trusted`);
5. the static scan for forbidden calls (:mod:`autograder.scanner`), the early signal;
6. run notebook and checks in the sandbox, past kernel deaths (:mod:`autograder.execute`);
7. judge each exercise: on its own, with the reference of failed dependencies, forbidden calls;
8. write the annotated, autograded notebook.
"""
from __future__ import annotations

import copy
import dataclasses
import os
import pathlib
import shutil
import tempfile
import time
import traceback

import nbformat

from . import harness, notebook, reference, sandbox, scanner, trusted
from .notebook import nb_meta
from .records import (CellStatus, CheckErrorKind, Event, EventKind, ExerciseResult, Status, SubmissionResult,
                      Task)
from .trusted import PlannedCheck

WEAK_TEST = "the notebook's own test passed but the trusted check failed"
MAX_EXTRA_FILES = 50
MAX_KERNEL_RESTARTS = 2
MAX_EXTRA_BYTES = 50 * 1024 * 1024
HOME = "/home/student"
KERNEL_DIED_TEXT = "the kernel died in this cell (it was skipped when grading)"

_SLOT = {"uid": sandbox.BASE_UID}


def set_slot(slot: int):
    _SLOT["uid"] = sandbox.BASE_UID + int(slot)


def grade_one(task: Task | dict) -> dict:
    """Grade one submission; never raises (a failure is a result with a status).

    ``task`` is a :class:`Task` or its dict form (:meth:`Task.from_dict`).
    """
    t0 = time.monotonic()
    raw = task.as_dict() if isinstance(task, Task) else task
    res = SubmissionResult(raw["student"], raw["chapter"], sha256=raw.get("sha256", ""))
    try:
        _grade(task if isinstance(task, Task) else Task.from_dict(task), res)
    except notebook.Ungradeable as exc:
        res.status = Status.UNGRADEABLE
        res.reason = str(exc)
    except Exception as exc:  # noqa: BLE001  - a grader fault must not stop the class
        res.status = Status.ERROR
        res.reason = "grader error: %s: %s" % (type(exc).__name__, exc)
        res.traceback = traceback.format_exc()[-3000:]
    res.seconds = round(time.monotonic() - t0, 3)
    if res.status != Status.GRADED:
        res.score = 0.0
    return res.as_dict()


def _grade(task: Task, res: SubmissionResult) -> None:
    source = _read_source(task)
    _declare_exercises(source, res)
    chapter = _load_chapter(task, source)
    nb = _read_and_restore(task, chapter, res)
    plan = _plan_checks(task, chapter, res)
    static = _static_scan(nb, chapter, plan, res)
    mark = harness.new_mark()
    run_nb, run = _run_in_sandbox(task, nb, plan, chapter.reference, mark, res)
    _judge_exercises(task, run_nb, run, plan, static, mark, res)
    # whether the anomalies are tampering is decided by autograder.verdict.classify
    res.score = float(sum(c.points for c in res.cells.values()))
    _write_autograded(task, run_nb, res)


# ------------------------------------------------------------------ 1-3: the author's side, the submission
@dataclasses.dataclass(frozen=True)
class _Chapter:
    """What the author wrote for one chapter."""
    source: nbformat.NotebookNode
    release: nbformat.NotebookNode | None      # the students' copy, when it is in the release folder
    checks: dict                               # grade id -> autograder.checks.Check
    reference: object                          # the reference solution, as a module

    def authors(self) -> scanner.AuthorCells:
        return scanner.AuthorCells(self.source, *([self.release] if self.release is not None else []))


def _notebook_in(folder, chapter: str) -> pathlib.Path:
    return pathlib.Path(folder) / chapter / ("%s.ipynb" % chapter)


def _read_source(task: Task):
    return nbformat.read(str(_notebook_in(task.solutions_dir, task.chapter)), as_version=4)


def _points(cell) -> float:
    return float(nb_meta(cell).get("points", 0) or 0)


def _declare_exercises(source, res: SubmissionResult) -> None:
    graded = [c for c in source.cells if nb_meta(c).get("grade")]
    autograded = [c for c in graded if not nb_meta(c).get("solution")]
    res.max_score = float(sum(_points(c) for c in autograded))
    # written answers (graded and solution cells) are graded by hand in the formgrader
    res.manual_max = float(sum(_points(c) for c in graded if nb_meta(c).get("solution")))
    for c in autograded:
        res.cells[nb_meta(c)["grade_id"]] = ExerciseResult(max_points=_points(c))


def _load_chapter(task: Task, source) -> _Chapter:
    sdir = pathlib.Path(task.solutions_dir)
    release_path = _notebook_in(task.release_dir or "", task.chapter)
    release = nbformat.read(str(release_path), as_version=4) if release_path.is_file() else None
    checks = {c.grade_id: c for c in reference.load_checks(task.chapter, sdir)}
    return _Chapter(source, release, checks, reference.load(task.chapter, sdir))


def _read_and_restore(task: Task, chapter: _Chapter, res: SubmissionResult):
    submitted, notes = notebook.read_submission(pathlib.Path(task.notebook))
    res.notes += notes
    nb, anomalies = notebook.restore(submitted, chapter.source, chapter.release)
    res.anomalies = [a.text for a in anomalies]
    res.anomaly_records = [a.as_dict() for a in anomalies]
    return nb


# ------------------------------------------------------------------ 4-5: plan the checks, scan
def _plan_checks(task: Task, chapter: _Chapter, res: SubmissionResult) -> dict[str, PlannedCheck]:
    plan = {}
    for gid, cell in res.cells.items():
        check = chapter.checks.get(gid)
        if check is None:
            cell.message = "no trusted check is declared for %s: not autograded (tell the instructor)" % gid
            res.add_event(Event(EventKind.NO_CHECK, "no trusted check for %s" % gid))
            continue
        cell.function = check.function
        seed = trusted.derive_seed(task.seed, task.student, task.chapter, gid)
        plan[gid] = PlannedCheck.plan(check, chapter.reference, seed)
    return plan


def _hit_label(name: str, where: list[str]) -> str:
    return "%s (%s)" % (name, ", ".join(where))


def _static_scan(nb, chapter: _Chapter, plan, res: SubmissionResult) -> dict[str, dict[str, list[str]]]:
    """{grade id: {forbidden name: [where]}}; the run-time guard in the sandbox decides
    (:mod:`autograder.tripwire`), this scan is the early signal and the fallback."""
    authors = chapter.authors()
    hits = {}
    for gid, planned in plan.items():
        found = scanner.forbidden_hits(nb, authors, planned.check.forbid, function=planned.check.function)
        if found:
            hits[gid] = found
            res.cells[gid].forbidden_static = [_hit_label(name, where) for name, where in found.items()]
    return hits


# ------------------------------------------------------------------ 6: run in the sandbox
@dataclasses.dataclass
class _Kernel:
    """What every sandboxed run of one submission shares."""
    task: Task
    work: pathlib.Path
    files: list                                 # copy-in list [(host path, path in the sandbox)]
    mark: str
    proxies: trusted.DependencyProxies | None

    def run(self, nb, calls, skip):
        followup, answer = (self.proxies.followup, self.proxies.answer) if self.proxies else (None, None)
        # _run keeps its dict argument: it is the seam with autograder.execute
        return _run(nb, harness.harness_cells(calls, self.mark), self.work, sandbox.Limits(**self.task.limits),
                    [tuple(b) for b in self.task.binds], self.files, self.task.as_dict(), skip=skip,
                    followup=followup, stdin=answer)


def _run_in_sandbox(task: Task, nb, plan, ref, mark, res: SubmissionResult):
    """Execute the notebook, then the checks, in the sandbox: (executed notebook, execute.Run)."""
    proxies = trusted.DependencyProxies(plan, ref, mark, task.proxy_cap) if task.proxies else None
    work = pathlib.Path(tempfile.mkdtemp(prefix="ag-%s-" % task.chapter, dir=task.scratch))
    try:
        os.chmod(work, 0o711)
        kernel = _Kernel(task, work, _copy_in(task, work, res), mark, proxies)
        calls = [p.call for p in plan.values()]
        run_nb, run, skip = _run_past_kernel_deaths(kernel, nb, calls, res)
        _rerun_checks_after_death(kernel, nb, calls, run, skip, res)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return run_nb, run


def _copy_in(task: Task, work: pathlib.Path, res: SubmissionResult) -> list:
    sub = pathlib.Path(task.notebook)
    files, notes = _files_for(sub.parent, sub.name, HOME, task.chapter)
    res.notes += notes
    if not task.sandboxed:
        for src, _dest in files:   # unsandboxed: the kernel's cwd is the scratch folder
            shutil.copy(src, work / os.path.basename(src))
    return files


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


def _run_past_kernel_deaths(kernel: _Kernel, nb, calls, res: SubmissionResult):
    """(executed notebook, run, skipped cells).  A notebook cell that kills the kernel is reported,
    then the notebook runs again in a fresh kernel without it, so the functions can still be checked."""
    skip = set()
    for attempt in range(MAX_KERNEL_RESTARTS + 1):
        run_nb = copy.deepcopy(nb)
        if kernel.proxies is not None:
            kernel.proxies.reset()
        run = kernel.run(run_nb, calls, skip)
        died = run.kernel_died_at
        if died is None or attempt == MAX_KERNEL_RESTARTS:
            break
        skip.add(died)
        for event in run.events:
            res.add_event(event)
        res.add_event(Event(EventKind.NOTEBOOK_RERUN, "re-ran the notebook in a fresh kernel without cell %d" % died,
                            died))
        if res.kernel_died is None:
            res.kernel_died = died
    for i in sorted(skip):
        run_nb.cells[i].outputs = [nbformat.v4.new_output("error", ename="KernelDied", evalue=KERNEL_DIED_TEXT,
                                                          traceback=[KERNEL_DIED_TEXT])]
    for event in run.events:
        res.add_event(event)
    return run_nb, run, skip


def _rerun_checks_after_death(kernel: _Kernel, nb, calls, run, skip, res: SubmissionResult) -> None:
    """A check that killed the kernel must not cost the checks after it: they run in a fresh kernel."""
    later = [gid for gid, e in run.harness_error.items() if e.kind == CheckErrorKind.KERNEL_DEAD_BEFORE]
    if not later or not any(e.kind == CheckErrorKind.KERNEL_DIED for e in run.harness_error.values()):
        return
    res.add_event(Event(EventKind.CHECKS_RERUN, "the kernel died during a trusted check; %s ran in a fresh "
                        "kernel" % ", ".join(later)))
    again = kernel.run(copy.deepcopy(nb), [c for c in calls if c[0] in later], skip)
    for gid in later:
        for key in (gid, gid + "@ref"):
            if key in again.harness:
                run.harness[key] = again.harness.get(key)
            run.harness_error.pop(key, None)
            if key in again.harness_error:
                run.harness_error[key] = again.harness_error[key]


# ------------------------------------------------------------------ 7-8: judge, annotate, write
def _judge_exercises(task: Task, run_nb, run, plan, static, mark, res: SubmissionResult) -> None:
    code_cells = {nb_meta(c)["grade_id"]: (i, c) for i, c in enumerate(run_nb.cells)
                  if nb_meta(c).get("grade_id") and c.cell_type == "code"}
    for gid, cell in res.cells.items():
        idx, nbcell = code_cells.get(gid, (None, None))
        if nbcell is not None:
            cell.own_test = run.cell_status.get(idx, CellStatus.NOT_RUN) == CellStatus.OK
        if gid not in plan:
            continue
        ok = _judge_exercise(task, cell, plan[gid], run, static.get(gid, {}), mark)
        if cell.own_test and not ok and not cell.forbidden:
            res.weak_tests.append("%s: %s (%s)" % (gid, WEAK_TEST, cell.message[:200]))
        if nbcell is not None:
            _annotate(nbcell, gid, cell, ok)


def _forbidden_message(calls: list[str]) -> str:
    return "uses a forbidden call: %s. This exercise asks you to implement it yourself." % "; ".join(calls)


def _judge_exercise(task: Task, cell: ExerciseResult, planned: PlannedCheck, run, static_hits, mark) -> bool:
    """Decide one exercise's points and message; whether its check passed."""
    gid = planned.grade_id
    _record_guard(cell, planned, run, static_hits, mark)
    error = run.harness_error.get(gid) or run.harness_error.get(gid + "@ref")
    if error is not None:
        cell.check_error = str(error.kind)
    if gid in run.harness_error:
        ok, msg = False, run.harness_error[gid].message
    else:
        ok, msg = trusted.judge_output(planned, run.harness.get(gid), mark)
        if not ok and trusted.name_undefined(planned, run.harness.get(gid), mark):
            cell.name_undefined = True
    if cell.forbidden:
        ok, msg = False, _forbidden_message(cell.forbidden)
    elif cell.forbidden_static and ok:
        msg += " (the static scan sees %s, but the function did not call it when checked)" % "; ".join(
            cell.forbidden_static)
    credit = 1.0 if ok else 0.0
    if not ok and (gid + "@ref") in run.harness:
        msg, credit = _judge_with_dependencies(task, cell, planned, run, mark, msg)
    ok = ok or bool(cell.passes_with_reference)
    cell.trusted, cell.message, cell.points = bool(ok), msg, cell.max_points * credit
    return ok


def _record_guard(cell: ExerciseResult, planned: PlannedCheck, run, static_hits, mark) -> None:
    """The run-time guard's findings and timings; a forbidden name it could not arm (not
    importable in the kernel) falls back on the static scan."""
    gid = planned.grade_id
    text = run.harness.get(gid) or ""
    fired, unarmed = harness.parse_guard(text, mark)
    if planned.check.forbid:
        cell.guard_seconds = round(harness.parse_guard_seconds(text, mark), 4)
    if (gid + "@ref") in run.check_seconds:
        cell.proxy_seconds = round(run.check_seconds[gid + "@ref"], 3)
    fallback = [_hit_label(name, where) for name, where in static_hits.items() if name in unarmed]
    if fired or fallback:
        cell.forbidden = fired + fallback


def _credit_words(credit: float) -> str:
    return {1.0: "full credit", 0.0: "no credit"}.get(credit, "%g%% credit" % (100 * credit))


def _judge_with_dependencies(task: Task, cell: ExerciseResult, planned: PlannedCheck, run, mark, msg):
    """(message, credit) of a failed exercise checked again with the reference of its failed
    dependencies (:class:`autograder.trusted.DependencyProxies`)."""
    ok2, msg2, used, fired2 = _judge_with_reference(planned, run, mark)
    if used and not fired2:
        cell.on_its_own = False
        cell.with_reference = used
        names = ", ".join("`%s`" % u for u in used)
        if not ok2:
            return "fails on its own, and with the reference %s too: %s" % (names, msg2), 0.0
        credit = _policy(task)
        cell.passes_with_reference = True
        if cell.forbidden:   # the forbidden call was in the dependency
            cell.forbidden_in_dependency, cell.forbidden = cell.forbidden, None
        return ("fails on its own but passes with the reference %s (%s): the mistake is in %s. On its own: %s" % (
            names, _credit_words(credit), "that function" if len(used) == 1 else "those functions", msg)), credit
    if fired2:
        cell.forbidden = fired2
        return _forbidden_message(fired2), 0.0
    return msg, 0.0


def _judge_with_reference(planned: PlannedCheck, run, mark):
    """(ok, message, dependencies actually answered by the reference, forbidden calls fired)."""
    key = planned.grade_id + "@ref"
    text = run.harness.get(key)
    if key in run.harness_error or not text:
        error = run.harness_error.get(key)
        return False, error.message if error is not None else "no result", [], []
    used = sorted(d for d, n in harness.parse_proxied(text, mark).items() if n > 0)
    fired, _u = harness.parse_guard(text, mark)
    ok, msg = trusted.judge_output(planned, text, mark)
    return ok, msg, used, fired


def _annotate(nbcell, gid: str, cell: ExerciseResult, ok: bool) -> None:
    verdict = "PASSED WITH THE REFERENCE" if cell.passes_with_reference else "PASSED" if ok else "FAILED"
    nbcell.outputs.append(nbformat.v4.new_output("stream", name="stdout" if ok else "stderr",
                                                 text="\n[trusted check %s] %s: %s\n" % (gid, verdict, cell.message)))


def _write_autograded(task: Task, run_nb, res: SubmissionResult) -> None:
    if not task.autograded_dir:
        return
    out = pathlib.Path(task.autograded_dir) / task.student / task.chapter
    out.mkdir(parents=True, exist_ok=True)
    run_nb.metadata.setdefault("autograder", {})
    path = out / ("%s.ipynb" % task.chapter)
    nbformat.write(run_nb, str(path))
    res.autograded = str(path)


def _policy(task) -> float:
    """Credit of an exercise that passes only with the reference of the functions it calls
    (``task``: a :class:`Task`, or a dict with its ``dependency_credit``)."""
    value = task.dependency_credit if isinstance(task, Task) else task.get("dependency_credit", "full")
    return trusted.credit_of(value)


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
