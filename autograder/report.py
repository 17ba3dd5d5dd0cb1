"""RESULTS: grades.csv, results.json, the class report (Markdown and HTML) and histograms.

Every submission the intake saw is a row of grades.csv: graded, ungradeable, error or
refused, with the reason.  ``tampering_suspected`` is "yes" only on evidence in the notebook
(locked cells edited or retagged, test machinery patched); a notebook whose own test passed
while the trusted check failed is ``weak_visible_test`` (usually an honest mistake).
"""
from __future__ import annotations

import csv
import functools
import json
import pathlib
import re

import jinja2
import mistune

from .records import DEATH_EVENTS, TIMEOUT_EVENTS, CheckErrorKind, event_kinds

TEMPLATES = pathlib.Path(__file__).parent / "templates"

COLUMNS = ["student_id", "assignment", "score", "max_score", "status", "tampering_suspected",
           "weak_visible_test", "late", "late_penalty", "final_score", "anomalies", "flags", "reason", "source",
           "manual_max"]

EXPLAIN_RATES = (
    "*Pass rate* is the share of graded submissions whose trusted check passed (the points). "
    "*Own test passed* is the share whose test cell in the notebook ran without an error. "
    "When the own-test rate is higher, some answers pass the notebook's tests but not the trusted check: "
    "the visible tests are weaker than the documented contract (see *Weak visible tests*; usually honest "
    "mistakes). When it is lower, some right answers have a test cell that failed for another reason "
    "(an earlier cell raised, timed out or killed the kernel, or the hidden tests are stricter).")

EXPLAIN_SUSPICION = (
    "Evidence in the notebook itself: a locked cell edited or retagged (beyond what a change of the source "
    "after the student's copy explains), or code that replaces NumPy's or the builtins' functions, IPython's "
    "exception or input hooks, or installs a trace function. Look at these by hand; the points already come "
    "from the trusted checks only.")

EXPLAIN_WEAK = (
    "The notebook's own test of an exercise passed but its trusted check failed. This is not tampering: "
    "the check tries more inputs, including every case the docstring promises (errors to raise, "
    "thresholds), so an answer can satisfy the visible tests and still break the contract. The feedback "
    "names the failing input.")


def flags_of(r):
    """Short flags for the report's table and grades.csv."""
    flags = []
    if r.get("tampering"):
        flags.append("suspected tampering")
    if r.get("weak_tests"):
        flags.append("own test passed, check failed (%d)" % len(r["weak_tests"]))
    if r.get("syntax_errors"):
        flags.append("syntax error")
    if r.get("anomalies"):
        flags.append("%d structural edits" % len(r["anomalies"]))
    kinds = event_kinds(r)
    if r.get("kernel_died") is not None or DEATH_EVENTS.intersection(kinds):
        flags.append("kernel died")
    n_to = sum(k in TIMEOUT_EVENTS for k in kinds)
    n_to += sum(c.get("check_error") == CheckErrorKind.TIMEOUT for c in r.get("cells", {}).values())
    if n_to:
        flags.append("timeout (%d)" % n_to)
    for cap in r.get("caps", []):
        flags.append(cap)
    if any(c.get("forbidden") for c in r.get("cells", {}).values()):
        flags.append("forbidden call")
    if r.get("late"):
        flags.append(r["late"])
    return flags


def _reason(r):
    if r.get("reason"):
        return r["reason"]
    if r.get("syntax_errors"):
        return "syntax error: " + r["syntax_errors"][0]
    return ""


def write_csv(out: pathlib.Path, results):
    with open(out / "grades.csv", "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(COLUMNS)
        for r in results:
            final = r.get("final_score")
            if final is None:
                final = max(0.0, r["score"] - float(r.get("late_penalty") or 0))
            w.writerow([r["student"], r["chapter"], "%g" % r["score"], "%g" % r["max_score"], r["status"],
                        "yes" if r.get("tampering") else "no", "yes" if r.get("weak_tests") else "no",
                        r.get("late", ""), "%g" % float(r.get("late_penalty") or 0), "%g" % final,
                        len(r.get("anomalies", [])), "; ".join(flags_of(r)), _reason(r), r.get("source", ""),
                        "%g" % float(r.get("manual_max") or 0)])


def _slug(ch):
    return re.sub(r"[^A-Za-z0-9_.-]", "_", ch)


def histogram(out: pathlib.Path, results):
    """histogram.png (every chapter) and histogram-<chapter>.png (one per chapter)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import MaxNLocator
    rs_all = [r for r in results if r["status"] != "refused"]
    chapters = sorted({r["chapter"] for r in rs_all})

    def draw(ax, ch):
        rs = [r for r in rs_all if r["chapter"] == ch]
        mx = max((r["max_score"] for r in rs), default=1) or 1
        ax.hist([100.0 * r["score"] / mx for r in rs], bins=[i * 10 for i in range(11)], color="#4477aa",
                edgecolor="white")
        ax.set_title("%s (%d submissions)" % (ch, len(rs)))
        ax.set_xlabel("score (%% of %g points)" % mx)
        ax.set_ylabel("students")
        ax.yaxis.set_major_locator(MaxNLocator(integer=True))

    fig, axes = plt.subplots(1, max(1, len(chapters)), figsize=(4 * max(1, len(chapters)), 3), squeeze=False)
    for ax, ch in zip(axes[0], chapters):
        draw(ax, ch)
    if not chapters:
        axes[0][0].set_title("no submissions graded")
    fig.tight_layout()
    fig.savefig(out / "histogram.png", dpi=100)
    plt.close(fig)
    for ch in chapters:
        fig, ax = plt.subplots(figsize=(5, 3))
        draw(ax, ch)
        fig.tight_layout()
        fig.savefig(out / ("histogram-%s.png" % _slug(ch)), dpi=100)
        plt.close(fig)


def _chapter_summary(ch, results):
    rs = [r for r in results if r["chapter"] == ch]
    graded = [r for r in rs if r["status"] == "graded"]
    scored = [r for r in rs if r["status"] != "refused"]
    gids = list(dict.fromkeys(g for r in rs for g in r.get("cells", {})))
    exercises = []
    for g in gids:
        cells = [r["cells"][g] for r in graded if g in r.get("cells", {})]
        n = len(cells) or 1
        passed = sum(c["trusted"] for c in cells)
        own = sum(bool(c["own_test"]) for c in cells)
        exercises.append({"gid": g, "points": cells[0]["max_points"] if cells else 0, "pass_rate": 100.0 * passed / n,
                          "passed": passed, "n": len(cells), "own_rate": 100.0 * own / n,
                          "weak": sum(bool(c["own_test"]) and not c["trusted"] for c in cells)})
    return {"name": ch, "slug": _slug(ch), "n": len(rs), "n_graded": len(graded),
            "mean": sum(r["score"] for r in scored) / len(scored) if scored else 0,
            "max": max((r["max_score"] for r in rs), default=0), "exercises": exercises, "rows": rs}


def _entries(results, key):
    """(result, text) for each text of the list ``key`` of every result."""
    return [(r, t) for r in results for t in r.get(key) or []]


def _faults(results):
    out = []
    for r in results:
        for a in r.get("anomalies", []) + r.get("events", []) + r.get("notes", []) + r.get("caps_detail", []):
            out.append((r, a))
        for g, c in r.get("cells", {}).items():
            if c.get("forbidden"):
                out.append((r, "%s uses a forbidden call: %s" % (g, "; ".join(c["forbidden"]))))
    return out


def _judged_with_reference(results):
    return [(r, g, c, ", ".join("`%s`" % u for u in c["with_reference"]))
            for r in results for g, c in r.get("cells", {}).items() if c.get("with_reference")]


def _context(results, problems, meta):
    """Everything templates/report.md.j2 shows, computed from the results (no formatting here)."""
    return {
        "meta": meta, "results": results, "problems": problems, "flags_of": flags_of,
        "n_graded": sum(r["status"] == "graded" for r in results),
        "due_dates": ", ".join("%s %s" % kv for kv in sorted((meta.get("due_dates") or {}).items())),
        "late_penalty": meta.get("late_penalty", "none"),
        "chapters": [_chapter_summary(ch, results)
                     for ch in sorted({r["chapter"] for r in results if r["status"] != "refused"})],
        "refused": [r for r in results if r["status"] == "refused"],
        "bad": [r for r in results if r["status"] not in ("graded", "refused")],
        "tampering": _entries(results, "tampering"), "weak_tests": _entries(results, "weak_tests"),
        "syntax_errors": _entries(results, "syntax_errors"), "late": [r for r in results if r.get("late")],
        "faults": _faults(results), "judged_with_reference": _judged_with_reference(results),
        "explain_rates": EXPLAIN_RATES, "explain_suspicion": EXPLAIN_SUSPICION, "explain_weak": EXPLAIN_WEAK,
    }


@functools.cache
def _templates() -> jinja2.Environment:
    return jinja2.Environment(loader=jinja2.FileSystemLoader(TEMPLATES), trim_blocks=True, lstrip_blocks=True,
                              keep_trailing_newline=True, autoescape=jinja2.select_autoescape(["html.j2"]))


def class_report(results, problems, meta):
    """The class report as Markdown text (templates/report.md.j2), with the exercises judged with
    the reference of their dependencies."""
    return _templates().get_template("report.md.j2").render(_context(results, problems, meta))


@functools.cache
def _markdown():
    # escape=True: student ids, messages and exception texts are the students' text
    return mistune.create_markdown(escape=True, plugins=["table"])


def md_to_html(md: str, title="Grading report") -> str:
    """The report's HTML page (templates/report.html.j2) around the Markdown text."""
    # the body is HTML already, its text escaped by mistune (the template marks it safe)
    return _templates().get_template("report.html.j2").render(title=title, body=_markdown()(md))


def write_all(out: pathlib.Path, results, problems, meta, similarity=None):
    results = sorted(results, key=lambda r: (r["chapter"], r["student"]))
    write_csv(out, results)
    md = class_report(results, problems, meta)
    page = md_to_html(md)
    if similarity is not None:
        md, page = _with_similarity(md, page, similarity, meta.get("similarity_threshold", 0.5))
    (out / "report.md").write_text(md, encoding="utf-8")
    (out / "report.html").write_text(page, encoding="utf-8")
    histogram(out, results)
    (out / "results.json").write_text(json.dumps({"meta": meta, "problems": problems, "results": results,
                                                  "similarity": similarity}, indent=1, default=str,
                                                 ensure_ascii=False), encoding="utf-8")


def _with_similarity(md, page, similarity, threshold):
    """The report with its similarity section (autograder.similarity): Markdown list, HTML side by side."""
    from . import similarity as sim
    return md + "\n" + sim.markdown(similarity, threshold), page + "\n" + sim.html_section(similarity, threshold)
