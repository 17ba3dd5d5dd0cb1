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
import signal
import subprocess
import time

from . import gradebook, intake, job, lms, reference, report, sandbox, verdict
from .records import Event, EventKind, Status, add_event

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
    # Ctrl-C is the main process's business: it ends the workers and their kernels at once
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    job.set_slot(q.get())


def build_parser():
    p = argparse.ArgumentParser(prog="python -m autograder", description=__doc__)
    sub = p.add_subparsers(dest="cmd", required=True)
    g = sub.add_parser("grade", help="grade a class")
    g.add_argument("submissions", help="folder SUBMISSIONS/<student>/<chapter>/<chapter>.ipynb, or an LMS "
                   "download (Canvas, Moodle; folder or zip)")
    g.add_argument("--out", required=True, help="RESULTS folder (grades.csv, report, feedback, state)")
    g.add_argument("--chapters", default="", help="comma-separated chapters (default: every chapter with checks.py)")
    g.add_argument("--jobs", type=int, default=1, help="submissions graded concurrently")
    g.add_argument("--seed", default=None,
                   help="the run's secret seed (default: drawn with secrets; recorded in state.json)")
    g.add_argument("--course-dir", default=None, help="nbgrader course directory (default: the repository)")
    g.add_argument("--gradebook", default=None, help="gradebook file or database URL (default: COURSE/gradebook.db)")
    g.add_argument("--roster", default=None, help="CSV with columns lms_id, student_id (optional name, email): "
                   "maps Canvas user ids / Moodle participant ids to student ids")
    g.add_argument("--allow-refused", action="store_true",
                   help="exit 0 even when some submissions were refused (they are still rows of grades.csv)")
    g.add_argument("--fresh", action="store_true",
                   help="ignore the state of a previous run (new seed, grade everything)")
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
    g.add_argument("--scheduler", default=None,
                   help="grade on an existing Dask cluster at this address (tcp://HOST:PORT)")
    g.add_argument("--cluster", choices=("local",), default=None,
                   help="grade on a local Dask cluster of --jobs workers")
    g.add_argument("--dependency-credit", default="full",
                   help="credit of an exercise that fails on its own but passes with the reference of the earlier "
                        "exercise functions it calls: full, partial (half), none, or a fraction (default full)")
    g.add_argument("--similarity-threshold", type=float, default=0.5,
                   help="report pairs of submissions (and submissions and the reference) whose answer cells are "
                        "at least this similar, 0..1 (default 0.5; 0 turns the similarity report off)")
    g.add_argument("--no-proxies", action="store_true",
                   help="judge every exercise only as submitted (no reference proxies for earlier exercises)")
    e = sub.add_parser("export", help="after manual grading: refresh feedback and the LMS grade files in RESULTS")
    e.add_argument("--out", required=True, help="the RESULTS folder of a grading run")
    e.add_argument("--course-dir", default=None)
    e.add_argument("--gradebook", default=None)
    e.add_argument("--roster", default=None)
    e.add_argument("--no-feedback", action="store_true")
    return p


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    if args.cmd == "export":
        return export(args)
    return grade(args)


def course_config(course: pathlib.Path):
    """The course's nbgrader_config.py as a traitlets Config (empty when it does not load)."""
    try:
        from traitlets.config.loader import PyFileConfigLoader
        return PyFileConfigLoader("nbgrader_config.py", path=str(course)).load_config()
    except Exception:  # noqa: BLE001
        from traitlets.config import Config
        return Config()


def course_id_of(course: pathlib.Path) -> str:
    cid = course_config(course).get("CourseDirectory", {}).get("course_id", "default_course")
    return cid if isinstance(cid, str) and cid else "default_course"


def due_dates(course: pathlib.Path) -> dict:
    """{chapter: naive UTC datetime} from ``c.Autograder.due_dates`` in nbgrader_config.py."""
    from nbgrader.utils import parse_utc
    raw = course_config(course).get("Autograder", {}).get("due_dates", {}) or {}
    out = {}
    for ch, when in dict(raw).items():
        out[ch] = parse_utc(when)
    return out


def penalty_method(course: pathlib.Path) -> str:
    m = course_config(course).get("LateSubmissionPlugin", {}).get("penalty_method", "none")
    return m if m in ("none", "zero") else "none"


def _course(args):
    if args.course_dir:
        return pathlib.Path(args.course_dir).resolve()
    if (pathlib.Path.cwd() / "solutions").is_dir() and (pathlib.Path.cwd() / "nbgrader_config.py").is_file():
        return pathlib.Path.cwd().resolve()
    return reference.ROOT


# ------------------------------------------------------------ Ctrl-C: nothing left behind
def _descendants(root_pid):
    kids = {}
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open("/proc/%s/stat" % d) as f:
                ppid = int(f.read().rsplit(")", 1)[1].split()[1])
        except (OSError, ValueError, IndexError):
            continue
        kids.setdefault(ppid, []).append(int(d))
    out, todo = [], [root_pid]
    while todo:
        for c in kids.get(todo.pop(), []):
            out.append(c)
            todo.append(c)
    return out


def _end_children():
    """SIGKILL every process below this one (workers, launchers, bwrap, kernels) and reap them."""
    for _ in range(3):
        pids = _descendants(os.getpid())
        if not pids:
            break
        for pid in pids:
            try:
                os.kill(pid, signal.SIGKILL)
            except OSError:
                pass
        time.sleep(0.05)
    deadline = time.monotonic() + 2.0
    while time.monotonic() < deadline:
        try:
            pid, _st = os.waitpid(-1, os.WNOHANG)
        except ChildProcessError:
            break
        if pid == 0:
            if not _descendants(os.getpid()):
                break
            time.sleep(0.02)


def _become_subreaper():
    # orphaned sandbox processes are re-parented to us (not to a container's init that may
    # never reap them), so an interrupted run can reap them: no defunct bwrap left behind
    try:
        import ctypes
        ctypes.CDLL(None, use_errno=True).prctl(36, 1, 0, 0, 0)   # PR_SET_CHILD_SUBREAPER
    except (OSError, AttributeError):
        pass


def _on_sigint(signum, frame):
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _end_children()
    raise KeyboardInterrupt


# ------------------------------------------------------------ the sandbox's fontconfig
FONTS_CONF = """<?xml version="1.0"?>
<!DOCTYPE fontconfig SYSTEM "urn:fontconfig:fonts.dtd">
<!-- written by the autograder: fonts for the kernel's sandbox, whose /etc has no fonts.conf -->
<fontconfig>
  <dir>/usr/share/fonts</dir>
  <cachedir>%s</cachedir>
</fontconfig>
"""


def fontconfig_dir(out: pathlib.Path):
    """(folder with fonts.conf and a prebuilt cache, bind list, env) for the sandbox."""
    d = out / ".sandbox" / "fontconfig"
    cache = d / "cache"
    cache.mkdir(parents=True, exist_ok=True)
    conf = d / "fonts.conf"
    conf.write_text(FONTS_CONF % "/etc/fonts/cache")
    fc = shutil.which("fc-cache")
    if fc and not any(cache.iterdir()):
        host = d / "build.conf"
        host.write_text(FONTS_CONF % cache)
        subprocess.run([fc, "-s"], env=dict(os.environ, FONTCONFIG_FILE=str(host)), capture_output=True, timeout=120)
    for p in [d] + list(d.rglob("*")):
        os.chmod(p, 0o755 if p.is_dir() else 0o644)
    return [(str(d), "/etc/fonts")], {"FONTCONFIG_FILE": "/etc/fonts/fonts.conf", "FONTCONFIG_PATH": "/etc/fonts"}


def _refused_result(it, maxes=None):
    return {"student": it.student, "chapter": it.chapter or "(unknown)", "status": Status.REFUSED,
            "reason": it.refused, "cells": {}, "score": 0.0, "max_score": (maxes or {}).get(it.chapter, 0.0),
            "anomalies": [], "events": [],
            "notes": list(it.notes), "tampering": [], "weak_tests": [], "source": it.source, "lms": it.lms}


def _late_text(res, due):
    secs = res.get("late_seconds") or 0
    if secs > 0:
        return "%s late" % _duration(secs)
    if res.get("lms_late") and not due:
        return "late (LMS flag)"
    return ""


def _duration(secs):
    secs = int(round(secs))
    d, rem = divmod(secs, 86400)
    h, rem = divmod(rem, 3600)
    m = rem // 60
    parts = ("%dd" % d if d else "", "%dh" % h if h else "", "%dmin" % m if m or not (d or h) else "")
    return " ".join(x for x in parts if x)


def grade(args) -> int:
    # nbgrader's gradebook runs the alembic script of this environment
    bindir = os.path.dirname(sys.executable)
    if bindir not in os.environ.get("PATH", "").split(os.pathsep):
        os.environ["PATH"] = bindir + os.pathsep + os.environ.get("PATH", "")
    t_start = time.monotonic()
    out = pathlib.Path(args.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    course = _course(args)
    sdir, rdir = course / "solutions", course / "notebooks"
    if args.chapters:
        chapters = [c.strip() for c in args.chapters.split(",") if c.strip()]
    else:
        chapters = sorted(p.name for p in sdir.glob("[0-9][0-9]_*")
                          if (p / "checks.py").is_file() and (p / ("%s.ipynb" % p.name)).is_file())
    for ch in chapters:
        missing = [n for n in ("%s.ipynb" % ch, "checks.py") if not (sdir / ch / n).is_file()]
        if missing:
            why = ("it is not a chapter folder of %s" % sdir if not (sdir / ch).is_dir() else
                   "it has no trusted checks (checks.py): it is not autograded" if missing == ["checks.py"] else
                   "%s missing in %s" % (" and ".join(missing), sdir / ch))
            print("autograder: cannot grade chapter %s: %s" % (ch, why), file=sys.stderr)
            return 2
    if not chapters:
        print("autograder: no chapter with a solution notebook and checks.py in %s" % sdir, file=sys.stderr)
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

    roster = None
    if args.roster:
        try:
            roster = intake.read_roster(args.roster)
        except (OSError, ValueError) as exc:
            print("autograder: %s" % exc, file=sys.stderr)
            return 2

    db_url = gradebook.db_url_for(course, args.gradebook)
    try:
        gradebook.check(db_url)
        backup = gradebook.backup(db_url)
    except gradebook.GradebookFault as exc:
        print("autograder: %s" % exc, file=sys.stderr)
        return 2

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

    src = pathlib.Path(args.submissions)
    if not src.exists():
        print("autograder: %s does not exist (%s)" % (src, intake.LAYOUT_HELP), file=sys.stderr)
        return 2
    if not src.is_dir() and src.suffix.lower() != ".zip":
        print("autograder: %s is neither a folder nor a .zip" % src, file=sys.stderr)
        return 2
    chapter_ids = {ch: intake.grade_ids_of(sdir / ch / ("%s.ipynb" % ch)) for ch in chapters}
    items, layout = intake.collect(src, chapters, chapter_ids, out / ".intake", roster)
    accepted = [it for it in items if not it.refused]
    refused = [it for it in items if it.refused]
    found = [(it.student, it.chapter, it.path) for it in accepted]   # (student, chapter, notebook) to grade

    problems = []
    cid = course_id_of(course)
    dues = due_dates(course)
    pmethod = penalty_method(course)
    try:
        for ch in chapters:
            note = gradebook.register(db_url, ch, sdir / ch / ("%s.ipynb" % ch), course_id=cid, duedate=dues.get(ch))
            if note:
                problems.append(("(gradebook)", ch, note))
    except Exception as exc:  # noqa: BLE001 - a database fault, said in one paragraph
        msg = "%s: %s" % (type(exc).__name__, str(exc).splitlines()[0][:300])
        print("autograder: %s" % gradebook.fault_text(db_url, msg), file=sys.stderr)
        return 2

    mirror = (os.environ.get("CAMGEO_DATA_MIRROR") or os.environ.get("CAMGEO_DATA_CACHE")
              or str(course / "data" / "cache"))
    data_dirs = [d for d in [mirror] + list(args.data_dir) if d and os.path.isdir(d)]
    binds = sandbox.default_ro_binds(course, data_dirs)
    kenv = {"CAMGEO_DATA_CACHE": "/home/student/.cache/camgeo"}
    if mirror and os.path.isdir(mirror):
        kenv["CAMGEO_DATA_MIRROR"] = str(pathlib.Path(mirror).resolve())
    if not unsafe:
        fbinds, fenv = fontconfig_dir(out)
        binds += fbinds
        kenv.update(fenv)
    fps = {ch: _chapter_fingerprint(sdir, ch) for ch in chapters}
    releases = {ch: verdict.earlier_releases(course, ch) for ch in chapters}
    autograded = course / "autograded"
    specs, results, by_key = [], {}, {}
    for it in accepted:
        key = "%s/%s" % (it.student, it.chapter)
        by_key[key] = it
        sha = intake.sha256_file(it.path)
        prev = state["results"].get(key)
        if prev and prev.get("sha256") == sha and prev.get("fingerprint") == fps[it.chapter] and (
                prev["status"] != Status.GRADED
                or (autograded / it.student / it.chapter / ("%s.ipynb" % it.chapter)).is_file()):
            results[key] = prev
            continue
        specs.append({"student": it.student, "chapter": it.chapter, "notebook": str(it.path), "sha256": sha,
                      "seed": "%s:%s" % (seed, sha), "solutions_dir": str(sdir), "release_dir": str(rdir),
                      "limits": limits.as_dict(), "binds": binds, "kernel_env": kenv,
                      "autograded_dir": str(autograded), "sandboxed": not unsafe,
                      "dependency_credit": args.dependency_credit, "proxies": not args.no_proxies})
    reused = len(results)

    def done(res):
        key = "%s/%s" % (res["student"], res["chapter"])
        it = by_key[key]
        res["fingerprint"] = fps[res["chapter"]]
        verdict.classify(res, it.path, sdir / it.chapter / ("%s.ipynb" % it.chapter), releases[it.chapter])
        res["notes"] = list(it.notes) + [n for n in res.get("notes", []) if n not in it.notes]
        res["source"], res["lms"], res["lms_late"] = it.source, it.lms, it.lms_late
        res["submitted_at"] = it.timestamp.strftime("%Y-%m-%d %H:%M:%S UTC") if it.timestamp else ""
        ts = it.timestamp
        if ts and ts.tzinfo:
            ts = ts.astimezone(datetime.timezone.utc).replace(tzinfo=None)
        try:
            late, penalty = gradebook.record(db_url, res, course_id=cid, timestamp=ts, penalty_method=pmethod)
        except Exception as exc:  # noqa: BLE001 - the result is kept in state.json and the report
            late, penalty = 0.0, 0.0
            msg = "not recorded in the gradebook (%s: %s)" % (type(exc).__name__, str(exc).splitlines()[0][:200])
            add_event(res, Event(EventKind.NOT_RECORDED, msg))
            problems.append((res["student"], res["chapter"], msg))
        res["late_seconds"], res["late_penalty"] = late, penalty
        res["late"] = _late_text(res, dues.get(res["chapter"]))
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
    def crashed(spec, exc):
        return {"student": spec["student"], "chapter": spec["chapter"], "status": Status.ERROR,
                "reason": "worker crashed: %s" % exc, "cells": {}, "score": 0.0,
                "max_score": 0.0, "anomalies": [], "events": [], "notes": [], "tampering": [],
                "sha256": spec["sha256"]}

    _become_subreaper()
    old_handler = signal.signal(signal.SIGINT, _on_sigint)
    pool = None
    try:
        if specs and (args.scheduler or args.cluster):
            from . import distributed
            distributed.run(specs, done, scheduler=args.scheduler, n_workers=max(1, args.jobs),
                            progress=(lambda: bar.update(1)) if bar else None, crashed=crashed)
        elif specs:
            # always in worker processes (one for --jobs 1): Ctrl-C then ends a whole process tree
            # at once instead of unwinding a kernel's event loop in this process
            ctx = mp.get_context("fork")
            q = ctx.Queue()
            for i in range(max(1, args.jobs)):
                q.put(i)
            pool = cf.ProcessPoolExecutor(max_workers=max(1, args.jobs), mp_context=ctx, initializer=_init_worker,
                                          initargs=(q,))
            futs = {pool.submit(job.grade_one, s): s for s in specs}
            for fut in cf.as_completed(futs):
                spec = futs[fut]
                try:
                    res = fut.result()
                except Exception as exc:  # noqa: BLE001  - a worker crash
                    res = crashed(spec, exc)
                done(res)
                bar and bar.update(1)
            pool.shutdown(wait=True)
    except KeyboardInterrupt:
        _end_children()
        if pool is not None:
            pool.shutdown(wait=False, cancel_futures=True)
        if bar:
            bar.close()
            bar = None
        print("\nautograder: interrupted; %d results kept in %s, re-run to resume" % (len(results), state_path),
              file=sys.stderr)
        return 130
    finally:
        signal.signal(signal.SIGINT, old_handler)
        if bar:
            bar.close()

    # feedback (nbgrader generate_feedback), copied into RESULTS
    log = []
    if not args.no_feedback:
        refresh_feedback(course, db_url, chapters, results.values(), out, log, force=False)
    for line in log:
        problems.append(("(feedback)", "", line))
    maxes = {ch: intake.max_points(sdir / ch / ("%s.ipynb" % ch)) for ch in chapters}
    all_results = list(results.values()) + [_refused_result(it, maxes) for it in refused]
    meta = {"when": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC"),
            "jobs": args.jobs, "unsafe": unsafe, "sandbox_reason": why, "course_dir": str(course),
            "gradebook": db_url, "gradebook_backup": backup or "", "chapters": chapters, "graded_now": len(specs),
            "reused": reused, "layout": layout, "roster": str(args.roster or ""),
            "due_dates": {ch: d.strftime("%Y-%m-%d %H:%M:%S UTC") for ch, d in dues.items()},
            "late_penalty": pmethod, "seconds": round(time.monotonic() - t_start, 1),
            "limits": "CPU %ds, memory %d MB, %d processes, files %d MB, %gs per cell, %gs per notebook" % (
                limits.cpu_seconds, limits.memory_bytes >> 20, limits.nproc, limits.fsize_bytes >> 20,
                limits.cell_timeout, limits.notebook_timeout)}
    sim = None
    if args.similarity_threshold > 0:
        from . import similarity
        sim = similarity.class_similarity(found, sdir, rdir, args.similarity_threshold)
        meta["similarity_threshold"] = args.similarity_threshold
    report.write_all(out, all_results, problems, meta, similarity=sim)
    if layout in ("canvas", "moodle") or roster is not None:
        lms.write(out, all_results, lms.gradebook_scores(db_url, cid, chapters), chapters, roster)
    n_bad = sum(r["status"] != "graded" for r in results.values())
    print("autograder: %d submissions (%d graded now, %d from the previous run), %d could not be graded, "
          "%d refused; see %s" % (len(all_results), len(specs), reused, n_bad, len(refused), out / "report.html"),
          file=sys.stderr)
    if refused:
        print("autograder: refused (layout read as %s; %s):" % (layout, intake.LAYOUT_HELP), file=sys.stderr)
        for it in refused[:20]:
            print("  - %s%s: %s" % (it.source, " (%s)" % it.student if it.student not in it.source else "", it.refused),
                  file=sys.stderr)
        if len(refused) > 20:
            print("  ... and %d more (grades.csv, status refused)" % (len(refused) - 20), file=sys.stderr)
    if not results:
        print("autograder: nothing was graded (exit status 1)", file=sys.stderr)
        return 1
    if refused and not args.allow_refused:
        print("autograder: exit status 1 because %d submission(s) were refused; --allow-refused accepts that"
              % len(refused), file=sys.stderr)
        return 1
    return 0


def refresh_feedback(course, db_url, chapters, results, out, log, force=False):
    """nbgrader generate_feedback for every chapter with graded work, copied into RESULTS/feedback."""
    results = list(results)
    for ch in chapters:
        if any(r["chapter"] == ch and r["status"] == "graded" for r in results):
            gradebook.generate_feedback(course, db_url, ch, log, force=force)
    n = 0
    for r in results:
        html = course / "feedback" / r["student"] / r["chapter"] / ("%s.html" % r["chapter"])
        if r["status"] == "graded" and html.is_file():
            dest = out / "feedback" / r["student"] / r["chapter"]
            dest.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(html, dest / html.name)
            n += 1
    return n


def export(args) -> int:
    """After manual grading: feedback regenerated and copied, grades files rewritten from the gradebook."""
    bindir = os.path.dirname(sys.executable)
    if bindir not in os.environ.get("PATH", "").split(os.pathsep):
        os.environ["PATH"] = bindir + os.pathsep + os.environ.get("PATH", "")
    out = pathlib.Path(args.out).resolve()
    course = _course(args)
    try:
        data = json.loads((out / "results.json").read_text())
    except (OSError, ValueError):
        print("autograder: %s has no results.json of a grading run" % out, file=sys.stderr)
        return 2
    db_url = gradebook.db_url_for(course, args.gradebook)
    try:
        gradebook.check(db_url)
    except gradebook.GradebookFault as exc:
        print("autograder: %s" % exc, file=sys.stderr)
        return 2
    roster = intake.read_roster(args.roster) if args.roster else None
    chapters = data["meta"]["chapters"]
    results = data["results"]
    log = []
    n = 0
    if not args.no_feedback:
        n = refresh_feedback(course, db_url, chapters, results, out, log, force=True)
    scores = lms.gradebook_scores(db_url, course_id_of(course), chapters)
    for r in results:
        if (r["student"], r["chapter"]) in scores and r["status"] == "graded":
            r["final_score"] = scores[(r["student"], r["chapter"])][0]
    report.write_csv(out, results)
    canvas, moodle = lms.write(out, results, scores, chapters, roster)
    for line in log:
        print("autograder: %s" % line, file=sys.stderr)
    print("autograder: %d feedback files refreshed in %s; grades from the gradebook (manual grades included) in "
          "%s, %s and %s" % (n, out / "feedback", out / "grades.csv", canvas, moodle), file=sys.stderr)
    return 0
