"""The similarity report (issue 15): precision and recall on a generated class, and report.html.

The class (tests/corpus/similar_class.py): 25 honest students whose answers are written in
five structurally different ways per exercise (two share at most one of four answers),
6 copies of honest students (renamed variables, reordered statements, comments, an extra
line) and 4 near-copies of the reference.
"""
import json
import pathlib
import subprocess
import sys

import nbformat
import pytest

from autograder import sandbox, similarity

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "corpus"))
import chain  # noqa: E402
import similar_class  # noqa: E402

needs_sandbox = pytest.mark.skipif(not sandbox.available()[0],
                                   reason="bubblewrap unavailable: %s" % sandbox.available()[1])


def _measure(threshold):
    answers, true, sol = similar_class.make()
    pairs = similarity.compare_class(answers, similar_class.template(), sol, threshold=threshold)
    flagged = {frozenset((p["a"], p["b"])) for p in pairs}
    tp = len(flagged & true)
    return (tp / len(flagged) if flagged else 1.0), tp / len(true), answers, true


def test_generated_class_is_as_described():
    answers, true, _sol = similar_class.make()
    honest = [s for s in answers if s.startswith("honest_")]
    assert len(honest) >= 20
    assert sum(1 for s in answers if s.startswith("copy_of_")) >= 5
    assert sum(1 for p in true if "(reference)" in p) >= 4
    # honest students share at most one answer verbatim
    for i, a in enumerate(honest):
        for b in honest[i + 1:]:
            assert sum(answers[a][f] == answers[b][f] for f in similar_class.ORDER) <= 1


def test_precision_and_recall_at_the_default_threshold():
    precision, recall, _a, _t = _measure(similarity.DEFAULT_THRESHOLD)
    assert precision == 1.0 and recall == 1.0, (precision, recall)


def test_renaming_and_reordering_do_not_hide_a_copy():
    src = similar_class.V_TP[1]
    copy = similar_class.reorder_and_comment(similar_class.rename(src))
    assert copy != src
    a, b = similarity.fingerprints(src), similarity.fingerprints(copy)
    assert len(a & b) / len(a | b) > 0.5
    assert similarity.tokens("x = 1  # c\n") == similarity.tokens("renamed = 1\n\n")


def test_template_alone_is_never_similar():
    tmpl = similar_class.template()
    answers = {"blank1": dict(tmpl), "blank2": dict(tmpl), "honest": similar_class.honest(1, 2)}
    assert similarity.compare_class(answers, tmpl, threshold=0.01) == []


@needs_sandbox
def test_report_html_side_by_side(tmp_path):
    course = chain.make_course(tmp_path / "course")
    rel = course / "notebooks" / chain.CHAPTER / ("%s.ipynb" % chain.CHAPTER)
    answers, _true, _sol = similar_class.make()
    subs = tmp_path / "subs"
    picks = {s: answers[s] for s in ("honest_01", "copy_of_honest_01", "honest_23", "refcopy_renamed")}
    picks["blank_a"] = picks["blank_b"] = None
    for student, ans in picks.items():
        nb = nbformat.read(str(rel), as_version=4)
        if ans:
            for c in nb.cells:
                gid = (c.metadata.get("nbgrader") or {}).get("grade_id")
                if gid in ans:
                    c.source = ans[gid]
        (subs / student / chain.CHAPTER).mkdir(parents=True)
        nbformat.write(nb, str(subs / student / chain.CHAPTER / ("%s.ipynb" % chain.CHAPTER)))
    r = subprocess.run([sys.executable, "-m", "autograder", "grade", str(subs), "--out", str(tmp_path / "res"),
                        "--course-dir", str(course), "--jobs", "2", "--quiet", "--no-feedback"],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    page = (tmp_path / "res" / "report.html").read_text()
    assert "Similar answers" in page and "<table class='sbs'>" in page
    sim = json.loads((tmp_path / "res" / "results.json").read_text())["similarity"][chain.CHAPTER]
    pairs = {frozenset((p["a"], p["b"])) for p in sim}
    assert pairs == {frozenset(("honest_01", "copy_of_honest_01")), frozenset(("refcopy_renamed", "(reference)"))}, sim
    assert "copy_of_honest_01" in page and "(reference)" in page
    assert "copy_of_honest_01" in (tmp_path / "res" / "report.md").read_text()
    # the threshold is a setting: at 0 the section is off
    r = subprocess.run([sys.executable, "-m", "autograder", "grade", str(subs), "--out", str(tmp_path / "res2"),
                        "--course-dir", str(course), "--quiet", "--no-feedback", "--similarity-threshold", "0",
                        "--gradebook", str(tmp_path / "gb2.db")], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert "Similar answers" not in (tmp_path / "res2" / "report.html").read_text()
