"""Seconds per submission: raw nbclient, stock ``nbgrader autograde``, this grader (--jobs 1, 2,
a local Dask cluster of 2 workers), and a projection for large classes.

Not a timed test.  On the same submissions in one run (half the reference solution, half the
blank release, of each chapter), in a throw-away nbgrader course folder:

1. raw execution of each submitted notebook with nbclient (no sandbox, no grading): the limit;
2. stock ``nbgrader autograde`` (its own kernel per notebook, unsandboxed, serial);
3. ``python -m autograder grade --jobs 1`` and ``--jobs 2`` (sandboxed, trusted checks,
   gradebook, report; feedback off so that it does the same work as autograde);
4. ``--cluster local --jobs 2`` (the same on a local Dask cluster of two workers).

Usage: ``python benchmarks/bench_grading.py [--chapters 01_frames,04_distortion,05_plucker]
[--n 20] [--json out.json]`` (``--n`` submissions per chapter).
"""
from __future__ import annotations

import argparse
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time

REPO = pathlib.Path(__file__).resolve().parent.parent
PY = sys.executable
BIN = pathlib.Path(PY).parent


def make_course(root: pathlib.Path, chapters):
    (root / "solutions").mkdir(parents=True)
    for ch in chapters:
        shutil.copytree(REPO / "solutions" / ch, root / "solutions" / ch)
    (root / "nbgrader_config.py").write_text(
        "c = get_config()\n"
        "c.CourseDirectory.root = %r\n"
        "c.CourseDirectory.source_directory = 'solutions'\n"
        "c.CourseDirectory.release_directory = 'notebooks'\n"
        "c.CourseDirectory.ignore = ['.ipynb_checkpoints', '*.pyc', '__pycache__', 'feedback', 'checks.py']\n"
        "c.ClearSolutions.code_stub = {'python': '# YOUR CODE HERE\\nraise NotImplementedError()'}\n"
        "c.Execute.timeout = 120\n" % str(root))
    os.symlink(REPO / "camgeo", root / "camgeo")
    if (REPO / "data").is_dir():
        os.symlink(REPO / "data", root / "data")
    for ch in chapters:
        run([str(BIN / "nbgrader"), "generate_assignment", ch, "--force", "--log-level=ERROR"], cwd=root)


def run(cmd, cwd=None, env=None):
    r = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit("failed: %s\n%s" % (" ".join(map(str, cmd)), (r.stderr or r.stdout)[-3000:]))
    return r


def make_submissions(root: pathlib.Path, chapters, n: int):
    subs = root / "submitted"
    for ch, i in ((ch, i) for ch in chapters for i in range(n)):
        student = "s%02d" % i
        src = root / ("solutions" if i % 2 == 0 else "notebooks") / ch / ("%s.ipynb" % ch)
        d = subs / student / ch
        d.mkdir(parents=True)
        shutil.copy(src, d / ("%s.ipynb" % ch))
    return subs


def bench_nbclient(subs):
    import nbformat
    from nbclient import NotebookClient
    t0 = time.perf_counter()
    for nbp in sorted(subs.glob("*/*/*.ipynb")):
        nb = nbformat.read(str(nbp), as_version=4)
        NotebookClient(nb, timeout=120, allow_errors=True, kernel_name="python3",
                       resources={"metadata": {"path": str(nbp.parent)}}).execute(stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def projection(per_sub_one, speedup2, sizes=(1_000, 10_000), cores=(2, 16, 64, 256)):
    """Hours to grade a class on N cores, from the measured figures.

    Per core the rate is that of --jobs 1; the parallel efficiency measured at two workers
    (speed-up / 2) is assumed to hold per node of two cores, which is optimistic for a shared
    file system and pessimistic for nodes with more memory bandwidth: a planning figure.
    """
    eff = min(1.0, speedup2 / 2)
    rows = []
    for n in sizes:
        rows.append((n, [n * per_sub_one / (c * eff) / 3600 for c in cores]))
    return cores, rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--chapters", default="01_frames,04_distortion,05_plucker")
    ap.add_argument("--n", type=int, default=20, help="submissions per chapter (half reference, half blank)")
    ap.add_argument("--json", default=None, help="also write the figures here")
    args = ap.parse_args()
    chapters = [c for c in args.chapters.split(",") if c]
    # the sandboxed kernels run single-threaded BLAS; give every contender the same
    env = dict(os.environ, MPLBACKEND="Agg", PATH=str(BIN) + os.pathsep + os.environ.get("PATH", ""),
               OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", MKL_NUM_THREADS="1")
    os.environ.update(env)
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="bench-grading-"))
    try:
        course = tmp / "course"
        make_course(course, chapters)
        subs = make_submissions(course, chapters, args.n)
        n = args.n * len(chapters)
        times = {}
        times["nbclient (raw execution)"] = bench_nbclient(subs)
        t0 = time.perf_counter()
        for ch in chapters:
            run([str(BIN / "nbgrader"), "autograde", ch, "--force", "--log-level=ERROR"], cwd=course, env=env)
        times["nbgrader autograde (stock)"] = time.perf_counter() - t0
        for label, extra in (("autograder --jobs 1", ["--jobs", "1"]), ("autograder --jobs 2", ["--jobs", "2"]),
                             ("autograder, Dask 2 workers", ["--cluster", "local", "--jobs", "2"])):
            t0 = time.perf_counter()
            run([PY, "-m", "autograder", "grade", str(subs), "--out", str(tmp / label.replace(" ", "_")),
                 "--course-dir", str(course), "--gradebook", str(tmp / (label.replace(" ", "_") + ".db")),
                 "--no-feedback", "--quiet", "--fresh"] + extra, cwd=course, env=env)
            times[label] = time.perf_counter() - t0
        raw = times["nbclient (raw execution)"]
        one = times["autograder --jobs 1"]
        print("chapters %s, %d submissions (half reference, half blank), %d CPUs" % (
            ", ".join(chapters), n, os.cpu_count()))
        print("%-30s %12s %14s" % ("", "s/submission", "vs raw"))
        for k, v in times.items():
            print("%-30s %12.2f %13.2fx" % (k, v / n, v / raw))
        sp2 = one / times["autograder --jobs 2"]
        spd = one / times["autograder, Dask 2 workers"]
        print("speed-up over --jobs 1: --jobs 2 %.2fx, Dask 2 workers %.2fx" % (sp2, spd))
        cores, rows = projection(one / n, max(sp2, spd))
        print("\nprojected hours to grade (per-core rate of --jobs 1, efficiency of the best 2-worker run):")
        print("%-14s" % "submissions" + "".join("%12s" % ("%d cores" % c) for c in cores))
        for size, hours in rows:
            print("%-14d" % size + "".join("%12.2f" % h for h in hours))
        if args.json:
            pathlib.Path(args.json).write_text(json.dumps({"chapters": chapters, "n": n, "seconds": times,
                                                           "projection": rows}, indent=1))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
