"""Seconds per submission: raw nbclient, stock ``nbgrader autograde``, this grader (--jobs 1, 2,
a local Dask cluster of 2 workers), and a projection for large classes.

Not a timed test.  On the same submissions in one run (a third the reference solution, a third
the blank release, a third half-solved, of each chapter), in a throw-away nbgrader course folder:

1. raw execution of each submitted notebook with nbclient (no sandbox, no grading): the limit;
2. stock ``nbgrader autograde`` (its own kernel per notebook, unsandboxed, serial);
3. ``python -m autograder grade --jobs 1`` and ``--jobs 2`` (sandboxed, trusted checks,
   gradebook, report; feedback off so that it does the same work as autograde);
4. ``--cluster local --jobs 2`` (the same on a local Dask cluster of two workers).

Each contender but stock autograde runs ``--repeat`` times (the machine may be shared: the load
average is printed with every figure).  Then the main process's serial work per result
(recording into the gradebook, appending to the resume state's journal) is replayed on the results of the
``--jobs 1`` run, and the projection for 1,000 and 10,000 submissions is printed, as markdown
(``--out`` also saves it).

Usage: ``python benchmarks/bench_grading.py [--chapters 01_frames,04_distortion,06_photogrammetry]
[--n 20] [--repeat 2] [--out benchmarks/results/bench_grading.md] [--json out.json]``
(``--n`` submissions per chapter).
"""
from __future__ import annotations

import argparse
import json
import os
import pathlib
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

REPO = pathlib.Path(__file__).resolve().parent.parent
PY = sys.executable
BIN = pathlib.Path(PY).parent
RAW = "nbclient (raw execution)"
STOCK = "nbgrader autograde (stock)"
JOBS1, JOBS2, DASK2 = "autograder --jobs 1", "autograder --jobs 2", "autograder, Dask 2 workers"
GRADER_RUNS = ((JOBS1, ["--jobs", "1"]), (JOBS2, ["--jobs", "2"]), (DASK2, ["--cluster", "local", "--jobs", "2"]))
SIZES, CORES = (1_000, 10_000), (2, 8, 32, 128)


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
        "c.Execute.timeout = 120\n"
        # the grader binds only what the course configures (autograder/config.py)
        "c.Autograder.helper_packages = ['camgeo']\n"
        "c.Autograder.data_dirs = ['data']\n" % str(root))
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


def half_solved(solution, release):
    """The release with the first half of its solution cells answered as the reference does."""
    import nbformat
    nb = nbformat.read(str(release), as_version=4)
    ref = {c.metadata.get("nbgrader", {}).get("grade_id"): c.source
           for c in nbformat.read(str(solution), as_version=4).cells}
    answers = [c for c in nb.cells if c.metadata.get("nbgrader", {}).get("solution")]
    for cell in answers[: len(answers) // 2]:
        cell.source = ref.get(cell.metadata["nbgrader"].get("grade_id"), cell.source)
    return nb


def make_submissions(root: pathlib.Path, chapters, n: int):
    import nbformat
    subs = root / "submitted"
    for ch, i in ((ch, i) for ch in chapters for i in range(n)):
        d = subs / ("s%02d" % i) / ch
        d.mkdir(parents=True)
        solution = root / "solutions" / ch / ("%s.ipynb" % ch)
        release = root / "notebooks" / ch / ("%s.ipynb" % ch)
        if i % 3 == 0:
            shutil.copy(solution, d / ("%s.ipynb" % ch))
        elif i % 3 == 1:
            shutil.copy(release, d / ("%s.ipynb" % ch))
        else:
            nbformat.write(half_solved(solution, release), str(d / ("%s.ipynb" % ch)))
    return subs


def bench_nbclient(subs):
    import nbformat

    # nbclient itself, minus the Output-widget echo that now and then stalls a cell for its
    # whole timeout (autograder/headless.py): the limit, not the limit plus a lottery
    from autograder.headless import HeadlessClient
    t0 = time.perf_counter()
    for nbp in sorted(subs.glob("*/*/*.ipynb")):
        nb = nbformat.read(str(nbp), as_version=4)
        HeadlessClient(nb, timeout=120, allow_errors=True, kernel_name="python3",
                       resources={"metadata": {"path": str(nbp.parent)}}).execute(stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def load():
    return "%.1f" % os.getloadavg()[0]


def replay_serial_work(course, results_dir, db_path):
    """Seconds per result of the main process's own work: gradebook record + the state's journal line.

    Replayed on the results of a finished run, into a copy of its gradebook (the records are
    updates then, as in a re-run; a first record also creates the submission's rows).
    """
    sys.path.insert(0, str(REPO))
    from autograder import gradebook
    results = [r for r in json.loads((results_dir / "results.json").read_text())["results"]
               if r["status"] == "graded"]
    copy = db_path.with_name("replay.db")
    shutil.copy(db_path, copy)
    url = gradebook.db_url_for(course, str(copy))
    t0 = time.perf_counter()
    for r in results:
        gradebook.record(url, r)
    t_record = (time.perf_counter() - t0) / len(results)
    # the verdict (tampering, syntax errors, caps) is decided in the main process too
    from copy import deepcopy

    from autograder import verdict
    verdict._patches.cache_clear()
    verdict._compile_error.cache_clear()
    t0 = time.perf_counter()
    for r in results:
        ch = r["chapter"]
        verdict.classify(deepcopy(r), course / "submitted" / r["student"] / ch / ("%s.ipynb" % ch),
                         course / "solutions" / ch / ("%s.ipynb" % ch))
    t_verdict = (time.perf_counter() - t0) / len(results)
    from autograder.state import RunState
    folder = results_dir / "state.replay"
    folder.mkdir()
    state = RunState.resume(folder, seed="replay")
    state_at = {}
    for size in SIZES:
        # one journal line per result (autograder/state.py): the cost must not grow with the class
        t0 = time.perf_counter()
        for i, r in zip(range(size), _cycle(results, size)):
            state.add("s%05d/%s" % (i, r["chapter"]), r)
        state_at[size] = (time.perf_counter() - t0) / size
    state.close()
    shutil.rmtree(folder)
    return {"record": t_record, "verdict": t_verdict, "state_at": state_at, "results": len(results)}


def _cycle(items, n):
    for i in range(n):
        yield items[i % len(items)]


def projection(per_core, fixed, serial):
    """Hours to grade N submissions on C cores (Amdahl, conservative).

    T = fixed + N * (record + verdict + a journal line of the resume state) + N * per_core / C:
    per_core is the measured seconds per submission and core with every core busy (the
    --jobs 2 run on 2 cores); the main process's per-result work is counted as serial,
    not overlapped with the workers (in a run it mostly is).
    """
    rows = []
    for n in SIZES:
        s = serial["record"] + serial["verdict"] + serial["state_at"][n]
        rows.append((n, s, [(fixed + n * s + n * per_core / c) / 3600 for c in CORES]))
    return rows


def markdown(meta, figures, serial, rows, per_core, fixed):
    raw = statistics.mean(figures[RAW]["seconds"])
    one = statistics.mean(figures[JOBS1]["seconds"])
    n = meta["n"]
    out = ["# Grading benchmark (benchmarks/bench_grading.py)", "",
           "%s; chapters %s, %d submissions (a third reference, a third blank, a third half-solved), "
           "%d CPUs; load average before each run in brackets." % (
               meta["when"], ", ".join(meta["chapters"]), n, os.cpu_count()), "",
           "| | s/submission (each run) | mean | vs raw | speed-up over --jobs 1 |",
           "|---|---|---|---|---|"]
    for label, f in figures.items():
        each = ", ".join("%.2f [%s]" % (s / n, ld) for s, ld in zip(f["seconds"], f["load"]))
        mean = statistics.mean(f["seconds"])
        speed = "%.2f" % (one / mean) if label in (JOBS2, DASK2) else ""
        out.append("| %s | %s | %.2f | %.2fx | %s |" % (label, each, mean / n, mean / raw, speed))
    out += ["", "Main process, per result (replayed on the graded results of the --jobs 1 run): gradebook "
            "record %.3f s; verdict (tampering, syntax errors, caps) %.3f s; resume-state journal line %s. "
            "Fixed cost of a run (start-up, report; --jobs 1 time less the workers' seconds): "
            "%.1f s." % (serial["record"], serial["verdict"], ", ".join(
                "%.5f s over %d results" % (v, k) for k, v in serial["state_at"].items()), fixed), "",
            "## Projection: hours to grade", "",
            "Assumes: %.2f s per submission and core with every core busy (measured: --jobs 2 on this "
            "%d-core machine), the main process's per-result work serial (Amdahl: gradebook record, "
            "verdict and a line appended to the resume state's journal), the fixed cost once; no shared-file-system "
            "or scheduler limits. A planning figure." % (per_core, os.cpu_count()), "",
            "| submissions | serial s/result | " + " | ".join("%d cores" % c for c in CORES) + " |",
            "|---|---|" + "---|" * len(CORES)]
    for size, s, hours in rows:
        out.append("| %d | %.3f | %s |" % (size, s, " | ".join("%.2f" % h for h in hours)))
    return "\n".join(out) + "\n"


def report(args, chapters, n, figures, serial, worker, final):
    # the workers' seconds are those of the first --jobs 1 run: pair it with that run's time
    fixed = max(0.0, figures[JOBS1]["seconds"][0] - worker)
    per_core = statistics.mean(figures[JOBS2]["seconds"]) * 2 / n
    rows = projection(per_core, fixed, serial)
    meta = {"when": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "chapters": chapters, "n": n}
    text = markdown(meta, {k: v for k, v in figures.items() if v["seconds"]}, serial, rows, per_core, fixed)
    if final:
        print(text)
    if args.out:
        pathlib.Path(args.out).parent.mkdir(parents=True, exist_ok=True)
        pathlib.Path(args.out).write_text(text)
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps({"meta": meta, "seconds": figures, "serial": serial,
                                                       "fixed": fixed, "per_core": per_core,
                                                       "projection": rows}, indent=1))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--chapters", default="01_frames,04_distortion,06_photogrammetry")
    ap.add_argument("--n", type=int, default=20, help="submissions per chapter")
    ap.add_argument("--repeat", type=int, default=2, help="runs of each contender but stock autograde")
    ap.add_argument("--no-stock", action="store_true", help="leave stock nbgrader autograde out (a repeat)")
    ap.add_argument("--out", default=None, help="also write the markdown table here")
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
        figures = {k: {"seconds": [], "load": []} for k in (RAW, STOCK, JOBS1, JOBS2, DASK2)}

        def timed(label, fn, *fn_args):
            figures[label]["load"].append(load())
            t0 = time.perf_counter()
            fn(*fn_args)
            figures[label]["seconds"].append(time.perf_counter() - t0)
            print("%-28s %7.1f s (load %s)" % (label, figures[label]["seconds"][-1], figures[label]["load"][-1]),
                  file=sys.stderr, flush=True)

        def grader(label, extra, k):
            name = "%s_%d" % (label.replace(" ", "_").replace(",", ""), k)
            run([PY, "-m", "autograder", "grade", str(subs), "--out", str(tmp / name), "--course-dir", str(course),
                 "--gradebook", str(tmp / (name + ".db")), "--no-feedback", "--quiet", "--fresh"] + extra,
                cwd=course, env=env)

        def stock():
            for ch in chapters:
                run([str(BIN / "nbgrader"), "autograde", ch, "--force", "--log-level=ERROR"], cwd=course, env=env)

        if not args.no_stock:
            timed(STOCK, stock)
        serial = None
        for k in range(args.repeat):
            timed(RAW, bench_nbclient, subs)
            for label, extra in GRADER_RUNS:
                timed(label, grader, label, extra, k)
            first = "%s_0" % JOBS1.replace(" ", "_")
            if serial is None:
                serial = replay_serial_work(course, tmp / first, tmp / (first + ".db"))
                results = json.loads((tmp / first / "results.json").read_text())["results"]
                worker = sum(r.get("seconds", 0.0) for r in results)
            # the table after every round: a long run on a shared machine still leaves figures
            report(args, chapters, n, figures, serial, worker, final=k == args.repeat - 1)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
