"""RESULTS: grades.csv, results.json, the class report (Markdown and HTML) and a histogram."""
from __future__ import annotations

import csv
import html
import json
import pathlib


def write_csv(out: pathlib.Path, results):
    with open(out / "grades.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["student_id", "assignment", "score", "max_score", "status", "tampering_suspected",
                    "anomalies", "reason"])
        for r in results:
            w.writerow([r["student"], r["chapter"], "%g" % r["score"], "%g" % r["max_score"], r["status"],
                        "yes" if r.get("tampering") else "no", len(r.get("anomalies", [])), r.get("reason", "")])


def histogram(out: pathlib.Path, results):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import MaxNLocator
    chapters = sorted({r["chapter"] for r in results})
    fig, axes = plt.subplots(1, max(1, len(chapters)), figsize=(4 * max(1, len(chapters)), 3), squeeze=False)
    for ax, ch in zip(axes[0], chapters):
        rs = [r for r in results if r["chapter"] == ch]
        mx = max((r["max_score"] for r in rs), default=1) or 1
        ax.hist([100.0 * r["score"] / mx for r in rs], bins=[i * 10 for i in range(11)], color="#4477aa",
                edgecolor="white")
        ax.set_title("%s (%d submissions)" % (ch, len(rs)))
        ax.set_xlabel("score (%% of %g points)" % mx)
        ax.set_ylabel("students")
        ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    if not chapters:
        axes[0][0].set_title("no submissions graded")
    fig.tight_layout()
    fig.savefig(out / "histogram.png", dpi=100)
    plt.close(fig)


def class_report(results, problems, meta):
    """The class report as Markdown text."""
    L = ["# Grading report", ""]
    L.append("- run: %s; seed recorded in `state.json`; %d submissions graded with --jobs %s" % (
        meta["when"], len(results), meta["jobs"]))
    if meta.get("unsafe"):
        L.append("- **UNSAFE: student code ran WITHOUT a sandbox** (`--unsafe-no-sandbox`): %s" % meta.get("sandbox_reason", ""))
    else:
        L.append("- sandbox: bubblewrap (no network, private filesystem, caps: %s)" % meta.get("limits", ""))
    L.append("")
    chapters = sorted({r["chapter"] for r in results})
    for ch in chapters:
        rs = [r for r in results if r["chapter"] == ch]
        graded = [r for r in rs if r["status"] == "graded"]
        mx = max((r["max_score"] for r in rs), default=0)
        mean = sum(r["score"] for r in rs) / len(rs) if rs else 0
        L += ["## %s" % ch, "", "%d submissions, %d graded, mean score %.2f / %g" % (len(rs), len(graded), mean, mx), "",
              "| exercise (test cell) | points | pass rate | notebook's own test passed |", "| --- | --- | --- | --- |"]
        gids = []
        for r in rs:
            for g in r.get("cells", {}):
                if g not in gids:
                    gids.append(g)
        for g in gids:
            cells = [r["cells"][g] for r in graded if g in r.get("cells", {})]
            n = len(cells) or 1
            L.append("| %s | %g | %.0f%% (%d/%d) | %.0f%% |" % (
                g, cells[0]["max_points"] if cells else 0, 100.0 * sum(c["trusted"] for c in cells) / n,
                sum(c["trusted"] for c in cells), len(cells), 100.0 * sum(bool(c["own_test"]) for c in cells) / n))
        L += ["", "| student | score | status | flags |", "| --- | --- | --- | --- |"]
        for r in rs:
            flags = []
            if r.get("tampering"):
                flags.append("suspected tampering")
            if r.get("anomalies"):
                flags.append("%d structural edits" % len(r["anomalies"]))
            if r.get("kernel_died") is not None:
                flags.append("kernel died")
            if any(c.get("forbidden") for c in r.get("cells", {}).values()):
                flags.append("forbidden call")
            L.append("| %s | %g / %g | %s | %s |" % (r["student"], r["score"], r["max_score"], r["status"],
                                                   ", ".join(flags)))
        L.append("")
    L += ["## Could not be graded", ""]
    bad = [r for r in results if r["status"] != "graded"]
    if not bad and not problems:
        L.append("None.")
    for r in bad:
        L.append("- %s / %s: %s (%s)" % (r["student"], r["chapter"], r["status"], r.get("reason", "")))
    for who, what, why in problems:
        L.append("- %s%s: %s" % (who, " / " + what if what else "", why))
    L += ["", "## Suspected tampering", "",
          "Locked cells edited or retagged, or the notebook's own test passed while the trusted check "
          "failed (a trick that silences tests, or hidden tests weaker than the check): look at these by hand.", ""]
    sus = [r for r in results if r.get("tampering")]
    if not sus:
        L.append("None.")
    for r in sus:
        for t in r["tampering"]:
            L.append("- %s / %s: %s" % (r["student"], r["chapter"], t))
    L += ["", "## Faults and anomalies", ""]
    any_ = False
    for r in results:
        for a in r.get("anomalies", []) + r.get("events", []) + r.get("notes", []):
            L.append("- %s / %s: %s" % (r["student"], r["chapter"], a))
            any_ = True
        for g, c in r.get("cells", {}).items():
            if c.get("forbidden"):
                L.append("- %s / %s: %s uses a forbidden call: %s" % (r["student"], r["chapter"], g, "; ".join(c["forbidden"])))
                any_ = True
    if not any_:
        L.append("None.")
    L.append("")
    return "\n".join(L)


def md_to_html(md: str) -> str:
    """A tiny Markdown-to-HTML for the report (headings, lists, tables, paragraphs)."""
    out, in_list, in_table = ["<!doctype html><meta charset='utf-8'><title>Grading report</title>",
                              "<style>body{font-family:sans-serif;max-width:60em;margin:2em auto}"
                              "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 8px}</style>",
                              "<img src='histogram.png' alt='score histogram' style='max-width:100%'>"], False, False
    import re
    def inline(s):
        s = html.escape(s)
        s = re.sub(r"\*\*(.+?)\*\*", r"<b>\1</b>", s)
        return re.sub(r"`(.+?)`", r"<code>\1</code>", s)
    for line in md.splitlines():
        if in_list and not line.startswith("- "):
            out.append("</ul>"); in_list = False
        if in_table and not line.startswith("|"):
            out.append("</table>"); in_table = False
        if line.startswith("#"):
            n = len(line) - len(line.lstrip("#"))
            out.append("<h%d>%s</h%d>" % (n, inline(line[n:].strip()), n))
        elif line.startswith("- "):
            if not in_list:
                out.append("<ul>"); in_list = True
            out.append("<li>%s</li>" % inline(line[2:]))
        elif line.startswith("|"):
            cells = [c.strip() for c in line.strip("|").split("|")]
            if all(set(c) <= {"-"} for c in cells):
                continue
            if not in_table:
                out.append("<table>"); in_table = True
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
    (out / "report.md").write_text(md)
    (out / "report.html").write_text(page)
    histogram(out, results)
    (out / "results.json").write_text(json.dumps({"meta": meta, "problems": problems, "results": results,
                                                  "similarity": similarity}, indent=1, default=str))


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
