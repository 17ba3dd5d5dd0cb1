"""``python -m autograder grade SUBMISSIONS --out RESULTS [--chapters ...] [--jobs N]``.

A grading run is three stages, each with one job:

* :func:`plan`: the configuration (:mod:`autograder.config`) and the course, checks of the
  set-up (chapters, references, sandbox, gradebook), and the submissions: a :class:`Plan` of the
  tasks to grade now, the results reused from the previous run and the submissions refused;
* :func:`run`: the tasks graded in worker processes (or on Dask), ``done(result)`` for each;
  here :func:`record` (gradebook and the resume state, :mod:`autograder.state`). The chapters
  are registered in the gradebook (:func:`register_chapters`) once the tasks are handed out,
  while the workers start their kernels, and before the first result is recorded;
* :func:`finish`: feedback, report, LMS grade files, the closing summary and the exit status.
"""
from __future__ import annotations

import sys

# jsonschema imports the optional rfc3987_syntax (seconds of grammar compilation) for an
# IRI format checker nbformat never uses; keep this process's start-up fast.
sys.modules.setdefault("rfc3987_syntax", None)

import argparse
import concurrent.futures as cf
import dataclasses
import datetime
import functools
import hashlib
import json
import multiprocessing as mp
import os
import pathlib
import shutil
import signal
import time

from . import config, gradebook, intake, job, lms, reference, report, sandbox, verdict
from .records import Event, EventKind, Status, SubmissionResult, Task, add_event
from .state import RunState


class SetupError(Exception):
    """A usage or set-up error found before any student code runs (exit status 2)."""


def _chapter_fingerprint(sdir: pathlib.Path, ch: str) -> str:
    h = hashlib.sha256()
    for name in ("%s.ipynb" % ch, "checks.py"):
        p = sdir / ch / name
        h.update(p.read_bytes() if p.exists() else b"")
    return h.hexdigest()[:20]


def _init_worker(q):
    # Ctrl-C is the main process's business: it ends the workers and their kernels at once
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    job.set_slot(q.get())


# ------------------------------------------------------------ command line
# flags that override a c.Autograder setting of nbgrader_config.py when given (None: not given)
OVERRIDING_FLAGS = ("jobs", "cell_timeout", "notebook_timeout", "check_timeout", "memory_mb", "cpu_seconds",
                    "dependency_credit", "similarity_threshold")


def build_parser():
    p = argparse.ArgumentParser(prog="python -m autograder", description=__doc__.split("\n")[0],
                                epilog="Settings not given as flags come from c.Autograder in the course's "
                                       "nbgrader_config.py (README, section Configuration).")
    sub = p.add_subparsers(dest="cmd", required=True)
    _grade_flags(sub.add_parser("grade", help="grade a class"))
    e = sub.add_parser("export", help="after manual grading: refresh feedback and the LMS grade files in RESULTS")
    e.add_argument("--out", required=True, help="the RESULTS folder of a grading run")
    e.add_argument("--course-dir", default=None)
    e.add_argument("--gradebook", default=None)
    e.add_argument("--roster", default=None)
    e.add_argument("--no-feedback", action="store_true")
    return p


def _grade_flags(g):
    g.add_argument("submissions", help="folder SUBMISSIONS/<student>/<chapter>/<chapter>.ipynb, or an LMS "
                   "download (Canvas, Moodle; folder or zip)")
    g.add_argument("--out", required=True, help="RESULTS folder (grades.csv, report, feedback, state)")
    g.add_argument("--chapters", default="", help="comma-separated chapters (default: every chapter with checks.py)")
    g.add_argument("--jobs", type=int, default=None, help="submissions graded concurrently (c.Autograder.jobs, 1)")
    g.add_argument("--seed", default=None,
                   help="the run's secret seed (default: drawn with secrets; recorded in state.json)")
    g.add_argument("--course-dir", default=None, help="nbgrader course directory, where nbgrader_config.py is "
                   "(default: the working folder if it has one, else the repository)")
    g.add_argument("--gradebook", default=None, help="gradebook file or database URL (default: the course's "
                   "CourseDirectory.db_url, COURSE/gradebook.db)")
    g.add_argument("--roster", default=None, help="CSV with columns lms_id, student_id (optional name, email): "
                   "maps Canvas user ids / Moodle participant ids to student ids")
    g.add_argument("--allow-refused", action="store_true",
                   help="exit 0 even when some submissions were refused (they are still rows of grades.csv)")
    g.add_argument("--fresh", action="store_true",
                   help="ignore the state of a previous run (new seed, grade everything)")
    g.add_argument("--no-feedback", action="store_true", help="skip nbgrader generate_feedback")
    g.add_argument("--unsafe-no-sandbox", action="store_true",
                   help="run student code WITHOUT a sandbox when bubblewrap is unavailable (dangerous)")
    g.add_argument("--data-dir", action="append", default=[],
                   help="extra read-only course data folder for the kernel (adds to c.Autograder.data_dirs)")
    g.add_argument("--cell-timeout", type=float, default=None, help="c.Autograder.cell_timeout (60 s)")
    g.add_argument("--notebook-timeout", type=float, default=None, help="c.Autograder.notebook_timeout (300 s)")
    g.add_argument("--check-timeout", type=float, default=None, help="c.Autograder.check_timeout (30 s)")
    g.add_argument("--memory-mb", type=int, default=None, help="c.Autograder.memory_mb (4096)")
    g.add_argument("--cpu-seconds", type=int, default=None, help="c.Autograder.cpu_seconds (300)")
    g.add_argument("--quiet", action="store_true", help="no progress bar")
    g.add_argument("--scheduler", default=None,
                   help="grade on an existing Dask cluster at this address (tcp://HOST:PORT)")
    g.add_argument("--cluster", choices=("local",), default=None,
                   help="grade on a local Dask cluster of --jobs workers")
    g.add_argument("--dependency-credit", default=None,
                   help="credit of an exercise that fails on its own but passes with the reference of the earlier "
                        "exercise functions it calls: full, partial (half), none, or a fraction "
                        "(c.Autograder.dependency_credit, default full)")
    g.add_argument("--similarity-threshold", type=float, default=None,
                   help="report pairs of submissions (and submissions and the reference) whose answer cells are "
                        "at least this similar, 0..1 (c.Autograder.similarity_threshold, default 0.5; 0 turns "
                        "the similarity report off)")
    g.add_argument("--no-proxies", action="store_true", default=None,
                   help="judge every exercise only as submitted (no reference proxies for earlier exercises; "
                        "c.Autograder.proxies = False)")


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return export(args) if args.cmd == "export" else grade(args)
    except SetupError as exc:
        print("autograder: %s" % exc, file=sys.stderr)
        return 2


def _put_environment_on_path():
    # nbgrader's gradebook runs the alembic script of this environment
    bindir = os.path.dirname(sys.executable)
    if bindir not in os.environ.get("PATH", "").split(os.pathsep):
        os.environ["PATH"] = bindir + os.pathsep + os.environ.get("PATH", "")


def flag_overrides(args) -> dict:
    """The c.Autograder settings the command line gives (flags not given are absent)."""
    out = {name: getattr(args, name) for name in OVERRIDING_FLAGS if getattr(args, name, None) is not None}
    if getattr(args, "no_proxies", None):
        out["proxies"] = False
    return out


def load_configuration(args) -> tuple[config.Course, config.Autograder]:
    """The course and the grader's settings: nbgrader_config.py read once, the flags given on top."""
    try:
        return config.load(args.course_dir, flag_overrides(args))
    except config.ConfigError as exc:
        raise SetupError(str(exc)) from None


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


def _refused_result(it, maxes=None):
    res = SubmissionResult(it.student, it.chapter or "(unknown)", status=Status.REFUSED, reason=it.refused,
                           max_score=(maxes or {}).get(it.chapter, 0.0), notes=list(it.notes)).as_dict()
    res.update(source=it.source, lms=it.lms)
    return res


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


# ------------------------------------------------------------ stage 1: plan
@dataclasses.dataclass
class Plan:
    """What a grading run does, decided before any student code runs."""

    args: argparse.Namespace
    course: config.Course
    settings: config.Autograder
    out: pathlib.Path
    chapters: list
    db_url: str
    backup: str | None
    unsafe: bool                 # grading without a sandbox (--unsafe-no-sandbox)
    sandbox_reason: str
    roster: dict | None
    state: RunState              # state.json (+ journal): the seed and every result recorded so far
    layout: str = ""
    items: dict = dataclasses.field(default_factory=dict)     # "student/chapter" -> accepted intake.Item
    refused: list = dataclasses.field(default_factory=list)   # intake.Items not graded, with the reason
    tasks: list = dataclasses.field(default_factory=list)     # records.Task: what is graded now
    results: dict = dataclasses.field(default_factory=dict)   # "student/chapter" -> result (reused or new)
    reused: int = 0
    problems: list = dataclasses.field(default_factory=list)  # (who, chapter, text) for the report
    binds: list = dataclasses.field(default_factory=list)     # read-only binds of every kernel
    kernel_env: dict = dataclasses.field(default_factory=dict)
    fingerprints: dict = dataclasses.field(default_factory=dict)
    releases: dict = dataclasses.field(default_factory=dict)  # chapter -> earlier committed releases
    due_dates: dict = dataclasses.field(default_factory=dict)  # chapter -> naive UTC datetime
    started: float = 0.0         # time.monotonic() when the run began

    def source_notebook(self, chapter) -> pathlib.Path:
        return self.course.solutions / chapter / ("%s.ipynb" % chapter)


def plan(args) -> Plan:
    """Resolve the configuration and the course, check the set-up, and decide what to grade."""
    started = time.monotonic()
    _put_environment_on_path()
    course, settings = load_configuration(args)
    out = pathlib.Path(args.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    chapters = select_chapters(course.solutions, args.chapters)
    check_references(course.solutions, chapters)
    unsafe, why = check_sandbox(settings, args.unsafe_no_sandbox, out)
    roster = read_roster(args.roster)
    db_url, backup = open_gradebook(course, args.gradebook)
    p = Plan(args=args, course=course, settings=settings, out=out, chapters=chapters, db_url=db_url,
             backup=backup, unsafe=unsafe, sandbox_reason=why, roster=roster,
             state=RunState.resume(out, args.fresh, args.seed), started=started)
    collect_submissions(p, args.submissions)
    p.due_dates = {ch: datetime_utc(when) for ch, when in settings.due_dates.items()}
    p.binds, p.kernel_env = kernel_setup(course, settings, args.data_dir, out, unsafe, p.problems)
    for ch in chapters:
        p.fingerprints[ch] = _chapter_fingerprint(course.solutions, ch)
        p.releases[ch] = earlier_releases(course, ch)
    plan_tasks(p)
    return p


def plan_tasks(p: Plan):
    """Each accepted submission: its previous result when nothing changed, else a task to grade."""
    for key, it in p.items.items():
        sha = intake.sha256_file(it.path)
        prev = reusable(p, key, it, sha)
        if prev:
            p.results[key] = prev
        else:
            p.tasks.append(task_spec(p, it, sha))
    p.reused = len(p.results)


def earlier_releases(course, chapter) -> list:
    """The chapter's earlier committed releases (git history of the release directory)."""
    if not course.release.is_relative_to(course.root):
        return []
    return verdict.earlier_releases(course.root, chapter, release=str(course.release.relative_to(course.root)))


def datetime_utc(when):
    """A due date of nbgrader's format as a naive UTC datetime (nbgrader's own parser)."""
    from nbgrader.utils import parse_utc
    return parse_utc(when)


def select_chapters(sdir: pathlib.Path, wanted: str) -> list:
    """--chapters, or every chapter of the source directory with a notebook and checks.py."""
    if wanted:
        chapters = [c.strip() for c in wanted.split(",") if c.strip()]
    else:
        chapters = sorted(p.name for p in sdir.glob("[0-9][0-9]_*")
                          if (p / "checks.py").is_file() and (p / ("%s.ipynb" % p.name)).is_file())
    for ch in chapters:
        missing = [n for n in ("%s.ipynb" % ch, "checks.py") if not (sdir / ch / n).is_file()]
        if missing:
            why = ("it is not a chapter folder of %s" % sdir if not (sdir / ch).is_dir() else
                   "it has no trusted checks (checks.py): it is not autograded" if missing == ["checks.py"] else
                   "%s missing in %s" % (" and ".join(missing), sdir / ch))
            raise SetupError("cannot grade chapter %s: %s" % (ch, why))
    if not chapters:
        raise SetupError("no chapter with a solution notebook and checks.py in %s" % sdir)
    return chapters


def check_references(sdir: pathlib.Path, chapters):
    """Every chapter's reference and checks load (and are cached for the workers)."""
    for ch in chapters:
        try:
            reference.load(ch, sdir)
            reference.load_checks(ch, sdir)
        except Exception as exc:  # noqa: BLE001
            raise SetupError("chapter %s: its reference or checks.py does not load: %s: %s"
                             % (ch, type(exc).__name__, exc)) from None


def check_sandbox(settings, allow_unsafe: bool, out: pathlib.Path) -> tuple[bool, str]:
    """(unsafe, why): whether student code runs without a sandbox, which only --unsafe-no-sandbox allows."""
    sandbox.use_bwrap(settings.sandbox_executable)
    ok, why = sandbox.available()
    if ok:
        return False, why
    if not allow_unsafe:
        msg = ("REFUSED: %s. Student code must not run unsandboxed; install bubblewrap "
               "(apt-get install -y bubblewrap) or pass --unsafe-no-sandbox at your own risk." % why)
        (out / "report.md").write_text("# Grading report\n\n%s\n" % msg)
        raise SetupError(msg)
    print("autograder: WARNING: grading WITHOUT a sandbox (%s)" % why, file=sys.stderr)
    return True, why


def read_roster(path):
    if not path:
        return None
    try:
        return intake.read_roster(path)
    except (OSError, ValueError) as exc:
        raise SetupError(str(exc)) from None


def open_gradebook(course, flag) -> tuple[str, str | None]:
    """(URL, backup file): the gradebook checked and backed up before anything is written to it."""
    db_url = gradebook.db_url_for(course.db_url, flag)
    try:
        gradebook.check(db_url)
        return db_url, gradebook.backup(db_url)
    except gradebook.GradebookFault as exc:
        raise SetupError(str(exc)) from None


def collect_submissions(p: Plan, submissions):
    """The intake: the plan's accepted items (by "student/chapter"), refused ones and the layout."""
    src = pathlib.Path(submissions)
    if not src.exists():
        raise SetupError("%s does not exist (%s)" % (src, intake.LAYOUT_HELP))
    if not src.is_dir() and src.suffix.lower() != ".zip":
        raise SetupError("%s is neither a folder nor a .zip" % src)
    chapter_ids = {ch: intake.grade_ids_of(p.source_notebook(ch)) for ch in p.chapters}
    items, p.layout = intake.collect(src, p.chapters, chapter_ids, p.out / ".intake", p.roster)
    p.items = {"%s/%s" % (it.student, it.chapter): it for it in items if not it.refused}
    p.refused = [it for it in items if it.refused]


def register_chapters(p: Plan):
    """Each chapter (its cells, points, due date) in the gradebook, as generate_assignment does."""
    try:
        for ch in p.chapters:
            note = gradebook.register(p.db_url, ch, p.source_notebook(ch), course_id=p.course.course_id,
                                      duedate=p.due_dates.get(ch))
            if note:
                p.problems.append(("(gradebook)", ch, note))
    except Exception as exc:  # noqa: BLE001 - a database fault, said in one paragraph
        msg = "%s: %s" % (type(exc).__name__, str(exc).splitlines()[0][:300])
        raise SetupError(gradebook.fault_text(p.db_url, msg)) from None


def kernel_setup(course, settings, extra_data_dirs, out, unsafe, problems) -> tuple[list, dict]:
    """(read-only binds, environment) of every kernel, from the course's configuration."""
    helpers = []
    for name in settings.helper_packages:
        path = course.path(name)
        if path.is_dir():
            helpers.append(path)
        else:
            note = "helper package %s (c.Autograder.helper_packages) is not a folder: not in the sandbox" % path
            print("autograder: WARNING: %s" % note, file=sys.stderr)
            problems.append(("(configuration)", "", note))
    data = [course.path(d) for d in settings.data_dirs] + [pathlib.Path(d).resolve() for d in extra_data_dirs]
    env = dict(settings.kernel_env)
    for var, folder in settings.kernel_env_dirs.items():
        path = course.path(folder)
        if path.is_dir():
            data.append(path)
            env[var] = str(path)
    binds = sandbox.default_ro_binds(helpers, [d for d in data if d.is_dir()])
    if not unsafe:
        fbinds, fenv = sandbox.fontconfig_dir(out / ".sandbox" / "fontconfig")
        binds += fbinds
        env.update(fenv)
    return binds, env


def reusable(p: Plan, key, it, sha):
    """The previous run's result of this submission when nothing it depends on changed, else None."""
    prev = p.state.results.get(key)
    if not prev or prev.get("sha256") != sha or prev.get("fingerprint") != p.fingerprints[it.chapter]:
        return None
    autograded = p.course.autograded / it.student / it.chapter / ("%s.ipynb" % it.chapter)
    return prev if prev["status"] != Status.GRADED or autograded.is_file() else None


def task_spec(p: Plan, it, sha) -> Task:
    """What :func:`job.grade_one` needs to grade one submission (plain data: it may cross to a Dask worker)."""
    s = p.settings
    return Task(student=it.student, chapter=it.chapter, notebook=str(it.path), sha256=sha,
                seed="%s:%s" % (p.state.seed, sha), solutions_dir=str(p.course.solutions),
                release_dir=str(p.course.release), limits=s.limits().as_dict(), binds=p.binds,
                kernel_env=p.kernel_env, autograded_dir=str(p.course.autograded), sandboxed=not p.unsafe,
                dependency_credit=s.dependency_credit, proxies=s.proxies, proxy_cap=s.proxy_cap)


# ------------------------------------------------------------ stage 2: run
def run(tasks, done, jobs=1, scheduler=None, cluster=None, quiet=False, meanwhile=None):
    """Grade ``tasks`` in worker processes, or on Dask with ``scheduler``/``cluster``; ``done(result)``
    in this process as each ends.  ``meanwhile()``, when given, runs in this process once the tasks
    are handed out and before the first result is taken (work that need not wait for the workers,
    such as registering the chapters in the gradebook, then costs no time of its own); it runs
    even when there is nothing to grade, and what it raises ends the run.  Ctrl-C ends every
    worker, sandbox and kernel, then raises KeyboardInterrupt."""
    if not tasks:
        if meanwhile:
            meanwhile()
        return
    bar = _progress_bar(len(tasks), quiet)
    progress = (lambda: bar.update(1)) if bar else None
    _become_subreaper()
    old_handler = signal.signal(signal.SIGINT, _on_sigint)
    try:
        if scheduler or cluster:
            from . import distributed
            distributed.run(tasks, done, scheduler=scheduler, n_workers=jobs, progress=progress, crashed=_crashed,
                            meanwhile=meanwhile)
        else:
            _run_in_processes(tasks, done, jobs, progress, meanwhile)
    except BaseException:
        # Ctrl-C, or a fault of ``meanwhile``: no worker, sandbox or kernel outlives the run
        _end_children()
        raise
    finally:
        signal.signal(signal.SIGINT, old_handler)
        if bar:
            bar.close()


def _run_in_processes(tasks, done, jobs, progress, meanwhile=None):
    # always in worker processes (one for --jobs 1): Ctrl-C then ends a whole process tree
    # at once instead of unwinding a kernel's event loop in this process
    ctx = mp.get_context("fork")
    q = ctx.Queue()
    for i in range(jobs):
        q.put(i)
    pool = cf.ProcessPoolExecutor(max_workers=jobs, mp_context=ctx, initializer=_init_worker, initargs=(q,))
    try:
        futs = {pool.submit(job.grade_one, s): s for s in tasks}
        if meanwhile:
            meanwhile()
        for fut in cf.as_completed(futs):
            try:
                res = fut.result()
            except Exception as exc:  # noqa: BLE001  - a worker crash
                res = _crashed(futs[fut], exc)
            done(res)
            if progress:
                progress()
    except BaseException:
        _end_children()
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown(wait=True)


def _progress_bar(total, quiet):
    if quiet:
        return None
    try:
        from tqdm import tqdm
    except ImportError:
        return None
    return tqdm(total=total, unit="nb", desc="grading", file=sys.stderr)


def _crashed(task, exc):
    return SubmissionResult(task.student, task.chapter, sha256=task.sha256, status=Status.ERROR,
                            reason="worker crashed: %s" % exc).as_dict()


def record(p: Plan, res):
    """The ``done`` callback of a run: a result completed, recorded in the gradebook and state.json."""
    key = "%s/%s" % (res["student"], res["chapter"])
    it = p.items[key]
    res["fingerprint"] = p.fingerprints[res["chapter"]]
    verdict.classify(res, it.path, p.source_notebook(it.chapter), p.releases[it.chapter])
    res["notes"] = list(it.notes) + [n for n in res.get("notes", []) if n not in it.notes]
    res["source"], res["lms"], res["lms_late"] = it.source, it.lms, it.lms_late
    res["submitted_at"] = it.timestamp.strftime("%Y-%m-%d %H:%M:%S UTC") if it.timestamp else ""
    res["late_seconds"], res["late_penalty"] = _record_in_gradebook(p, res, it.timestamp)
    res["late"] = _late_text(res, p.due_dates.get(res["chapter"]))
    p.results[key] = res
    p.state.add(key, res)


def _record_in_gradebook(p: Plan, res, ts) -> tuple[float, float]:
    """(seconds late, late penalty); a gradebook fault stays with this result (kept in state.json)."""
    if ts and ts.tzinfo:
        ts = ts.astimezone(datetime.timezone.utc).replace(tzinfo=None)
    try:
        return gradebook.record(p.db_url, res, course_id=p.course.course_id, timestamp=ts,
                                penalty_method=p.course.penalty_method)
    except Exception as exc:  # noqa: BLE001 - the result is kept in state.json and the report
        msg = "not recorded in the gradebook (%s: %s)" % (type(exc).__name__, str(exc).splitlines()[0][:200])
        add_event(res, Event(EventKind.NOT_RECORDED, msg))
        p.problems.append((res["student"], res["chapter"], msg))
        return 0.0, 0.0


# ------------------------------------------------------------ stage 3: finish
def finish(p: Plan) -> int:
    """Feedback, the report, the LMS grade files; the closing summary; the exit status."""
    p.state.compact()
    if not p.args.no_feedback:
        log = []
        refresh_feedback(p.course, p.db_url, p.chapters, p.results.values(), p.out, log, force=False)
        p.problems.extend(("(feedback)", "", line) for line in log)
    maxes = {ch: intake.max_points(p.source_notebook(ch)) for ch in p.chapters}
    all_results = list(p.results.values()) + [_refused_result(it, maxes) for it in p.refused]
    meta = run_meta(p)
    sim = None
    if p.settings.similarity_threshold > 0:
        from . import similarity
        found = [(it.student, it.chapter, it.path) for it in p.items.values()]
        sim = similarity.class_similarity(found, p.course.solutions, p.course.release, p.settings.similarity_threshold)
        meta["similarity_threshold"] = p.settings.similarity_threshold
    report.write_all(p.out, all_results, p.problems, meta, similarity=sim)
    if p.layout in ("canvas", "moodle") or p.roster is not None:
        scores = lms.gradebook_scores(p.db_url, p.course.course_id, p.chapters)
        lms.write(p.out, all_results, scores, p.chapters, p.roster)
    print_summary(p, len(all_results))
    return exit_status(p)


def run_meta(p: Plan) -> dict:
    """The run's facts for the report and results.json."""
    lim = p.settings.limits()
    return {"when": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC"),
            "jobs": p.settings.jobs, "unsafe": p.unsafe, "sandbox_reason": p.sandbox_reason,
            "course_dir": str(p.course.root), "gradebook": p.db_url, "gradebook_backup": p.backup or "",
            "chapters": p.chapters, "graded_now": len(p.tasks), "reused": p.reused, "layout": p.layout,
            "roster": str(p.args.roster or ""),
            "due_dates": {ch: d.strftime("%Y-%m-%d %H:%M:%S UTC") for ch, d in p.due_dates.items()},
            "late_penalty": p.course.penalty_method, "seconds": round(time.monotonic() - p.started, 1),
            "limits": "CPU %ds, memory %d MB, %d processes, files %d MB, %gs per cell, %gs per notebook" % (
                lim.cpu_seconds, lim.memory_bytes >> 20, lim.nproc, lim.fsize_bytes >> 20,
                lim.cell_timeout, lim.notebook_timeout)}


def print_summary(p: Plan, n_results):
    n_bad = sum(r["status"] != "graded" for r in p.results.values())
    print("autograder: %d submissions (%d graded now, %d from the previous run), %d could not be graded, "
          "%d refused; see %s" % (n_results, len(p.tasks), p.reused, n_bad, len(p.refused), p.out / "report.html"),
          file=sys.stderr)
    if not p.refused:
        return
    print("autograder: refused (layout read as %s; %s):" % (p.layout, intake.LAYOUT_HELP), file=sys.stderr)
    for it in p.refused[:20]:
        print("  - %s%s: %s" % (it.source, " (%s)" % it.student if it.student not in it.source else "", it.refused),
              file=sys.stderr)
    if len(p.refused) > 20:
        print("  ... and %d more (grades.csv, status refused)" % (len(p.refused) - 20), file=sys.stderr)


def exit_status(p: Plan) -> int:
    """0; 1 when nothing was graded, or when something was refused without --allow-refused."""
    if not p.results:
        print("autograder: nothing was graded (exit status 1)", file=sys.stderr)
        return 1
    if p.refused and not p.args.allow_refused:
        print("autograder: exit status 1 because %d submission(s) were refused; --allow-refused accepts that"
              % len(p.refused), file=sys.stderr)
        return 1
    return 0


# ------------------------------------------------------------ the three stages
def grade(args) -> int:
    """plan, run, finish (raises SetupError, exit status 2, for a usage or set-up error)."""
    p = plan(args)
    try:
        # the chapters are registered while the workers start their kernels and grade
        run(p.tasks, functools.partial(record, p), jobs=p.settings.jobs, scheduler=args.scheduler,
            cluster=args.cluster, quiet=args.quiet, meanwhile=functools.partial(register_chapters, p))
    except KeyboardInterrupt:
        p.state.compact()
        print("\nautograder: interrupted; %d results kept in %s, re-run to resume" % (len(p.results), p.state.path),
              file=sys.stderr)
        return 130
    return finish(p)


def refresh_feedback(course, db_url, chapters, results, out, log, force=False):
    """nbgrader generate_feedback for every chapter with graded work, copied into RESULTS/feedback."""
    results = list(results)
    for ch in chapters:
        if any(r["chapter"] == ch and r["status"] == "graded" for r in results):
            gradebook.generate_feedback(course.root, db_url, ch, log, force=force, config=course.config)
    n = 0
    for r in results:
        html = course.feedback / r["student"] / r["chapter"] / ("%s.html" % r["chapter"])
        if r["status"] == "graded" and html.is_file():
            dest = out / "feedback" / r["student"] / r["chapter"]
            dest.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(html, dest / html.name)
            n += 1
    return n


def export(args) -> int:
    """After manual grading: feedback regenerated and copied, grades files rewritten from the gradebook."""
    _put_environment_on_path()
    out = pathlib.Path(args.out).resolve()
    course, _settings = load_configuration(args)
    try:
        data = json.loads((out / "results.json").read_text())
    except (OSError, ValueError):
        raise SetupError("%s has no results.json of a grading run" % out) from None
    db_url = gradebook.db_url_for(course.db_url, args.gradebook)
    try:
        gradebook.check(db_url)
    except gradebook.GradebookFault as exc:
        raise SetupError(str(exc)) from None
    roster = intake.read_roster(args.roster) if args.roster else None
    chapters, results = data["meta"]["chapters"], data["results"]
    log, n = [], 0
    if not args.no_feedback:
        n = refresh_feedback(course, db_url, chapters, results, out, log, force=True)
    scores = lms.gradebook_scores(db_url, course.course_id, chapters)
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
