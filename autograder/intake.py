"""Finding submissions: nbgrader's folder layout, Canvas and Moodle downloads, a plain zip.

Every submission the intake sees becomes one :class:`Item`: either accepted (a notebook to
grade) or refused (with the reason).  Refused items are rows of ``grades.csv`` like any other,
so no student disappears without a word.

Layouts (a folder or a zip of it; one common top folder of a zip is dropped):

``nbgrader``
    ``<student_id>/<chapter>/<chapter>.ipynb`` (the course's ``submitted/``).  A chapter folder
    holding one notebook under another name (``Submission.ipynb``) is accepted with a note.
``plain``
    ``<student_id>_<chapter>.ipynb`` or ``<student_id>/<chapter>.ipynb``.
``canvas``
    Canvas's "Download submissions": ``<name>[_LATE]_<user id>_<submission id>_<file>``, where
    ``<file>`` is the student's file name, ``03_dlt-1.ipynb`` for a resubmission under the
    same name (the highest number is the latest and counts).  ``LATE`` is Canvas's late flag.
``moodle``
    Moodle's "Download all submissions": ``<Full Name>_<participant id>_assignsubmission_file_``
    then ``/<file>`` (folders) or ``<file>`` (flat).  The file time in the zip is the upload
    time; among several files of one participant for one chapter the newest counts.

Student ids: for Canvas and Moodle the roster CSV (``--roster``: columns ``lms_id`` and
``student_id``, optional ``name``, ``email``) maps the LMS id to the course's student id; with
no roster the LMS id itself is the student id.  An id may hold any Unicode letters and digits
and ``_ . @ + -`` (at most 64 characters, NFC-normalised); a space becomes ``_`` (reversible:
refused when the name also holds ``_``).  Zip-slip entries, symlinks and oversized files are
refused, each with a row.
"""
from __future__ import annotations

import csv
import dataclasses
import datetime
import hashlib
import json
import os
import pathlib
import re
import shutil
import stat
import unicodedata
import zipfile

from .notebook import MAX_NOTEBOOK_BYTES

MAX_ZIP_TOTAL = 2 * 1024 * 1024 * 1024
MAX_ZIP_ENTRY = MAX_NOTEBOOK_BYTES
ID_PUNCT = "_.@+-"
FLAT = re.compile(r"^(?P<student>[^/]+?)[_-](?P<chapter>\d\d_[A-Za-z0-9_]+)\.ipynb$")
CANVAS = re.compile(r"^(?P<name>[^_/]+?)(?P<late>_LATE)?_(?P<uid>\d+)_(?P<sid>\d+)_(?P<file>[^/]+)$", re.I)
MOODLE = re.compile(r"^(?P<name>[^/]+?)_(?P<pid>\d+)_assignsubmission_(?P<plugin>[a-z]+)_(?:/|$)?(?P<file>.*)$")
# "03_dlt-1.ipynb" (Canvas), "03_dlt (1).ipynb" (browsers, Moodle)
RESUB = re.compile(r"^(?P<stem>.+?)(?:-(?P<n>\d+)| \((?P<m>\d+)\))$")

LAYOUT_HELP = ("expected one of: SUBMISSIONS/<student_id>/<chapter>/<chapter>.ipynb (nbgrader), "
               "<student_id>_<chapter>.ipynb, a Canvas download (<name>[_LATE]_<user id>_<submission id>_<file>) "
               "or a Moodle download (<Full Name>_<participant id>_assignsubmission_file_/<file>)")


class Refused(Exception):
    pass


@dataclasses.dataclass
class Item:
    """One submission as the intake saw it."""
    student: str
    chapter: str
    source: str                       # the folder or zip entry it came from
    path: pathlib.Path | None = None  # the notebook to grade (None when refused)
    refused: str = ""                 # why it is not graded ("" when accepted)
    notes: list = dataclasses.field(default_factory=list)
    timestamp: datetime.datetime | None = None   # submission time (UTC), when known
    lms_late: bool | None = None      # the LMS's own late flag (Canvas), when given
    lms: dict = dataclasses.field(default_factory=dict)   # {"system", "id", "name"} for LMS downloads


def sha256_file(path, cap=MAX_NOTEBOOK_BYTES + 1):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        h.update(f.read(cap))
    return h.hexdigest()


# ------------------------------------------------------------------ student ids
def student_id(raw: str) -> tuple[str, str]:
    """(student id, note) for a raw name; raises :class:`Refused` with the reason.

    Any Unicode letters and digits and ``_ . @ + -``; the first character a letter or digit;
    NFC-normalised; at most 64 characters; spaces become ``_`` (noted), refused when the
    name also holds ``_`` because the mapping would not be reversible.
    """
    s = unicodedata.normalize("NFC", raw.strip())
    note = ""
    if " " in s:
        if "_" in s:
            raise Refused("student id %r holds both spaces and '_': the space-to-'_' mapping would not "
                          "be reversible; rename the folder or use a roster" % raw)
        s = re.sub(" +", "_", s)
        note = "student id %r mapped to %r (spaces become '_')" % (raw, s)
    if not s or len(s) > 64 or ".." in s or not s[0].isalnum() or not all(
            ch.isalnum() or ch in ID_PUNCT for ch in s):
        raise Refused("odd student id %r (allowed: Unicode letters and digits, spaces, _ . @ + -, "
                      "at most 64 characters, starting with a letter or digit)" % raw)
    return s, note


def read_roster(path) -> dict:
    """``{lms_id: {"student_id", "name", "email"}}`` from a roster CSV; raises ValueError."""
    with open(path, newline="", encoding="utf-8-sig") as f:
        rows = list(csv.DictReader(f))
    if not rows or "student_id" not in rows[0] or "lms_id" not in rows[0]:
        raise ValueError("the roster %s needs the columns lms_id and student_id (optional: name, email)" % path)
    out = {}
    for i, r in enumerate(rows, start=2):
        lms, sid = (r.get("lms_id") or "").strip(), (r.get("student_id") or "").strip()
        if not lms or not sid:
            raise ValueError("roster %s line %d: empty lms_id or student_id" % (path, i))
        if lms in out and out[lms]["student_id"] != sid:
            raise ValueError("roster %s line %d: lms_id %s maps to two student ids" % (path, i, lms))
        out[lms] = {"student_id": sid, "name": (r.get("name") or "").strip(), "email": (r.get("email") or "").strip()}
    return out


# ------------------------------------------------------------------ chapters
def grade_ids_of(source_nb_path) -> set:
    nb = json.loads(pathlib.Path(source_nb_path).read_text())
    return {((c.get("metadata") or {}).get("nbgrader") or {}).get("grade_id") for c in nb.get("cells", [])} - {None}


def max_points(source_nb_path) -> float:
    """The chapter's maximum score: the points of its graded test cells."""
    nb = json.loads(pathlib.Path(source_nb_path).read_text())
    metas = [((c.get("metadata") or {}).get("nbgrader") or {}) for c in nb.get("cells", [])]
    return float(sum(float(m.get("points") or 0) for m in metas if m.get("grade") and not m.get("solution")))


def chapter_by_content(path, chapter_ids: dict) -> str | None:
    """The chapter whose grade ids a renamed notebook carries (most in common), or None."""
    try:
        ids = grade_ids_of(path)
    except (OSError, ValueError, AttributeError, TypeError):
        return None
    best = max(chapter_ids, key=lambda ch: len(ids & chapter_ids[ch]), default=None)
    return best if best is not None and ids & chapter_ids[best] else None


def _stem_and_attempt(fname: str) -> tuple[str, int]:
    stem = fname[:-6] if fname.lower().endswith(".ipynb") else fname
    m = RESUB.match(stem)
    if m:
        return m.group("stem"), int(m.group("n") or m.group("m"))
    return stem, 0


# ------------------------------------------------------------------ zip extraction
def _safe_entries(zf, items):
    """Entries of a zip that may be read: (info, parts); refusals become items."""
    total, out = 0, []
    for info in zf.infolist():
        name = info.filename
        if info.is_dir():
            continue
        parts = pathlib.PurePosixPath(name.replace("\\", "/")).parts
        if not parts or parts[-1].startswith(".") or "__MACOSX" in parts:
            continue
        mode = (info.external_attr >> 16) & 0o170000
        if mode == stat.S_IFLNK:
            items.append(Item("(zip)", "", name, refused="symlink entry refused"))
            continue
        if name.startswith(("/", "\\")) or re.match(r"^[A-Za-z]:", name) or ".." in parts:
            items.append(Item("(zip)", "", name, refused="entry points outside the target folder (zip slip) refused"))
            continue
        if info.file_size > MAX_ZIP_ENTRY:
            items.append(Item("(zip)", "", name, refused="oversized entry (%d bytes, cap %d) refused"
                              % (info.file_size, MAX_ZIP_ENTRY)))
            continue
        total += info.file_size
        if total > MAX_ZIP_TOTAL:
            items.append(Item("(zip)", "", name, refused="zip too large in total; this entry and the rest refused"))
            break
        out.append((info, parts))
    return out


def _extract(zf, info, dest: pathlib.Path):
    dest.parent.mkdir(parents=True, exist_ok=True)
    with zf.open(info) as src, open(dest, "wb") as dst:
        left = MAX_ZIP_ENTRY + 1
        while left > 0:
            buf = src.read(min(1 << 20, left))
            if not buf:
                break
            dst.write(buf)
            left -= len(buf)
    when = datetime.datetime(*info.date_time)
    os.utime(dest, (when.timestamp(), when.timestamp()))


def unpack(zpath, dest: pathlib.Path, items) -> pathlib.Path | None:
    """Safely extract a zip into ``dest`` (file times kept); refusals become items."""
    shutil.rmtree(dest, ignore_errors=True)
    dest.mkdir(parents=True)
    try:
        zf = zipfile.ZipFile(zpath)
    except (zipfile.BadZipFile, OSError) as exc:
        items.append(Item("(zip)", "", str(zpath), refused="not a readable zip file: %s" % exc))
        return None
    with zf:
        entries = _safe_entries(zf, items)
        for info, parts in entries:
            _extract(zf, info, dest.joinpath(*parts))
    return dest


# ------------------------------------------------------------------ layouts
def _files(root: pathlib.Path):
    """Relative POSIX paths of the regular files and symlinks under root (no dot files)."""
    out = []
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames[:] = sorted(d for d in dirnames if not d.startswith(".") and d != "__MACOSX")
        for fn in sorted(filenames):
            if not fn.startswith("."):
                out.append(pathlib.Path(dirpath, fn).relative_to(root).as_posix())
    return out


def detect_layout(root: pathlib.Path, chapters) -> tuple[str, pathlib.Path]:
    """('nbgrader'|'plain'|'canvas'|'moodle', the folder the layout starts in)."""
    base = root
    kids = [p for p in root.iterdir() if not p.name.startswith(".") and p.name != "__MACOSX"]
    if len(kids) == 1 and kids[0].is_dir() and not kids[0].is_symlink():
        inner = [p.name for p in kids[0].iterdir()]
        if not any(n in chapters or n[:-6] in chapters for n in inner) and not any(
                CANVAS.match(kids[0].name) or MOODLE.match(kids[0].name) for _ in [0]):
            base = kids[0]
    rels = _files(base)
    if rels and sum(bool(MOODLE.match(r)) for r in rels) * 2 >= len(rels):
        return "moodle", base
    if rels and sum(bool(CANVAS.match(r)) for r in rels if "/" not in r) * 2 >= len(rels):
        return "canvas", base
    if rels and all("/" not in r for r in rels):
        return "plain", base
    return "nbgrader", base


def _mtime(p: pathlib.Path):
    try:
        return datetime.datetime.fromtimestamp(p.lstat().st_mtime, datetime.timezone.utc)
    except OSError:
        return None


def _check_file(p: pathlib.Path, inside: pathlib.Path) -> str:
    """'' when p may be graded, else the reason it is refused."""
    if p.is_symlink():
        try:
            target = p.resolve(strict=True)
        except (OSError, RuntimeError):
            return "the notebook is a broken or looping symlink; refused"
        if not str(target).startswith(str(inside.resolve()) + os.sep):
            return "the notebook is a symlink pointing outside its folder (%s); refused" % target
    if not p.is_file():
        return "the notebook is not a regular file; refused"
    return ""


def _read_timestamp_txt(folder: pathlib.Path):
    p = folder / "timestamp.txt"
    if not p.is_file() or p.is_symlink() or p.stat().st_size > 200:
        return None
    try:
        from nbgrader.utils import parse_utc
        return parse_utc(p.read_text().strip())
    except Exception:  # noqa: BLE001
        return None


def _nbgrader_layout(root, chapters, chapter_ids, items):
    for sdir in sorted(root.iterdir(), key=lambda p: p.name):
        raw = sdir.name
        if raw.startswith(".") or raw == "__MACOSX":
            continue
        if not sdir.is_dir() and not sdir.is_symlink():
            m = FLAT.match(raw)
            if m and m.group("chapter") in chapters:       # <student>_<chapter>.ipynb beside the folders
                try:
                    sid, note = student_id(m.group("student"))
                except Refused as exc:
                    items.append(Item(m.group("student"), m.group("chapter"), raw, refused="%s; refused" % exc))
                    continue
                why = _check_file(sdir, root)
                items.append(Item(sid, m.group("chapter"), raw, path=None if why else sdir, refused=why,
                                  notes=[note] if note else []))
            elif raw.endswith(".ipynb"):
                items.append(Item(raw, "", raw, refused="a notebook outside any student folder; " + LAYOUT_HELP))
            continue
        try:
            sid, note = student_id(raw)
        except Refused as exc:
            items.append(Item(raw, "", raw, refused="%s; refused" % exc))
            continue
        if sdir.is_symlink():
            items.append(Item(sid, "", raw, refused="the student folder is a symlink; refused"))
            continue
        seen = False
        for ch in chapters:
            cdir = sdir / ch
            src = "%s/%s" % (raw, ch)
            if cdir.is_symlink():
                items.append(Item(sid, ch, src, refused="the assignment folder is a symlink; refused"))
                seen = True
                continue
            if not cdir.is_dir():
                if (sdir / ("%s.ipynb" % ch)).exists():    # plain <student>/<chapter>.ipynb
                    cdir, nb = sdir, sdir / ("%s.ipynb" % ch)
                    src = "%s/%s.ipynb" % (raw, ch)
                else:
                    continue
            else:
                nb = cdir / ("%s.ipynb" % ch)
            seen = True
            it = Item(sid, ch, src, notes=[note] if note else [])
            if not nb.exists() and not nb.is_symlink():
                others = sorted(p for p in cdir.glob("*.ipynb") if not p.name.startswith("."))
                if len(others) == 1:
                    nb = others[0]
                    it.notes.append("notebook %s graded as %s.ipynb (renamed)" % (nb.name, ch))
                else:
                    it.refused = ("no %s.ipynb in the submission folder%s" % (
                        ch, " (%d other notebooks: %s; which one?)" % (len(others), ", ".join(p.name for p in others))
                        if others else ""))
                    items.append(it)
                    continue
            why = _check_file(nb, cdir)
            if why:
                it.refused = why
            else:
                it.path = nb
                it.timestamp = _read_timestamp_txt(cdir)
            items.append(it)
        # work for other chapters only (a run with --chapters): nothing to say about this student
        if not seen and not any(p.is_dir() and re.match(r"^\d\d_", p.name) for p in sdir.iterdir()):
            nbs = sorted(p.name for p in sdir.rglob("*.ipynb"))
            items.append(Item(sid, "", raw, refused=(
                "no chapter folder of %s in this student folder (found %s); %s" % (
                    ", ".join(chapters), ", ".join(nbs[:5]) or "no notebooks", LAYOUT_HELP))))


def _lms_student(system, lms_id, name, roster, items, source):
    """(student id, notes) from the roster or the LMS id; None (and a refused item) if unknown."""
    info = {"system": system, "id": lms_id, "name": name}
    if roster is not None:
        row = roster.get(lms_id)
        if row is None:
            items.append(Item("%s:%s" % (system, lms_id), "", source, lms=info,
                              refused="%s id %s (%s) is not in the roster; refused" % (system, lms_id, name)))
            return None
        try:
            sid, note = student_id(row["student_id"])
        except Refused as exc:
            items.append(Item(row["student_id"], "", source, lms=info, refused="roster: %s" % exc))
            return None
        return sid, ([note] if note else []), info
    return lms_id, ["no roster: the %s id is the student id (%s)" % (system, name)], info


def _pick_chapter(fname, path, chapters, chapter_ids, notes):
    stem, attempt = _stem_and_attempt(fname)
    if stem in chapters:
        return stem, attempt
    ch = chapter_by_content(path, chapter_ids)
    if ch is not None:
        notes.append("notebook %s graded as %s.ipynb (renamed; identified by its cells)" % (fname, ch))
    return ch, attempt


def _lms_layout(system, base, chapters, chapter_ids, roster, items):
    groups = {}   # (student, chapter) -> list of candidates
    for rel in _files(base):
        path = base / rel
        m = (MOODLE if system == "moodle" else CANVAS).match(rel)
        if m is None:
            items.append(Item("(%s)" % system, "", rel, refused="not a %s file name; %s" % (system, LAYOUT_HELP)))
            continue
        fname = m.group("file").split("/")[-1]
        lms_id = m.group("pid") if system == "moodle" else m.group("uid")
        name = m.group("name")
        got = _lms_student(system, lms_id, name, roster, items, rel)
        if got is None:
            continue
        sid, notes, info = got
        if not fname.lower().endswith(".ipynb"):
            items.append(Item(sid, "", rel, lms=info, refused="not a notebook (%s); refused" % fname))
            continue
        why = _check_file(path, base)
        ch, attempt = (None, 0) if why else _pick_chapter(fname, path, chapters, chapter_ids, notes)
        if why or ch is None:
            items.append(Item(sid, "", rel, lms=info, refused=why or (
                "%s is not a notebook of %s (neither by name nor by its cells); refused" % (
                    fname, ", ".join(chapters)))))
            continue
        it = Item(sid, ch, rel, path=path, notes=list(notes), lms=info, timestamp=_mtime(path))
        if system == "canvas":
            it.lms_late = bool(m.group("late"))
            it.lms["submission_id"] = m.group("sid")
        groups.setdefault((sid, ch), []).append((attempt, it.timestamp or datetime.datetime.min.replace(
            tzinfo=datetime.timezone.utc), it))
    for _key, cands in sorted(groups.items()):
        cands.sort(key=lambda c: (c[0], c[1]))
        latest = cands[-1][2]
        if len(cands) > 1:
            latest.notes.append("%d files for this chapter; the latest (%s) counts, ignored: %s" % (
                len(cands), latest.source, ", ".join(c[2].source for c in cands[:-1])))
        items.append(latest)


def collect(src: pathlib.Path, chapters, chapter_ids: dict, inbox: pathlib.Path, roster=None):
    """Every submission under ``src`` (folder or zip) as a list of :class:`Item`, and the layout."""
    items = []
    src = pathlib.Path(src)
    if src.is_file() and src.suffix.lower() == ".zip":
        root = unpack(src, inbox, items)
        if root is None:
            return items, "zip"
    else:
        root = src.resolve()
    layout, base = detect_layout(root, chapters)
    if layout in ("canvas", "moodle"):
        _lms_layout(layout, base, chapters, chapter_ids, roster, items)
    elif layout == "plain":
        for rel in _files(base):
            m = FLAT.match(rel)
            if not m or m.group("chapter") not in chapters:
                items.append(Item("(file)", "", rel, refused="not <student_id>_<chapter>.ipynb; " + LAYOUT_HELP))
                continue
            try:
                sid, note = student_id(m.group("student"))
            except Refused as exc:
                items.append(Item(m.group("student"), m.group("chapter"), rel, refused="%s; refused" % exc))
                continue
            why = _check_file(base / rel, base)
            items.append(Item(sid, m.group("chapter"), rel, path=None if why else base / rel, refused=why,
                              notes=[note] if note else [], timestamp=_mtime(base / rel) if src.is_file() else None))
    else:
        _nbgrader_layout(base, chapters, chapter_ids, items)
    # one submission per (student, chapter): two folders mapping to one id is refused, loudly
    seen = {}
    for it in items:
        if it.refused or not it.chapter:
            continue
        key = (it.student, it.chapter)
        if key in seen:
            it.refused = "a second submission for %s / %s (also %s); refused" % (
                it.student, it.chapter, seen[key].source)
            it.path = None
        else:
            seen[key] = it
    return items, layout


# ------------------------------------------------------------------ compatibility
def discover(root: pathlib.Path, chapters, problems):
    """(student, chapter, notebook) in nbgrader layout; refusals appended to ``problems``."""
    items = []
    _nbgrader_layout(pathlib.Path(root).resolve(), chapters, {}, items)
    for it in items:
        if it.refused:
            problems.append((it.student, it.chapter, it.refused))
    return [(it.student, it.chapter, it.path) for it in items if not it.refused]
