"""Finding submissions: nbgrader's folder layout or an LMS zip, checked strictly.

Layout: ``SUBMISSIONS/<student_id>/<chapter>/<chapter>.ipynb``.  A zip may hold
that layout (optionally under one top folder) or flat files named
``<student_id>_<chapter>.ipynb`` / ``<student_id>/<chapter>.ipynb``.  Zip-slip
entries (absolute or ``..`` paths), symlinks, oversized files and odd student
ids are refused, each with a report line.
"""
from __future__ import annotations

import hashlib
import os
import pathlib
import re
import stat
import zipfile

from .notebook import MAX_NOTEBOOK_BYTES, valid_student_id

MAX_ZIP_TOTAL = 2 * 1024 * 1024 * 1024
MAX_ZIP_ENTRY = MAX_NOTEBOOK_BYTES
FLAT = re.compile(r"^(?P<student>[^/]+?)[_-](?P<chapter>\d\d_[A-Za-z0-9_]+)\.ipynb$")


def sha256_file(path, cap=MAX_NOTEBOOK_BYTES + 1):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        h.update(f.read(cap))
    return h.hexdigest()


def extract_zip(zpath, dest: pathlib.Path, chapters, problems):
    """Safely extract an LMS zip into ``dest`` in nbgrader layout; returns dest."""
    dest.mkdir(parents=True, exist_ok=True)
    try:
        zf = zipfile.ZipFile(zpath)
    except (zipfile.BadZipFile, OSError) as exc:
        problems.append(("(zip)", "", "not a readable zip file: %s" % exc))
        return dest
    total = 0
    names = []
    with zf:
        for info in zf.infolist():
            name = info.filename
            if info.is_dir():
                continue
            mode = (info.external_attr >> 16) & 0o170000
            if mode == stat.S_IFLNK:
                problems.append(("(zip)", name, "symlink entry refused"))
                continue
            parts = pathlib.PurePosixPath(name.replace("\\", "/")).parts
            if name.startswith(("/", "\\")) or re.match(r"^[A-Za-z]:", name) or ".." in parts or not parts:
                problems.append(("(zip)", name, "entry points outside the target folder (zip slip) refused"))
                continue
            if info.file_size > MAX_ZIP_ENTRY:
                problems.append(("(zip)", name, "oversized entry (%d bytes, cap %d) refused" % (info.file_size, MAX_ZIP_ENTRY)))
                continue
            total += info.file_size
            if total > MAX_ZIP_TOTAL:
                problems.append(("(zip)", name, "zip too large in total; rest refused"))
                break
            names.append((info, parts))
        # drop one common top folder (an LMS export usually has one)
        def layout_ok(p):
            return (len(p) == 3 and p[1] in chapters) or (len(p) == 2 and p[1][:-6] in chapters) \
                or (len(p) == 1 and FLAT.match(p[0]) is not None)
        tops = {p[0] for _, p in names}
        strip = 1 if (len(tops) == 1 and names and not any(layout_ok(p) for _, p in names)
                      and all(len(p) >= 2 for _, p in names)) else 0
        for info, parts in names:
            parts = parts[strip:]
            if not parts or parts[-1].startswith(".") or "__MACOSX" in parts:
                continue
            if len(parts) == 3:
                student, chapter, fname = parts
            elif len(parts) == 2 and parts[1].endswith(".ipynb"):
                student, chapter, fname = parts[0], parts[1][:-6], parts[1]
            elif len(parts) == 1 and FLAT.match(parts[0]):
                m = FLAT.match(parts[0])
                student, chapter = m.group("student"), m.group("chapter")
                fname = chapter + ".ipynb"
            else:
                problems.append(("(zip)", info.filename, "entry not in a known layout; ignored"))
                continue
            if not valid_student_id(student):
                problems.append((student, chapter, "odd student id %r in the zip; refused" % student))
                continue
            out = dest / student / chapter / fname
            out.parent.mkdir(parents=True, exist_ok=True)
            with zf.open(info) as src, open(out, "wb") as dst:
                left = MAX_ZIP_ENTRY + 1
                while left > 0:
                    buf = src.read(min(1 << 20, left))
                    if not buf:
                        break
                    dst.write(buf)
                    left -= len(buf)
    return dest


def discover(root: pathlib.Path, chapters, problems):
    """List (student, chapter, notebook path) in nbgrader layout; problems get report lines."""
    found = []
    root = root.resolve()
    for sdir in sorted(root.iterdir(), key=lambda p: p.name):
        name = sdir.name
        if name.startswith("."):
            continue
        if not valid_student_id(name):
            problems.append((name, "", "odd student id %r (allowed: letters, digits, _ . @ + -, at most 64 characters); skipped" % name))
            continue
        if sdir.is_symlink():
            problems.append((name, "", "the student folder is a symlink; refused"))
            continue
        if not sdir.is_dir():
            continue
        for ch in chapters:
            cdir = sdir / ch
            nb = cdir / ("%s.ipynb" % ch)
            if cdir.is_symlink():
                problems.append((name, ch, "the assignment folder is a symlink; refused"))
                continue
            if not nb.exists() and not nb.is_symlink():
                if cdir.is_dir():
                    problems.append((name, ch, "no %s.ipynb in the submission folder" % ch))
                continue
            if nb.is_symlink():
                try:
                    target = nb.resolve(strict=True)
                except (OSError, RuntimeError):
                    problems.append((name, ch, "the notebook is a broken or looping symlink; refused"))
                    continue
                if not str(target).startswith(str(cdir.resolve()) + os.sep):
                    problems.append((name, ch, "the notebook is a symlink pointing outside its folder (%s); refused" % target))
                    continue
            if not nb.is_file():
                problems.append((name, ch, "the notebook is not a regular file; refused"))
                continue
            found.append((name, ch, nb))
    return found
