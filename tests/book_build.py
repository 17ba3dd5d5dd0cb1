"""The book, built once per test session and shared by tests/test_book.py and tests/test_browser.py.

It is built with `make book`'s own script into the usual build/book folder, so an unchanged
course comes from the execution cache. Under pytest-xdist every worker asks for it: a file lock
lets the first build and the others reuse the result (then a cached rebuild of a few seconds).
"""

from __future__ import annotations

import fcntl
import importlib.util
import os
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
BOOK_OUT = REPO / "build" / "book"
HTML = BOOK_OUT / "html"
_built: dict = {}


def book_script():
    """book/build.py as a module, loaded from its path under its own name.

    A plain ``import build`` is ambiguous in this suite: tests/corpus/build.py (the adversarial
    corpus) is on sys.path too, and whichever module a worker imports first wins.
    """
    name = "camgeo_book_build"
    if name not in sys.modules:
        spec = importlib.util.spec_from_file_location(name, REPO / "book" / "build.py")
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module
        spec.loader.exec_module(module)
    return sys.modules[name]


def rebuild_book(timeout: int = 900) -> tuple[float, str]:
    """Run the book's build (under the lock); return (seconds, log). Fails on a failed build."""
    BOOK_OUT.mkdir(parents=True, exist_ok=True)
    with open(BOOK_OUT / ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        start = time.perf_counter()
        proc = subprocess.run([sys.executable, str(REPO / "book" / "build.py"), "--out", str(BOOK_OUT)],
                              capture_output=True, text=True, timeout=timeout, cwd=REPO,
                              env=dict(os.environ))
        seconds = time.perf_counter() - start
    log = proc.stdout + proc.stderr
    if proc.returncode:
        raise AssertionError(f"make book failed ({proc.returncode}):\n{log[-6000:]}")
    return seconds, log


def build_book() -> dict:
    """The book of this session: {'html': folder, 'seconds': build time, 'log': text}."""
    if not _built:
        seconds, log = rebuild_book()
        _built.update(html=HTML, seconds=seconds, log=log)
    return _built
