"""RESULTS: grades.csv, results.json, the class report (Markdown and HTML) and histograms.

Every submission the intake saw is a row of grades.csv: graded, ungradeable, error or
refused, with the reason.  ``tampering_suspected`` is "yes" only on evidence in the notebook
(locked cells edited or retagged, test machinery patched); a notebook whose own test passed
while the trusted check failed is ``weak_visible_test`` (usually an honest mistake).
"""
from __future__ import annotations

import csv
import html
import json
import pathlib
import re

from .records import DEATH_EVENTS, TIMEOUT_EVENTS, CheckErrorKind, event_kinds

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


def class_report(results, problems, meta):
    """The class report as Markdown text."""
    L = ["# Grading report", ""]
    n_ref = sum(r["status"] == "refused" for r in results)
    L.append("- run: %s; seed recorded in `state.json`; %d submissions seen, %d graded, %d refused, with --jobs %s" % (
        meta["when"], len(results), sum(r["status"] == "graded" for r in results), n_ref, meta["jobs"]))
    if meta.get("layout"):
        L.append("- submissions read as the %s layout%s" % (meta["layout"], "; roster %s" % meta["roster"]
                                                           if meta.get("roster") else ""))
    if meta.get("gradebook_backup"):
        L.append("- gradebook backed up before this run to `%s`" % meta["gradebook_backup"])
    if meta.get("due_dates"):
        dues = ", ".join("%s %s" % kv for kv in sorted(meta["due_dates"].items()))
        L.append("- due dates: %s; late penalty: %s" % (dues, meta.get("late_penalty", "none")))
    if meta.get("unsafe"):
        L.append("- **UNSAFE: student code ran WITHOUT a sandbox** (`--unsafe-no-sandbox`): %s"
                 % meta.get("sandbox_reason", ""))
    else:
        L.append("- sandbox: bubblewrap (no network, private filesystem, caps: %s)" % meta.get("limits", ""))
    L.append("")
    chapters = sorted({r["chapter"] for r in results if r["status"] != "refused"})
    for ch in chapters:
        rs = [r for r in results if r["chapter"] == ch]
        graded = [r for r in rs if r["status"] == "graded"]
        scored = [r for r in rs if r["status"] != "refused"]
        mx = max((r["max_score"] for r in rs), default=0)
        mean = sum(r["score"] for r in scored) / len(scored) if scored else 0
        L += ["## %s" % ch, "", "![score histogram of %s](histogram-%s.png)" % (ch, _slug(ch)), "",
              "%d submissions, %d graded, mean score %.2f / %g" % (len(rs), len(graded), mean, mx), "",
              "| exercise (test cell) | points | pass rate | notebook's own test passed "
              "| own test passed, check failed |",
              "| --- | --- | --- | --- | --- |"]
        gids = []
        for r in rs:
            for g in r.get("cells", {}):
                if g not in gids:
                    gids.append(g)
        for g in gids:
            cells = [r["cells"][g] for r in graded if g in r.get("cells", {})]
            n = len(cells) or 1
            L.append("| %s | %g | %.0f%% (%d/%d) | %.0f%% | %d |" % (
                g, cells[0]["max_points"] if cells else 0, 100.0 * sum(c["trusted"] for c in cells) / n,
                sum(c["trusted"] for c in cells), len(cells), 100.0 * sum(bool(c["own_test"]) for c in cells) / n,
                sum(bool(c["own_test"]) and not c["trusted"] for c in cells)))
        L += ["", EXPLAIN_RATES, "", "| student | score | status | flags |", "| --- | --- | --- | --- |"]
        for r in rs:
            L.append("| %s | %g / %g | %s | %s |" % (r["student"], r["score"], r["max_score"], r["status"],
                                                   ", ".join(flags_of(r))))
        L.append("")
    L += ["## Refused", ""]
    refused = [r for r in results if r["status"] == "refused"]
    if not refused:
        L.append("None.")
    else:
        L += ["Not graded; each is a row of grades.csv with status `refused`. Expected layouts: "
              "`SUBMISSIONS/<student_id>/<chapter>/<chapter>.ipynb`, a Canvas or a Moodle download "
              "(README, *Submissions from an LMS*).", ""]
    for r in refused:
        L.append("- %s%s (from `%s`): %s" % (r["student"], " / " + r["chapter"] if r["chapter"] != "(unknown)" else "",
                                            r.get("source", ""), r.get("reason", "")))
    L += ["", "## Could not be graded", ""]
    bad = [r for r in results if r["status"] not in ("graded", "refused")]
    if not bad and not problems:
        L.append("None.")
    for r in bad:
        L.append("- %s / %s: %s (%s)" % (r["student"], r["chapter"], r["status"], r.get("reason", "")))
    for who, what, why in problems:
        L.append("- %s%s: %s" % (who, " / " + what if what else "", why))
    L += ["", "## Suspected tampering", "", EXPLAIN_SUSPICION, ""]
    sus = [r for r in results if r.get("tampering")]
    if not sus:
        L.append("None.")
    for r in sus:
        for t in r["tampering"]:
            L.append("- %s / %s: %s" % (r["student"], r["chapter"], t))
    L += ["", "## Weak visible tests (not tampering)", "", EXPLAIN_WEAK, ""]
    weak = [r for r in results if r.get("weak_tests")]
    if not weak:
        L.append("None.")
    for r in weak:
        for t in r["weak_tests"]:
            L.append("- %s / %s: %s" % (r["student"], r["chapter"], t))
    L += ["", "## Syntax errors", ""]
    syn = [r for r in results if r.get("syntax_errors")]
    if not syn:
        L.append("None.")
    for r in syn:
        for t in r["syntax_errors"]:
            L.append("- %s / %s: %s" % (r["student"], r["chapter"], t))
    L += ["", "## Late submissions", ""]
    late = [r for r in results if r.get("late")]
    if not late:
        L.append("None." if meta.get("due_dates") else "None flagged (no due date in nbgrader_config.py, "
                 "`c.Autograder.due_dates`, and no LMS late flag).")
    for r in late:
        L.append("- %s / %s: %s (submitted %s; penalty %g)" % (
            r["student"], r["chapter"], r["late"], r.get("submitted_at") or "?", float(r.get("late_penalty") or 0)))
    L += ["", "## Faults and anomalies", ""]
    any_ = False
    for r in results:
        for a in r.get("anomalies", []) + r.get("events", []) + r.get("notes", []) + r.get("caps_detail", []):
            L.append("- %s / %s: %s" % (r["student"], r["chapter"], a))
            any_ = True
        for g, c in r.get("cells", {}).items():
            if c.get("forbidden"):
                L.append("- %s / %s: %s uses a forbidden call: %s" % (
                    r["student"], r["chapter"], g, "; ".join(c["forbidden"])))
                any_ = True
    if not any_:
        L.append("None.")
    L.append("")
    return "\n".join(L)


def md_to_html(md: str, title="Grading report") -> str:
    """A tiny Markdown-to-HTML for the report (headings, images, lists, tables, paragraphs)."""
    out = ["<!doctype html><meta charset='utf-8'><title>%s</title>" % html.escape(title),
           "<style>body{font-family:sans-serif;max-width:60em;margin:2em auto}"
           "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 8px}</style>"]
    in_list = in_table = False

    def inline(s):
        s = html.escape(s)
        s = re.sub(r"\*\*(.+?)\*\*", r"<b>\1</b>", s)
        s = re.sub(r"(?<![\w*])\*([^*]+?)\*(?![\w*])", r"<i>\1</i>", s)
        return re.sub(r"`(.+?)`", r"<code>\1</code>", s)
    for line in md.splitlines():
        if in_list and not line.startswith("- "):
            out.append("</ul>")
            in_list = False
        if in_table and not line.startswith("|"):
            out.append("</table>")
            in_table = False
        img = re.match(r"^!\[(.*)\]\((.+)\)$", line)
        if img:
            out.append("<img src='%s' alt='%s' style='max-width:100%%'>" % (html.escape(img.group(2), quote=True),
                                                                             html.escape(img.group(1), quote=True)))
        elif line.startswith("#"):
            n = len(line) - len(line.lstrip("#"))
            out.append("<h%d>%s</h%d>" % (n, inline(line[n:].strip()), n))
        elif line.startswith("- "):
            if not in_list:
                out.append("<ul>")
                in_list = True
            out.append("<li>%s</li>" % inline(line[2:]))
        elif line.startswith("|"):
            cells = [c.strip() for c in line.strip("|").split("|")]
            if all(set(c) <= {"-"} for c in cells):
                continue
            if not in_table:
                out.append("<table>")
                in_table = True
                out.append("<tr>%s</tr>" % "".join("<th>%s</th>" % inline(c) for c in cells))
            else:
                out.append("<tr>%s</tr>" % "".join("<td>%s</td>" % inline(c) for c in cells))
        elif line.strip():
            out.append("<p>%s</p>" % inline(line))
    if in_list:
        out.append("</ul>")
    if in_table:
        out.append("</table>")
    return "\n".join(out)


def write_all(out: pathlib.Path, results, problems, meta, similarity=None):
    results = sorted(results, key=lambda r: (r["chapter"], r["student"]))
    write_csv(out, results)
    md = class_report(results, problems, meta) + dependency_section(results)
    page = md_to_html(md)
    if similarity is not None:
        md, page = _with_similarity(md, page, similarity, meta.get("similarity_threshold", 0.5))
    (out / "report.md").write_text(md, encoding="utf-8")
    (out / "report.html").write_text(page, encoding="utf-8")
    histogram(out, results)
    (out / "results.json").write_text(json.dumps({"meta": meta, "problems": problems, "results": results,
                                                  "similarity": similarity}, indent=1, default=str,
                                                 ensure_ascii=False), encoding="utf-8")


def dependency_section(results):
    """Exercises judged with the reference of the earlier exercise functions they call."""
    L = ["## Judged on their own", "",
         "An exercise that fails as submitted is checked again with the earlier exercise functions whose "
         "own checks failed replaced by the reference (computed by the grader): \"fails on its own\" or "
         "\"passes with the reference\" (credit as set by --dependency-credit).", ""]
    n = 0
    for r in results:
        for g, c in r.get("cells", {}).items():
            if c.get("with_reference"):
                n += 1
                names = ", ".join("`%s`" % u for u in c["with_reference"])
                L.append("- %s / %s: %s %s (%g / %g points)" % (
                    r["student"], r["chapter"], g,
                    "fails on its own; passes with the reference %s" % names if c.get("passes_with_reference")
                    else "fails on its own, and with the reference %s too" % names, c["points"], c["max_points"]))
    if not n:
        L.append("None.")
    L.append("")
    return "\n".join(L)


def _with_similarity(md, page, similarity, threshold):
    """The report with its similarity section (autograder.similarity): Markdown list, HTML side by side."""
    from . import similarity as sim
    return md + "\n" + sim.markdown(similarity, threshold), page + "\n" + sim.html_section(similarity, threshold)
