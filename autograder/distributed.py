"""Grading on a Dask cluster: one task per submission, graded in a sandbox on its worker.

``--scheduler tcp://HOST:PORT`` uses an existing cluster (``dask scheduler`` and ``dask worker``
started by hand, over SSH, by dask-jobqueue on SLURM or by dask-kubernetes); ``--cluster local``
starts one on this machine. What a worker needs: bubblewrap, this course checkout at the same
path as on the grading machine (the reference solutions, ``checks.py``, the helper package and
the data are read from there), and the pinned environment; what the grading machine wrote for
the sandbox in its results folder (the fontconfig folder) each worker writes for itself.
Submissions need not be on a shared file system: each task carries its submission folder's
bytes, and brings the autograded notebook back as text.

The main process stays the only writer of the gradebook, ``state.json`` and ``autograded/``:
it records each result as its task completes, so resume and idempotence work as with
``--jobs``. A worker that dies mid-task loses nothing: the scheduler runs the task again on
another worker (Dask's ``allowed-failures``), and the result is recorded once, when the one
future completes. Seeds derive from the run's seed and the submission's hash, so the scores are
the ones ``--jobs 1`` gives.
"""
from __future__ import annotations

import os
import pathlib
import shutil
import tempfile

from . import job, sandbox
from .records import Task

__all__ = ["pack_spec", "grade_task", "run", "local_cluster"]

# A worker process keeps one sandbox uid for its life; two workers on one machine must differ.
_WORKER_SLOT = {}


def pack_spec(task) -> dict:
    """The task (a :class:`~autograder.records.Task` or its dict) with the submission folder's files
    as bytes, for a worker without shared disks."""
    spec = task.as_dict() if isinstance(task, Task) else dict(task)
    sub = pathlib.Path(spec["notebook"])
    files = {sub.name: sub.read_bytes()}
    total = len(files[sub.name])
    for p in sorted(sub.parent.iterdir()):
        if p.name == sub.name or p.name.startswith(".") or p.is_symlink() or not p.is_file():
            continue
        size = p.stat().st_size
        if len(files) > job.MAX_EXTRA_FILES or total + size > job.MAX_EXTRA_BYTES:
            continue  # the worker's _files_for reports what the cap left out, as locally
        files[p.name] = p.read_bytes()
        total += size
    packed = dict(spec, packed_files=files, packed_name=sub.name)
    packed["autograded_dir"] = None
    return packed


def _slot():
    pid = os.getpid()
    if pid not in _WORKER_SLOT:
        # 1 + pid mod 4000 keeps clear of slot 0 (the main process) and below the uid range's end
        _WORKER_SLOT.clear()
        _WORKER_SLOT[pid] = 1 + pid % 4000
        job.set_slot(_WORKER_SLOT[pid])
    return _WORKER_SLOT[pid]


def grade_task(packed: dict) -> tuple:
    """Run on a worker: (result, autograded notebook text or None)."""
    _slot()
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="ag-dask-"))
    try:
        sub = tmp / "submission" / packed["student"] / packed["chapter"]
        sub.mkdir(parents=True)
        for name, data in packed["packed_files"].items():
            (sub / name).write_bytes(data)
        spec = {k: v for k, v in packed.items() if k not in ("packed_files", "packed_name")}
        spec["notebook"] = str(sub / packed["packed_name"])
        # a worker on another machine has no copy of the grading machine's results folder
        spec["binds"] = sandbox.binds_on_this_machine(spec["binds"])
        spec["autograded_dir"] = str(tmp / "autograded")
        res = job.grade_one(spec)
        text = None
        if res.get("autograded"):
            text = pathlib.Path(res["autograded"]).read_text()
        res.pop("autograded", None)
        return res, text
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _store_autograded(res, text, autograded_dir):
    if text is None or not autograded_dir:
        return
    out = pathlib.Path(autograded_dir) / res["student"] / res["chapter"]
    out.mkdir(parents=True, exist_ok=True)
    path = out / ("%s.ipynb" % res["chapter"])
    path.write_text(text)
    res["autograded"] = str(path)


def local_cluster(n_workers: int):
    """A LocalCluster of ``n_workers`` processes with one thread each (one kernel at a time)."""
    from distributed import LocalCluster
    return LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True,
                        dashboard_address=None, host="127.0.0.1")


def run(specs, done, scheduler: str | None = None, n_workers: int = 2, progress=None,
        crashed=None, meanwhile=None) -> None:
    """Grade ``specs`` on a Dask cluster, calling ``done(result)`` in this process as each ends.

    scheduler: the address of an existing scheduler, or None for a local cluster of
               ``n_workers`` workers started (and stopped) here.
    crashed:   ``spec, exception -> result`` for a task that failed on every worker it was tried on.
    meanwhile: run here once every task is submitted, before the first result is taken.
    """
    from distributed import Client, as_completed

    cluster = None
    if scheduler is None:
        cluster = local_cluster(n_workers)
        address = cluster
    else:
        address = scheduler
    client = Client(address, set_as_default=False)
    as_done = as_completed(loop=client.loop)
    try:
        futures = {}
        for spec in (s if isinstance(s, Task) else Task.from_dict(s) for s in specs):
            fut = client.submit(grade_task, pack_spec(spec), key="grade-%s-%s-%s" % (
                spec.student, spec.chapter, spec.sha256[:12]), pure=False)
            futures[fut] = spec
            as_done.add(fut)
        if meanwhile:
            meanwhile()
        for fut in as_done:
            spec = futures[fut]
            try:
                res, text = fut.result()
                _store_autograded(res, text, spec.autograded_dir)
            except Exception as exc:  # noqa: BLE001 - the task failed on every worker it was given
                if crashed is None:
                    raise
                res = crashed(spec, exc)
            done(res)
            if progress:
                progress()
    except BaseException:
        for fut in futures:
            fut.cancel()
        raise
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
