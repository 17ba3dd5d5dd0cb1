"""``python -m autograder grade SUBMISSIONS --out RESULTS [--chapters ...] [--jobs N]``."""
from __future__ import annotations

import sys

# jsonschema imports the optional rfc3987_syntax (seconds of grammar compilation) for an
# IRI format checker nbformat never uses; keep this process's start-up fast.
sys.modules.setdefault("rfc3987_syntax", None)

import argparse
import concurrent.futures as cf
import datetime
import hashlib
import json
import multiprocessing as mp
import os
import pathlib
import secrets
import shutil

from . import gradebook, intake, job, reference, report, sandbox

STATE_VERSION = 1


def _chapter_fingerprint(sdir: pathlib.Path, ch: str) -> str:
    h = hashlib.sha256()
    for name in ("%s.ipynb" % ch, "checks.py"):
        p = sdir / ch / name
        h.update(p.read_bytes() if p.exists() else b"")
    return h.hexdigest()[:20]


def _load_state(path: pathlib.Path):
    try:
        st = json.loads(path.read_text())
        if st.get("version") == STATE_VERSION:
            return st
    except (OSError, ValueError):
        pass
    return None


def _save_state(path: pathlib.Path, state):
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(state, default=str))
    os.replace(tmp, path)


def _init_worker(q):
    job.set_slot(q.get())


def build_parser():
    p = argparse.ArgumentParser(prog="python -m autograder", description=__doc__)
    sub = p.add_subparsers(dest="cmd", required=True)
    g = sub.add_parser("grade", help="grade a class")
    g.add_argument("submissions", help="folder SUBMISSIONS/<student>/<chapter>/<chapter>.ipynb, or an LMS zip")
    g.add_argument("--out", required=True, help="RESULTS folder (grades.csv, report, feedback, state)")
    g.add_argument("--chapters", default="", help="comma-separated chapters (default: every chapter with checks.py)")
    g.add_argument("--jobs", type=int, default=1, help="submissions graded concurrently")
    g.add_argument("--seed", default=None, help="the run's secret seed (default: drawn with secrets; recorded in state.json)")
    g.add_argument("--course-dir", default=None, help="nbgrader course directory (default: the repository)")
    g.add_argument("--gradebook", default=None, help="gradebook file or database URL (default: COURSE/gradebook.db)")
    g.add_argument("--fresh", action="store_true", help="ignore the state of a previous run (new seed, grade everything)")
    g.add_argument("--no-feedback", action="store_true", help="skip nbgrader generate_feedback")
    g.add_argument("--unsafe-no-sandbox", action="store_true",
                   help="run student code WITHOUT a sandbox when bubblewrap is unavailable (dangerous)")
    g.add_argument("--data-dir", action="append", default=[], help="extra read-only course data folder for the kernel")
    g.add_argument("--cell-timeout", type=float, default=None)
    g.add_argument("--notebook-timeout", type=float, default=None)
    g.add_argument("--check-timeout", type=float, default=None)
    g.add_argument("--memory-mb", type=int, default=None)
    g.add_argument("--cpu-seconds", type=int, default=None)
    g.add_argument("--quiet", action="store_true", help="no progress bar")
    g.add_argument("--dependency-credit", default="full",
                   help="credit of an exercise that fails on its own but passes with the reference of the earlier "
                        "exercise functions it calls: full, partial (half), none, or a fraction (default full)")
    g.add_argument("--similarity-threshold", type=float, default=0.5,
                   help="report pairs of submissions (and submissions and the reference) whose answer cells are "
                        "at least this similar, 0..1 (default 0.5; 0 turns the similarity report off)")
    g.add_argument("--no-proxies", action="store_true",
                   help="judge every exercise only as submitted (no reference proxies for earlier exercises)")
    return p


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    return grade(args)


def course_id_of(course: pathlib.Path) -> str:
    try:
        from traitlets.config.loader import PyFileConfigLoader
        cfg = PyFileConfigLoader("nbgrader_config.py", path=str(course)).load_config()
        cid = cfg.get("CourseDirectory", {}).get("course_id", "default_course")
        return cid if isinstance(cid, str) and cid else "default_course"
    except Exception:  # noqa: BLE001
        return "default_course"


def grade(args) -> int:
    # nbgrader's gradebook runs the alembic script of this environment
    bindir = os.path.dirname(sys.executable)
    if bindir not in os.environ.get("PATH", "").split(os.pathsep):
        os.environ["PATH"] = bindir + os.pathsep + os.environ.get("PATH", "")
    out = pathlib.Path(args.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    if args.course_dir:
        course = pathlib.Path(args.course_dir).resolve()
    elif (pathlib.Path.cwd() / "solutions").is_dir() and (pathlib.Path.cwd() / "nbgrader_config.py").is_file():
        course = pathlib.Path.cwd().resolve()
    else:
        course = reference.ROOT
    sdir, rdir = course / "solutions", course / "notebooks"
    if args.chapters:
        chapters = [c.strip() for c in args.chapters.split(",") if c.strip()]
    else:
        chapters = sorted(p.name for p in sdir.glob("[0-9][0-9]_*")
                          if (p / "checks.py").is_file() and (p / ("%s.ipynb" % p.name)).is_file())
    for ch in chapters:
        if not (sdir / ch / ("%s.ipynb" % ch)).is_file() or not (sdir / ch / "checks.py").is_file():
            print("autograder: chapter %s has no solution notebook or checks.py in %s" % (ch, sdir), file=sys.stderr)
            return 2

    # pre-flight: every chapter's reference and checks load (and are cached for the workers)
    for ch in chapters:
        try:
            reference.load(ch, sdir)
            reference.load_checks(ch, sdir)
        except Exception as exc:  # noqa: BLE001
            print("autograder: chapter %s: its reference or checks.py does not load: %s: %s"
                  % (ch, type(exc).__name__, exc), file=sys.stderr)
            return 2

    ok, why = sandbox.available()
    unsafe = False
    if not ok:
        if not args.unsafe_no_sandbox:
            msg = ("REFUSED: %s. Student code must not run unsandboxed; install bubblewrap "
                   "(apt-get install -y bubblewrap) or pass --unsafe-no-sandbox at your own risk." % why)
            (out / "report.md").write_text("# Grading report\n\n%s\n" % msg)
            print("autograder: " + msg, file=sys.stderr)
            return 2
        unsafe = True
        print("autograder: WARNING: grading WITHOUT a sandbox (%s)" % why, file=sys.stderr)

    try:
        job._policy({"dependency_credit": args.dependency_credit})
    except ValueError:
        print("autograder: --dependency-credit must be full, partial, none or a number in [0, 1]", file=sys.stderr)
        return 2
    limits = sandbox.Limits()
    for attr, val in (("cell_timeout", args.cell_timeout), ("notebook_timeout", args.notebook_timeout),
                      ("check_timeout", args.check_timeout), ("cpu_seconds", args.cpu_seconds)):
        if val is not None:
            setattr(limits, attr, val)
    if args.memory_mb:
        limits.memory_bytes = args.memory_mb << 20

    state_path = out / "state.json"
    state = None if args.fresh else _load_state(state_path)
    seed = args.seed or (state or {}).get("seed") or secrets.token_hex(16)
    if state is None or state.get("seed") != seed:
        state = {"version": STATE_VERSION, "seed": seed, "results": {}}
    _save_state(state_path, state)

    problems = []
    src = pathlib.Path(args.submissions)
    if src.is_file() and src.suffix == ".zip":
        inbox = out / ".intake"
        shutil.rmtree(inbox, ignore_errors=True)
        intake.extract_zip(src, inbox, chapters, problems)
        root = inbox
    elif src.is_dir():
        root = src
    else:
        print("autograder: %s is neither a folder nor a .zip" % src, file=sys.stderr)
        return 2
    found = intake.discover(root, chapters, problems)

    db_url = gradebook.db_url_for(course, args.gradebook)
    cid = course_id_of(course)
    for ch in chapters:
        note = gradebook.register(db_url, ch, sdir / ch / ("%s.ipynb" % ch), course_id=cid)
        if note:
            problems.append(("(gradebook)", ch, note))

    mirror = os.environ.get("CAMGEO_DATA_MIRROR") or os.environ.get("CAMGEO_DATA_CACHE") or str(course / "data" / "cache")
    data_dirs = [d for d in [mirror] + list(args.data_dir) if d and os.path.isdir(d)]
    binds = sandbox.default_ro_binds(course, data_dirs)
    kenv = {"CAMGEO_DATA_CACHE": "/home/student/.cache/camgeo"}
    if mirror and os.path.isdir(mirror):
        kenv["CAMGEO_DATA_MIRROR"] = str(pathlib.Path(mirror).resolve())
    fps = {ch: _chapter_fingerprint(sdir, ch) for ch in chapters}
    autograded = course / "autograded"
    specs, results = [], {}
    for student, ch, nb in found:
        key = "%s/%s" % (student, ch)
        sha = intake.sha256_file(nb)
        prev = state["results"].get(key)
        if prev and prev.get("sha256") == sha and prev.get("fingerprint") == fps[ch] and (
                prev["status"] != "graded" or (autograded / student / ch / ("%s.ipynb" % ch)).is_file()):
            results[key] = prev
            continue
        specs.append({"student": student, "chapter": ch, "notebook": str(nb), "sha256": sha,
                      "seed": "%s:%s" % (seed, sha), "solutions_dir": str(sdir), "release_dir": str(rdir),
                      "limits": limits.as_dict(), "binds": binds, "kernel_env": kenv,
                      "autograded_dir": str(autograded), "sandboxed": not unsafe,
                      "dependency_credit": args.dependency_credit, "proxies": not args.no_proxies})
    reused = len(results)

    def done(res):
        key = "%s/%s" % (res["student"], res["chapter"])
        res["fingerprint"] = fps[res["chapter"]]
        sub_dir = root / res["student"] / res["chapter"]
        gradebook.record(db_url, res, course_id=cid, timestamp=gradebook.read_timestamp(sub_dir))
        results[key] = res
        state["results"][key] = res
        _save_state(state_path, state)

    bar = None
    if not args.quiet:
        try:
            from tqdm import tqdm
            bar = tqdm(total=len(specs), unit="nb", desc="grading", file=sys.stderr)
        except ImportError:
            bar = None
    try:
        if args.jobs <= 1 or len(specs) <= 1:
            job.set_slot(0)
            for spec in specs:
                done(job.grade_one(spec))
                bar and bar.update(1)
        else:
            ctx = mp.get_context("fork")
            q = ctx.Queue()
            for i in range(args.jobs):
                q.put(i)
            with cf.ProcessPoolExecutor(max_workers=args.jobs, mp_context=ctx, initializer=_init_worker,
                                        initargs=(q,)) as pool:
                futs = {pool.submit(job.grade_one, s): s for s in specs}
                for fut in cf.as_completed(futs):
                    spec = futs[fut]
                    try:
                        res = fut.result()
                    except Exception as exc:  # noqa: BLE001  - a worker crash
                        res = {"student": spec["student"], "chapter": spec["chapter"], "status": "error",
                               "reason": "worker crashed: %s" % exc, "cells": {}, "score": 0.0,
                               "max_score": 0.0, "anomalies": [], "events": [], "notes": [], "tampering": [],
                               "sha256": spec["sha256"]}
                    done(res)
                    bar and bar.update(1)
    except KeyboardInterrupt:
        print("\nautograder: interrupted; %d results kept in %s, re-run to resume" % (len(results), state_path),
              file=sys.stderr)
        return 130
    finally:
        if bar:
            bar.close()

    # feedback (nbgrader generate_feedback), copied into RESULTS
    log = []
    if not args.no_feedback:
        for ch in chapters:
            if any(r["chapter"] == ch and r["status"] == "graded" for r in results.values()):
                gradebook.generate_feedback(course, db_url, ch, log)
        for r in results.values():
            html = course / "feedback" / r["student"] / r["chapter"] / ("%s.html" % r["chapter"])
            if r["status"] == "graded" and html.is_file():
                dest = out / "feedback" / r["student"] / r["chapter"]
                dest.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(html, dest / html.name)
    for line in log:
        problems.append(("(feedback)", "", line))
    meta = {"when": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC"),
            "jobs": args.jobs, "unsafe": unsafe, "sandbox_reason": why, "course_dir": str(course),
            "gradebook": db_url, "chapters": chapters, "graded_now": len(specs), "reused": reused,
            "limits": "CPU %ds, memory %d MB, %d processes, files %d MB, %gs per cell, %gs per notebook" % (
                limits.cpu_seconds, limits.memory_bytes >> 20, limits.nproc, limits.fsize_bytes >> 20,
                limits.cell_timeout, limits.notebook_timeout)}
    sim = None
    if args.similarity_threshold > 0:
        from . import similarity
        sim = similarity.class_similarity(found, sdir, rdir, args.similarity_threshold)
        meta["similarity_threshold"] = args.similarity_threshold
    report.write_all(out, list(results.values()), problems, meta, similarity=sim)
    n_bad = sum(r["status"] != "graded" for r in results.values())
    print("autograder: %d submissions (%d graded now, %d from the previous run), %d could not be graded; "
          "see %s" % (len(results), len(specs), reused, n_bad, out / "report.html"), file=sys.stderr)
    return 0
