"""The instructor guide's table of points and minutes is the one the chapters give today.

``docs/instructor-guide.md`` carries, between its ``<!-- stats`` markers, the table printed by
``python tests/course_stats.py``; when a chapter gains an exercise or changes its points or
minutes, this test says to paste the new table.
"""
import re

from course_stats import REPO, table


def test_guide_table_matches_the_chapters():
    text = (REPO / "docs" / "instructor-guide.md").read_text()
    m = re.search(r"<!-- stats[^\n]*-->\n(.*?)<!-- /stats -->", text, re.S)
    assert m, "docs/instructor-guide.md lost its stats markers"
    assert m.group(1).strip() == table().strip(), (
        "the guide's table is out of date: run `python tests/course_stats.py` and paste its output "
        "between the stats markers of docs/instructor-guide.md")
