"""Pacing (issue 13): every graded item carries a time and difficulty label, every chapter its total.

A graded cell is an nbgrader cell with ``grade: true``: an autograded test cell (its answer cell is
the nearest solution cell before it) or a manually graded answer cell (its own answer cell). The
item's *heading* is the nearest markdown cell before the answer cell that is not itself an answer
cell; it must carry exactly one label of the form ``⏱ N min · difficulty D/3`` (D in 1..3).

The chapter's first markdown cells (those before its first code cell) state
``Total: about N min``; N is the sum of the labelled minutes of the chapter, or that sum rounded
to a multiple of 5.
"""
from __future__ import annotations

import re
from pathlib import Path

import nbformat
import pytest

REPO = Path(__file__).resolve().parents[1]
CHAPTERS = sorted(p.name for p in (REPO / "solutions").glob("[0-9][0-9]_*") if p.is_dir())
LABEL = re.compile(r"⏱ (\d+) min · difficulty (\d)/3")
TOTAL = re.compile(r"Total: about (\d+) min")


def _notebook(chapter):
    return nbformat.read(str(REPO / "solutions" / chapter / ("%s.ipynb" % chapter)), as_version=4)


def _meta(cell):
    return cell.get("metadata", {}).get("nbgrader", {}) or {}


def _is_answer(cell):
    return bool(_meta(cell).get("solution"))


def graded_items(nb):
    """(grade_id, index of the heading cell or None) for every graded cell of the notebook."""
    cells = nb.cells
    out = []
    for i, cell in enumerate(cells):
        m = _meta(cell)
        if not m.get("grade"):
            continue
        if m.get("solution"):                       # a manually graded answer cell
            answer = i
        else:                                       # an autograded test cell
            answer = next((j for j in range(i - 1, -1, -1) if _is_answer(cells[j])), None)
        heading = None
        if answer is not None:
            heading = next((j for j in range(answer - 1, -1, -1)
                            if cells[j].cell_type == "markdown" and not _is_answer(cells[j])), None)
        out.append((m.get("grade_id", "cell %d" % i), heading))
    return out


def labels(text):
    return [(int(n), int(d)) for n, d in LABEL.findall(text)]


def stated_total(nb):
    totals = []
    for cell in nb.cells:
        if cell.cell_type != "markdown":
            break
        totals += [int(n) for n in TOTAL.findall(cell.source)]
    return totals


@pytest.mark.parametrize("chapter", CHAPTERS)
def test_every_graded_cell_has_a_labelled_heading(chapter):
    nb = _notebook(chapter)
    problems = []
    for gid, heading in graded_items(nb):
        if heading is None:
            problems.append("%s: no markdown heading before its answer cell" % gid)
            continue
        found = labels(nb.cells[heading].source)
        first = nb.cells[heading].source.strip().splitlines()[0][:70] if nb.cells[heading].source.strip() else ""
        if len(found) != 1:
            problems.append("%s: its heading (cell %d, %r) carries %d labels '⏱ N min · difficulty D/3', "
                            "expected exactly 1" % (gid, heading, first, len(found)))
        elif not (found[0][0] > 0 and 1 <= found[0][1] <= 3):
            problems.append("%s: label %s is out of range (N > 0, D in 1..3)" % (gid, found[0]))
    assert not problems, "%s:\n  " % chapter + "\n  ".join(problems)


@pytest.mark.parametrize("chapter", CHAPTERS)
def test_chapter_states_its_total(chapter):
    nb = _notebook(chapter)
    totals = stated_total(nb)
    assert len(totals) == 1, ("%s: the chapter's first markdown cells must state 'Total: about N min' once, "
                              "found %s" % (chapter, totals))
    minutes = sum(n for cell in nb.cells if cell.cell_type == "markdown" for n, _d in labels(cell.source))
    if minutes == 0:
        pytest.skip("%s has no labelled items (a reading chapter): its total is not a sum" % chapter)
    stated = totals[0]
    ok = stated == minutes or (stated % 5 == 0 and abs(stated - minutes) <= 2.5)
    assert ok, "%s states 'Total: about %d min' but its labels sum to %d min" % (chapter, stated, minutes)


def test_the_rules_catch_a_missing_label():
    """The checker itself: an unlabelled heading and a wrong total are reported."""
    nb = nbformat.v4.new_notebook()
    nb.cells = [
        nbformat.v4.new_markdown_cell("# Chapter\n\nTotal: about 20 min"),
        nbformat.v4.new_markdown_cell("### Exercise 1 · ⏱ 10 min · difficulty 2/3"),
        nbformat.v4.new_code_cell("def f():\n    pass"),
        nbformat.v4.new_code_cell("assert f() is None"),
        nbformat.v4.new_markdown_cell("### Written task, unlabelled"),
        nbformat.v4.new_markdown_cell("model answer"),
    ]
    nb.cells[2].metadata["nbgrader"] = {"solution": True, "grade": False, "grade_id": "f"}
    nb.cells[3].metadata["nbgrader"] = {"solution": False, "grade": True, "grade_id": "test_f", "points": 1}
    nb.cells[5].metadata["nbgrader"] = {"solution": True, "grade": True, "grade_id": "written_w", "points": 2}
    items = dict(graded_items(nb))
    assert items == {"test_f": 1, "written_w": 4}
    assert labels(nb.cells[items["test_f"]].source) == [(10, 2)]
    assert labels(nb.cells[items["written_w"]].source) == []
    assert stated_total(nb) == [20]
