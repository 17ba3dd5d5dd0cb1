"""LMS intake and export on generated downloads (no grading, no sandbox: fast).

Canvas's "Download submissions" names each file ``<name>[_LATE]_<user id>_<submission id>_<file>``
(a resubmission under the same file name gets ``-1``, ``-2``...); Moodle's "Download all
submissions" gives ``<Full Name>_<participant id>_assignsubmission_file_/<file>`` (or flat).
"""
import csv
import datetime
import sys
import zipfile
from pathlib import Path

import nbformat
import pytest

from autograder import intake, lms

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "corpus"))
import synth  # noqa: E402

CH = synth.CHAPTER


@pytest.fixture(scope="module")
def nbtext():
    nb = synth.source_notebook()
    return nbformat.writes(nb).encode()


@pytest.fixture(scope="module")
def chapter_ids():
    nb = synth.source_notebook()
    return {CH: {c.metadata["nbgrader"]["grade_id"] for c in nb.cells if "nbgrader" in c.metadata},
            "91_other": {"other_cell"}}


def _zip(path, entries):
    with zipfile.ZipFile(path, "w") as zf:
        for name, data, when in entries:
            info = zipfile.ZipInfo(name, date_time=when)
            zf.writestr(info, data)
    return path


def _by(items):
    return {(it.student, it.chapter): it for it in items if not it.refused}


def test_student_ids():
    assert intake.student_id("café") == ("café", "")
    assert intake.student_id("Jane Doe")[0] == "Jane_Doe" and "mapped" in intake.student_id("Jane Doe")[1]
    assert intake.student_id("Zoë.Ångström@uni.example")[0] == "Zoë.Ångström@uni.example"
    assert intake.student_id("cafe\u0301")[0] == "café"          # NFC: one id for both spellings
    for bad in ("bad id!", "../x", "-x", "a/b", "x" * 65, "", "Jane Doe_2"):
        with pytest.raises(intake.Refused):
            intake.student_id(bad)


def test_canvas_download(tmp_path, nbtext, chapter_ids):
    early, late = (2026, 1, 9, 10, 0, 0), (2026, 1, 11, 9, 30, 0)
    z = _zip(tmp_path / "submissions.zip", [
        ("doejane_1001_5001_%s.ipynb" % CH, b"{}", early),                  # first attempt
        ("doejane_1001_5009_%s-1.ipynb" % CH, nbtext, late),                 # resubmission: counts
        ("smithbob_LATE_1002_5002_%s.ipynb" % CH, nbtext, late),             # Canvas's late flag
        ("leeann_1003_5003_Submission.ipynb", nbtext, early),                # renamed: found by its cells
        ("ghost_1999_5004_%s.ipynb" % CH, nbtext, early),                    # not in the roster
        ("doejane_1001_5001_notes.txt", b"hi", early),
    ])
    roster = tmp_path / "roster.csv"
    roster.write_text("lms_id,student_id,name,email\n1001,jdoe,Jane Doe,jane@uni.example\n"
                      "1002,bsmith,Bob Smith,bob@uni.example\n1003,alee,Ann Lee,ann@uni.example\n", encoding="utf-8")
    items, layout = intake.collect(z, [CH], chapter_ids, tmp_path / "inbox", intake.read_roster(roster))
    assert layout == "canvas"
    got = _by(items)
    assert set(got) == {("jdoe", CH), ("bsmith", CH), ("alee", CH)}
    jane = got[("jdoe", CH)]
    assert jane.source.endswith("-1.ipynb") and jane.path.read_bytes() == nbtext
    assert any("latest" in n for n in jane.notes) and jane.lms == {"system": "canvas", "id": "1001",
                                                                   "name": "doejane", "submission_id": "5009"}
    assert got[("bsmith", CH)].lms_late is True and jane.lms_late is False
    # the zip's file time (local time, as zip files keep it) is the submission time
    assert got[("bsmith", CH)].timestamp == datetime.datetime(*late).astimezone(datetime.timezone.utc)
    assert any("renamed" in n for n in got[("alee", CH)].notes)
    refused = [it for it in items if it.refused]
    assert any("1999" in it.refused and "roster" in it.refused for it in refused)
    assert any("notes.txt" in it.source and "not a notebook" in it.refused for it in refused)


def test_canvas_without_roster_uses_the_canvas_id(tmp_path, nbtext, chapter_ids):
    z = _zip(tmp_path / "s.zip", [("full1_1002_51002_%s.ipynb" % CH, nbtext, (2026, 1, 1, 0, 0, 0)),
                                  ("full1_LATE_1002_51003_%s-2.ipynb" % CH, nbtext, (2026, 1, 2, 0, 0, 0))])
    items, layout = intake.collect(z, [CH], chapter_ids, tmp_path / "inbox")
    got = _by(items)
    assert layout == "canvas" and list(got) == [("1002", CH)]      # one person, not two
    assert got[("1002", CH)].source.endswith("-2.ipynb") and got[("1002", CH)].lms_late


@pytest.mark.parametrize("folders", [True, False])
def test_moodle_download(tmp_path, nbtext, chapter_ids, folders):
    sep = "/" if folders else ""
    z = _zip(tmp_path / "moodle.zip", [
        ("Jane Doe_123456_assignsubmission_file_%s%s.ipynb" % (sep, CH), b"{}", (2026, 1, 9, 8, 0, 0)),
        ("Jane Doe_123456_assignsubmission_file_%s%s (1).ipynb" % (sep, CH), nbtext, (2026, 1, 10, 8, 0, 0)),
        ("José Núñez_123457_assignsubmission_file_%s%s.ipynb" % (sep, CH), nbtext, (2026, 1, 9, 8, 0, 0)),
        ("Ann Lee_123458_assignsubmission_file_%sMy work.ipynb" % sep, nbtext, (2026, 1, 9, 8, 0, 0)),
        ("Ann Lee_123458_assignsubmission_onlinetext_%sonlinetext.html" % sep, b"<p>hi</p>", (2026, 1, 9, 8, 0, 0)),
    ])
    items, layout = intake.collect(z, [CH], chapter_ids, tmp_path / "inbox")
    assert layout == "moodle"
    got = _by(items)
    assert set(got) == {("123456", CH), ("123457", CH), ("123458", CH)}
    assert got[("123456", CH)].path.read_bytes() == nbtext          # the newest file counts
    assert got[("123457", CH)].lms["name"] == "José Núñez"
    assert got[("123456", CH)].timestamp == datetime.datetime(2026, 1, 10, 8, 0, 0).astimezone(datetime.timezone.utc)
    roster = {"123456": {"student_id": "jdoe", "name": "", "email": ""},
              "123457": {"student_id": "jnunez", "name": "", "email": ""}}
    items, _ = intake.collect(z, [CH], chapter_ids, tmp_path / "inbox2", roster)
    got = _by(items)
    assert set(got) == {("jdoe", CH), ("jnunez", CH)}
    assert any("123458" in it.refused for it in items if it.refused)


def test_nbgrader_layout_every_folder_accounted_for(tmp_path, nbtext, chapter_ids):
    subs = tmp_path / "submitted"
    for sid, name in (("alice", CH + ".ipynb"), ("Jane Doe", CH + ".ipynb"), ("café", CH + ".ipynb"),
                      ("ren", "Submission.ipynb"), ("bad id!", CH + ".ipynb")):
        (subs / sid / CH).mkdir(parents=True)
        (subs / sid / CH / name).write_bytes(nbtext)
    (subs / "two" / CH).mkdir(parents=True)
    for name in ("a.ipynb", "b.ipynb"):
        (subs / "two" / CH / name).write_bytes(nbtext)
    (subs / "lost" / "homework").mkdir(parents=True)
    (subs / "lost" / "homework" / "x.ipynb").write_bytes(nbtext)
    (subs / "alice" / CH / "timestamp.txt").write_text("2026-01-09 10:00:00.000000 UTC")
    (subs / "kim" / "07_zhang").mkdir(parents=True)          # work for a chapter not graded in this run
    (subs / "kim" / "07_zhang" / "07_zhang.ipynb").write_bytes(nbtext)
    items, layout = intake.collect(subs, [CH], chapter_ids, tmp_path / "inbox")
    assert layout == "nbgrader"
    got = _by(items)
    assert set(got) == {("alice", CH), ("Jane_Doe", CH), ("café", CH), ("ren", CH)}
    assert got[("alice", CH)].timestamp == datetime.datetime(2026, 1, 9, 10, 0, 0)
    refused = {it.source: it.refused for it in items if it.refused}
    assert "odd student id" in refused["bad id!"]
    assert "2 other notebooks" in refused["two/%s" % CH]
    assert "no chapter folder" in refused["lost"] and "expected one of" in refused["lost"]
    assert not any(it.student == "kim" for it in items)


def test_exports(tmp_path):
    results = [
        {"student": "jdoe", "chapter": CH, "status": "graded", "score": 5.0, "max_score": 5.0,
         "lms": {"system": "canvas", "id": "1001", "name": "doejane"}},
        {"student": "bsmith", "chapter": CH, "status": "graded", "score": 2.0, "max_score": 5.0,
         "lms": {"system": "canvas", "id": "1002", "name": "smithbob"}},
        {"student": "(zip)", "chapter": "(unknown)", "status": "refused", "score": 0.0, "max_score": 0.0},
    ]
    scores = {("jdoe", CH): (4.5, 5.0), ("bsmith", CH): (2.0, 5.0)}     # 4.5: a manual grade in the gradebook
    roster = {"1001": {"student_id": "jdoe", "name": "Jane Doe", "email": "jane@uni.example"}}
    canvas, moodle = lms.write(tmp_path, results, scores, [CH], roster)
    rows = list(csv.reader(open(canvas, encoding="utf-8")))
    assert rows[0] == ["Student", "ID", "SIS User ID", "SIS Login ID", "Section", CH]
    assert rows[1][0].strip() == "Points Possible" and rows[1][5] == "5"
    body = {r[2]: r for r in rows[2:]}
    assert body["jdoe"][:2] == ["Jane Doe", "1001"] and body["jdoe"][5] == "4.5"
    assert body["bsmith"][1] == "1002" and body["bsmith"][5] == "2"
    assert "(zip)" not in body
    m = list(csv.DictReader(open(moodle, encoding="utf-8")))
    assert {r["ID number"] for r in m} == {"jdoe", "bsmith"}
    assert next(r for r in m if r["ID number"] == "jdoe")["Email address"] == "jane@uni.example"


def test_roster_errors(tmp_path):
    p = tmp_path / "r.csv"
    p.write_text("id,name\n1,x\n")
    with pytest.raises(ValueError, match="lms_id and student_id"):
        intake.read_roster(p)
    p.write_text("lms_id,student_id\n1,a\n1,b\n")
    with pytest.raises(ValueError, match="two student ids"):
        intake.read_roster(p)
