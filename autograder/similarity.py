"""Near-identical answer cells: pairs of students, and students against the reference.

Fingerprinting is *winnowing* (Schleimer, Wilkerson and Aiken, "Winnowing: local
algorithms for document fingerprinting", SIGMOD 2003; the algorithm behind MOSS) on
Python tokens, written here rather than taken from a package:

* the tokens come from Python's own ``tokenize``, so the normalisation can be exact for
  Python: every local name becomes ``V`` (renaming variables changes nothing), while
  keywords, builtins, module names (``np``, ``cv2``...), attribute names (``.svd``,
  ``.T``) and numbers are kept, because they carry the method; comments, blank lines and
  string contents (docstrings) are dropped;
* each answer cell yields the k-grams of its token stream (k = :data:`K`), hashed; in every
  window of :data:`W` consecutive hashes the minimum is kept (the rightmost on ties).  Any
  passage of ``K + W - 1`` tokens that two cells share is guaranteed to give a common
  fingerprint, and reordering statements keeps the fingerprints inside each statement;
* the fingerprints of the release's own cell (the template: signature, docstring, stub)
  are removed, and so are those found in more than :data:`COMMON` of the class's answers
  to that exercise (code everybody writes, as MOSS does);
* two submissions are compared exercise by exercise; their similarity is the summed
  overlap over the summed union of fingerprints (weighted Jaccard), so one short identical
  cell among many different ones does not flag a pair.

copydetect (PyPI) implements the same algorithm for whole files through Pygments tokens;
we need it per answer cell, with nbgrader's template removed and a Python-exact
normalisation, which is a page of code, so no dependency is added for it.
"""
from __future__ import annotations

import builtins
import hashlib
import html
import io
import keyword
import tokenize

K = 8          # tokens per k-gram
W = 4          # winnowing window (in k-grams)
COMMON = 0.4   # fingerprints in more than this share of a class's answers are ignored
MIN_FINGERPRINTS = 3   # an answer with fewer (a stub, one line) is not compared
DEFAULT_THRESHOLD = 0.5

KEEP = set(dir(builtins)) | {"np", "numpy", "cv2", "scipy", "sp", "math", "linalg", "plt", "sympy", "camgeo", "self"}


def tokens(src):
    """Normalised tokens of Python source (see the module docstring); [] if it does not tokenize."""
    out, prev = [], None
    try:
        for t in tokenize.generate_tokens(io.StringIO(src).readline):
            if t.type in (tokenize.COMMENT, tokenize.NL, tokenize.ENCODING, tokenize.ENDMARKER):
                continue
            if t.type == tokenize.NEWLINE:
                tok = ";"
            elif t.type == tokenize.INDENT:
                tok = "{"
            elif t.type == tokenize.DEDENT:
                tok = "}"
            elif t.type == tokenize.NAME:
                tok = t.string if (keyword.iskeyword(t.string) or t.string in KEEP or prev == ".") else "V"
            elif t.type == tokenize.NUMBER:
                tok = t.string
            elif t.type == tokenize.STRING:
                tok = "S"
            else:
                tok = t.string
            out.append(tok)
            prev = t.string
    except (tokenize.TokenError, IndentationError, SyntaxError):
        return out
    return out


def _h(gram):
    return int.from_bytes(hashlib.blake2b("\x1f".join(gram).encode(), digest_size=8).digest(), "little")


def fingerprints(src, k=K, w=W):
    """The winnowed fingerprints of a cell's source (a set of 64-bit hashes)."""
    toks = tokens(src)
    if len(toks) < k:
        return {_h(toks)} if toks else set()
    hs = [_h(toks[i:i + k]) for i in range(len(toks) - k + 1)]
    if len(hs) <= w:
        return {min(hs)}
    out = set()
    for i in range(len(hs) - w + 1):
        win = hs[i:i + w]
        m = min(win)
        out.add(m)
    return out


def answer_cells(nb, grade_ids):
    """{grade_id: source} of a notebook's answer cells among ``grade_ids``."""
    out = {}
    for c in nb.cells:
        meta = (c.get("metadata", {}) or {}).get("nbgrader", {}) or {}
        gid = meta.get("grade_id")
        if c.get("cell_type") == "code" and gid in grade_ids and gid not in out:
            out[gid] = c.source if isinstance(c.source, str) else "".join(c.source)
    return out


def compare_class(answers, template, reference=None, threshold=DEFAULT_THRESHOLD, common=COMMON):
    """Pairs of near-identical submissions of one chapter.

    answers:   {student: {grade_id: source}}
    template:  {grade_id: source of the release's cell} (its fingerprints are excluded)
    reference: {grade_id: source of the solution's cell}, compared with every student
    Returns a list of dicts (a, b, score, cells: [(grade_id, score, source_a, source_b)]),
    highest score first; ``b`` is ``"(reference)"`` for a near-copy of the reference.
    """
    gids = sorted(set(template) | {g for a in answers.values() for g in a} | set(reference or {}))
    tmpl = {g: fingerprints(template.get(g, "")) for g in gids}
    fps = {s: {g: fingerprints(src) - tmpl[g] for g, src in a.items()} for s, a in answers.items()}
    n = max(1, len(fps))
    ignore = {}
    for g in gids:
        count = {}
        for s in fps:
            for h in fps[s].get(g, ()):
                count[h] = count.get(h, 0) + 1
        ignore[g] = {h for h, c in count.items() if n >= 5 and c > common * n}
    for s in fps:
        for g in list(fps[s]):
            fps[s][g] = fps[s][g] - ignore[g]
    sources = {s: dict(a) for s, a in answers.items()}
    if reference:
        fps["(reference)"] = {g: fingerprints(src) - tmpl[g] for g, src in reference.items()}
        sources["(reference)"] = dict(reference)
    names = sorted(s for s in fps if s != "(reference)") + (["(reference)"] if reference else [])
    pairs = []
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            inter = union = 0
            cells = []
            for g in gids:
                fa, fb = fps[a].get(g, set()), fps[b].get(g, set())
                if len(fa) < MIN_FINGERPRINTS or len(fb) < MIN_FINGERPRINTS:
                    continue
                ci, cu = len(fa & fb), len(fa | fb)
                inter += ci
                union += cu
                cells.append((g, ci / cu if cu else 0.0, sources[a].get(g, ""), sources[b].get(g, "")))
            if union == 0:
                continue
            score = inter / union
            if score >= threshold:
                cells.sort(key=lambda c: -c[1])
                pairs.append({"a": a, "b": b, "score": round(score, 3), "cells": cells})
    pairs.sort(key=lambda p: -p["score"])
    return pairs


def class_similarity(found, sdir, rdir, threshold=DEFAULT_THRESHOLD, read=None):
    """{chapter: pairs} for the submissions ``found`` [(student, chapter, notebook path)]."""
    import nbformat
    from .notebook import Ungradeable, nb_meta, read_submission
    out = {}
    for ch in sorted({c for _s, c, _p in found}):
        try:
            src = nbformat.read(str(sdir / ch / ("%s.ipynb" % ch)), as_version=4)
        except (OSError, ValueError):
            continue
        gids = {nb_meta(c)["grade_id"] for c in src.cells if nb_meta(c).get("solution") and nb_meta(c).get("grade_id")}
        reference = answer_cells(src, gids)
        rel_path = rdir / ch / ("%s.ipynb" % ch)
        template = answer_cells(nbformat.read(str(rel_path), as_version=4), gids) if rel_path.is_file() else {}
        answers = {}
        for student, c, path in found:
            if c != ch:
                continue
            try:
                nb, _notes = read_submission(path)
            except Ungradeable:
                continue
            answers[student] = answer_cells(nb, gids)
        out[ch] = compare_class(answers, template, reference, threshold)
    return out


def markdown(sim, threshold):
    """The report's similarity section (Markdown; the side-by-side view is in :func:`html_section`)."""
    L = ["## Similar answers", "",
         "Pairs of submissions whose answer cells are near-identical after renaming and reordering, and "
         "submissions near-identical to the reference solution (winnowed token fingerprints, template code "
         "excluded; threshold %.2f). Similar is not proof of copying: read the cells side by side." % threshold, ""]
    any_ = False
    for ch, pairs in sorted(sim.items()):
        for p in pairs:
            any_ = True
            top = ", ".join("%s %.0f%%" % (g, 100 * s) for g, s, _a, _b in p["cells"][:4])
            L.append("- %s: %s and %s: %.0f%% (%s)" % (ch, p["a"], p["b"], 100 * p["score"], top))
    if not any_:
        L.append("None.")
    L.append("")
    return "\n".join(L)


def html_section(sim, threshold):
    """The similarity section of report.html, each pair with its cells side by side."""
    out = ["<h2 id='similar'>Similar answers</h2>",
           "<p>Pairs of submissions whose answer cells are near-identical after renaming and reordering, and "
           "submissions near-identical to the reference (winnowed token fingerprints, template code excluded; "
           "threshold %.2f). Similar is not proof of copying: read the cells side by side.</p>" % threshold]
    n = 0
    for ch, pairs in sorted(sim.items()):
        for p in pairs:
            n += 1
            out.append("<details><summary>%s: <b>%s</b> and <b>%s</b>: %.0f%%</summary>" % (
                html.escape(ch), html.escape(p["a"]), html.escape(p["b"]), 100 * p["score"]))
            out.append("<table class='sbs'><tr><th>cell</th><th>%s</th><th>%s</th></tr>" % (
                html.escape(p["a"]), html.escape(p["b"])))
            for g, s, a, b in p["cells"]:
                out.append("<tr><td>%s<br>%.0f%%</td><td><pre>%s</pre></td><td><pre>%s</pre></td></tr>" % (
                    html.escape(g), 100 * s, html.escape(a), html.escape(b)))
            out.append("</table></details>")
    if not n:
        out.append("<p>None.</p>")
    out.append("<style>table.sbs pre{margin:0;font-size:85%;white-space:pre-wrap}"
               "table.sbs td{vertical-align:top;max-width:30em}</style>")
    return "\n".join(out)
