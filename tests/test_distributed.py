"""Grading on a real Dask cluster on loopback (autograder/distributed.py).

Protected: ``--scheduler`` grades a class on an existing scheduler with two workers, and the
scores equal those of ``--jobs 1``; a worker killed mid-run loses nothing (its submission is
graded again on the other worker) and nothing is recorded twice; ``--cluster local`` works too.
The test starts the scheduler and the workers itself and stops them.
"""
import csv
import json
import os
import pathlib
import signal
import socket
import subprocess
import sys
import time

import nbformat
import pytest

from autograder import sandbox
from autograder.state import RunState

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "corpus"))
import synth  # noqa: E402

BIN = pathlib.Path(sys.executable).parent
needs_sandbox = pytest.mark.skipif(not sandbox.available()[0],
                                   reason="bubblewrap unavailable: %s" % (sandbox.available()[1],))
FAST = ["--seed", "dask-seed", "--no-feedback", "--quiet", "--cell-timeout", "20"]


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _class(root, n=6):
    """n submissions of the tiny chapter (6 by default): full, blank and one-exercise answers, each a little slow."""
    course = synth.make_course(root / "course")
    src = nbformat.read(str(course / "solutions" / synth.CHAPTER / ("%s.ipynb" % synth.CHAPTER)), as_version=4)
    rel = nbformat.read(str(course / "notebooks" / synth.CHAPTER / ("%s.ipynb" % synth.CHAPTER)), as_version=4)
    subs = root / "subs"
    for i in range(n):
        nb = nbformat.from_dict(json.loads(json.dumps(src if i % 3 != 1 else rel)))
        sol = [c for c in nb.cells if c.get("metadata", {}).get("nbgrader", {}).get("solution")]
        if i % 3 == 2:
            sol[1].source = "def line_through(p, q):\n    return np.zeros(3)\n"
        sol[0].source += "\nimport time as _t\n_t.sleep(0.5)\n"   # keeps each task in flight a while
        d = subs / ("s%02d" % i) / synth.CHAPTER
        d.mkdir(parents=True)
        nbformat.write(nb, str(d / ("%s.ipynb" % synth.CHAPTER)))
    return course, subs


def _grade(subs, out, course, extra):
    return subprocess.Popen([sys.executable, "-m", "autograder", "grade", str(subs), "--out", str(out),
                             "--course-dir", str(course)] + FAST + extra,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _scores(out):
    return {r["student_id"]: float(r["score"]) for r in csv.DictReader(open(out / "grades.csv"))}


@pytest.fixture
def cluster():
    port = _free_port()
    procs = []
    env = dict(os.environ, DASK_DISTRIBUTED__SCHEDULER__ALLOWED_FAILURES="3")
    procs.append(subprocess.Popen([str(BIN / "dask"), "scheduler", "--host", "127.0.0.1", "--port", str(port),
                                   "--no-dashboard"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                  env=env, start_new_session=True))
    addr = "tcp://127.0.0.1:%d" % port
    for name in ("w1", "w2"):
        procs.append(subprocess.Popen([str(BIN / "dask"), "worker", addr, "--nthreads", "1", "--no-nanny",
                                       "--no-dashboard", "--name", name, "--host", "127.0.0.1"],
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env,
                                      start_new_session=True))
    from distributed import Client
    deadline = time.monotonic() + 60
    with Client(addr, timeout=60) as c:
        while len(c.scheduler_info()["workers"]) < 2:
            assert time.monotonic() < deadline, "the Dask workers did not start"
            time.sleep(0.2)
    yield addr, procs
    for p in procs:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGTERM)
    for p in procs:
        try:
            p.wait(timeout=15)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)


@needs_sandbox
def test_dask_grading_survives_a_dead_worker(tmp_path, cluster):
    addr, procs = cluster
    course, subs = _class(tmp_path)
    serial = _grade(subs, tmp_path / "serial", course, ["--jobs", "1"])
    assert serial.wait(timeout=600) == 0, serial.stderr.read()
    expected = _scores(tmp_path / "serial")
    assert len(expected) == 6 and len(set(expected.values())) > 1

    out = tmp_path / "dask"
    run = _grade(subs, out, course, ["--scheduler", addr])
    # kill worker w1 (no nanny: the process is the worker) once grading is under way
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline:
        state = RunState.read(out)     # the results recorded so far (snapshot and journal)
        if state is not None and state.results:
            break
        time.sleep(0.1)
    os.killpg(procs[1].pid, signal.SIGKILL)
    assert run.wait(timeout=600) == 0, run.stderr.read()
    assert _scores(out) == expected
    results = json.loads((out / "results.json").read_text())["results"]
    assert sorted(r["student"] for r in results) == sorted(expected)   # each recorded once
    assert all((course / "autograded" / s / synth.CHAPTER / ("%s.ipynb" % synth.CHAPTER)).is_file()
               for s in expected)

    again = _grade(subs, out, course, ["--scheduler", addr])   # idempotent: nothing to grade
    assert again.wait(timeout=300) == 0
    assert "0 graded now" in again.stderr.read()


@needs_sandbox
def test_local_dask_cluster_matches_jobs_1(tmp_path):
    course, subs = _class(tmp_path, n=4)
    a = _grade(subs, tmp_path / "a", course, ["--jobs", "1"])
    assert a.wait(timeout=600) == 0, a.stderr.read()
    b = _grade(subs, tmp_path / "b", course, ["--cluster", "local", "--jobs", "2"])
    assert b.wait(timeout=600) == 0, b.stderr.read()
    assert _scores(tmp_path / "a") == _scores(tmp_path / "b")


@needs_sandbox
def test_a_worker_on_another_machine_writes_its_own_fontconfig(tmp_path):
    """The fontconfig folder lives in the grading machine's results folder; a worker elsewhere
    has none: it must write its own, not fail every kernel on a missing bind."""
    from autograder import cli, distributed
    course, subs = _class(tmp_path, n=1)
    args = cli.build_parser().parse_args(["grade", str(subs), "--out", str(tmp_path / "res"), "--course-dir",
                                          str(course), "--gradebook", str(tmp_path / "gb.db")] + FAST)
    task, = cli.plan(args).tasks
    packed = distributed.pack_spec(task)
    fonts = [b for b in packed["binds"] if b[1] == sandbox.FONTS_MOUNT]
    assert fonts, "the kernels bind no fontconfig folder"
    elsewhere = str(tmp_path / "not-on-this-machine" / "fontconfig")
    packed["binds"] = [(elsewhere, dest) if dest == sandbox.FONTS_MOUNT else (src, dest)
                       for src, dest in packed["binds"]]
    local = sandbox.binds_on_this_machine(packed["binds"])
    (src, _dest), = [b for b in local if b[1] == sandbox.FONTS_MOUNT]
    assert src != elsewhere and os.path.isfile(os.path.join(src, "fonts.conf"))
    assert [b for b in local if b[1] != sandbox.FONTS_MOUNT] == [b for b in packed["binds"]
                                                                 if b[1] != sandbox.FONTS_MOUNT]
    res, _text = distributed.grade_task(packed)
    assert res["status"] == "graded" and res["score"] == res["max_score"] > 0, (res["reason"], res["events"])
