"""The student release is generated from solutions/, is up to date, and leaks nothing."""

import re
import subprocess
import sys

import nbformat
import pytest

from conftest import REPO, chapters
from notebooks import is_solution_cell, is_test_cell, nbgrader_meta, release_path, source_path, tags

MARKERS = re.compile(r"BEGIN SOLUTION|END SOLUTION|BEGIN HIDDEN TESTS|END HIDDEN TESTS")


def _between(source: str, begin: str, end: str) -> list[str]:
    """Meaningful lines inside every begin/end region of a cell."""
    lines, inside = [], False
    for line in source.splitlines():
        if begin in line:
            inside = True
        elif end in line:
            inside = False
        elif inside and len(line.strip()) > 12 and not line.strip().startswith("#"):
            lines.append(line.strip())
    return lines


def _outside_secrets(nb) -> list[str]:
    """Lines of a source notebook outside every solution and hidden-test region."""
    lines = []
    for cell in nb.cells:
        inside = False
        for line in cell.source.splitlines():
            if "BEGIN SOLUTION" in line or "BEGIN HIDDEN TESTS" in line:
                inside = True
            elif "END SOLUTION" in line or "END HIDDEN TESTS" in line:
                inside = False
            elif not inside:
                lines.append(line)
    return lines


@pytest.fixture(scope="module")
def fresh_release(tmp_path_factory):
    """Regenerate every chapter into a temporary release folder with nbgrader."""
    out = tmp_path_factory.mktemp("release")
    for chapter in chapters():
        subprocess.run(
            [sys.executable, "-m", "nbgrader", "generate_assignment", chapter, "--force", "--no-db",
             "--log-level=WARN", f"--CourseDirectory.release_directory={out}"],
            cwd=REPO, check=True, capture_output=True,
        )
    return out


def test_release_is_up_to_date(fresh_release):
    committed = sorted(p.relative_to(REPO / "notebooks") for p in (REPO / "notebooks").rglob("*") if p.is_file())
    expected = sorted(p.relative_to(fresh_release) for p in fresh_release.rglob("*") if p.is_file())
    assert committed == expected, "notebooks/ has other files than `make release` makes: run `make release`"
    stale = [str(p) for p in expected if (REPO / "notebooks" / p).read_bytes() != (fresh_release / p).read_bytes()]
    assert not stale, f"stale release notebooks (run `make release`): {stale}"


@pytest.mark.parametrize("chapter", chapters())
def test_release_carries_no_solution_nor_hidden_test(chapter):
    text = release_path(chapter).read_text()
    assert not MARKERS.search(text), "solution or hidden-test markers in the release"
    assert not (REPO / "notebooks" / chapter / "checks.py").exists(), "trusted checks must never be released"
    release = nbformat.read(release_path(chapter), as_version=4)
    release_lines = {line.strip() for c in release.cells for line in c.source.splitlines()}
    source = nbformat.read(source_path(chapter), as_version=4)
    # A secret line that also stands in the source's public text (say `except ValueError:`)
    # proves nothing; any other secret line found in the release is a leak.
    public = {line.strip() for line in _outside_secrets(source)}
    for cell in source.cells:
        secret = _between(cell.source, "BEGIN SOLUTION", "END SOLUTION")
        secret += _between(cell.source, "BEGIN HIDDEN TESTS", "END HIDDEN TESTS")
        leaked = [line for line in secret if line in release_lines and line not in public]
        assert not leaked, f"{cell.get('id')}: solution/hidden lines in the release: {leaked[:3]}"


@pytest.mark.parametrize("chapter", chapters())
def test_source_notebook_is_stored_without_outputs(chapter):
    nb = nbformat.read(source_path(chapter), as_version=4)
    dirty = [c.get("id") for c in nb.cells if c.cell_type == "code" and (c.outputs or c.execution_count)]
    assert not dirty, f"cells stored with outputs (run `make clean-outputs`): {dirty}"


@pytest.mark.parametrize("chapter", chapters())
def test_notebook_follows_the_chapter_contract(chapter):
    """The structure CONTRIBUTING.md promises the grader and the reference loader."""
    nb = nbformat.read(source_path(chapter), as_version=4)
    nbformat.validate(nb)
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert code and "imports" in tags(code[0]), "the first code cell must be tagged 'imports'"
    assert sum("imports" in tags(c) for c in code) == 1, "exactly one cell is tagged 'imports'"
    ids = [nbgrader_meta(c)["grade_id"] for c in nb.cells if nbgrader_meta(c)]
    assert len(ids) == len(set(ids)), f"duplicate grade_id: {sorted(ids)}"
    cell_ids = [c.get("id") for c in nb.cells]
    assert len(cell_ids) == len(set(cell_ids)), "duplicate cell ids"
    answers = {nbgrader_meta(c)["grade_id"]: c for c in code if is_solution_cell(c)}
    for grade_id, cell in answers.items():
        assert re.search(rf"^def {re.escape(grade_id)}\(", cell.source, re.M), \
            f"answer cell {grade_id} must define a function of the same name"
        assert "BEGIN SOLUTION" in cell.source, f"answer cell {grade_id} has no solution region"
    for cell in code:
        if is_test_cell(cell) and nbgrader_meta(cell).get("points", 0) > 0:
            grade_id = nbgrader_meta(cell)["grade_id"]
            assert grade_id.startswith("test_") and grade_id[5:] in answers, \
                f"test cell {grade_id} must be named test_<function> after an answer cell"
            visible = cell.source.split("### BEGIN HIDDEN TESTS")[0]
            assert "assert" in visible or "raises" in visible, f"{grade_id} has no visible test"
