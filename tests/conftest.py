"""Test-suite set-up shared by every test module.

Where the data tests get real data from (set before anything imports camgeo.data):

1. ``CAMGEO_DATA_MIRROR`` when you set it (a folder laid out as ``<mirror>/<dataset>/<path>``);
2. else the local mirror ``../shared/data`` beside the repository, when that folder exists;
3. else the network: files are downloaded (URL and sha256 from ``data/registry.csv``);
4. offline with no mirror, a test that needs data is skipped with a message naming
   ``CAMGEO_DATA_MIRROR``, instead of failing.

Downloads and copies go to a throw-away cache (``CAMGEO_DATA_CACHE``, a temporary folder unless
set), so tests never touch the user's cache.
"""

import atexit
import os
import shutil
import socket
import tempfile
from pathlib import Path
from urllib.parse import urlparse

import pytest

REPO = Path(__file__).resolve().parent.parent
# CAMGEO_TEST_SHARED_DATA lets the tests of this file pretend to be a fresh clone elsewhere
SHARED_DATA = Path(os.environ.get("CAMGEO_TEST_SHARED_DATA") or (REPO.parent / "shared" / "data")).resolve()
MIRROR_ENV = "CAMGEO_DATA_MIRROR"
OFFLINE_MESSAGE = (
    "needs real data: no local mirror (../shared/data does not exist and %s is not set) and the "
    "data host is unreachable; set %s to a folder laid out as <mirror>/<dataset>/<path>, or go online"
    % (MIRROR_ENV, MIRROR_ENV))


def _data_host():
    try:
        with open(REPO / "data" / "registry.csv", encoding="utf-8") as f:
            next(f)
            url = next(f).split(",")[2]
        return urlparse(url).hostname
    except (OSError, StopIteration, IndexError):
        return None


def online(host=None, timeout=3.0):
    """Whether the data host answers on port 443 (CAMGEO_TEST_NETWORK=on|off forces it)."""
    forced = os.environ.get("CAMGEO_TEST_NETWORK")
    if forced in ("on", "off"):
        return forced == "on"
    host = host or _data_host()
    if not host:
        return False
    try:
        socket.create_connection((host, 443), timeout=timeout).close()
        return True
    except OSError:
        return False


def data_source(env=os.environ, shared=SHARED_DATA, is_online=online):
    """'mirror', 'download' or 'offline'; sets ``env[CAMGEO_DATA_MIRROR]`` to ``shared`` when used."""
    if env.get(MIRROR_ENV):
        return "mirror"
    if shared.is_dir():
        env[MIRROR_ENV] = str(shared)
        return "mirror"
    return "download" if is_online() else "offline"


DATA_SOURCE = data_source()
if not os.environ.get("CAMGEO_DATA_CACHE"):
    os.environ["CAMGEO_DATA_CACHE"] = tempfile.mkdtemp(prefix="camgeo-cache-")
    atexit.register(shutil.rmtree, os.environ["CAMGEO_DATA_CACHE"], ignore_errors=True)
os.environ.setdefault("MPLBACKEND", "Agg")
# Kernels run two at a time on two cores (pytest -n 2): one BLAS thread each avoids the
# oversubscription that made a thin 280x9 SVD take 1000 times longer on a loaded machine.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

# what a test that could not get its data fails with (camgeo.data.DataError, a notebook cell
# that raised it, a test reading the mirror folder directly)
_DATA_FAILURES = ("could not download", "not found in the local mirror", "DataError", str(SHARED_DATA))


def _is_data_failure(text):
    return any(s in text for s in _DATA_FAILURES)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    rep = outcome.get_result()
    if not rep.failed or call.excinfo is None or (DATA_SOURCE == "mirror" and SHARED_DATA.is_dir()):
        return
    text = "%s\n%s" % (call.excinfo.exconly(), rep.longreprtext[-20000:])
    if DATA_SOURCE == "offline" and _is_data_failure(text):
        rep.outcome = "skipped"
        rep.longrepr = (str(item.path), item.location[1] or 0, "Skipped: " + OFFLINE_MESSAGE)
    elif not SHARED_DATA.is_dir() and str(SHARED_DATA) in text and "No such file" in text:
        # a test that compares against the mirror's own files (SHA256SUMS, a copy of it)
        rep.outcome = "skipped"
        rep.longrepr = (str(item.path), item.location[1] or 0,
                        "Skipped: needs the local mirror ../shared/data or %s" % MIRROR_ENV)


def pytest_report_header(config):
    return "camgeo data: %s%s" % (DATA_SOURCE, " (%s)" % os.environ[MIRROR_ENV] if DATA_SOURCE == "mirror" else "")


def chapters():
    """Chapter folders of solutions/ that hold their notebook."""
    return sorted(
        p.name for p in (REPO / "solutions").glob("[0-9][0-9]_*") if (p / f"{p.name}.ipynb").is_file()
    )


@pytest.fixture(scope="session")
def repo():
    return REPO
