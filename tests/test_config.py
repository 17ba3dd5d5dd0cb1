"""The grader's one configuration (issue 16): ``c.Autograder`` in nbgrader_config.py, flags on top,
folders from nbgrader's CourseDirectory, and nothing of this course unless the course says so.

The tiny synthetic chapter (tests/corpus/synth.py) is a course without camgeo/ or data/: it must
grade as it is, and its kernel must not see this repository's helper package.
"""
import csv
import json
import os
import pathlib
import shutil
import subprocess
import sys

import nbformat
import pytest

from autograder import cli, config, sandbox

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parent
sys.path.insert(0, str(HERE / "corpus"))
import synth  # noqa: E402

PY = sys.executable
CH = synth.CHAPTER
SANDBOXED = sandbox.available()[0]
needs_sandbox = pytest.mark.skipif(not SANDBOXED, reason="bubblewrap unavailable: %s" % sandbox.available()[1])

# what the student's extra cell reports from inside the kernel: its limits, its environment, camgeo
PROBE = """\
import os, resource
print("AS_MB", resource.getrlimit(resource.RLIMIT_AS)[0] >> 20)
print("CPU_S", resource.getrlimit(resource.RLIMIT_CPU)[0])
print("FLAVOUR", os.environ.get("COURSE_FLAVOUR"))
print("TABLE", open(os.path.join(os.environ["TINY_DATA"], "table.txt")).read() if "TINY_DATA" in os.environ else None)
try:
    import camgeo
    print("CAMGEO", "importable")
except ImportError:
    print("CAMGEO", "absent")
"""


def grade(args, cwd):
    return subprocess.run([PY, "-m", "autograder", "grade"] + [str(a) for a in args], cwd=cwd,
                          capture_output=True, text=True, timeout=600)


def add_config(course, text):
    with open(course / "nbgrader_config.py", "a") as f:
        f.write("\n" + text)


def answered(course, release="notebooks", extra=None):
    """The release with the reference answers (full marks), plus an optional extra code cell."""
    nb = nbformat.read(str(course / release / CH / f"{CH}.ipynb"), 4)
    for c in nb.cells:
        gid = c.metadata.get("nbgrader", {}).get("grade_id")
        if gid == "dehomogenise":
            c.source = synth.SOL_DEHOM
        elif gid == "line_through":
            c.source = synth.SOL_LINE
    if extra:
        nb.cells.append(nbformat.v4.new_code_cell(extra))
    return nb


def submit(subs, student, nb):
    (subs / student / CH).mkdir(parents=True)
    nbformat.write(nb, str(subs / student / CH / f"{CH}.ipynb"))


def probe_output(course, student, autograded="autograded"):
    nb = nbformat.read(str(course / autograded / student / CH / f"{CH}.ipynb"), 4)
    text = "".join(o.get("text", "") for o in nb.cells[-1].outputs if o.get("output_type") == "stream")
    return dict(line.split(" ", 1) for line in text.splitlines() if " " in line)


def args_for(subs, out, course, *flags):
    return cli.build_parser().parse_args(["grade", str(subs), "--out", str(out), "--course-dir", str(course),
                                          "--quiet", "--no-feedback"] + [str(f) for f in flags])


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    """The synthetic course (no camgeo, no data) and one full-marks submission."""
    base = tmp_path_factory.mktemp("tiny")
    course = synth.make_course(base / "course")
    submit(base / "subs", "alice", answered(course))
    return course, base / "subs"


# ------------------------------------------------------------ plan: precedence, validation, binds
def test_file_setting_reaches_the_tasks_and_a_given_flag_beats_it(tiny, tmp_path):
    course, subs = tiny
    work = tmp_path / "course"
    shutil.copytree(course, work, symlinks=True)
    add_config(work, "c.CourseDirectory.root = %r\nc.Autograder.cell_timeout = 7\nc.Autograder.check_timeout = 11\n"
               "c.Autograder.jobs = 3\nc.Autograder.dependency_credit = 0.25\n" % str(work))
    p = cli.plan(args_for(subs, tmp_path / "a", work, "--gradebook", tmp_path / "a.db"))
    (task,) = [t.as_dict() for t in p.tasks]
    assert (task["limits"]["cell_timeout"], task["limits"]["check_timeout"]) == (7, 11)
    assert task["dependency_credit"] == "0.25" and p.settings.jobs == 3
    p = cli.plan(args_for(subs, tmp_path / "b", work, "--gradebook", tmp_path / "b.db", "--cell-timeout", 9,
                          "--jobs", 1))
    (task,) = [t.as_dict() for t in p.tasks]
    # the flag given wins; the setting whose flag was not given keeps the file's value
    assert (task["limits"]["cell_timeout"], task["limits"]["check_timeout"], p.settings.jobs) == (9, 11, 1)


def test_defaults_without_any_setting(tiny, tmp_path):
    course, subs = tiny
    p = cli.plan(args_for(subs, tmp_path / "r", course, "--gradebook", tmp_path / "gb.db"))
    (task,) = [t.as_dict() for t in p.tasks]
    assert task["limits"] == sandbox.Limits().as_dict()
    assert task["dependency_credit"] == "full" and task["proxies"] is True and p.settings.jobs == 1


def test_no_course_binds_unless_configured(tiny, tmp_path):
    course, subs = tiny
    p = cli.plan(args_for(subs, tmp_path / "r", course, "--gradebook", tmp_path / "gb.db"))
    (task,) = [t.as_dict() for t in p.tasks]
    dests = [d for _src, d in task["binds"]]
    assert not any(d.startswith(sandbox.HELPERS_MOUNT) for d in dests), dests
    assert not any("camgeo" in s or "camgeo" in d for s, d in task["binds"]), task["binds"]
    assert not any(k.startswith("CAMGEO") for k in task["kernel_env"]), task["kernel_env"]


def test_this_course_configures_camgeo_and_its_data():
    course, settings = config.load(REPO)
    assert (course.solutions, course.release) == (REPO / "solutions", REPO / "notebooks")
    binds, env = cli.kernel_setup(course, settings, [], REPO / "results", True, [])
    assert (str((REPO / "camgeo").resolve()), "/opt/course/camgeo") in binds
    assert (str((REPO / "data").resolve()), str((REPO / "data").resolve())) in binds
    assert env["CAMGEO_DATA_CACHE"] == "/home/student/.cache/camgeo"


def test_a_missing_helper_package_is_said_not_bound(tiny, tmp_path):
    course, _subs = tiny
    c, s = config.load(course, {"helper_packages": ["nosuchpkg"]})
    problems = []
    binds, _env = cli.kernel_setup(c, s, [], tmp_path, True, problems)
    assert not any(d.endswith("/nosuchpkg") for _s, d in binds)
    assert problems and "nosuchpkg" in problems[0][2] and "helper_packages" in problems[0][2]


@pytest.mark.parametrize("setting, flags, said", [
    ("c.Autograder.cell_timeout = -5", [], "cell_timeout must be positive, not -5"),
    ("c.Autograder.similarity_threshold = 2", [], "similarity_threshold must be in [0, 1]"),
    ("c.Autograder.due_dates = {'90_tiny': 'next Friday-ish'}", [], "is not a time in nbgrader's format"),
    ("c.Autograder.cell_timout = 60", [], "c.Autograder.cell_timout is not a setting of the grader "
                                          "(did you mean cell_timeout?)"),
    ("c.Autograder.kernel_env = {'HOME': '/tmp'}", [], "kernel_env may not set HOME"),
    ("", ["--dependency-credit", "most"], "dependency_credit must be full, partial, none or a number in [0, 1]"),
    ("", ["--memory-mb", "0"], "memory_mb must be positive"),
])
def test_invalid_setting_is_refused_with_exit_2(tiny, tmp_path, setting, flags, said):
    course, subs = tiny
    work = tmp_path / "course"
    shutil.copytree(course, work, symlinks=True)
    add_config(work, "c.CourseDirectory.root = %r\n%s\n" % (str(work), setting))
    r = grade([subs, "--out", tmp_path / "res", "--course-dir", work, "--quiet"] + flags, cwd=tmp_path)
    assert r.returncode == 2, r.stderr
    assert said in r.stderr and "Traceback" not in r.stderr and r.stderr.strip().count("\n") == 0, r.stderr
    assert not (tmp_path / "res" / "state.json").exists(), "grading started with an invalid setting"


# ------------------------------------------------------------ in the sandbox
@needs_sandbox
def test_settings_reach_the_kernel(tiny, tmp_path):
    """Limits, environment and data folders of c.Autograder are what the student's kernel sees;
    a flag given beats the file; this course's camgeo is not there."""
    course, _subs = tiny
    work = tmp_path / "course"
    shutil.copytree(course, work, symlinks=True)
    (work / "tinydata").mkdir()
    (work / "tinydata" / "table.txt").write_text("42")
    add_config(work, "c.CourseDirectory.root = %r\nc.Autograder.memory_mb = 1536\nc.Autograder.cpu_seconds = 77\n"
               "c.Autograder.kernel_env = {'COURSE_FLAVOUR': 'tiny'}\n"
               "c.Autograder.kernel_env_dirs = {'TINY_DATA': 'tinydata', 'NOT_THERE': 'absent'}\n" % str(work))
    subs = tmp_path / "subs"
    submit(subs, "alice", answered(work, extra=PROBE))
    r = grade([subs, "--out", tmp_path / "r1", "--course-dir", work, "--quiet", "--no-feedback"], cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    seen = probe_output(work, "alice")
    assert seen == {"AS_MB": "1536", "CPU_S": "77", "FLAVOUR": "tiny", "TABLE": "42", "CAMGEO": "absent"}, seen
    meta = json.loads((tmp_path / "r1" / "results.json").read_text())["meta"]
    assert "memory 1536 MB" in meta["limits"] and "CPU 77s" in meta["limits"]
    r = grade([subs, "--out", tmp_path / "r2", "--course-dir", work, "--quiet", "--no-feedback", "--memory-mb", 1024],
              cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    seen = probe_output(work, "alice")
    assert (seen["AS_MB"], seen["CPU_S"]) == ("1024", "77"), seen


def test_course_directory_names_are_nbgrader_s(tmp_path):
    """A course whose CourseDirectory names its folders otherwise (source/, release/, graded/, fb/)."""
    course = synth.make_course(tmp_path / "course")
    (course / "solutions").rename(course / "source")
    (course / "notebooks").rename(course / "release")
    add_config(course, "c.CourseDirectory.source_directory = 'source'\nc.CourseDirectory.release_directory = "
               "'release'\nc.CourseDirectory.autograded_directory = 'graded'\n"
               "c.CourseDirectory.feedback_directory = 'fb'\n")
    subs = tmp_path / "subs"
    submit(subs, "alice", answered(course, release="release"))
    r = grade([subs, "--out", tmp_path / "res", "--course-dir", course, "--quiet"]
              + ([] if SANDBOXED else ["--unsafe-no-sandbox"]), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    (row,) = list(csv.DictReader(open(tmp_path / "res" / "grades.csv", newline="", encoding="utf-8")))
    assert (row["status"], float(row["score"]), float(row["max_score"])) == ("graded", 5, 5), row
    assert (course / "graded" / "alice" / CH / f"{CH}.ipynb").is_file()
    assert (course / "fb" / "alice" / CH / f"{CH}.html").is_file()
    assert (tmp_path / "res" / "feedback" / "alice" / CH / f"{CH}.html").is_file()
    made = {p.name for p in course.iterdir() if p.is_dir()}
    assert not made & {"solutions", "notebooks", "autograded", "feedback"}, made


def test_export_reads_the_same_configuration(tmp_path):
    course = synth.make_course(tmp_path / "course")
    add_config(course, "c.Autograder.cell_timout = 1\n")
    (tmp_path / "res").mkdir()
    r = subprocess.run([PY, "-m", "autograder", "export", "--out", tmp_path / "res", "--course-dir", course],
                       capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 2 and "did you mean cell_timeout" in r.stderr, r.stderr


def test_reference_loader_default_is_the_configured_source_directory():
    from autograder import reference
    assert reference.solutions_dir() == config.load(REPO)[0].solutions
    assert os.path.isdir(reference.solutions_dir())
