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
