"""The nbgrader backbone: gradebook writes (main process only) and feedback.

``register`` records an assignment, its notebook and its cells from the source
notebook exactly as ``nbgrader generate_assignment`` does (same preprocessors,
so checksums match).  ``record`` adds the student and the submission and sets
``auto_score`` of every grade cell from the trusted result, plus an
``auto_comment`` per solution cell with the trusted check's message.
"""
from __future__ import annotations

import contextlib
import copy
import datetime
import os
import pathlib
import shutil
import sqlite3
import subprocess
import sys
import warnings

import nbformat
from sqlalchemy import event
from sqlalchemy.engine import Engine
from nbgrader.api import Comment, Grade, GradeCell, Gradebook, MissingEntry, SolutionCell
from nbgrader.preprocessors import (CheckCellMetadata, ClearOutput, ClearSolutions,
                                    ComputeChecksums, LockCells, SaveCells)


def db_url_for(configured, gradebook=None):
    """The gradebook's URL: ``--gradebook FILE|URL`` when given, else the course's
    ``CourseDirectory.db_url`` (nbgrader's default: ROOT/gradebook.db)."""
    if gradebook:
        return gradebook if "://" in gradebook else "sqlite:///%s" % os.path.abspath(gradebook)
    return configured


NBGRADER_TABLES = {"assignment", "student", "submitted_assignment", "submitted_notebook", "grade_cells", "grade"}
KEEP_BACKUPS = 5


class GradebookFault(Exception):
    """The gradebook cannot be used; the message is one paragraph for the instructor."""


def sqlite_path(db_url):
    return db_url[len("sqlite:///"):] if db_url.startswith("sqlite:///") else None


def fault_text(db_url, what):
    path = sqlite_path(db_url) or db_url
    backups = sorted(pathlib.Path(path).parent.glob(pathlib.Path(path).name + ".bak-*")) if sqlite_path(db_url) else []
    restore = ("restore the newest backup, written before each grading run: cp %s %s" % (backups[-1], path)
               if backups else "restore it from your own backup (no gradebook.db.bak-* beside it)")
    return ("The gradebook %s cannot be used: %s. Nothing was graded and the file was left as it is. "
            "To go on, %s; or move the file away to start an empty gradebook (the next grading run "
            "records every submission again); or grade into another file with --gradebook FILE."
            % (path, what, restore))


def check(db_url):
    """Raise :class:`GradebookFault` when an existing SQLite gradebook is corrupt or foreign."""
    path = sqlite_path(db_url)
    if path is None or not os.path.exists(path) or os.path.getsize(path) == 0:
        return
    try:
        con = sqlite3.connect("file:%s?mode=ro" % path, uri=True)
        try:
            ok = con.execute("PRAGMA quick_check").fetchone()[0]
            tables = {r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type='table'")}
        finally:
            con.close()
    except sqlite3.DatabaseError as exc:
        raise GradebookFault(fault_text(db_url, "it is not a readable SQLite database (%s)" % exc)) from None
    if ok != "ok":
        raise GradebookFault(fault_text(db_url, "SQLite reports it damaged (%s)" % ok))
    if tables and not NBGRADER_TABLES <= tables:
        raise GradebookFault(fault_text(db_url, "it is an SQLite database but not an nbgrader gradebook "
                                        "(missing tables: %s)" % ", ".join(sorted(NBGRADER_TABLES - tables))))


def backup(db_url, when=None):
    """Copy an existing SQLite gradebook to ``<file>.bak-<UTC time>`` (keeps the newest 5)."""
    path = sqlite_path(db_url)
    if path is None or not os.path.exists(path) or os.path.getsize(path) == 0:
        return None
    stamp = (when or datetime.datetime.now(datetime.timezone.utc)).strftime("%Y%m%d-%H%M%S")
    dest = "%s.bak-%s" % (path, stamp)
    src = sqlite3.connect("file:%s?mode=ro" % path, uri=True)
    dst = sqlite3.connect(dest)
    try:
        src.backup(dst)        # consistent even while another process writes
    finally:
        dst.close()
        src.close()
    shutil.copymode(path, dest)
    old = sorted(pathlib.Path(path).parent.glob(pathlib.Path(path).name + ".bak-*"))
    for p in old[:-KEEP_BACKUPS]:
        p.unlink()
    return dest


def _create_if_new(db_url):
    """Create a new SQLite gradebook as nbgrader's Gradebook does, with the schema version read
    in this process: nbgrader asks a subprocess (``alembic heads``), seconds at each new gradebook."""
    path = sqlite_path(db_url)
    if path is None or (os.path.exists(path) and os.path.getsize(path) > 0):
        return
    import nbgrader
    import sqlalchemy
    from alembic.script import ScriptDirectory
    from nbgrader.api import Base
    head = ScriptDirectory(os.path.join(os.path.dirname(nbgrader.__file__), "alembic")).get_current_head()
    engine = sqlalchemy.create_engine(db_url, future=True)
    try:
        with engine.begin() as con:
            if sqlalchemy.inspect(con).get_table_names():
                return
            Base.metadata.create_all(bind=con)
            con.execute(sqlalchemy.text("CREATE TABLE alembic_version (version_num VARCHAR(32) NOT NULL)"))
            con.execute(sqlalchemy.text("INSERT INTO alembic_version (version_num) VALUES (:v)"), {"v": head})
    finally:
        engine.dispose()


def register(db_url, chapter, source_path, course_id="default_course", duedate=None):
    """Record assignment ``chapter`` and its cells (idempotent). Returns a note or ''.

    A points change after submissions were recorded updates the cells' maximum scores (same
    cells); adding or removing a graded cell then is refused by nbgrader, and the note says so.
    """
    nb = nbformat.read(str(source_path), as_version=4)
    resources = {"nbgrader": {"notebook": chapter, "assignment": chapter, "db_url": db_url,
                              "course_id": course_id}}
    _create_if_new(db_url)
    with _unsynced_sqlite():
        with Gradebook(db_url, course_id=course_id) as gb:
            gb.update_or_create_assignment(chapter, **({"duedate": duedate} if duedate is not None else {}))
        try:
            for pp in (LockCells(), ClearSolutions(), ClearOutput(), CheckCellMetadata(), ComputeChecksums(),
                       SaveCells()):
                nb, resources = pp.preprocess(nb, resources)
        except RuntimeError as exc:
            # cells added or removed after submissions were recorded: keep the gradebook's cells
            return ("gradebook: %s; the gradebook keeps the old cells (README, 'Adding an exercise "
                    "after release')" % exc)
    return ""


@contextlib.contextmanager
def _unsynced_sqlite():
    """SQLite connections opened meanwhile do not wait for the disk at each commit.

    nbgrader's SaveCells commits once per cell: with a disk sync each, registering three
    chapters took seconds of every run. What it writes is the assignment's structure, rebuilt
    from the source notebooks by any run, and a backup of the gradebook was made before; a
    crash of the operating system meanwhile (not of this process) could cost the file.
    """
    def unsynced(dbapi_connection, _record):
        if isinstance(dbapi_connection, sqlite3.Connection):
            dbapi_connection.execute("PRAGMA synchronous = OFF")
    event.listen(Engine, "connect", unsynced)
    try:
        yield
    finally:
        event.remove(Engine, "connect", unsynced)


def record(db_url, result, course_id="default_course", timestamp=None, penalty_method="none"):
    """Write one graded result into the gradebook (single writer: the main process).

    Returns ``(seconds late, penalty)`` as nbgrader computes them from the assignment's due
    date, the submission time and ``LateSubmissionPlugin.penalty_method``.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return _record(db_url, result, course_id, timestamp, penalty_method)


def _record(db_url, result, course_id, timestamp, penalty_method="none"):
    ch, student = result["chapter"], result["student"]
    graded = result["status"] == "graded"
    with Gradebook(db_url, course_id=course_id) as gb:
        gb.update_or_create_student(student)
        kw = {}
        if timestamp is not None:
            kw["timestamp"] = timestamp
        sub = gb.update_or_create_submission(ch, student, **kw)
        # the main process records every result: two queries for all of a notebook's grades and
        # comments instead of two per cell, and one commit
        grades, comments = _grades_and_comments(gb, ch, student)
        with gb.db.no_autoflush:
            for gid, cell in result.get("cells", {}).items():
                grade = grades.get(gid)
                if grade is None:
                    continue
                grade.auto_score = float(cell.get("points", 0.0)) if graded else 0.0
                grade.needs_manual_grade = grade.manual_score is not None
                comment = comments.get(cell.get("function") or "")
                if comment is not None:
                    comment.auto_comment = "Trusted check %s: %s" % (
                        "passed" if cell.get("trusted") else "failed", cell.get("message", ""))
        gb.db.commit()
        late = float(sub.total_seconds_late or 0)
        penalty = 0.0
        if late > 0 and penalty_method != "none":
            from nbgrader.plugins import LateSubmissionPlugin
            plugin = LateSubmissionPlugin(penalty_method=penalty_method)
            for nb in sub.notebooks:
                nb.late_submission_penalty = plugin.late_submission_penalty(student, nb.score, late) or 0.0
                penalty += nb.late_submission_penalty
            gb.db.commit()
        return late, penalty


def _grades_and_comments(gb, chapter, student):
    """({grade cell name: Grade}, {solution cell name: Comment}) of a student's chapter notebook."""
    try:
        nb = gb.find_submission_notebook(chapter, chapter, student)
    except MissingEntry:
        return {}, {}
    grades = dict((name, g) for g, name in gb.db.query(Grade, GradeCell.name)
                  .join(GradeCell, GradeCell.id == Grade.cell_id).filter(Grade.notebook_id == nb.id))
    comments = dict((name, c) for c, name in gb.db.query(Comment, SolutionCell.name)
                    .join(SolutionCell, SolutionCell.id == Comment.cell_id).filter(Comment.notebook_id == nb.id))
    return grades, comments


def read_timestamp(sub_dir: pathlib.Path):
    p = sub_dir / "timestamp.txt"
    if not p.is_file() or p.stat().st_size > 200:
        return None
    try:
        from nbgrader.utils import parse_utc
        return parse_utc(p.read_text().strip())
    except Exception:  # noqa: BLE001
        return None


def generate_feedback(course_dir, db_url, chapter, log, force=False, config=None):
    """Run ``nbgrader generate_feedback`` for a chapter (incremental unless ``force``; in this process).

    ``config`` is the course's nbgrader configuration as the grader read it (``config.Course.config``).
    """
    try:
        from traitlets.config import Config
        from nbgrader.apps import NbGraderAPI
        from nbgrader.coursedir import CourseDirectory
        cfg = copy.deepcopy(config) if config is not None else Config()
        cfg.CourseDirectory.root = os.path.abspath(course_dir)
        cfg.CourseDirectory.db_url = db_url
        coursedir = CourseDirectory(config=cfg)
        api = NbGraderAPI(coursedir=coursedir, config=cfg)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            res = api.generate_feedback(chapter, force=force)
        if not res.get("success"):
            log.append("nbgrader generate_feedback %s reported errors: %s" % (
                chapter, (res.get("error") or res.get("log") or "")[-500:]))
        return bool(res.get("success"))
    except Exception as exc:  # noqa: BLE001 - fall back to the command line
        log.append("in-process feedback failed (%s); used the nbgrader command" % exc)
        return _generate_feedback_cli(course_dir, db_url, chapter, log, force)


def _generate_feedback_cli(course_dir, db_url, chapter, log, force=False):
    nbgrader = pathlib.Path(sys.executable).parent / "nbgrader"
    cmd = [str(nbgrader) if nbgrader.exists() else "nbgrader", "generate_feedback", chapter,
           "--CourseDirectory.root=%s" % os.path.abspath(course_dir),
           "--CourseDirectory.db_url=%s" % db_url, "--log-level=WARN"] + (["--force"] if force else [])
    r = subprocess.run(cmd, cwd=course_dir, capture_output=True, text=True)
    if r.returncode != 0:
        log.append("nbgrader generate_feedback %s failed: %s" % (chapter, (r.stderr or r.stdout)[-500:]))
    return r.returncode == 0
