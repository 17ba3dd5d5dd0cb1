"""The run stage (autograder.cli.run): work that need not wait for the workers overlaps them.

The chapters are registered in the gradebook while the workers grade (``meanwhile``): that
must happen before the first result is recorded, also when nothing is graded, and a fault
there must end the run without leaving a worker behind.
"""
import os
import time

import pytest

from autograder import cli
from autograder.records import Task


def _tasks(n):
    return [Task(student="s%d" % i, chapter="ch", notebook="/nonexistent/ch.ipynb", sha256="%064d" % i,
                 seed="x", solutions_dir="/nonexistent", release_dir="/nonexistent", limits={}, binds=[])
            for i in range(n)]


def _slow_grade(task):
    time.sleep(0.4)
    return {"student": task.student, "chapter": task.chapter, "pid": os.getpid(), "ended": time.time()}


@pytest.fixture
def fake_grading(monkeypatch):
    # the workers are forked: they inherit the patched grade_one
    monkeypatch.setattr(cli.job, "grade_one", _slow_grade)


def test_meanwhile_overlaps_the_workers_and_ends_before_the_first_record(fake_grading):
    seen, span = [], {}

    def meanwhile():
        span["start"] = time.time()
        time.sleep(1.0)
        span["end"] = time.time()

    def done(res):
        seen.append((time.time(), res))

    t0 = time.time()
    cli.run(_tasks(4), done, jobs=2, quiet=True, meanwhile=meanwhile)
    assert len(seen) == 4
    # the workers graded while meanwhile ran (tasks of 0.4 s each ended during its 1 s) ...
    assert min(res["ended"] for _, res in seen) < span["end"], "meanwhile ran before the tasks were handed out"
    # ... and no result was taken before it ended
    assert min(t for t, _ in seen) >= span["end"], "a result was recorded before meanwhile had ended"
    # 4 tasks of 0.4 s on 2 workers overlapped with 1 s: well under the 2.6 s of doing both in turn
    assert time.time() - t0 < 2.4


def test_meanwhile_runs_when_there_is_nothing_to_grade():
    calls = []
    cli.run([], calls.append, jobs=2, quiet=True, meanwhile=lambda: calls.append("registered"))
    assert calls == ["registered"]


def test_a_fault_of_meanwhile_ends_the_run_and_its_workers(fake_grading):
    recorded = []

    def broken():
        raise cli.SetupError("the gradebook refused the chapter")

    with pytest.raises(cli.SetupError, match="refused the chapter"):
        cli.run(_tasks(6), recorded.append, jobs=2, quiet=True, meanwhile=broken)
    assert recorded == [], "a result was recorded although the chapters were never registered"
    time.sleep(0.2)
    assert cli._descendants(os.getpid()) == [], "a worker outlived the failed run"
