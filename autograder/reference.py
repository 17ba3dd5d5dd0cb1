"""Reference implementations extracted from a chapter's solution notebook.

``load("01_frames")`` executes, in a fresh module namespace, the code cell tagged
``imports`` and every nbgrader solution code cell of
``solutions/01_frames/01_frames.ipynb`` (in notebook order) and returns the
namespace.  ``load_checks("01_frames")`` imports ``solutions/01_frames/checks.py``
and returns its ``CHECKS`` list.  Runs in the grader's process only: nothing of
this ever enters a student's kernel.
"""
from __future__ import annotations

import functools
import importlib.util
import pathlib
import sys
import types

import nbformat

from .notebook import strip_magics

ROOT = pathlib.Path(__file__).resolve().parent.parent

__all__ = ["load", "load_checks", "solutions_dir", "reference_cells"]


def solutions_dir(solutions_dir=None) -> pathlib.Path:
    """The folder given, else this repository's nbgrader source directory (its nbgrader_config.py)."""
    if solutions_dir is not None:
        return pathlib.Path(solutions_dir)
    return _repository_solutions()


@functools.lru_cache(maxsize=1)
def _repository_solutions() -> pathlib.Path:
    from . import config
    return config.course(ROOT, config.read_file(ROOT)).solutions


def _notebook_path(chapter, sdir):
    return solutions_dir(sdir) / chapter / ("%s.ipynb" % chapter)


def reference_cells(nb):
    """The sources of the cells that build the reference: ``imports`` and solution code cells."""
    out = []
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        tags = cell.get("metadata", {}).get("tags", []) or []
        meta = cell.get("metadata", {}).get("nbgrader", {}) or {}
        if "imports" in tags or meta.get("solution", False):
            out.append(cell.source)
    return out


_CACHE: dict = {}


def load(chapter: str, solutions_dir=None, fresh: bool = False) -> types.ModuleType:
    """Return a module whose attributes are the chapter's reference functions."""
    path = _notebook_path(chapter, solutions_dir).resolve()
    key = (str(path), path.stat().st_mtime_ns)
    if not fresh and key in _CACHE:
        return _CACHE[key]
    nb = nbformat.read(str(path), as_version=4)
    mod = types.ModuleType("reference_%s" % chapter.replace("-", "_"))
    mod.__file__ = str(path)
    for i, src in enumerate(reference_cells(nb)):
        # IPython magics/shell escapes have no meaning in a reference module.
        code = compile(strip_magics(src), "%s[ref cell %d]" % (path.name, i), "exec")
        exec(code, mod.__dict__)
    _CACHE[key] = mod
    return mod


def load_checks(chapter: str, solutions_dir=None) -> list:
    """Import ``solutions/<chapter>/checks.py`` and return its ``CHECKS`` list."""
    path = _notebook_path(chapter, solutions_dir).parent / "checks.py"
    if not path.exists():
        raise FileNotFoundError("no trusted checks for chapter %s: %s is missing" % (chapter, path))
    name = "autograder_checks_%s" % chapter.replace("-", "_")
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    spec.loader.exec_module(mod)
    checks = list(getattr(mod, "CHECKS", []))
    from .checks import Check
    ids = [c.grade_id for c in checks]
    for c in checks:
        if not isinstance(c, Check):
            raise TypeError("%s: CHECKS must hold autograder.checks.Check objects" % path)
    if len(set(ids)) != len(ids):
        raise ValueError("%s: two checks for the same grade_id" % path)
    return checks
