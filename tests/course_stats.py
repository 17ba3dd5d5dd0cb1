"""What each chapter asks of a student, counted from the source notebooks (for the instructor guide).

``python tests/course_stats.py`` prints the Markdown table that ``docs/instructor-guide.md``
carries; ``tests/test_instructor_guide.py`` fails when the two disagree, so the guide's points
and minutes follow the chapters.

Kinds, by the graded item's name: ``derive_*`` a derivation graded symbolically, ``quick_*`` a
quick check, ``written_*`` (a manually graded answer cell) a written task graded by hand, any other
function an implementation exercise.
"""
from __future__ import annotations

import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from test_pacing import CHAPTERS, REPO, _meta, _notebook, graded_items, labels  # noqa: E402, F401 - REPO: re-exported for test_instructor_guide.py


def chapter_stats(chapter) -> dict:
    nb = _notebook(chapter)
    s = {"exercises": 0, "derivations": 0, "quick": 0, "written": 0, "auto_points": 0.0,
         "manual_points": 0.0, "minutes": 0}
    headings = set()
    for cell in nb.cells:
        m = _meta(cell)
        if not m.get("grade"):
            continue
        pts = float(m.get("points", 0) or 0)
        gid = m.get("grade_id", "")
        if m.get("solution"):
            s["written"] += 1
            s["manual_points"] += pts
            continue
        s["auto_points"] += pts
        name = gid[len("test_"):] if gid.startswith("test_") else gid
        kind = "derivations" if name.startswith("derive_") else "quick" if name.startswith("quick_") else "exercises"
        s[kind] += 1
    for _gid, heading in graded_items(nb):
        if heading is not None and heading not in headings:
            headings.add(heading)
            s["minutes"] += sum(n for n, _d in labels(nb.cells[heading].source))
    return s


def table() -> str:
    rows = ["| chapter | exercises | derivations | quick checks | written tasks | points (auto + by hand) | minutes |",
            "| --- | ---: | ---: | ---: | ---: | ---: | ---: |"]
    tot = dict.fromkeys(("exercises", "derivations", "quick", "written", "auto_points", "manual_points", "minutes"), 0)
    for ch in CHAPTERS:
        s = chapter_stats(ch)
        for k in tot:
            tot[k] += s[k]
        rows.append("| `%s` | %d | %d | %d | %d | %g + %g | %d |" % (
            ch, s["exercises"], s["derivations"], s["quick"], s["written"], s["auto_points"],
            s["manual_points"], s["minutes"]))
    rows.append("| all | %d | %d | %d | %d | %g + %g | %d (%.0f h) |" % (
        tot["exercises"], tot["derivations"], tot["quick"], tot["written"], tot["auto_points"],
        tot["manual_points"], tot["minutes"], tot["minutes"] / 60))
    return "\n".join(rows)


if __name__ == "__main__":
    print(table())
