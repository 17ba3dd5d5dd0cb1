"""The nbgrader backbone: gradebook writes (main process only) and feedback.

``register`` records an assignment, its notebook and its cells from the source
notebook exactly as ``nbgrader generate_assignment`` does (same preprocessors,
so checksums match).  ``record`` adds the student and the submission and sets
``auto_score`` of every grade cell from the trusted result, plus an
``auto_comment`` per solution cell with the trusted check's message.
"""
from __future__ import annotations

import os
import pathlib
import subprocess
import sys
import warnings

import nbformat
from nbgrader.api import Gradebook, MissingEntry
from nbgrader.preprocessors import (CheckCellMetadata, ClearOutput, ClearSolutions,
                                    ComputeChecksums, LockCells, SaveCells)


def db_url_for(course_dir, gradebook=None):
    if gradebook:
        return gradebook if "://" in gradebook else "sqlite:///%s" % os.path.abspath(gradebook)
    return "sqlite:///%s" % os.path.join(os.path.abspath(course_dir), "gradebook.db")


def register(db_url, chapter, source_path, course_id="default_course"):
    """Record assignment ``chapter`` and its cells (idempotent). Returns a note or ''."""
    nb = nbformat.read(str(source_path), as_version=4)
    resources = {"nbgrader": {"notebook": chapter, "assignment": chapter, "db_url": db_url,
                              "course_id": course_id}}
    with Gradebook(db_url, course_id=course_id) as gb:
        gb.update_or_create_assignment(chapter)
    try:
        for pp in (LockCells(), ClearSolutions(), ClearOutput(), CheckCellMetadata(), ComputeChecksums(), SaveCells()):
            nb, resources = pp.preprocess(nb, resources)
    except RuntimeError as exc:
        # cells changed after submissions were recorded: keep the gradebook's cells
        return "gradebook: %s" % exc
    return ""


def record(db_url, result, course_id="default_course", timestamp=None):
    """Write one graded result into the gradebook (single writer: the main process)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        _record(db_url, result, course_id, timestamp)


def _record(db_url, result, course_id, timestamp):
    ch, student = result["chapter"], result["student"]
    with Gradebook(db_url, course_id=course_id) as gb:
        gb.update_or_create_student(student)
        kw = {}
        if timestamp is not None:
            kw["timestamp"] = timestamp
        gb.update_or_create_submission(ch, student, **kw)
        for gid, cell in result.get("cells", {}).items():
            try:
                grade = gb.find_grade(gid, ch, ch, student)
            except MissingEntry:
                continue
            grade.auto_score = float(cell.get("points", 0.0)) if result["status"] == "graded" else 0.0
            grade.needs_manual_grade = grade.manual_score is not None
            fn = cell.get("function")
            if fn:
                try:
                    comment = gb.find_comment(fn, ch, ch, student)
                    comment.auto_comment = "Trusted check %s: %s" % (
                        "passed" if cell.get("trusted") else "failed", cell.get("message", ""))
                except MissingEntry:
                    pass
        gb.db.commit()


def read_timestamp(sub_dir: pathlib.Path):
    p = sub_dir / "timestamp.txt"
    if not p.is_file() or p.stat().st_size > 200:
        return None
    try:
        from nbgrader.utils import parse_utc
        return parse_utc(p.read_text().strip())
    except Exception:  # noqa: BLE001
        return None


def generate_feedback(course_dir, db_url, chapter, log):
    """Run ``nbgrader generate_feedback`` for a chapter (incremental, in this process)."""
    try:
        from traitlets.config import Config
        from traitlets.config.loader import PyFileConfigLoader
        from nbgrader.apps import NbGraderAPI
        from nbgrader.coursedir import CourseDirectory
        cfg = Config()
        if os.path.exists(os.path.join(course_dir, "nbgrader_config.py")):
            cfg.merge(PyFileConfigLoader("nbgrader_config.py", path=str(course_dir)).load_config())
        cfg.CourseDirectory.root = os.path.abspath(course_dir)
        cfg.CourseDirectory.db_url = db_url
        coursedir = CourseDirectory(config=cfg)
        api = NbGraderAPI(coursedir=coursedir, config=cfg)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            res = api.generate_feedback(chapter, force=False)
        if not res.get("success"):
            log.append("nbgrader generate_feedback %s reported errors: %s" % (
                chapter, (res.get("error") or res.get("log") or "")[-500:]))
        return bool(res.get("success"))
    except Exception as exc:  # noqa: BLE001 - fall back to the command line
        log.append("in-process feedback failed (%s); used the nbgrader command" % exc)
        return _generate_feedback_cli(course_dir, db_url, chapter, log)


def _generate_feedback_cli(course_dir, db_url, chapter, log):
    nbgrader = pathlib.Path(sys.executable).parent / "nbgrader"
    cmd = [str(nbgrader) if nbgrader.exists() else "nbgrader", "generate_feedback", chapter,
           "--CourseDirectory.root=%s" % os.path.abspath(course_dir),
           "--CourseDirectory.db_url=%s" % db_url, "--log-level=WARN"]
    r = subprocess.run(cmd, cwd=course_dir, capture_output=True, text=True)
    if r.returncode != 0:
        log.append("nbgrader generate_feedback %s failed: %s" % (chapter, (r.stderr or r.stdout)[-500:]))
    return r.returncode == 0
