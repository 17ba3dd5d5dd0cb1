"""Every chapter runs: solutions pass their own tests quickly, releases run and score zero."""

import pytest

from conftest import chapters
from notebooks import errors, execute, is_solution_cell, is_test_cell, release_path, source_path, tags

# DEVELOPERS.md: "every solution notebook runs top to bottom in well under a minute on 2 cores".
SOLUTION_SECONDS = 60.0


@pytest.mark.notebook
@pytest.mark.parametrize("chapter", chapters())
def test_solution_notebook_runs_with_all_tests_passing(chapter):
    nb, seconds = execute(source_path(chapter), allow_errors=False)
    print(f"{chapter}: solution notebook ran in {seconds:.1f} s")
    assert seconds < SOLUTION_SECONDS, f"{chapter} took {seconds:.1f} s, the budget is {SOLUTION_SECONDS} s"


@pytest.mark.notebook
@pytest.mark.parametrize("chapter", chapters())
def test_release_notebook_runs_and_its_autograded_tests_fail(chapter):
    path = release_path(chapter)
    assert path.is_file(), f"{path} is missing: run `make release`"
    nb, _ = execute(path, allow_errors=True)
    problems = []
    for index, cell in enumerate(nb.cells):
        if cell.cell_type != "code":
            continue
        errs = errors(cell)
        where = f"cell {index} ({cell.get('id')})"
        if is_test_cell(cell):
            if cell.metadata["nbgrader"].get("points", 0) > 0 and not errs:
                problems.append(f"{where}: autograded test passes on the blank release")
        elif "uses-exercises" in tags(cell):
            bad = [e["ename"] for e in errs if e["ename"] != "NotImplementedError"]
            if bad:
                problems.append(f"{where} (uses-exercises) failed with {bad}, only NotImplementedError is allowed")
        elif errs:
            kind = "answer cell" if is_solution_cell(cell) else "cell"
            problems.append(f"{where}: {kind} failed in the release with {errs[0]['ename']}: {errs[0]['evalue'][:200]}")
    assert not problems, "\n".join(problems)
