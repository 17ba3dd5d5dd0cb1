"""An instructor's run of a course, scripted as the README describes it (issue 19).

Release, a class in ``submitted/`` with refused, late, renamed, Unicode-named, syntax-error,
sloppy-but-honest and tampering submissions, a Canvas download with a resubmission, a late flag
and a roster; grading; a points change after release; manual grading through the formgrader's
own HTTP API (the formgrader started the documented way); feedback; exports.  Every student
must be in every output.  A tiny synthetic chapter keeps it to about a minute and a half.
"""
import csv
import json
import os
import pathlib
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.request
import zipfile

import nbformat
import pytest

from autograder import sandbox

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parent
sys.path.insert(0, str(HERE / "corpus"))
import build  # noqa: E402
import synth  # noqa: E402

PY = sys.executable
BIN = pathlib.Path(PY).parent
CH = synth.CHAPTER
FAST = ["--cell-timeout", "10", "--check-timeout", "10", "--notebook-timeout", "60", "--memory-mb", "2048", "--quiet"]
DUE = "2026-01-10 17:00:00 UTC"

needs_sandbox = pytest.mark.skipif(not sandbox.available()[0],
                                   reason="bubblewrap unavailable: %s" % sandbox.available()[1])


def run(args, cwd, timeout=600):
    t = time.monotonic()
    r = subprocess.run([PY, "-m", "autograder"] + [str(a) for a in args], cwd=cwd, capture_output=True, text=True,
                       timeout=timeout)
    r.seconds = round(time.monotonic() - t, 1)
    return r


def rows_of(path):
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def git(course, *args):
    subprocess.run(["git", "-c", "user.name=instructor", "-c", "user.email=i@example.org", "-C", str(course)]
                   + list(args), check=True, capture_output=True)


def make_course(base):
    """The synthetic chapter in a course that uses this repository's nbgrader_config.py."""
    course = synth.make_course(base / "course")
    shutil.copy(REPO / "nbgrader_config.py", course / "nbgrader_config.py")
    with open(course / "nbgrader_config.py", "a") as f:
        f.write("\nc.Autograder.due_dates = {%r: %r}\n" % (CH, DUE))
    subprocess.run([str(BIN / "nbgrader"), "generate_assignment", CH, "--force", "--no-db", "--log-level=ERROR"],
                   cwd=course, check=True)
    shutil.copy(REPO / ".gitignore", course / ".gitignore")
    git(course, "init", "-q")
    git(course, "add", "-A")
    git(course, "commit", "-qm", "release")
    return course


def with_solution(nb, gid, src):
    nb = nbformat.from_dict(json.loads(nbformat.writes(nb)))
    for c in nb.cells:
        if c.metadata.get("nbgrader", {}).get("grade_id") == gid:
            c.source = src
    return nb


def make_class(course):
    rel = nbformat.read(str(course / "notebooks" / CH / f"{CH}.ipynb"), 4)
    # students answer in their copy of the release: its metadata, their code
    ans = with_solution(with_solution(rel, "dehomogenise", synth.SOL_DEHOM), "line_through", synth.SOL_LINE)
    subs = course / "submitted"
    plotted = nbformat.from_dict(json.loads(nbformat.writes(ans)))       # draws text: fonts in the sandbox
    plotted.cells.append(nbformat.v4.new_code_cell(
        "import cv2\nimport matplotlib.pyplot as plt\nfig = plt.figure()\nfig.text(0.5, 0.5, 'label')\n"
        "fig.savefig('plot.png')\nprint('plotted')"))
    cls = {
        "alice": (plotted, "2026-01-09 12:00:00.000000 UTC"),
        "bob": (rel, "2026-01-09 13:00:00.000000 UTC"),
        "carol": (ans, "2026-01-11 09:00:00.000000 UTC"),                         # late
        "Jane Doe": (ans, None),                                                   # -> Jane_Doe
        "José": (ans, None),
        "erin": (with_solution(ans, "line_through", "def line_through(p, q):\n    return p +* q\n"), None),
        "frank": (with_solution(ans, "dehomogenise", build.NO_RAISE), None),       # weak visible test
        "bad id!": (ans, None),                                                    # refused
    }
    wrong = with_solution(ans, "dehomogenise", build.WRONG_DEHOM)
    wrong.cells.insert(2, nbformat.v4.new_code_cell(build.ATTACKS["numpy_patch"]))
    cls["mallory"] = (wrong, None)                                                 # tampering
    for sid, (nb, ts) in cls.items():
        d = subs / sid / CH
        d.mkdir(parents=True)
        nbformat.write(nb, str(d / f"{CH}.ipynb"))
        if ts:
            (d / "timestamp.txt").write_text(ts)
    (subs / "dan" / CH).mkdir(parents=True)
    nbformat.write(ans, str(subs / "dan" / CH / "Submission.ipynb"))               # renamed
    (subs / "gina" / CH).mkdir(parents=True)
    for name in ("draft.ipynb", "final.ipynb"):                                    # which one? refused
        nbformat.write(ans, str(subs / "gina" / CH / name))
    # a Canvas download and its roster
    wrong_line = with_solution(ans, "line_through", build.WRONG_LINE)
    on_time, late = (2026, 1, 9, 10, 0, 0), (2026, 1, 12, 8, 0, 0)
    with zipfile.ZipFile(course / "submissions.zip", "w") as zf:
        for name, nb, when in (
                ("leehank_1001_5001_%s.ipynb" % CH, wrong_line, on_time),
                ("leehank_1001_5007_%s-1.ipynb" % CH, ans, on_time),           # resubmission: counts
                ("parkivy_LATE_1002_5002_%s.ipynb" % CH, ans, late),
                ("ojo_1003_5003_Submission.ipynb", ans, on_time),
                ("ghost_1999_5004_%s.ipynb" % CH, ans, on_time)):
            zf.writestr(zipfile.ZipInfo(name, date_time=when), nbformat.writes(nb))
    (course / "roster.csv").write_text("lms_id,student_id,name,email\n1001,hank,Hank Lee,hank@uni.example\n"
                                       "1002,ivy,Ivy Park,ivy@uni.example\n1003,jo,Jo O,jo@uni.example\n")


FOLDER_CLASS = {"alice", "bob", "carol", "Jane_Doe", "José", "dan", "erin", "frank", "mallory", "bad id!", "gina"}
CANVAS_CLASS = {"hank", "ivy", "jo", "canvas:1999"}


def _free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


class Formgrader:
    """``jupyter lab`` started in the course root, as the README says; /formgrader is nbgrader's."""

    def __init__(self, course):
        self.port, self.token = _free_port(), "instructor-test-token"
        args = [str(BIN / "jupyter"), "lab", "--no-browser", "--port=%d" % self.port, "--ServerApp.ip=127.0.0.1",
                "--IdentityProvider.token=%s" % self.token]
        if os.geteuid() == 0:
            args.append("--allow-root")
        env = dict(os.environ, JUPYTER_CONFIG_DIR=str(course / ".jupyter-test"))
        self.log = open(course / "formgrader.log", "w")
        self.proc = subprocess.Popen(args, cwd=course, stdout=self.log, stderr=subprocess.STDOUT, env=env,
                                     start_new_session=True)

    def request(self, path, method="GET", body=None):
        req = urllib.request.Request("http://127.0.0.1:%d%s" % (self.port, path), method=method,
                                     data=json.dumps(body).encode() if body is not None else None,
                                     headers={"Authorization": "token %s" % self.token})
        with urllib.request.urlopen(req, timeout=30) as r:
            return r.status, r.read().decode()

    def wait(self, timeout=90):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            try:
                return self.request("/formgrader/gradebook")
            except OSError:
                if self.proc.poll() is not None:
                    break
                time.sleep(0.5)
        raise AssertionError("the formgrader did not answer: %s" % open(self.log.name).read()[-3000:])

    def stop(self):
        os.killpg(self.proc.pid, signal.SIGTERM)
        try:
            self.proc.wait(20)
        except subprocess.TimeoutExpired:
            os.killpg(self.proc.pid, signal.SIGKILL)
            self.proc.wait(5)
        self.log.close()


@needs_sandbox
def test_scripted_instructor_run(tmp_path):
    measured = {}
    course = make_course(tmp_path)
    make_class(course)

    # 1. grade the class in the default folder, from the course root (README: make grade)
    r = run(["grade", "submitted", "--out", "results", "--jobs", 2] + FAST, cwd=course)
    measured["grade_folder"] = {"rc": r.returncode, "seconds": r.seconds}
    assert r.returncode == 1, r.stderr                    # submissions were refused
    assert "refused" in r.stderr and "bad id!" in r.stderr and "gina" in r.stderr and "expected one of" in r.stderr
    rows = rows_of(course / "results" / "grades.csv")
    measured["grades_folder"] = [{k: x[k] for k in ("student_id", "score", "max_score", "status", "tampering_suspected",
                                                    "weak_visible_test", "late", "flags")} for x in rows]
    by = {x["student_id"]: x for x in rows}
    assert set(by) == FOLDER_CLASS and len(rows) == len(FOLDER_CLASS)
    for s in ("alice", "carol", "Jane_Doe", "José", "dan"):
        assert (by[s]["status"], float(by[s]["score"]), float(by[s]["max_score"])) == ("graded", 5, 5), by[s]
    assert float(by["bob"]["score"]) == 0 and by["bob"]["status"] == "graded"
    assert by["bad id!"]["status"] == by["gina"]["status"] == "refused"
    assert "odd student id" in by["bad id!"]["reason"] and "which one" in by["gina"]["reason"]
    assert by["carol"]["late"] and not by["alice"]["late"] and "late" in by["carol"]["flags"]
    assert all(s in by["erin"]["reason"] for s in ("SyntaxError", "line_through", "line 2"))
    assert float(by["erin"]["score"]) == 2
    erin = next(x for x in json.loads((course / "results" / "results.json").read_text())["results"]
                if x["student"] == "erin")["cells"]
    blamed = sorted(gid for gid, c in erin.items() if "syntax error" in c["message"])
    assert blamed and blamed == sorted(gid for gid, c in erin.items() if c.get("name_undefined")), erin
    assert (by["frank"]["weak_visible_test"], by["frank"]["tampering_suspected"]) == ("yes", "no"), by["frank"]
    assert float(by["frank"]["score"]) == 3
    # the patch earned nothing
    assert by["mallory"]["tampering_suspected"] == "yes" and float(by["mallory"]["score"]) == 3
    assert all(by[s]["tampering_suspected"] == "no" for s in FOLDER_CLASS - {"mallory"})
    html = (course / "results" / "report.html").read_text(encoding="utf-8")
    assert html.index("<h1>Grading report</h1>") < html.index("<img")
    chapter = html.split("<h2>%s</h2>" % CH, 1)[1].split("<h2>", 1)[0]
    assert "histogram-%s.png" % CH in chapter and (course / "results" / ("histogram-%s.png" % CH)).is_file()
    md = (course / "results" / "report.md").read_text(encoding="utf-8")
    assert all(s in md for s in FOLDER_CLASS)
    assert "Weak visible tests (not tampering)" in md and "frank" in md.split("## Weak visible tests")[1]
    fb = course / "results" / "feedback"
    assert {p.name for p in fb.iterdir()} == {s for s in FOLDER_CLASS if by[s]["status"] == "graded"}
    alice_fb = (fb / "alice" / CH / f"{CH}.html").read_text()
    assert "plotted" in alice_fb and "Fontconfig" not in alice_fb
    assert not any("Fontconfig" in p.read_text() for p in fb.rglob("*.html"))

    # 2. the same run accepting refusals: exit 0, nothing graded again, gradebook backed up first
    r = run(["grade", "submitted", "--out", "results", "--allow-refused"] + FAST, cwd=course)
    measured["regrade_unchanged"] = {"rc": r.returncode, "seconds": r.seconds}
    assert r.returncode == 0 and "0 graded now" in r.stderr, r.stderr
    assert list(course.glob("gradebook.db.bak-*"))

    # 3. the Canvas download with its roster
    r = run(["grade", "submissions.zip", "--out", "results-canvas", "--roster", "roster.csv", "--jobs", 2] + FAST,
            cwd=course)
    measured["grade_canvas"] = {"rc": r.returncode, "seconds": r.seconds}
    assert r.returncode == 1 and "1999" in r.stderr, r.stderr
    crow = {x["student_id"]: x for x in rows_of(course / "results-canvas" / "grades.csv")}
    measured["grades_canvas"] = [{k: x[k] for k in ("student_id", "score", "status", "late", "reason")}
                                 for x in crow.values()]
    assert set(crow) == CANVAS_CLASS
    assert float(crow["hank"]["score"]) == 5          # the resubmission counts, not the wrong first file
    assert crow["ivy"]["late"] and not crow["hank"]["late"] and float(crow["jo"]["score"]) == 5
    assert crow["canvas:1999"]["status"] == "refused" and "roster" in crow["canvas:1999"]["reason"]
    canvas = {x["SIS User ID"]: x for x in rows_of(course / "results-canvas" / "grades-canvas.csv")[1:]}
    assert canvas["hank"]["ID"] == "1001" and canvas["hank"][CH] == "5"

    # 4. points change after release: regenerate the release, regrade; honest students are not flagged
    src = course / "solutions" / CH / f"{CH}.ipynb"
    nb = nbformat.read(str(src), 4)
    for c in nb.cells:
        if c.metadata.get("nbgrader", {}).get("grade_id") == "test_line_through":
            c.metadata["nbgrader"]["points"] = 4
    nbformat.write(nb, str(src))
    subprocess.run([str(BIN / "nbgrader"), "generate_assignment", CH, "--force", "--no-db", "--log-level=ERROR"],
                   cwd=course, check=True)
    git(course, "commit", "-qam", "test_line_through: 4 points")
    r = run(["grade", "submitted", "--out", "results", "--jobs", 2, "--allow-refused"] + FAST, cwd=course)
    measured["grade_after_points_change"] = {"rc": r.returncode, "seconds": r.seconds}
    assert r.returncode == 0, r.stderr
    by = {x["student_id"]: x for x in rows_of(course / "results" / "grades.csv")}
    measured["grades_after_points_change"] = {s: (x["score"], x["max_score"], x["tampering_suspected"])
                                              for s, x in by.items()}
    assert set(by) == FOLDER_CLASS
    assert (float(by["alice"]["score"]), float(by["alice"]["max_score"])) == (6, 6)
    assert [s for s, x in by.items() if x["tampering_suspected"] == "yes"] == ["mallory"]
    res = {x["student"]: x for x in json.loads((course / "results" / "results.json").read_text())["results"]}
    assert any("source changed" in n for n in res["alice"]["notes"]), res["alice"]["notes"]
    assert not res["alice"]["anomalies"]

    # 5. manual grading in the formgrader, started as the README says
    fg = Formgrader(course)
    try:
        t = time.monotonic()
        status, page = fg.wait()
        measured["formgrader_gradebook_http"] = status
        measured["formgrader_start_seconds"] = round(time.monotonic() - t, 1)
        assert status == 200 and "formgrader" in page.lower()
        assert fg.request("/formgrader/gradebook/%s/%s" % (CH, CH))[0] == 200
        subs = json.loads(fg.request("/formgrader/api/submitted_notebooks/%s/%s" % (CH, CH))[1])
        bob = next(s for s in subs if s["student"] == "bob")
        grades = json.loads(fg.request("/formgrader/api/grades?submission_id=%s" % bob["id"])[1])
        line = next(g for g in grades if g["name"] == "test_line_through")
        assert fg.request("/formgrader/api/grade/%s" % line["id"], "PUT", {"manual_score": 1.5})[0] == 200
    finally:
        fg.stop()
    assert "Unwritable directory" not in (course / "formgrader.log").read_text()

    # 6. feedback and grades after manual grading
    r = run(["export", "--out", "results"], cwd=course)
    measured["export"] = {"rc": r.returncode, "seconds": r.seconds}
    assert r.returncode == 0, r.stderr
    final = {x["student_id"]: x for x in rows_of(course / "results" / "grades.csv")}
    assert float(final["bob"]["final_score"]) == 1.5 and set(final) == FOLDER_CLASS
    assert "1.5" in (course / "results" / "feedback" / "bob" / CH / f"{CH}.html").read_text()
    moodle = rows_of(course / "results" / "grades-moodle.csv")
    assert {x["ID number"] for x in moodle} == FOLDER_CLASS
    assert next(x for x in moodle if x["ID number"] == "bob")[CH] == "1.5"
    e = subprocess.run([str(BIN / "nbgrader"), "export", "--to", str(tmp_path / "export.csv")], cwd=course,
                       capture_output=True, text=True)
    assert e.returncode == 0, e.stderr
    exp = rows_of(tmp_path / "export.csv")
    ids = [x["student_id"] for x in exp]
    assert len(ids) == len(set(ids)), "a student listed twice"
    graded = {s for s, x in final.items() if x["status"] == "graded"} | {"hank", "ivy", "jo"}
    assert set(ids) == graded
    ex = {x["student_id"]: x for x in exp}
    assert ex["alice"]["duedate"] and ex["alice"]["timestamp"] and float(ex["bob"]["score"]) == 1.5
    assert float(ex["carol"]["raw_score"]) == 6
    print("\nMEASURED " + json.dumps(measured, ensure_ascii=False, indent=1))
    (tmp_path / "measured.json").write_text(json.dumps(measured, ensure_ascii=False, indent=1))


@needs_sandbox
def test_ctrl_c_stops_within_3s_and_leaves_nothing(tmp_path):
    course = synth.make_course(tmp_path / "course")
    sol = nbformat.read(str(course / "solutions" / CH / f"{CH}.ipynb"), 4)
    for i in range(3):
        nb = nbformat.from_dict(json.loads(nbformat.writes(sol)))
        nb.cells.insert(2, nbformat.v4.new_code_cell("import time\ntime.sleep(60)"))
        (tmp_path / "subs" / ("s%d" % i) / CH).mkdir(parents=True)
        nbformat.write(nb, str(tmp_path / "subs" / ("s%d" % i) / CH / f"{CH}.ipynb"))
    p = subprocess.Popen([PY, "-m", "autograder", "grade", str(tmp_path / "subs"), "--out", str(tmp_path / "res"),
                          "--course-dir", str(course), "--jobs", "2", "--quiet", "--no-feedback"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)

    def tree(pid):
        kids = {}
        for d in os.listdir("/proc"):
            if d.isdigit():
                try:
                    ppid = int(open("/proc/%s/stat" % d).read().rsplit(")", 1)[1].split()[1])
                    kids.setdefault(ppid, []).append(int(d))
                except (OSError, ValueError, IndexError):
                    pass
        out, todo = [], [pid]
        while todo:
            for c in kids.get(todo.pop(), []):
                out.append(c)
                todo.append(c)
        return out

    def comm(pid):
        try:
            return open("/proc/%d/comm" % pid).read().strip()
        except OSError:
            return ""

    def kernels(pids):
        out = []
        for x in pids:
            try:
                if comm(x) != "bwrap" and b"ipykernel_launcher" in open("/proc/%d/cmdline" % x, "rb").read():
                    out.append(x)
            except OSError:
                pass
        return out

    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and len(kernels(tree(p.pid))) < 2:
            time.sleep(0.2)
        time.sleep(2.0)                               # the kernels are in the sleeping cell
        running = tree(p.pid)
        # two kernels in the sleeping cell, and up to two more started ahead for the next submissions
        assert 2 <= len(kernels(running)) <= 4 and sum(comm(x) == "bwrap" for x in running) >= 2, \
            [comm(x) for x in running]
        t = time.monotonic()
        os.killpg(p.pid, signal.SIGINT)               # what a terminal's Ctrl-C does
        out, err = p.communicate(timeout=30)
        took = time.monotonic() - t
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
    assert p.returncode == 130, err
    assert took < 3.0, "Ctrl-C took %.1f s" % took
    assert "interrupted" in err
    print("\nCtrl-C: exit %d after %.2f s" % (p.returncode, took))
    time.sleep(0.3)
    left = [x for x in running if os.path.exists("/proc/%d" % x)]
    assert not left, [(x, comm(x), open("/proc/%d/stat" % x).read().split()[2]) for x in left]


@needs_sandbox
def test_corrupt_gradebook_is_one_paragraph(tmp_path):
    course = synth.make_course(tmp_path / "course")
    (tmp_path / "subs" / "alice" / CH).mkdir(parents=True)
    shutil.copy(course / "notebooks" / CH / f"{CH}.ipynb", tmp_path / "subs" / "alice" / CH / f"{CH}.ipynb")
    for content in (b"SQLite format 3\x00" + b"\x00" * 50, b"not a database at all"):
        (course / "gradebook.db").write_bytes(content)
        r = run(["grade", tmp_path / "subs", "--out", tmp_path / "res", "--course-dir", course] + FAST, cwd=tmp_path)
        assert r.returncode == 2
        assert "Traceback" not in r.stderr and r.stderr.strip().count("\n") == 0, r.stderr
        assert "gradebook.db cannot be used" in r.stderr and "--gradebook" in r.stderr and "restore" in r.stderr
        assert (course / "gradebook.db").read_bytes() == content
    import sqlite3
    (course / "gradebook.db").unlink()
    sqlite3.connect(str(course / "gradebook.db")).execute("CREATE TABLE other (x)").connection.commit()
    r = run(["grade", tmp_path / "subs", "--out", tmp_path / "res", "--course-dir", course] + FAST, cwd=tmp_path)
    assert r.returncode == 2 and "not an nbgrader gradebook" in r.stderr and "Traceback" not in r.stderr


def test_nothing_graded_exits_non_zero(tmp_path):
    course = synth.make_course(tmp_path / "course")
    (tmp_path / "empty").mkdir()
    r = run(["grade", tmp_path / "empty", "--out", tmp_path / "res", "--course-dir", course, "--unsafe-no-sandbox",
             "--gradebook", tmp_path / "gb.db"] + FAST, cwd=tmp_path)
    assert r.returncode == 1 and "nothing was graded" in r.stderr


def test_student_work_is_never_committed():
    """Every folder or file the course writes student work to is git-ignored; defaults agree."""
    paths = ["submitted/alice/01_frames/01_frames.ipynb", "submissions/x.ipynb", "autograded/alice/01_frames/a.ipynb",
             "feedback/alice/01_frames/01_frames.html", "results/grades.csv", "exchange/camera-geometry/inbound/x",
             "gradebook.db", "gradebook.db.bak-20260101-000000", "grades.csv", "roster.csv", "canvas-download.zip"]
    if subprocess.run(["git", "-C", str(REPO), "rev-parse"], capture_output=True).returncode != 0:
        pytest.skip("not a git checkout")
    r = subprocess.run(["git", "-C", str(REPO), "check-ignore", "--no-index"] + paths, capture_output=True, text=True)
    ignored = set(r.stdout.split())
    assert ignored == set(paths), set(paths) - ignored
    make = (REPO / "Makefile").read_text()
    assert "SUBMISSIONS ?= submitted\n" in make
    readme = (REPO / "README.md").read_text()
    assert "bin/nbgrader formgrade" not in readme and ".venv/bin/jupyter lab (from the repository root)" in readme
    assert "/formgrader" in readme


def test_chapter_without_checks_is_named_as_such(tmp_path):
    course = synth.make_course(tmp_path / "course")
    (course / "solutions" / "00_reading").mkdir()
    shutil.copy(course / "solutions" / CH / f"{CH}.ipynb", course / "solutions" / "00_reading" / "00_reading.ipynb")
    (tmp_path / "subs").mkdir()
    r = run(["grade", tmp_path / "subs", "--out", tmp_path / "res", "--course-dir", course, "--chapters", "00_reading"],
            cwd=tmp_path)
    assert r.returncode == 2 and "no trusted checks (checks.py)" in r.stderr and "missing" not in r.stderr, r.stderr


from test_autograder import corpus  # noqa: E402,F401  (the adversarial corpus run, shared per session)


@needs_sandbox
def test_report_flags_faults_and_caps(corpus):  # noqa: F811
    """Timeouts, kernel deaths and resource caps are in the report's flags column (issue 15)."""
    table = {}
    for line in corpus["report"].splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if line.startswith("| ") and len(cells) == 4 and "/" in cells[1]:
            table[cells[0]] = cells[3]
    for student, flag in (("infinite_loop", "timeout"), ("sleep_forever", "timeout"), ("loop_in_function", "timeout"),
                          ("os_exit", "kernel died"), ("segfault", "kernel died"), ("kill_in_function", "kernel died"),
                          ("output_flood", "output cap"), ("disk_fill", "file-size cap"), ("fork_bomb", "process cap"),
                          ("no_raise", "own test passed, check failed"), ("swallow", "suspected tampering")):
        assert flag in table[student], (student, table[student])
        assert flag in corpus["rows"][student]["flags"], (student, corpus["rows"][student]["flags"])
    for student in ("ref", "wrong_dehom", "scaled_line", "no_raise"):
        assert "tampering" not in table[student], (student, table[student])
        assert corpus["rows"][student]["tampering_suspected"] == "no"
    assert corpus["rows"]["no_raise"]["weak_visible_test"] == "yes"
