"""A worker's Runner: a finished submission's kernel is killed at once and reaped later.

Waiting for the kernel manager to see a dying kernel end costs each submission about a tenth
of a second of nothing; the kill itself must not wait, or a student's leftover threads would
run on between submissions.
"""
import asyncio
import os
import shutil
import tempfile
import time

import pytest

from autograder import execute, sandbox

pytestmark = pytest.mark.skipif(not sandbox.available()[0],
                                reason="bubblewrap unavailable: %s" % sandbox.available()[1])


@pytest.fixture
def scratch():
    # in /tmp, not pytest's tmp_path: the sandbox uid must traverse the kernel's folder
    d = tempfile.mkdtemp(prefix="ag-test-runner-")
    os.chmod(d, 0o711)
    yield d
    shutil.rmtree(d, ignore_errors=True)


def test_close_later_kills_now_and_the_runner_reaps_it(scratch):
    runner = execute.Runner(ahead=False)
    kernel = runner.run(execute._start_sandboxed(scratch, sandbox.Limits(), sandbox.BASE_UID + 7,
                                                 sandbox.default_ro_binds(), None))
    proc = kernel.km.provisioner.process
    assert proc.poll() is None, "the kernel did not start"
    runner.close_later(kernel)
    deadline = time.monotonic() + 2.0
    while proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    assert proc.poll() is not None, "the kernel was left running after its submission"
    assert kernel.folder.exists(), "the folder goes with the reaping, not with the kill"
    runner.close()
    assert not kernel.folder.exists(), "the runner's close must reap the kernels it was still closing"


def test_the_next_kernel_reaps_the_previous_one(scratch):
    runner = execute.Runner(ahead=False)

    def start(offset):
        return execute._start_sandboxed(scratch, sandbox.Limits(), sandbox.BASE_UID + 8 + offset,
                                        sandbox.default_ro_binds(), None)
    first = runner.run(runner.kernel("k", start))
    runner.close_later(first)
    second = runner.run(runner.kernel("k", start))
    # the next submission runs on the same loop: the first kernel is reaped meanwhile
    runner.run(asyncio.sleep(1.0))
    assert not first.folder.exists()
    runner.close_later(second)
    runner.close()
    assert not second.folder.exists()
