"""Typed values that flow between the grading steps (execute -> job -> verdict -> report).

Decisions are taken on these kinds, never on the wording of a message: the message text
is for people (results.json, the report) and may be reworded freely.  Every enum is a
``StrEnum``, so a value stored in results.json or the state file is its plain string and
compares equal to it after a round trip through JSON.
"""
from __future__ import annotations

import dataclasses
from enum import StrEnum


class Status(StrEnum):
    """What became of one submission."""
    GRADED = "graded"
    UNGRADEABLE = "ungradeable"      # the notebook could not be read or restored
    ERROR = "error"                  # a grader fault (or a crashed worker); never the student's
    REFUSED = "refused"              # intake refused it (unknown student, wrong file...)


class CellStatus(StrEnum):
    """How one code cell of the notebook (or one harness cell) ended."""
    OK = "ok"
    ERROR = "error"
    TIMEOUT = "timeout"
    DIED = "died"                    # the kernel died while it ran
    SKIPPED = "skipped"              # it killed the kernel on an earlier attempt
    NOT_RUN = "not-run"              # the kernel was dead or the notebook's time was up


class EventKind(StrEnum):
    """Something that happened to the kernel while a submission ran."""
    CELL_KILLED = "cell-killed"              # a cell ignored the interrupt: kernel killed
    CELL_TIMEOUT = "cell-timeout"
    NOTEBOOK_TIME_LIMIT = "notebook-time-limit"
    CELLS_NOT_RUN = "cells-not-run"          # the notebook's time ran out before these cells
    OUTPUT_CAPPED = "output-capped"          # a cell printed more than the output cap: the rest was dropped
    KERNEL_DIED = "kernel-died"              # in a cell of the notebook
    CHECK_KILLED_KERNEL = "check-killed-kernel"
    CHECKS_RERUN = "checks-rerun"            # the checks after such a death ran in a fresh kernel
    NOTEBOOK_RERUN = "notebook-rerun"        # re-ran without the cell that killed the kernel
    KERNEL_FAILURE = "kernel-failure"        # the kernel did not start, or the client failed
    NO_CHECK = "no-check"                    # a graded cell without a trusted check
    NOT_RECORDED = "not-recorded"            # the gradebook refused the result


TIMEOUT_EVENTS = frozenset({EventKind.CELL_KILLED, EventKind.CELL_TIMEOUT, EventKind.NOTEBOOK_TIME_LIMIT,
                            EventKind.CELLS_NOT_RUN})
DEATH_EVENTS = frozenset({EventKind.KERNEL_DIED, EventKind.CHECK_KILLED_KERNEL, EventKind.CHECKS_RERUN})


@dataclasses.dataclass(frozen=True)
class Event:
    kind: EventKind
    text: str                        # the sentence shown to the instructor
    cell: int | None = None          # index of the notebook cell concerned, if any

    def as_dict(self) -> dict:
        return {"kind": str(self.kind), "text": self.text, "cell": self.cell}


class CheckErrorKind(StrEnum):
    """Why a trusted check produced no result to judge."""
    KERNEL_DEAD_BEFORE = "kernel-dead-before"    # an earlier cell or check killed the kernel
    KERNEL_DIED = "kernel-died"                  # the checked function killed the kernel
    TIMEOUT = "timeout"                          # the function did not return in time
    KERNEL_FAILED = "kernel-failed"              # the kernel did not start or the client failed


@dataclasses.dataclass(frozen=True)
class CheckError:
    kind: CheckErrorKind
    message: str


def add_event(res: dict, event: Event) -> None:
    """Record ``event`` in a job result: its sentence in ``events`` (for people), the whole
    record in ``run_events`` (for decisions such as the report's flags)."""
    res.setdefault("events", []).append(event.text)
    res.setdefault("run_events", []).append(event.as_dict())


def event_kinds(res: dict) -> list[EventKind]:
    """The kinds of the events recorded in a job result (see :func:`add_event`)."""
    return [EventKind(e["kind"]) for e in res.get("run_events", [])]


class AnomalyKind(StrEnum):
    """A structural change of the submission that :func:`autograder.notebook.restore` repaired."""
    UNKNOWN_CELL = "unknown"         # a grade id the source does not have
    DUPLICATED = "duplicated"
    RETAGGED = "retagged"            # nbgrader metadata or cell type changed
    EDITED = "edited"                # a locked cell's source changed
    DELETED = "deleted"
    REORDERED = "reordered"


LOCKED_ANOMALIES = frozenset({AnomalyKind.RETAGGED, AnomalyKind.EDITED})


@dataclasses.dataclass(frozen=True)
class Anomaly:
    kind: AnomalyKind
    text: str
    grade_id: str | None = None

    def as_dict(self) -> dict:
        return {"kind": str(self.kind), "text": self.text, "grade_id": self.grade_id}

    @classmethod
    def from_dict(cls, d: dict) -> Anomaly:
        return cls(AnomalyKind(d["kind"]), d["text"], d.get("grade_id"))


# ------------------------------------------------------------------ one submission's plan and result
@dataclasses.dataclass(frozen=True)
class Task:
    """The plan of one submission, built by the main process and sent to a worker (plain data).

    ``seed`` is the run's secret seed joined with the notebook's sha256; the per-check seeds are
    derived from it in the worker (:func:`autograder.trusted.derive_seed`).
    """
    student: str
    chapter: str
    notebook: str                    # path of the submitted notebook
    sha256: str
    seed: str
    solutions_dir: str
    release_dir: str
    limits: dict                     # autograder.sandbox.Limits as a dict
    binds: list                      # read-only binds of the sandbox: [(host, inside), ...]
    kernel_env: dict | None = None
    autograded_dir: str | None = None
    sandboxed: bool = True
    dependency_credit: str | float = "full"
    proxies: bool = True
    scratch: str | None = None       # parent folder of the worker's scratch directory
    proxy_cap: int = 500             # reference calls answered per proxied check

    @classmethod
    def from_dict(cls, d: dict) -> Task:
        names = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(d) - names)
        if unknown:
            # a key nothing reads is a plan the worker would silently ignore
            raise ValueError("unknown task field(s): %s" % ", ".join(unknown))
        return cls(**d)

    def as_dict(self) -> dict:
        return dataclasses.asdict(self)


def _without_absent(d: dict) -> dict:
    return {k: v for k, v in d.items() if v is not None}


@dataclasses.dataclass
class ExerciseResult:
    """The result of one autograded exercise (one graded test cell), ``results.json``'s ``cells[gid]``.

    The fields after ``function`` are absent from the dict (``None`` here) unless they apply.
    """
    max_points: float
    points: float = 0.0
    trusted: bool = False            # the trusted check passed (on its own or with the reference)
    own_test: bool | None = None     # the notebook's own test cell ran without an error
    message: str = ""
    function: str | None = None
    forbidden_static: list[str] | None = None    # the static scan's hits, "name (cell N line L, ...)"
    guard_seconds: float | None = None           # CPU seconds of the run-time guard (forbidding checks)
    proxy_seconds: float | None = None           # wall seconds of the check run with the reference
    forbidden: list[str] | None = None           # forbidden calls that cost the points
    check_error: str | None = None               # a CheckErrorKind: why the check had no result
    on_its_own: bool | None = None               # False: judged again with the reference of dependencies
    with_reference: list[str] | None = None      # the dependencies the reference answered
    passes_with_reference: bool | None = None
    forbidden_in_dependency: list[str] | None = None
    name_undefined: bool | None = None           # True: missing, or raised NameError (trusted.name_undefined)

    def as_dict(self) -> dict:
        d = dataclasses.asdict(self)
        head = {k: d.pop(k) for k in ("points", "max_points", "trusted", "own_test", "message", "function")}
        return {**head, **_without_absent(d)}


@dataclasses.dataclass
class SubmissionResult:
    """What a worker returns for one submission; :meth:`as_dict` is the format of ``results.json``
    and ``state.json`` (the main process adds the verdict, the intake's fields and the fingerprint)."""
    student: str
    chapter: str
    sha256: str = ""
    status: Status = Status.GRADED
    reason: str = ""
    cells: dict[str, ExerciseResult] = dataclasses.field(default_factory=dict)
    anomalies: list[str] = dataclasses.field(default_factory=list)
    anomaly_records: list[dict] | None = None
    events: list[str] = dataclasses.field(default_factory=list)
    run_events: list[dict] = dataclasses.field(default_factory=list)
    notes: list[str] = dataclasses.field(default_factory=list)
    score: float = 0.0
    max_score: float = 0.0
    manual_max: float | None = None             # points of the written answers, graded by hand
    tampering: list[str] = dataclasses.field(default_factory=list)
    weak_tests: list[str] = dataclasses.field(default_factory=list)
    kernel_died: int | None = None              # the first notebook cell that killed the kernel
    autograded: str | None = None               # path of the autograded notebook
    traceback: str | None = None                # of a grader fault
    seconds: float | None = None

    def add_event(self, event: Event) -> None:
        """As :func:`add_event` on the dict form."""
        self.events.append(event.text)
        self.run_events.append(event.as_dict())

    def as_dict(self) -> dict:
        d = {"student": self.student, "chapter": self.chapter, "status": self.status, "reason": self.reason,
             "cells": {gid: c.as_dict() for gid, c in self.cells.items()}, "anomalies": list(self.anomalies),
             "events": list(self.events), "run_events": list(self.run_events), "notes": list(self.notes),
             "score": self.score, "max_score": self.max_score, "tampering": list(self.tampering),
             "weak_tests": list(self.weak_tests), "sha256": self.sha256}
        d.update(_without_absent({"manual_max": self.manual_max, "anomaly_records": self.anomaly_records,
                                  "kernel_died": self.kernel_died, "autograded": self.autograded,
                                  "traceback": self.traceback, "seconds": self.seconds}))
        return d
