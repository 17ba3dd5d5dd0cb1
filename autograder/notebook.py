"""Reading submissions strictly and restoring their locked cells (the static scan is autograder.scanner)."""
from __future__ import annotations

import copy
import json
import re

import nbformat

from .records import Anomaly, AnomalyKind

MAX_NOTEBOOK_BYTES = 20 * 1024 * 1024


class Ungradeable(Exception):
    """The submission cannot be graded at all (reason in the message)."""


def nb_meta(cell):
    return (cell.get("metadata", {}) or {}).get("nbgrader", {}) or {}


def _read_json(path):
    """(the notebook's JSON data, its text), or Ungradeable."""
    try:
        size = path.stat().st_size
    except OSError as exc:
        raise Ungradeable("cannot read the notebook: %s" % exc.strerror) from None
    if size > MAX_NOTEBOOK_BYTES:
        raise Ungradeable("notebook too large (%d bytes, cap %d)" % (size, MAX_NOTEBOOK_BYTES))
    try:
        text = path.read_bytes().decode("utf-8")
    except UnicodeDecodeError:
        raise Ungradeable("the notebook is not UTF-8 text") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise Ungradeable("the notebook is not valid JSON (%s at line %d); truncated or corrupted file?" % (
            exc.msg, exc.lineno)) from None
    if not isinstance(data, dict) or "cells" not in data and "worksheets" not in data:
        raise Ungradeable("the file is JSON but not a notebook")
    return data, text


def _as_v4(data, text, notes):
    major = data.get("nbformat")
    if major == 3:
        try:
            nb = nbformat.reads(text, as_version=4)
        except Exception as exc:  # noqa: BLE001
            raise Ungradeable("nbformat 3 notebook that could not be converted: %s" % str(exc)[:200]) from None
        notes.append("notebook was in nbformat 3; converted to nbformat 4 for grading")
        return nb
    if major != 4:
        raise Ungradeable("unsupported notebook format nbformat=%r (need 4)" % (major,))
    try:
        return nbformat.from_dict(data)
    except Exception as exc:  # noqa: BLE001
        raise Ungradeable("malformed notebook: %s" % str(exc)[:200]) from None


def _check_cell(i, cell, notes):
    """Refuse a malformed cell; normalise its source, drop malformed metadata and every output."""
    if not isinstance(cell, dict) or cell.get("cell_type") not in ("code", "markdown", "raw"):
        raise Ungradeable("malformed notebook: cell %d is not a valid cell" % i)
    src = cell.get("source", "")
    if isinstance(src, list):
        if not all(isinstance(s, str) for s in src):
            raise Ungradeable("malformed notebook: cell %d has a bad source" % i)
        cell["source"] = "".join(src)
    elif not isinstance(src, str):
        raise Ungradeable("malformed notebook: cell %d has a bad source" % i)
    md = cell.get("metadata")
    if not isinstance(md, dict):
        cell["metadata"] = nbformat.NotebookNode()
    elif not isinstance(md.get("nbgrader", {}), dict) or not isinstance(md.get("tags", []), list):
        md.pop("nbgrader", None) if not isinstance(md.get("nbgrader", {}), dict) else md.pop("tags", None)
        notes.append("cell %d had malformed metadata (ignored)" % i)
    if cell["cell_type"] == "code":
        cell["outputs"] = []
        cell["execution_count"] = None


def read_submission(path):
    """Read a submitted notebook strictly; returns (nb, notes)."""
    notes = []
    data, text = _read_json(path)
    nb = _as_v4(data, text, notes)
    if not isinstance(nb.get("cells"), list):
        raise Ungradeable("malformed notebook: no list of cells")
    for i, cell in enumerate(nb.cells):
        _check_cell(i, cell, notes)
    return nb, notes


def _keyfields(meta):
    return {k: meta.get(k) for k in ("grade", "solution", "locked", "points", "task")}


def _accepted_sources(src_by_id, release):
    """{grade id: the locked sources accepted as unedited}: the source's, and the release's."""
    accepted = {gid: {c.source.strip()} for gid, c in src_by_id.items()}
    if release is not None:
        for c in release.cells:
            gid = nb_meta(c).get("grade_id")
            if gid in accepted:
                accepted[gid].add(c.source.strip())
    return accepted


def _is_locked(meta) -> bool:
    return bool(meta.get("locked") or (meta.get("grade") and not meta.get("solution")))


def _restored(cell, ref, accepted, anomalies):
    """The submission's copy of ``ref`` with the source's metadata and, if locked, its source."""
    gid = nb_meta(ref)["grade_id"]
    if _keyfields(nb_meta(cell)) != _keyfields(nb_meta(ref)) or cell.cell_type != ref.cell_type:
        anomalies.append(Anomaly(AnomalyKind.RETAGGED, "retagged cell %r (metadata restored)" % gid, gid))
    new = copy.deepcopy(cell)
    new.cell_type = ref.cell_type
    new.metadata["nbgrader"] = copy.deepcopy(ref.metadata["nbgrader"])
    if _is_locked(nb_meta(ref)):
        if cell.source.strip() not in accepted:
            anomalies.append(Anomaly(AnomalyKind.EDITED, "edited locked cell %r (restored from the source)" % gid, gid))
        new.source = ref.source
    if new.cell_type == "code":
        new.setdefault("outputs", [])
        new.setdefault("execution_count", None)
    else:
        new.pop("outputs", None)
        new.pop("execution_count", None)
    return new


def _restore_cells(sub, src_by_id, accepted, anomalies):
    """(cells, grade ids seen): each submitted cell kept, restored, demoted or dropped."""
    out, seen = [], []
    for cell in sub.cells:
        gid = nb_meta(cell).get("grade_id")
        if gid is None:
            out.append(cell)
            continue
        ref = src_by_id.get(gid)
        if ref is None:
            anomalies.append(Anomaly(AnomalyKind.UNKNOWN_CELL,
                                     "unknown cell id %r (its nbgrader metadata was removed)" % gid, gid))
            cell.metadata.pop("nbgrader", None)
            out.append(cell)
            continue
        locked = _is_locked(nb_meta(ref))
        if gid in seen:
            anomalies.append(Anomaly(AnomalyKind.DUPLICATED, "duplicated cell %r (the copy was %s)" % (
                gid, "dropped" if locked else "kept as a plain cell"), gid))
            if not locked:
                cell.metadata.pop("nbgrader", None)
                out.append(cell)
            continue
        seen.append(gid)
        out.append(_restored(cell, ref, accepted[gid], anomalies))
    return out, seen


def _reinsert_deleted(out, seen, order, src_by_id, anomalies):
    """Put each deleted cell back after the cell of the preceding grade id."""
    for i, gid in enumerate(order):
        if gid in seen:
            continue
        anomalies.append(Anomaly(AnomalyKind.DELETED, "deleted cell %r (restored from the source)" % gid, gid))
        pos = 0
        for prev in reversed(order[:i]):
            idx = [j for j, c in enumerate(out) if nb_meta(c).get("grade_id") == prev]
            if idx:
                pos = idx[0] + 1
                break
        out.insert(pos, copy.deepcopy(src_by_id[gid]))
        seen.append(gid)


def _as_valid_v4(sub, cells):
    nb = copy.deepcopy(sub)
    nb.cells = cells
    for c in nb.cells:
        c.setdefault("id", None)
        if not c.get("id"):
            c.pop("id", None)
    nb.nbformat, nb.nbformat_minor = 4, max(int(nb.get("nbformat_minor", 4) or 4), 4)
    try:
        nbformat.validator.normalize(nb)
    except Exception:  # noqa: BLE001 - normalising is best effort; the cells are already restored
        pass
    return nb


def restore(sub, src, release=None):
    """Return (nb, anomalies): ``sub`` with the source's locked cells restored (anomalies are
    :class:`autograder.records.Anomaly` records).

    Like nbgrader's OverwriteCells: a locked (or graded, non-solution) cell of
    the source replaces the submission's copy; metadata of every nbgrader cell
    comes from the source.  Also detects and repairs deleted, duplicated,
    reordered, retagged and edited cells (each is reported).
    """
    anomalies = []
    src_cells = [c for c in src.cells if nb_meta(c).get("grade_id")]
    src_by_id = {nb_meta(c)["grade_id"]: c for c in src_cells}
    order = [nb_meta(c)["grade_id"] for c in src_cells]
    out, seen = _restore_cells(sub, src_by_id, _accepted_sources(src_by_id, release), anomalies)
    _reinsert_deleted(out, seen, order, src_by_id, anomalies)
    present = [nb_meta(c)["grade_id"] for c in out if nb_meta(c).get("grade_id") in src_by_id]
    if present != order:
        anomalies.append(Anomaly(AnomalyKind.REORDERED,
                                 "cells reordered (grade ids in the order %s)" % ", ".join(present)))
    return _as_valid_v4(sub, out), anomalies


# ---------------------------------------------------------------- cell sources
# IPython magics and shell escapes (%time, %%capture, !ls), not Python's % and != operators on
# a continuation line, which must be kept.
_MAGIC_LINE = re.compile(r"^\s*(%{1,2}[A-Za-z_]|![A-Za-z_./~$])")


def strip_magics(src):
    """The cell's source with magic and shell lines blanked (line numbers are kept)."""
    return "\n".join("" if _MAGIC_LINE.match(l) else l for l in src.splitlines())
