"""Grade exports for learning-management systems, beside nbgrader's own ``nbgrader export``.

``canvas_csv``
    Canvas's gradebook import: the columns ``Student, ID, SIS User ID, SIS Login ID, Section``
    then one column per assignment, ``<chapter>`` (Canvas matches students by ``ID``, the
    Canvas user id, and creates or matches the assignment column by name).  Canvas expects a
    "Points Possible" row first; it is written.
``moodle_csv``
    Moodle's grade import ("Import > CSV file"): ``Participant ID, Full name, Email address``,
    then one column per chapter; map ``Email address`` (or ``Participant ID``) to the user and
    each chapter column to its grade item when importing.  Moodle's offline grading worksheet
    for one assignment takes ``Identifier = Participant <id>``; that column is written too.

Scores are the gradebook's (autograded plus manual grades, minus nbgrader's late penalty), so
exporting after manual grading in the formgrader gives the final marks.  The LMS ids come from
the intake of the download (Canvas user id, Moodle participant id) or from the roster CSV.
"""
from __future__ import annotations

import csv
import pathlib
import warnings


def gradebook_scores(db_url, course_id, chapters):
    """{(student, chapter): (score after late penalty, max score)} from the gradebook."""
    from nbgrader.api import Gradebook, MissingEntry
    out = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with Gradebook(db_url, course_id=course_id) as gb:
            for ch in chapters:
                try:
                    a = gb.find_assignment(ch)
                except MissingEntry:
                    continue
                for sub in a.submissions:
                    out[(sub.student.id, ch)] = (max(0.0, float(sub.score) - float(sub.late_submission_penalty or 0)),
                                                 float(sub.max_score))
    return out


def people(results, roster=None):
    """{student: {"system", "id", "name", "email"}} from the results' LMS ids and the roster."""
    out = {}
    for r in results:
        lms = r.get("lms") or {}
        if lms.get("id") and r["student"] not in out:
            out[r["student"]] = {"system": lms.get("system", ""), "id": lms["id"], "name": lms.get("name", ""),
                                 "email": ""}
    for lms_id, row in (roster or {}).items():
        p = out.setdefault(row["student_id"], {"system": "", "id": lms_id, "name": row.get("name", ""), "email": ""})
        p["name"] = row.get("name") or p["name"]
        p["email"] = row.get("email") or p["email"]
    return out


def _fmt(x):
    return "" if x is None else "%g" % x


def write(out: pathlib.Path, results, scores, chapters, roster=None):
    """Write grades-canvas.csv and grades-moodle.csv into ``out``; returns the paths."""
    who = people(results, roster)
    students = sorted({r["student"] for r in results if not r["student"].startswith("(")} | set(who))
    maxes = {}
    for (_student, ch), (_sc, mx) in scores.items():
        maxes[ch] = max(maxes.get(ch, 0.0), mx)
    for r in results:
        if r.get("max_score"):
            maxes.setdefault(r["chapter"], float(r["max_score"]))
    got = {(r["student"], r["chapter"]): r for r in results}

    def score(s, ch):
        if (s, ch) in scores:
            return scores[(s, ch)][0]
        r = got.get((s, ch))
        return 0.0 if r is not None and r.get("status") in ("ungradeable", "refused", "error") else None

    canvas = out / "grades-canvas.csv"
    with open(canvas, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["Student", "ID", "SIS User ID", "SIS Login ID", "Section"] + list(chapters))
        w.writerow(["    Points Possible", "", "", "", ""] + [_fmt(maxes.get(ch)) for ch in chapters])
        for s in students:
            p = who.get(s, {})
            w.writerow([p.get("name") or s, p.get("id", "") if p.get("system") in ("canvas", "") else "", s, "", ""]
                       + [_fmt(score(s, ch)) for ch in chapters])
    moodle = out / "grades-moodle.csv"
    with open(moodle, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["Identifier", "Participant ID", "ID number", "Full name", "Email address"] + list(chapters))
        for s in students:
            p = who.get(s, {})
            pid = p.get("id", "") if p.get("system") in ("moodle", "") else ""
            w.writerow(["Participant %s" % pid if pid else "", pid, s, p.get("name") or s, p.get("email", "")]
                       + [_fmt(score(s, ch)) for ch in chapters])
    return canvas, moodle
