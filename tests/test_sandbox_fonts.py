"""matplotlib's font list: built once per grading process, copied into every sandboxed kernel.

Each kernel has a fresh HOME; without the copy every submission's first plot import scans
every font file again (a quarter of a second of each submission's kernel time).
"""
import json
import os
import sys

import pytest

from autograder import sandbox

pytestmark = pytest.mark.skipif(not sandbox.available()[0],
                                reason="bubblewrap unavailable: %s" % sandbox.available()[1])

IMPORT_MATPLOTLIB = ("import logging; logging.basicConfig(level=logging.INFO); "
                     "import matplotlib.font_manager as fm; print(len(fm.fontManager.ttflist))")


def _kernel_like(files, code):
    """Run ``code`` in a sandbox configured as a kernel is (binds, environment, limits)."""
    return sandbox.run_sandboxed([sys.executable, "-c", code], sandbox.BASE_UID, sandbox.default_ro_binds(),
                                 sandbox.kernel_env("/home/student"), sandbox.Limits().as_dict(), files=files,
                                 timeout=120)


def test_font_list_is_built_once_and_lands_in_mplconfigdir():
    binds, env = sandbox.default_ro_binds(), sandbox.kernel_env("/home/student")
    first = sandbox.font_list_files(sandbox.BASE_UID, binds, env, sandbox.Limits().as_dict())
    assert first, "no font list was built (is matplotlib installed in the environment?)"
    (host, dest), = first
    assert os.path.dirname(dest) == env["MPLCONFIGDIR"], "the copy must go where the kernel's matplotlib looks"
    assert json.load(open(host))["ttflist"], "the font list holds no font"
    again = sandbox.font_list_files(sandbox.BASE_UID, binds, env, sandbox.Limits().as_dict())
    assert again == first, "a second kernel of this process must reuse the list, not build another"


def test_a_kernel_with_the_copy_does_not_scan_the_fonts_again():
    files = sandbox.font_list_files(sandbox.BASE_UID, sandbox.default_ro_binds(),
                                    sandbox.kernel_env("/home/student"), sandbox.Limits().as_dict())
    without = _kernel_like([], IMPORT_MATPLOTLIB)
    assert without.returncode == 0, without.stderr[-800:]
    # the control: a fresh HOME builds the list, so the check below can fail
    assert "generated new fontManager" in without.stderr
    with_copy = _kernel_like([list(f) for f in files], IMPORT_MATPLOTLIB)
    assert with_copy.returncode == 0, with_copy.stderr[-800:]
    assert "generated new fontManager" not in with_copy.stderr, "the kernel rebuilt the font list"
    assert with_copy.stdout.strip() == without.stdout.strip(), "the copied list must hold the fonts a kernel sees"
