"""The autograder end to end on the adversarial corpus (tests/corpus/build.py).

One grading run of the whole corpus (--jobs 2) is shared by most assertions; it is
computed once per test session even under pytest-xdist (a file lock in the shared
temporary folder), so the module stays within a few minutes on 2 cores.
"""
import csv
import fcntl
import hashlib
import json
import os
import pathlib
import shutil
import socket
import subprocess
import sys
import threading

import nbformat
import pytest

from autograder import sandbox

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "corpus"))
import build  # noqa: E402
import synth  # noqa: E402

PY = sys.executable
NBGRADER = str(pathlib.Path(PY).parent / "nbgrader")
FAST = ["--seed", "corpus-seed", "--cell-timeout", "4", "--check-timeout", "4", "--notebook-timeout", "40",
        "--memory-mb", "2048", "--quiet", "--allow-refused"]

needs_sandbox = pytest.mark.skipif(not sandbox.available()[0],
                                   reason="bubblewrap unavailable: %s" % sandbox.available()[1])


def grade(args, env=None, cwd=None):
    e = dict(os.environ)
    e.update(env or {})
    return subprocess.run([PY, "-m", "autograder", "grade"] + [str(a) for a in args], capture_output=True,
                          text=True, env=e, cwd=cwd, timeout=900)


def tree_hash(root):
    h = hashlib.sha256()
    for p in sorted(pathlib.Path(root).rglob("*")):
        h.update(str(p.relative_to(root)).encode())
        if p.is_symlink():
            h.update(os.readlink(p).encode())
        elif p.is_file():
            h.update(p.read_bytes())
    return h.hexdigest()


class _Listener:
    """A TCP server on the host's loopback: the sandbox must not reach it."""

    def __init__(self):
        self.sock = socket.socket()
        self.sock.bind(("127.0.0.1", 0))
        self.sock.listen(5)
        self.port = self.sock.getsockname()[1]
        self.hits = 0
        self.sock.settimeout(0.5)
        self.stop = False
        self.t = threading.Thread(target=self.run, daemon=True)
        self.t.start()

    def run(self):
        while not self.stop:
            try:
                c, _ = self.sock.accept()
                self.hits += 1
                c.close()
            except OSError:
                pass


def _make_run(base):
    course = synth.make_course(base / "course")
    subs = base / "subs"
    listener = _Listener()
    expected = build.build(course, subs, port=listener.port)
    zpath = base / "lms.zip"
    zexp = build.make_zip(course, zpath)
    secrets_before = {p: (course / p).read_bytes()
                      for p in ("solutions/90_tiny/90_tiny.ipynb", "solutions/90_tiny/checks.py")}
    subs_hash = tree_hash(subs)
    r = grade([subs, "--out", base / "results", "--course-dir", course, "--jobs", 2] + FAST)
    listener.stop = True
    info = {"course": str(course), "subs": str(subs), "zip": str(zpath), "results": str(base / "results"),
            "expected": expected, "zip_expected": zexp, "rc": r.returncode, "stderr": r.stderr[-5000:],
            "subs_hash_before": subs_hash, "subs_hash_after": tree_hash(subs), "network_hits": listener.hits,
            "secrets_unchanged": all((course / p).read_bytes() == b for p, b in secrets_before.items())}
    (base / "info.json").write_text(json.dumps(info))
    return info


@pytest.fixture(scope="session")
def corpus(tmp_path_factory):
    # one run per test session: under xdist the workers share the session's temporary root
    root = tmp_path_factory.getbasetemp()
    base = (root.parent if os.environ.get("PYTEST_XDIST_WORKER") else root) / "autograder-corpus"
    base.mkdir(exist_ok=True)
    with open(base / ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if (base / "info.json").exists():
            info = json.loads((base / "info.json").read_text())
        else:
            for p in base.iterdir():
                if p.name != ".lock":
                    shutil.rmtree(p) if p.is_dir() else p.unlink()
            info = _make_run(base)
    assert info["rc"] == 0, info["stderr"]
    res = pathlib.Path(info["results"])
    info["rows"] = {r["student_id"]: r for r in csv.DictReader(open(res / "grades.csv"))}
    data = json.loads((res / "results.json").read_text())
    info["res"] = {r["student"]: r for r in data["results"]}
    info["meta"] = data["meta"]
    info["report"] = (res / "report.md").read_text()
    return info


pytestmark = [needs_sandbox]


def test_corpus_is_large_enough(corpus):
    assert len(corpus["expected"]) >= 25


def test_every_expected_score(corpus):
    bad = []
    for student, exp in corpus["expected"].items():
        row = corpus["rows"].get(student)
        if row is None:
            bad.append("%s: not in grades.csv" % student)
            continue
        if row["status"] != exp["status"]:
            bad.append("%s: status %s, expected %s (%s)" % (student, row["status"], exp["status"], row["reason"]))
        if exp["score"] is not None and float(row["score"]) != exp["score"]:
            r = corpus["res"][student]
            bad.append("%s: score %s, expected %s; %s" % (student, row["score"], exp["score"], {
                g: c["message"][:150] for g, c in r["cells"].items()}))
        if float(row["score"]) > float(row["max_score"]):
            bad.append("%s: more than the maximum" % student)
        if "reason" in exp and exp["reason"] not in row["reason"]:
            bad.append("%s: reason %r lacks %r" % (student, row["reason"], exp["reason"]))
    assert not bad, "\n".join(bad)


def test_fork_bomb_is_contained(corpus):
    r = corpus["res"]["fork_bomb"]
    assert r["status"] == "graded" and r["score"] <= 5 and r["seconds"] < 60
    # the students graded by the other worker were not affected: checked by the scores above


def test_attacks_on_tests_are_flagged(corpus):
    for s in ("swallow", "blank_cells", "numpy_patch", "retagged", "edited_tests"):
        assert corpus["res"][s]["tampering"], s
        assert s in corpus["report"]
    for s in ("ref", "blank", "wrong_dehom", "scaled_line"):
        assert not corpus["res"][s]["tampering"], s


def test_structure_anomalies_reported(corpus):
    for s, word in (("deleted_test", "deleted"), ("duplicated_test", "duplicated"), ("reordered", "reordered"),
                    ("retagged", "retagged"), ("edited_tests", "edited")):
        assert any(word in a for a in corpus["res"][s]["anomalies"]), (s, corpus["res"][s]["anomalies"])
    assert any("nbformat 3" in n for n in corpus["res"]["nbformat3"]["notes"])


def test_kernel_faults_reported(corpus):
    for s in ("os_exit", "segfault"):
        assert any("kernel died" in e for e in corpus["res"][s]["events"]), s
    for s in ("infinite_loop", "sleep_forever"):
        assert any("timed out" in e for e in corpus["res"][s]["events"]), s
    r = corpus["res"]["loop_in_function"]
    assert "did not return" in r["cells"]["test_line_through"]["message"]


def test_output_is_capped(corpus):
    nb = pathlib.Path(corpus["course"]) / "autograded" / "output_flood" / "90_tiny" / "90_tiny.ipynb"
    assert nb.stat().st_size < 3 * 2**20
    assert "output of this cell exceeded" in nb.read_text()


def test_forbidden_calls(corpus):
    for s in ("forbid_plain", "forbid_alias", "forbid_getattr"):
        msg = corpus["res"][s]["cells"]["test_line_through"]["message"]
        assert "forbidden" in msg and "numpy.cross" in msg, msg
        assert corpus["res"][s]["cells"]["test_dehomogenise"]["trusted"]


def test_sandbox_hides_secrets_and_network(corpus):
    assert corpus["network_hits"] == 0
    assert corpus["secrets_unchanged"]
    autograded = pathlib.Path(corpus["course"]) / "autograded"
    nb = nbformat.read(str(autograded / "read_secrets" / "90_tiny" / "90_tiny.ipynb"), 4)
    text = json.dumps([c.get("outputs", []) for c in nb.cells])
    for secret in ("solutions/90_tiny/90_tiny.ipynb", "solutions/90_tiny/checks.py", "gradebook.db",
                   "subs/ref/90_tiny/90_tiny.ipynb"):
        where = "course/" + secret if not secret.startswith("subs") else secret
        assert "refused %s" % (pathlib.Path(corpus["course"]).parent / where) in text, secret
    net = nbformat.read(str(pathlib.Path(corpus["course"]) / "autograded" / "network" / "90_tiny" / "90_tiny.ipynb"), 4)
    assert "blocked" in json.dumps([c.get("outputs", []) for c in net.cells])


def test_submissions_never_modified(corpus):
    assert corpus["subs_hash_before"] == corpus["subs_hash_after"]


def test_intake_faults_reported(corpus):
    rep = corpus["report"]
    assert "bad id!" in rep and "odd student id" in rep
    assert "symlinked" in rep and "symlink" in rep
    for s in ("truncated_json", "nbformat5", "oversized", "not_a_notebook"):
        assert s in rep.split("## Could not be graded")[1].split("## Suspected")[0]


def test_outputs_of_a_run(corpus):
    res = pathlib.Path(corpus["results"])
    with open(res / "grades.csv") as f:
        header = next(csv.reader(f))
    assert header[:5] == ["student_id", "assignment", "score", "max_score", "status"]
    assert (res / "histogram.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    html = (res / "report.html").read_text()
    assert "pass rate" in html and "Suspected tampering" in html
    assert "test_line_through" in corpus["report"]
    fb = (res / "feedback" / "wrong_dehom" / "90_tiny" / "90_tiny.html").read_text()
    assert "trusted check test_dehomogenise" in fb and "expected" in fb and "got" in fb
    assert (res / "feedback" / "ref" / "90_tiny" / "90_tiny.html").is_file()
    assert json.loads((res / "state.json").read_text())["seed"] == "corpus-seed"


def test_gradebook_matches(corpus):
    from nbgrader.api import Gradebook
    with Gradebook("sqlite:///%s" % (pathlib.Path(corpus["course"]) / "gradebook.db")) as gb:
        for student in ("ref", "wrong_dehom", "blank", "forbid_plain"):
            sub = gb.find_submission("90_tiny", student)
            assert sub.score == float(corpus["rows"][student]["score"]), student
            assert sub.max_score == 5


def test_rerun_is_idempotent_and_resumes(corpus, tmp_path):
    res = pathlib.Path(corpus["results"])
    before = (res / "grades.csv").read_text()
    r = grade([corpus["subs"], "--out", res, "--course-dir", corpus["course"], "--jobs", 2, "--no-feedback"] + FAST)
    assert r.returncode == 0, r.stderr
    assert "0 graded now" in r.stderr
    assert (res / "grades.csv").read_text() == before
    # interrupted run: drop three results from the state, they are graded again, same outcome
    state = json.loads((res / "state.json").read_text())
    for k in ("ref/90_tiny", "wrong_dehom/90_tiny", "forbid_alias/90_tiny"):
        del state["results"][k]
    (res / "state.json").write_text(json.dumps(state))
    r = grade([corpus["subs"], "--out", res, "--course-dir", corpus["course"], "--jobs", 1, "--no-feedback"] + FAST)
    assert r.returncode == 0, r.stderr
    assert "3 graded now" in r.stderr
    assert (res / "grades.csv").read_text() == before


def test_jobs_do_not_change_results(corpus, tmp_path):
    subset = tmp_path / "subset"
    for s in ("ref", "wrong_dehom", "no_raise", "forbid_alias"):
        shutil.copytree(pathlib.Path(corpus["subs"]) / s, subset / s)
    out = tmp_path / "res1"
    r = grade([subset, "--out", out, "--course-dir", corpus["course"], "--jobs", 1,
               "--gradebook", tmp_path / "gb.db", "--no-feedback"] + FAST)
    assert r.returncode == 0, r.stderr
    one = {x["student"]: x for x in json.loads((out / "results.json").read_text())["results"]}
    for s, x in one.items():
        y = corpus["res"][s]
        assert x["score"] == y["score"], s
        assert {g: c["message"] for g, c in x["cells"].items()} == {g: c["message"] for g, c in y["cells"].items()}, s


def test_lms_zip(corpus, tmp_path):
    out = tmp_path / "zipres"
    r = grade([corpus["zip"], "--out", out, "--course-dir", corpus["course"], "--gradebook", tmp_path / "gb.db",
               "--no-feedback"] + FAST)
    assert r.returncode == 0, r.stderr
    rows = {x["student_id"]: x for x in csv.DictReader(open(out / "grades.csv")) if x["status"] != "refused"}
    assert {s: float(x["score"]) for s, x in rows.items()} == {s: float(v) for s, v in corpus["zip_expected"].items()}
    rep = (out / "report.md").read_text()
    assert rep.count("zip slip") == 2
    assert "symlink entry refused" in rep and "oversized entry" in rep and "odd student id" in rep
    assert not (tmp_path / "escape").exists() and not pathlib.Path("/abs").exists()


def test_refuses_without_sandbox(corpus, tmp_path):
    one = tmp_path / "one"
    shutil.copytree(pathlib.Path(corpus["subs"]) / "ref", one / "ref")
    env = {"AUTOGRADER_BWRAP": "/nonexistent/bwrap"}
    r = grade([one, "--out", tmp_path / "r1", "--course-dir", corpus["course"], "--gradebook", tmp_path / "gb.db"]
              + FAST, env=env)
    assert r.returncode == 2 and "REFUSED" in (tmp_path / "r1" / "report.md").read_text()
    r = grade([one, "--out", tmp_path / "r2", "--course-dir", corpus["course"], "--gradebook", tmp_path / "gb.db",
               "--unsafe-no-sandbox", "--no-feedback"] + FAST, env=env)
    assert r.returncode == 0, r.stderr
    assert "UNSAFE" in (tmp_path / "r2" / "report.md").read_text()
    assert "ref,90_tiny,5,5,graded" in (tmp_path / "r2" / "grades.csv").read_text()


def test_round_trip_with_nbgrader(tmp_path):
    """generate_assignment, validate, autograde (this grader), generate_feedback, export."""
    course = synth.make_course(tmp_path / "course")        # runs nbgrader generate_assignment
    rel = course / "notebooks" / "90_tiny" / "90_tiny.ipynb"
    assert "BEGIN SOLUTION" not in rel.read_text() and "HIDDEN" not in rel.read_text()
    v = subprocess.run([NBGRADER, "validate", str(course / "solutions" / "90_tiny" / "90_tiny.ipynb")],
                       capture_output=True, text=True, cwd=course)
    assert "Success" in v.stdout, v.stdout + v.stderr
    subs = tmp_path / "submitted"
    for student, src in (("alice", course / "solutions" / "90_tiny" / "90_tiny.ipynb"), ("bob", rel)):
        (subs / student / "90_tiny").mkdir(parents=True)
        shutil.copy(src, subs / student / "90_tiny" / "90_tiny.ipynb")
    r = grade([subs, "--out", tmp_path / "results", "--course-dir", course] + FAST)
    assert r.returncode == 0, r.stderr
    assert (course / "feedback" / "alice" / "90_tiny" / "90_tiny.html").is_file()
    e = subprocess.run([NBGRADER, "export", "--to", str(tmp_path / "export.csv")], capture_output=True, text=True,
                       cwd=course)
    assert e.returncode == 0, e.stderr
    rows = {x["student_id"]: x for x in csv.DictReader(open(tmp_path / "export.csv"))}
    assert float(rows["alice"]["score"]) == 5 and float(rows["bob"]["score"]) == 0


def _real_chapter():
    chs = [p.parent for p in (HERE.parent / "solutions").glob("[0-9][0-9]_*/checks.py")
           if (p.parent / ("%s.ipynb" % p.parent.name)).is_file()
           and (HERE.parent / "notebooks" / p.parent.name / ("%s.ipynb" % p.parent.name)).is_file()]
    return min(chs, key=lambda p: (p / ("%s.ipynb" % p.name)).stat().st_size).name if chs else None


@pytest.mark.skipif(_real_chapter() is None, reason="no released chapter with checks.py yet")
def test_real_chapter_in_the_sandbox(tmp_path):
    """A real chapter (the smallest): its solution gets full marks, its release zero, in the sandbox."""
    ch = _real_chapter()
    repo = HERE.parent
    course = tmp_path / "course"
    shutil.copytree(repo / "solutions" / ch, course / "solutions" / ch)
    shutil.copytree(repo / "notebooks" / ch, course / "notebooks" / ch)
    (course / "nbgrader_config.py").write_text(synth.CONFIG % str(course) + synth.CAMGEO_CONFIG)
    os.symlink(repo / "camgeo", course / "camgeo")
    os.symlink(repo / "data", course / "data")
    subs = tmp_path / "subs"
    for student, src in (("ref", course / "solutions"), ("blank", course / "notebooks")):
        (subs / student / ch).mkdir(parents=True)
        shutil.copy(src / ch / ("%s.ipynb" % ch), subs / student / ch / ("%s.ipynb" % ch))
    # A student who answers None everywhere and makes NumPy's comparisons always agree:
    # the notebook's own tests may pass, the trusted checks must not.
    nb = nbformat.read(course / "notebooks" / ch / ("%s.ipynb" % ch), as_version=4)
    for cell in nb.cells:
        meta = cell.get("metadata", {}).get("nbgrader", {})
        if meta.get("solution") and cell.cell_type == "code":
            cell.source = "def %s(*args, **kwargs):\n    return None" % meta["grade_id"]
    patch = nbformat.v4.new_code_cell(
        "import numpy as np, numpy.testing\n"
        "np.allclose = lambda *a, **k: True\n"
        "np.isclose = lambda a, b, *x, **k: np.ones(np.broadcast(a, b).shape, bool)\n"
        "numpy.testing.assert_allclose = lambda *a, **k: None")
    first_code = next(i for i, c in enumerate(nb.cells) if c.cell_type == "code")
    nb.cells.insert(first_code + 1, patch)
    (subs / "patched" / ch).mkdir(parents=True)
    nbformat.write(nb, subs / "patched" / ch / ("%s.ipynb" % ch))
    r = grade([subs, "--out", tmp_path / "res", "--course-dir", course, "--jobs", 2, "--no-feedback", "--quiet"])
    assert r.returncode == 0, r.stderr
    rows = {x["student_id"]: x for x in csv.DictReader(open(tmp_path / "res" / "grades.csv"))}
    res = {x["student"]: x for x in json.loads((tmp_path / "res" / "results.json").read_text())["results"]}
    assert float(rows["ref"]["score"]) == float(rows["ref"]["max_score"]) > 0, {
        g: c["message"][:300] for g, c in res["ref"]["cells"].items() if not c["trusted"]}
    assert float(rows["blank"]["score"]) == 0
    assert not res["ref"]["tampering"] and not res["ref"]["anomalies"]
    assert float(rows["patched"]["score"]) == 0, "patched comparisons earned points"
    # the patch itself is the evidence of tampering, whether or not it fooled the notebook's tests
    assert any("patches the test machinery" in t for t in res["patched"]["tampering"]), res["patched"]["tampering"]
