"""Seconds per submission: raw nbclient, stock ``nbgrader autograde``, this grader (--jobs 1, 2).

Not a timed test.  On the same submissions in one run (half the reference solution,
half the blank release of one chapter), in a throw-away nbgrader course folder:

1. raw execution of each submitted notebook with nbclient (no sandbox, no grading);
2. stock ``nbgrader autograde`` (its own kernel per notebook, unsandboxed, serial);
3. ``python -m autograder grade --jobs 1`` and ``--jobs 2`` (sandboxed, trusted checks,
   gradebook, report; feedback off so that it does the same work as autograde).

Usage: ``python benchmarks/bench_grading.py [--chapter 05_plucker] [--n 6] [--json out.json]``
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


def default_chapter():
    chs = [p.parent for p in (REPO / "solutions").glob("[0-9][0-9]_*/checks.py")
           if (p.parent / ("%s.ipynb" % p.parent.name)).is_file()]
    if not chs:
        raise SystemExit("no chapter with checks.py in solutions/")
    return min(chs, key=lambda p: (p / ("%s.ipynb" % p.name)).stat().st_size).name


def make_course(root: pathlib.Path, ch: str):
    (root / "solutions").mkdir(parents=True)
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
    run([str(BIN / "nbgrader"), "generate_assignment", ch, "--force", "--log-level=ERROR"], cwd=root)


def run(cmd, cwd=None, env=None):
    r = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit("failed: %s\n%s" % (" ".join(map(str, cmd)), (r.stderr or r.stdout)[-3000:]))
    return r


def make_submissions(root: pathlib.Path, ch: str, n: int):
    subs = root / "submitted"
    for i in range(n):
        student = "s%02d" % i
        src = (root / "solutions" / ch / ("%s.ipynb" % ch)) if i % 2 == 0 else (root / "notebooks" / ch / ("%s.ipynb" % ch))
        d = subs / student / ch
        d.mkdir(parents=True)
        shutil.copy(src, d / ("%s.ipynb" % ch))
    return subs


def bench_nbclient(subs, ch):
    import nbformat
    from nbclient import NotebookClient
    t0 = time.perf_counter()
    for nbp in sorted(subs.glob("*/%s/%s.ipynb" % (ch, ch))):
        nb = nbformat.read(str(nbp), as_version=4)
        NotebookClient(nb, timeout=120, allow_errors=True, kernel_name="python3",
                       resources={"metadata": {"path": str(nbp.parent)}}).execute(stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--chapter", default=None)
    ap.add_argument("--n", type=int, default=6, help="number of submissions (half reference, half blank)")
    ap.add_argument("--json", default=None, help="also write the figures here")
    args = ap.parse_args()
    ch = args.chapter or default_chapter()
    # the sandboxed kernels run single-threaded BLAS; give every contender the same
    env = dict(os.environ, MPLBACKEND="Agg", PATH=str(BIN) + os.pathsep + os.environ.get("PATH", ""),
               OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", MKL_NUM_THREADS="1")
    os.environ.update(env)
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="bench-grading-"))
    try:
        course = tmp / "course"
        make_course(course, ch)
        subs = make_submissions(course, ch, args.n)
        n = args.n
        times = {}
        times["nbclient (raw execution)"] = bench_nbclient(subs, ch)
        t0 = time.perf_counter()
        run([str(BIN / "nbgrader"), "autograde", ch, "--force", "--log-level=ERROR"], cwd=course, env=env)
        times["nbgrader autograde (stock)"] = time.perf_counter() - t0
        for jobs in (1, 2):
            t0 = time.perf_counter()
            run([PY, "-m", "autograder", "grade", str(subs), "--out", str(tmp / ("res%d" % jobs)),
                 "--course-dir", str(course), "--gradebook", str(tmp / ("gb%d.db" % jobs)), "--jobs", str(jobs),
                 "--no-feedback", "--quiet", "--fresh"], cwd=course, env=env)
            times["autograder --jobs %d" % jobs] = time.perf_counter() - t0
        stock = times["nbgrader autograde (stock)"]
        one = times["autograder --jobs 1"]
        print("chapter %s, %d submissions (%d reference, %d blank), %d CPUs" % (
            ch, n, (n + 1) // 2, n // 2, os.cpu_count()))
        print("%-30s %12s %14s" % ("", "s/submission", "vs stock"))
        for k, v in times.items():
            print("%-30s %12.2f %13.2fx" % (k, v / n, v / stock))
        print("speed-up --jobs 2 over --jobs 1: %.2fx" % (one / times["autograder --jobs 2"]))
        with open(tmp / "res1" / "grades.csv") as f:
            print("grades (--jobs 1):", " ".join(l.split(",")[0] + "=" + l.split(",")[2] for l in f.read().split("\n")[1:] if l))
        if args.json:
            pathlib.Path(args.json).write_text(json.dumps({"chapter": ch, "n": n, "seconds": times}, indent=1))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
