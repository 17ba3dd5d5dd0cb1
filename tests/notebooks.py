"""Reading and executing chapter notebooks for the tests."""

from __future__ import annotations

import time
from pathlib import Path

import nbformat

from autograder.headless import HeadlessClient

REPO = Path(__file__).resolve().parent.parent


def source_path(chapter: str) -> Path:
    return REPO / "solutions" / chapter / f"{chapter}.ipynb"


def release_path(chapter: str) -> Path:
    return REPO / "notebooks" / chapter / f"{chapter}.ipynb"


def nbgrader_meta(cell) -> dict:
    return cell.get("metadata", {}).get("nbgrader", {})


def is_test_cell(cell) -> bool:
    meta = nbgrader_meta(cell)
    return cell.cell_type == "code" and bool(meta.get("grade")) and not meta.get("solution")


def is_solution_cell(cell) -> bool:
    return bool(nbgrader_meta(cell).get("solution"))


def tags(cell) -> list[str]:
    return list(cell.get("metadata", {}).get("tags", []))


def execute(path: Path, allow_errors: bool, timeout: int = 120):
    """Execute a notebook in its own folder; return (executed notebook, seconds)."""
    nb = nbformat.read(path, as_version=4)
    client = HeadlessClient(
        nb, timeout=timeout, kernel_name="python3", allow_errors=allow_errors,
        resources={"metadata": {"path": str(path.parent)}},
    )
    start = time.perf_counter()
    client.execute()
    return nb, time.perf_counter() - start


def errors(cell) -> list[dict]:
    return [out for out in cell.get("outputs", []) if out.get("output_type") == "error"]
