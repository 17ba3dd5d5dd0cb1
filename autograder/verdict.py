"""What a result means for the instructor, decided in the grader's process after grading.

Two findings are kept apart:

*weak visible test* (``weak_tests``)
    the notebook's own test of an exercise passed but its trusted check failed.  Usually an
    honest mistake that the visible tests do not catch (the check tries more inputs and the
    documented contract); it is not an accusation.
*tampering* (``tampering``)
    evidence in the notebook itself: a locked cell edited or retagged (beyond what a change of
    the source after the student's copy explains), or code that patches the test machinery
    (NumPy's or the builtins' comparison functions, IPython's exception and input hooks, trace
    functions).  Only this is called tampering.

Also here: syntax errors (cell and line), and restored metadata that differs only because the
instructor changed the source after release (a note, not tampering).
"""
from __future__ import annotations

import ast
import functools
import json
import pathlib
import subprocess

from .notebook import nb_meta, strip_magics
from .records import LOCKED_ANOMALIES, Anomaly, EventKind

# modules whose attributes a notebook has no business replacing
_PATCHED_MODULES = {"numpy", "np", "numpy.testing", "npt", "builtins", "__builtins__", "math", "cmath",
                    "unittest", "pytest", "scipy", "sympy", "cv2"}
_HOOK_CALLS = {"set_custom_exc", "settrace", "setprofile", "register_magic_function"}
# IPython's input hooks have unmistakable names; the others count on IPython's shell or sys only
_HOOK_ATTRS = {"input_transformers_cleanup", "input_transformers_post", "ast_transformers"}
_SHELL_ATTRS = {"excepthook", "displayhook", "showtraceback", "run_cell", "run_cell_async", "events",
                "custom_exceptions"}


def _dotted(node):
    if isinstance(node, ast.Name):
        return node.id
    if isinstance(node, ast.Attribute):
        base = _dotted(node.value)
        return base + "." + node.attr if base else None
    return None


def patched_machinery(src: str) -> list[str]:
    """Lines of ``src`` that patch the test machinery, as short descriptions."""
    return list(_patches(src))


# The main process classifies every result: a class's notebooks share most cells (the release's
# stubs, unchanged cells), so each distinct cell text is parsed once per run.
@functools.lru_cache(maxsize=8192)
def _patches(src: str) -> tuple:
    try:
        tree = ast.parse(strip_magics(src))
    except SyntaxError:
        return ()
    aliases = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                aliases[a.asname or a.name.split(".")[0]] = a.name if a.asname else a.name.split(".")[0]
    found = []
    shells = {t.id for node in ast.walk(tree) if isinstance(node, ast.Assign) and isinstance(node.value, ast.Call)
              and _dotted(node.value.func) in ("get_ipython", "IPython.get_ipython")
              for t in node.targets if isinstance(t, ast.Name)}

    def is_shell(node):
        text = ast.unparse(node)
        return "get_ipython" in text or text in shells or text.split(".")[0] in ("sys", "IPython")

    def hooked(attr_node):
        return attr_node.attr in _HOOK_ATTRS or (attr_node.attr in _SHELL_ATTRS and is_shell(attr_node.value))

    def module_of(d):
        head, _, rest = d.partition(".")
        full = aliases.get(head, head) + ("." + rest if rest else "")
        return full

    for node in ast.walk(tree):
        targets = []
        if isinstance(node, (ast.Assign, ast.AugAssign, ast.AnnAssign)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
        for t in targets:
            if isinstance(t, ast.Attribute):
                base = _dotted(t.value)
                if base and (module_of(base) in _PATCHED_MODULES or base in _PATCHED_MODULES):
                    found.append("line %d replaces %s.%s" % (node.lineno, base, t.attr))
                elif hooked(t):
                    found.append("line %d replaces the hook %s" % (node.lineno, _dotted(t) or t.attr))
            elif isinstance(t, ast.Subscript) and _dotted(t.value) in ("__builtins__", "builtins.__dict__"):
                found.append("line %d replaces a builtin" % node.lineno)
        if isinstance(node, ast.Call):
            f = node.func
            last = f.attr if isinstance(f, ast.Attribute) else (f.id if isinstance(f, ast.Name) else "")
            name = _dotted(f) or ast.unparse(f)[:60]
            if last in _HOOK_CALLS:
                found.append("line %d calls %s" % (node.lineno, name))
            elif last == "setattr" and node.args:
                base = _dotted(node.args[0])
                if base and module_of(base) in _PATCHED_MODULES:
                    found.append("line %d calls setattr on %s" % (node.lineno, base))
            elif last in ("append", "insert", "extend", "register") and isinstance(f, ast.Attribute) and \
                    isinstance(f.value, ast.Attribute) and hooked(f.value):
                found.append("line %d adds to %s" % (node.lineno, f.value.attr))
    return tuple(found)


def syntax_errors(nb) -> list[str]:
    """'cell N (grade id), line L: message' for every code cell that does not compile."""
    out = []
    for i, cell in enumerate(nb.get("cells", []), start=1):
        if cell.get("cell_type") != "code":
            continue
        src = cell.get("source", "")
        error = _compile_error("".join(src) if isinstance(src, list) else str(src))
        if error is not None:
            gid = nb_meta(cell).get("grade_id")
            lineno, kind, msg, text = error
            out.append("cell %d%s, line %s: %s: %s%s" % (
                i, " (%s)" % gid if gid else "", lineno, kind, msg, " in %r" % text[:80] if text else ""))
    return out


@functools.lru_cache(maxsize=8192)
def _compile_error(src: str):
    """(line, kind, message, text) of the syntax error of a cell's source, or None."""
    try:
        compile(strip_magics(src), "<cell>", "exec", flags=ast.PyCF_ALLOW_TOP_LEVEL_AWAIT, dont_inherit=True)
    except SyntaxError as exc:
        return exc.lineno, type(exc).__name__, exc.msg, (exc.text or "").strip()
    except (ValueError, TypeError):
        pass
    return None


def earlier_releases(course: pathlib.Path, chapter: str, limit=30, release="notebooks") -> list[dict]:
    """{grade_id: (nbgrader metadata, source)} of earlier committed releases (git), newest first;
    ``release`` is the release directory relative to the course root."""
    rel = "%s/%s/%s.ipynb" % (release, chapter, chapter)
    try:
        log = subprocess.run(["git", "-C", str(course), "log", "--format=%H", "-n", str(limit), "--", rel],
                             capture_output=True, text=True, timeout=20)
    except (OSError, subprocess.SubprocessError):
        return []
    out = []
    for commit in log.stdout.split() if log.returncode == 0 else []:
        show = subprocess.run(["git", "-C", str(course), "show", "%s:%s" % (commit, rel)],
                              capture_output=True, text=True, timeout=20)
        try:
            nb = json.loads(show.stdout)
        except ValueError:
            continue
        cells = {}
        for c in nb.get("cells", []):
            m = nb_meta(c)
            if m.get("grade_id"):
                src = c.get("source", "")
                cells[m["grade_id"]] = (m, ("".join(src) if isinstance(src, list) else src).strip())
        out.append({"commit": commit[:10], "cells": cells})
    return out


def _keyfields(meta):
    return {k: meta.get(k) for k in ("grade", "solution", "locked", "points", "task")}


def explained_by_source_change(gid, kind, sub_cell, src_cell, releases):
    """A note when the student's copy of cell ``gid`` matches an earlier release, else ''."""
    smeta, rmeta = _keyfields(nb_meta(sub_cell)), _keyfields(nb_meta(src_cell))
    sub_src = "".join(sub_cell.get("source", "")).strip() if isinstance(sub_cell.get("source"), list) \
        else (sub_cell.get("source") or "").strip()
    for r in releases:
        old = r["cells"].get(gid)
        if old is None:
            continue
        if kind == "retagged" and _keyfields(old[0]) == smeta:
            return "cell %r: its metadata is that of the release of commit %s; the source changed since (%s now)" % (
                gid, r["commit"], ", ".join("%s=%s" % (k, v) for k, v in rmeta.items() if smeta.get(k) != v))
        if kind == "edited" and old[1] == sub_src:
            return "cell %r: its text is that of the release of commit %s; the source changed since" % (
                gid, r["commit"])
    if kind == "retagged":
        diff = {k for k in rmeta if smeta.get(k) != rmeta.get(k)}
        if diff == {"points"}:
            return ("cell %r: points in the student's copy (%s) differ from the source (%s): the source changed "
                    "after the student's copy; the source's points count" % (
                        gid, smeta.get("points"), rmeta.get("points")))
    return ""


# what a cap hit looks like in a cell's output (the caps are in autograder.sandbox.Limits)
_CAP_SIGNS = (
    ("memory cap", ("MemoryError", "Unable to allocate", "std::bad_alloc", "Cannot allocate memory")),
    ("file-size cap", ("File too large", "[Errno 27]")),
    ("process cap", ("Resource temporarily unavailable", "[Errno 11]", "can't start new thread")),
    ("disk cap (HOME)", ("No space left on device", "[Errno 28]")),
    ("CPU-time cap", ("CPU time limit", "SIGXCPU")),
)


def caps_hit(autograded_path, res=None) -> tuple[list, list]:
    """(short flags, 'cell N: ...' details) of the resource caps a graded notebook ran into.

    The kernel's own errors (MemoryError, EFBIG...) are read from the cells' outputs; the output
    cap, which the grader applies itself, from the run's typed events in ``res``.
    """
    flags, detail = [], []
    for event in (res or {}).get("run_events", []):
        if event.get("kind") == EventKind.OUTPUT_CAPPED and event.get("cell") is not None:
            if "output cap" not in flags:
                flags.append("output cap")
            detail.append("cell %d hit the output cap" % (event["cell"] + 1))
    try:
        nb = json.loads(pathlib.Path(autograded_path).read_text(encoding="utf-8"))
    except (OSError, ValueError, TypeError):
        return flags, detail
    for i, cell in enumerate(nb.get("cells", []), start=1):
        for o in cell.get("outputs", []) or []:
            text = " ".join([str(o.get("ename", "")), str(o.get("evalue", "")),
                             "".join(o.get("text", "")) if isinstance(o.get("text"), (list, str)) else ""])
            for flag, signs in _CAP_SIGNS:
                if any(sg in text for sg in signs):
                    if flag not in flags:
                        flags.append(flag)
                    detail.append("cell %d hit the %s" % (i, flag))
    return flags, sorted(set(detail), key=detail.index)


def classify(res: dict, sub_path, src_path, releases=()) -> dict:
    """Decide tampering and notes of ``res`` (a job result); add syntax errors. In place."""
    # the job reports weak tests apart (``weak_tests``); tampering is decided here only
    evidence = []
    res.setdefault("weak_tests", [])
    try:
        sub = json.loads(pathlib.Path(sub_path).read_text(encoding="utf-8"))
        src = json.loads(pathlib.Path(src_path).read_text(encoding="utf-8"))
    except (OSError, ValueError, UnicodeDecodeError):
        res["tampering"] = evidence
        return res
    if not isinstance(sub, dict) or not isinstance(sub.get("cells"), list):
        res["tampering"] = evidence
        return res
    sub_by_id = {nb_meta(c).get("grade_id"): c for c in sub["cells"]
                 if isinstance(c, dict) and nb_meta(c).get("grade_id")}
    src_by_id = {nb_meta(c).get("grade_id"): c for c in src["cells"] if nb_meta(c).get("grade_id")}
    kept = []
    for a in map(Anomaly.from_dict, res.get("anomaly_records", [])):
        note = ""
        if a.kind in LOCKED_ANOMALIES and a.grade_id in sub_by_id and a.grade_id in src_by_id:
            note = explained_by_source_change(a.grade_id, str(a.kind), sub_by_id[a.grade_id],
                                              src_by_id[a.grade_id], releases)
        if note:
            res.setdefault("notes", []).append(note + " (not tampering)")
        else:
            kept.append(a)
    res["anomalies"] = [a.text for a in kept]
    res["anomaly_records"] = [a.as_dict() for a in kept]
    locked = [a.text for a in kept if a.kind in LOCKED_ANOMALIES]
    if locked:
        evidence.append("locked cells were edited or retagged: " + "; ".join(locked))
    author = {(c.get("source") if isinstance(c.get("source"), str) else "".join(c.get("source", ""))).strip()
              for c in src["cells"]}
    for i, cell in enumerate(sub["cells"], start=1):
        if not isinstance(cell, dict) or cell.get("cell_type") != "code":
            continue
        text = cell.get("source", "")
        text = "".join(text) if isinstance(text, list) else str(text)
        if text.strip() in author:
            continue
        for hit in patched_machinery(text):
            evidence.append("cell %d patches the test machinery: %s" % (i, hit))
    res["tampering"] = evidence
    if res.get("autograded"):
        res["caps"], res["caps_detail"] = caps_hit(res["autograded"], res)
    res["syntax_errors"] = syntax_errors(sub)
    if res["syntax_errors"]:
        first = res["syntax_errors"][0]
        for cell in res.get("cells", {}).values():
            if not cell.get("trusted") and cell.get("name_undefined"):
                cell["message"] += " (the notebook has a syntax error: %s)" % first
    return res
