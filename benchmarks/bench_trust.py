"""The measures of issue 15 (grading that is fair and hard to game), in one run.

Not a timed test.  Prints:

1. the cascade share: of the single-mistake submissions generated from each chapter's
   reference (tests/corpus/mutants.py, up to 2 per exercise, each failing its own check),
   the share that loses points outside the wrong exercise, judged as submitted (before) and
   with earlier failed exercises answered by the reference (after, what the grader's
   dependency proxies do); and whether any wrong exercise passed;
2. the forbidden-call corpus (tests/corpus/evasions.py) graded by the grader's harness:
   evasions caught, honest look-alikes at full marks, seconds per guarded check;
3. similarity precision and recall on the generated class (tests/corpus/similar_class.py)
   at several thresholds.

Usage: ``python benchmarks/bench_trust.py [--chapters 01_frames,02_rotations] [--json out.json]``
"""
from __future__ import annotations

import argparse
import json
import pathlib
import subprocess
import sys
import tempfile
import time
import warnings

REPO = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "tests" / "corpus"))


def cascade(chapters):
    import mutants
    out, allrows = {}, []
    for ch in chapters:
        t0 = time.monotonic()
        ms = mutants.chapter_mutants(ch, per_function=2)
        rows = mutants.cascade(ch, ms)
        allrows += rows
        out[ch] = {"mutants": len(rows), "before": mutants.share(rows, "lost_before"),
                   "after": mutants.share(rows, "lost_after"),
                   "wrong_passed": sum(not r["own_fails_after"] for r in rows),
                   "seconds": round(time.monotonic() - t0, 1)}
        print("%-18s %3d mutants  lose points elsewhere: before %5.1f%%  after %5.1f%%  wrong exercise passed: %d" % (
            ch, len(rows), 100 * out[ch]["before"], 100 * out[ch]["after"], out[ch]["wrong_passed"]), flush=True)
    out["all"] = {"mutants": len(allrows), "before": mutants.share(allrows, "lost_before"),
                  "after": mutants.share(allrows, "lost_after")}
    print("%-18s %3d mutants  lose points elsewhere: before %5.1f%%  after %5.1f%%" % (
        "all", len(allrows), 100 * out["all"]["before"], 100 * out["all"]["after"]))
    return out


def evasions():
    with tempfile.TemporaryDirectory() as d:
        path = pathlib.Path(d) / "scores.json"
        subprocess.run([sys.executable, "-W", "ignore", str(REPO / "tests" / "corpus" / "guarded.py"), str(path)],
                       check=True)
        rows = json.loads(path.read_text())
    ev = {k: v for k, v in rows.items() if v["expected"] == "caught"}
    ho = {k: v for k, v in rows.items() if v["expected"] == "honest"}
    caught = sum(v["points"] == 0 for v in ev.values())
    full = sum(v["points"] == 1 for v in ho.values())
    secs = sorted(v["seconds"] for v in rows.values())
    print("evasions caught %d / %d; honest look-alikes at full marks %d / %d; guarded check median %.2f s" % (
        caught, len(ev), full, len(ho), secs[len(secs) // 2]))
    return {"caught": caught, "evasions": len(ev), "honest_full": full, "honest": len(ho),
            "median_check_seconds": secs[len(secs) // 2]}


def similarity_pr():
    import similar_class
    from autograder import similarity
    answers, true, sol = similar_class.make()
    out = {}
    for th in (0.3, 0.4, 0.5, 0.6, 0.7):
        pairs = similarity.compare_class(answers, similar_class.template(), sol, threshold=th)
        flagged = {frozenset((p["a"], p["b"])) for p in pairs}
        tp = len(flagged & true)
        out[th] = {"precision": tp / len(flagged) if flagged else 1.0, "recall": tp / len(true),
                   "flagged": len(flagged), "true": len(true)}
        print("similarity threshold %.1f: precision %.3f recall %.3f (%d flagged, %d true pairs, %d students)" % (
            th, out[th]["precision"], out[th]["recall"], len(flagged), len(true), len(answers)))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--chapters", default="01_frames,02_rotations,03_dlt,04_distortion,05_plucker,"
                                          "06_photogrammetry,07_zhang")
    ap.add_argument("--json", default=None)
    a = ap.parse_args(argv)
    warnings.simplefilter("ignore")
    res = {"cascade": cascade([c for c in a.chapters.split(",") if c]), "evasions": evasions(),
           "similarity": similarity_pr()}
    if a.json:
        pathlib.Path(a.json).write_text(json.dumps(res, indent=1, default=str))


if __name__ == "__main__":
    main()
