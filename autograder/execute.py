"""Execute a notebook, then the trusted-check harness, in one sandboxed kernel.

Wall-time limits: each cell gets ``min(cell_timeout, time left for the
notebook)``; a cell that overruns is interrupted (``interrupt_mode=message``)
and, if the kernel does not come back within a grace period, the kernel is
killed.  Output kept per cell is capped.  A dead kernel is reported with the
cell that killed it.

Each worker keeps one :class:`Runner` (one event loop) that starts the next sandboxed
kernel while the current submission runs: a fresh kernel still serves exactly one
submission, and the kernel start is off the submission's path.
"""
from __future__ import annotations

import asyncio
import json
import multiprocessing.util as mp_util
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import threading
import time

import nbformat
from jupyter_client.kernelspec import KernelSpec, KernelSpecManager, NoSuchKernel
from jupyter_client.manager import AsyncKernelManager
from nbclient.exceptions import CellTimeoutError, DeadKernelError

from . import sandbox, wire
from .headless import HeadlessClient
from .records import CellStatus, CheckError, CheckErrorKind, Event, EventKind

GRACE = 10.0


SANDBOX_KERNEL = "autograder-sandbox"


class SingleSpecManager(KernelSpecManager):
    """A KernelSpecManager that knows one kernel, ``SANDBOX_KERNEL``: the sandboxed one.

    jupyter_client looks a kernel up by name through its ``kernel_spec_manager``; handing it
    this manager (and that name) is the supported way to launch a kernel from a spec built
    at run time, without installing a kernelspec on disk.
    """

    def __init__(self, spec: KernelSpec, **kw):
        super().__init__(**kw)
        self.spec = spec

    def find_kernel_specs(self) -> dict:
        return {SANDBOX_KERNEL: ""}

    def get_kernel_spec(self, kernel_name: str) -> KernelSpec:
        if kernel_name != SANDBOX_KERNEL:
            raise NoSuchKernel(kernel_name)
        return self.spec


class CappedClient(HeadlessClient):
    """HeadlessClient that caps the output kept per cell."""

    output_cap = 1 << 20

    def __init__(self, *a, **kw):
        super().__init__(*a, **kw)
        self._sizes = {}
        self._cut = set()

    @property
    def capped_cells(self) -> list[int]:
        """Indices of the cells whose output went over the cap (the rest of it was dropped)."""
        return sorted(self._cut)

    def reset_output_cap(self, cell_index: int):
        """Start counting cell ``cell_index``'s output afresh (an index reused by another cell)."""
        self._sizes.pop(cell_index, None)
        self._cut.discard(cell_index)

    def output(self, outs, msg, display_id, cell_index):
        size = len(json.dumps(msg.get("content", {}), default=str))
        total = self._sizes.get(cell_index, 0) + size
        self._sizes[cell_index] = total
        if total > self.output_cap:
            if cell_index not in self._cut:
                self._cut.add(cell_index)
                outs.append(nbformat.v4.new_output(
                    "stream", name="stderr",
                    text="\n[autograder: output of this cell exceeded %d bytes and was dropped]\n" % self.output_cap))
            return None
        return super().output(outs, msg, display_id, cell_index)


class Run:
    """The result of executing one notebook plus its harness."""

    def __init__(self):
        self.cell_status: dict[int, CellStatus] = {}   # cell index -> how it ended
        self.events: list[Event] = []                   # kernel deaths, timeouts, failures
        self.kernel_died_at = None
        self.harness = {}          # grade_id -> raw text or None
        self.harness_error: dict[str, CheckError] = {}  # grade_id -> why there is no result
        self.check_seconds = {}    # grade_id (and grade_id@ref) -> wall seconds of its harness cell
        self.seconds = 0.0
        # wall seconds of kernel_start, notebook, checks, shutdown: where a submission's time goes
        self.phase_seconds: dict[str, float] = {}


def _make_km(workdir: pathlib.Path, limits: sandbox.Limits, uid: int, binds, files,
             sandboxed: bool, home="/home/student", cwd=None, env=None):
    """(kernel manager, its run folder: the ZeroMQ sockets, bound read-write into the sandbox)."""
    run = pathlib.Path(tempfile.mkdtemp(prefix="run", dir=workdir))
    kernel_argv = [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}",
                   "--HistoryManager.enabled=False", "--IPKernelApp.trio_loop=False"]
    if sandboxed:
        if os.geteuid() == 0:
            os.chown(run, uid, uid)
        kenv = sandbox.kernel_env(home, env)
        files = list(files) + sandbox.font_list_files(uid, binds, kenv, limits.as_dict())
        cfg = {"uid": uid, "binds": binds, "rw_binds": [(str(run), str(run))], "files": files,
               "limits": limits.as_dict(), "argv": kernel_argv, "home": home, "mnt": str(workdir / ("mnt-" + run.name)),
               "cwd": cwd or home, "env": kenv, "parent": os.getpid()}
        argv = [sys.executable, "-m", "autograder.launch", json.dumps(cfg), "{connection_file}"]
    else:
        argv = kernel_argv
    spec = KernelSpec(argv=argv, display_name="sandbox", language="python",
                      interrupt_mode="message", env={} if sandboxed else {
                          "MPLBACKEND": "Agg", "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"})
    km = AsyncKernelManager(transport="ipc", ip=str(run / "k"), connection_file=str(run / "kernel.json"),
                            kernel_spec_manager=SingleSpecManager(spec), kernel_name=SANDBOX_KERNEL)
    return km, run


# A second uid per worker slot: the kernel started ahead never shares a uid (and so the
# RLIMIT_NPROC count) with the kernel of the submission being graded.
AHEAD_UID_OFFSET = 10000

# Run in the fresh kernel before any student code: brings the submission's files from the
# run folder into the kernel's HOME and enters the submission's folder. Trusted, and in a
# namespace of its own: it leaves no name in the notebook's.
_ENTER = r'''
def enter(src, dest, names, start):
    import os, shutil, sys
    os.makedirs(dest, exist_ok=True)
    for i, name in enumerate(names):
        shutil.copyfile(os.path.join(src, str(i)), os.path.join(dest, name))
    os.chdir(dest)
    sys.path[:] = [dest if p == start else p for p in sys.path]
enter(%r, %r, %r, %r)
'''


class Kernel:
    """A started sandboxed kernel for one submission, and the folder it owns (removed with it)."""

    def __init__(self, km, folder: pathlib.Path, run: pathlib.Path, home: str):
        self.km, self.folder, self.run, self.home = km, folder, run, home

    def kill(self):
        """SIGKILL the sandbox at once (its pid namespace ends with bwrap); :meth:`close` reaps it."""
        proc = getattr(self.km.provisioner, "process", None) if self.km.provisioner is not None else None
        if proc is not None and proc.poll() is None:
            try:
                proc.kill()
            except OSError:
                pass

    async def close(self):
        try:
            if await self.km.is_alive():
                await self.km.shutdown_kernel(now=True)
        except Exception:  # noqa: BLE001 - already gone
            pass
        shutil.rmtree(self.folder, ignore_errors=True)

    async def enter(self, kc, files, cwd, timeout):
        """Copy the submission's files in and make ``cwd`` the kernel's working folder."""
        inbox = self.run / "in"
        inbox.mkdir(mode=0o755)
        for i, (src, _dest) in enumerate(files):
            shutil.copyfile(src, inbox / str(i))
            os.chmod(inbox / str(i), 0o644)
        names = [os.path.basename(dest) for _src, dest in files]
        code = "exec(compile(%r, '<autograder setup>', 'exec'), {})" % (
            _ENTER % (str(inbox), cwd, names, self.home))
        reply = await kc.execute_interactive(code, silent=True, store_history=False, timeout=timeout,
                                             output_hook=lambda msg: None)
        if reply.get("content", {}).get("status") != "ok":
            raise RuntimeError("the sandbox setup failed in the kernel")
        shutil.rmtree(inbox, ignore_errors=True)


class Runner:
    """One worker's event loop; starts each sandboxed kernel while the previous submission runs.

    A kernel started ahead is student-independent (an empty HOME, the run's binds, limits and
    environment) and serves exactly one submission: it is taken by the next run of this
    worker, which copies its submission's files in before any cell runs, and is killed at the
    end of that run (reaped during the next one, :meth:`close_later`). It runs under the
    slot's second uid.
    """

    def __init__(self, ahead: bool = True):
        self.loop = asyncio.new_event_loop()
        self.ahead = ahead
        self._next = None          # (settings key, task -> Kernel)
        self._turn = 0
        self._closing = []         # kernels killed, being reaped while the next submission runs

    def run(self, coro):
        return self.loop.run_until_complete(coro)

    async def kernel(self, key, start) -> Kernel:
        """The kernel started ahead for ``key``, or a new one; then starts the next one."""
        self._closing = [t for t in self._closing if not t.done()]
        pending, self._next = self._next, None
        kernel = None
        if pending is not None:
            kernel = await _settled(pending[1])
            if kernel is not None and (pending[0] != key or not await kernel.km.is_alive()):
                await kernel.close()
                kernel = None
        if kernel is None:
            kernel = await start(self._uid_turn())
        if self.ahead:
            self._next = (key, self.loop.create_task(start(self._uid_turn())))
        return kernel

    def _uid_turn(self):
        self._turn += 1
        return AHEAD_UID_OFFSET * (self._turn % 2)

    def close_later(self, kernel: Kernel):
        """Kill ``kernel`` now; wait for it to end and remove its folder during the next run
        (the kernel manager polls a dying process every tenth of a second: no one need wait)."""
        kernel.kill()
        self._closing.append(self.loop.create_task(kernel.close()))

    async def settle(self):
        """Let the kernel being started ahead finish launching (nothing left mid-way between runs)."""
        if self._next is not None:
            await asyncio.wait([self._next[1]])

    def close(self):
        pending, self._next = self._next, None
        if self.loop.is_closed() or self.loop.is_running():
            return
        if pending is not None:
            kernel = self.run(_settled(pending[1]))
            if kernel is not None:
                self.run(kernel.close())
        closing, self._closing = self._closing, []
        if closing:
            self.run(asyncio.wait(closing))
        self.loop.close()


async def _settled(task):
    try:
        return await task
    except Exception:  # noqa: BLE001 - a kernel that failed to start ahead is started again in its run
        return None


_RUNNERS: dict = {}


def worker_runner() -> Runner:
    """This process's (and thread's) runner; a forked worker makes its own."""
    key = (os.getpid(), threading.get_ident())
    runner = _RUNNERS.get(key)
    if runner is None:
        for stale in [k for k in _RUNNERS if k[0] != key[0]]:
            del _RUNNERS[stale]          # inherited from the parent process: its kernels are not ours
        runner = _RUNNERS[key] = Runner()
        # a pool worker ends through multiprocessing's exit hook (atexit in a plain process)
        mp_util.Finalize(runner, runner.close, exitpriority=10)
    return runner


async def _start_sandboxed(scratch, limits, uid, binds, env, home="/home/student") -> Kernel:
    folder = pathlib.Path(tempfile.mkdtemp(prefix="ag-kernel-", dir=scratch))
    try:
        os.chmod(folder, 0o711)
        km, run = _make_km(folder, limits, uid, binds, [], True, home=home, cwd=home, env=env)
        await km.start_kernel(stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=str(folder))
    except BaseException:
        shutil.rmtree(folder, ignore_errors=True)
        raise
    return Kernel(km, folder, run, home)


async def _execute(nb, harness_cells, workdir, limits, uid, binds, files, sandboxed, run: Run,
                   skip=(), cwd=None, env=None, followup=None, stdin=None, runner=None):
    """Run the notebook, then the harness cells, in one sandboxed kernel; fills ``run``.

    ``followup(key, stdout_text)`` may return (key, cell) to run next (a check run again
    with dependency proxies); ``stdin(key, prompt)`` answers the kernel's input requests
    during the harness cells (the proxies' questions), returning the reply text.
    With a ``runner`` the sandboxed kernel is the one it started ahead (see :class:`Runner`)."""
    t0 = time.monotonic()
    kernel = None
    if sandboxed and runner is not None:
        try:
            kernel = await _kernel_started_ahead(runner, workdir, limits, uid, binds, env)
        except Exception as exc:  # noqa: BLE001 - reported as the kernel failing, as below
            _kernel_failed(run, harness_cells, exc)
            run.seconds = time.monotonic() - t0
            return run
        km = kernel.km
    else:
        km, _run_dir = _make_km(workdir, limits, uid, binds, files, sandboxed, cwd=cwd, env=env)
    session = _Session(nb, km, workdir, limits, run, t0)
    try:
        async with session.client.async_setup_kernel(stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL):
            if kernel is not None:
                await kernel.enter(session.client.kc, files, cwd or kernel.home, limits.kernel_start_timeout)
            session.phase("kernel_start")
            await session.run_notebook(skip)
            session.phase("notebook")
            await session.run_checks(harness_cells, followup, stdin)
            session.phase("checks")
    except Exception as exc:  # kernel failed to start etc.
        _kernel_failed(run, harness_cells, exc)
    finally:
        await session.close(kernel, runner)
        session.phase("shutdown")
    run.seconds = time.monotonic() - t0
    return run


async def _kernel_started_ahead(runner, workdir, limits, uid, binds, env):
    """The runner's kernel for these settings (started while the previous submission ran)."""
    key = json.dumps([uid, binds, limits.as_dict(), env], sort_keys=True, default=str)
    scratch = str(pathlib.Path(workdir).parent)

    def start(offset):
        return _start_sandboxed(scratch, limits, uid + offset, binds, env)
    return await runner.kernel(key, start)


class _Session:
    """One kernel's run of one submission: the notebook's cells, then the trusted checks."""

    def __init__(self, nb, km, workdir, limits, run: Run, t0: float):
        self.nb, self.km, self.limits, self.run = nb, km, limits, run
        self.client = CappedClient(nb, km=km, timeout=int(limits.cell_timeout), allow_errors=True,
                                   interrupt_on_timeout=True, startup_timeout=int(limits.kernel_start_timeout),
                                   record_timing=False, iopub_timeout=4,
                                   resources={"metadata": {"path": str(workdir)}})
        self.client.output_cap = limits.output_bytes
        self.client.shutdown_kernel = "immediate"
        self.deadline = time.monotonic() + limits.notebook_timeout
        self.dead = False          # the kernel died or was killed: nothing more runs in it
        self._mark = t0

    def phase(self, name):
        """Add the time since the previous phase ended to ``run.phase_seconds[name]``."""
        now = time.monotonic()
        self.run.phase_seconds[name] = self.run.phase_seconds.get(name, 0.0) + now - self._mark
        self._mark = now

    async def run_cell(self, cell, index, timeout) -> CellStatus:
        started = time.monotonic()
        self.client.timeout = max(1, int(timeout))
        try:
            await asyncio.wait_for(self.client.async_execute_cell(cell, index), timeout + GRACE)
        except asyncio.TimeoutError:
            self.run.events.append(Event(EventKind.CELL_KILLED, "cell %d did not stop after %.0f s and an "
                                         "interrupt: kernel killed" % (index, timeout), index))
            self.dead = True
            return CellStatus.TIMEOUT
        except (DeadKernelError, RuntimeError):
            self.dead = True
            return CellStatus.DIED
        except CellTimeoutError:
            return CellStatus.TIMEOUT
        if not await self.km.is_alive():
            self.dead = True
            return CellStatus.DIED
        errors = [o for o in cell.get("outputs", []) if o.get("output_type") == "error"]
        # an interrupt at the deadline reaches the cell as KeyboardInterrupt: a timeout, not an error
        if time.monotonic() - started > timeout - 0.05 and any(o.get("ename") == "KeyboardInterrupt" for o in errors):
            return CellStatus.TIMEOUT
        return CellStatus.ERROR if errors else CellStatus.OK

    async def run_notebook(self, skip=()):
        """Every code cell in order, each within min(cell limit, the notebook's time left)."""
        run, limits = self.run, self.limits
        for index, cell in enumerate(self.nb.cells):
            if cell.cell_type != "code":
                continue
            if index in skip:
                run.cell_status[index] = CellStatus.SKIPPED
                continue
            left = self.deadline - time.monotonic()
            if self.dead or left <= 0:
                run.cell_status[index] = CellStatus.NOT_RUN
                continue
            timeout = min(limits.cell_timeout, left)
            st = run.cell_status[index] = await self.run_cell(cell, index, timeout)
            if st == CellStatus.TIMEOUT:
                run.events.append(
                    Event(EventKind.CELL_TIMEOUT, "cell %d timed out after %.0f s" % (index, timeout), index)
                    if timeout >= limits.cell_timeout else
                    Event(EventKind.NOTEBOOK_TIME_LIMIT, "notebook time limit (%.0f s) reached in cell %d" % (
                        limits.notebook_timeout, index), index))
            if st == CellStatus.DIED:
                run.kernel_died_at = index
                run.events.append(Event(EventKind.KERNEL_DIED, "the kernel died while running cell %d" % index,
                                        index))
        if any(s == CellStatus.NOT_RUN for s in run.cell_status.values()) and not self.dead:
            run.events.append(Event(EventKind.CELLS_NOT_RUN, "cells not run: notebook time limit of %.0f s reached"
                                    % limits.notebook_timeout))
        for index in self.client.capped_cells:
            run.events.append(Event(EventKind.OUTPUT_CAPPED, "cell %d printed more than %d bytes: the rest of "
                                    "its output was dropped" % (index, limits.output_bytes), index))

    async def run_checks(self, harness_cells, followup=None, stdin=None):
        """The harness cells in the same kernel, after the notebook; a followup may queue another."""
        # a check's one result line may be as long as the wire format allows
        self.client.output_cap = max(self.limits.output_bytes, wire.MAX_TEXT + 4096)
        if stdin is not None:
            self.client.kc.allow_stdin = True
        pending = list(harness_cells)
        while pending:
            gid, cell = pending.pop(0)
            if self.dead:
                self.run.harness[gid] = None
                self.run.harness_error[gid] = CheckError(CheckErrorKind.KERNEL_DEAD_BEFORE,
                                                         "the kernel was dead before the check could run")
                continue
            st, text = await self._run_check(gid, cell, stdin)
            if followup is not None and not self.dead and st == CellStatus.OK:
                more = followup(gid, text)
                if more is not None:
                    pending.insert(0, more)

    async def _run_check(self, gid, cell, stdin):
        """One harness cell, appended to the notebook while it runs: (status, its stdout)."""
        run, nb = self.run, self.nb
        started = time.monotonic()
        nb.cells.append(cell)
        self.client.reset_output_cap(len(nb.cells) - 1)
        pump = asyncio.ensure_future(_pump_stdin(self.client.kc, gid, stdin)) if stdin is not None else None
        try:
            st = await self.run_cell(cell, len(nb.cells) - 1, self.limits.check_timeout)
        finally:
            nb.cells.pop()
            if pump is not None:
                pump.cancel()
                try:
                    await pump
                except (asyncio.CancelledError, Exception):
                    pass
        text = "".join(o.get("text", "") for o in cell.outputs
                       if o.get("output_type") == "stream" and o.get("name") == "stdout")
        run.harness[gid] = text
        run.check_seconds[gid] = time.monotonic() - started
        if st == CellStatus.TIMEOUT:
            run.harness_error[gid] = CheckError(CheckErrorKind.TIMEOUT, "the function did not return within "
                                                "%.0f s" % self.limits.check_timeout)
        elif st == CellStatus.DIED:
            run.harness_error[gid] = CheckError(CheckErrorKind.KERNEL_DIED,
                                                "the kernel died while the function was being checked")
            run.events.append(Event(EventKind.CHECK_KILLED_KERNEL, "the kernel died during the trusted check %s"
                                    % gid))
        if os.environ.get("AUTOGRADER_DEBUG"):
            print(cell.outputs)
        else:
            cell.outputs = []
        return st, text

    async def close(self, kernel=None, runner=None):
        """Stop the channels and the kernel (a runner's kernel is killed now and reaped later)."""
        if self.client.kc is not None:
            self.client.kc.stop_channels()
        if kernel is not None:
            runner.close_later(kernel)
            await runner.settle()
            return
        try:
            if await self.km.is_alive():
                await self.km.shutdown_kernel(now=True)
        except Exception:  # noqa: BLE001 - a kernel that is gone already
            pass


def _kernel_failed(run: Run, harness_cells, exc):
    run.events.append(Event(EventKind.KERNEL_FAILURE,
                            "kernel failure: %s: %s" % (type(exc).__name__, str(exc)[:300])))
    for gid, _ in harness_cells:
        run.harness.setdefault(gid, None)
        run.harness_error.setdefault(gid, CheckError(CheckErrorKind.KERNEL_FAILED,
                                                     "the kernel failed (%s)" % type(exc).__name__))


async def _pump_stdin(kc, key, answer):
    """Answer the kernel's input requests of one harness cell (runs beside the cell)."""
    from queue import Empty
    while True:
        try:
            msg = await kc.stdin_channel.get_msg(timeout=0.05)
        except Empty:
            continue
        if msg.get("msg_type") != "input_request":
            continue
        try:
            reply = answer(key, msg.get("content", {}).get("prompt", ""))
        except Exception as exc:  # noqa: BLE001 - a grader fault answers as a failed call
            reply = wire.dumps({"raise": "RuntimeError", "msg": "grader error: %s" % exc})
        kc.input(reply)

