"""Test-suite set-up shared by every test module.

The data layer reads from the local mirror ``../shared/data`` (set before anything imports
camgeo.data) into a throw-away cache, so tests never touch the network nor the user's cache.
"""

import atexit
import os
import shutil
import tempfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
SHARED_DATA = (REPO.parent / "shared" / "data").resolve()

if not os.environ.get("CAMGEO_DATA_MIRROR"):
    os.environ["CAMGEO_DATA_MIRROR"] = str(SHARED_DATA)
if not os.environ.get("CAMGEO_DATA_CACHE"):
    os.environ["CAMGEO_DATA_CACHE"] = tempfile.mkdtemp(prefix="camgeo-cache-")
    atexit.register(shutil.rmtree, os.environ["CAMGEO_DATA_CACHE"], ignore_errors=True)
os.environ.setdefault("MPLBACKEND", "Agg")
# Kernels run two at a time on two cores (pytest -n 2): one BLAS thread each avoids the
# oversubscription that made a thin 280x9 SVD take 1000 times longer on a loaded machine.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")


def chapters():
    """Chapter folders of solutions/ that hold their notebook."""
    return sorted(
        p.name for p in (REPO / "solutions").glob("[0-9][0-9]_*") if (p / f"{p.name}.ipynb").is_file()
    )


@pytest.fixture(scope="session")
def repo():
    return REPO
