"""Each exercise judged on its own (issue 15): one mistake costs one exercise.

* The synthetic chain chapter (tests/corpus/chain.py) in the sandbox: a wrong
  ``to_homogeneous`` costs only its own point; ``transform_points`` and ``line_through``
  pass with the reference ``to_homogeneous`` (proxied over the kernel's stdin channel),
  and say so; a later exercise that is wrong on its own still fails; the instructor's
  policy (--dependency-credit) decides the credit.
* The cascade measure on real chapters: single-mistake submissions generated from the
  reference (tests/corpus/mutants.py) lose points outside the wrong exercise in about a
  third of the cases when every exercise is judged as submitted, and in none (goal < 5%)
  when earlier failed exercises are replaced by the reference; the wrong exercise itself
  always fails.
* A sample of those mutants of chapter 01 graded by the real grader in the sandbox agrees.
"""
import json
import os
import pathlib
import shutil
import subprocess
import sys

import nbformat
import pytest

from autograder import sandbox

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parent
sys.path.insert(0, str(HERE / "corpus"))
import chain  # noqa: E402
import mutants  # noqa: E402
import synth  # noqa: E402

PY = sys.executable
FAST = ["--seed", "chain-seed", "--cell-timeout", "20", "--check-timeout", "20", "--notebook-timeout", "120",
        "--memory-mb", "2048", "--quiet", "--no-feedback"]
needs_sandbox = pytest.mark.skipif(not sandbox.available()[0],
                                   reason="bubblewrap unavailable: %s" % sandbox.available()[1])
# mutants divide by zero on purpose
pytestmark = pytest.mark.filterwarnings("ignore::RuntimeWarning")

W_TOH = "def to_homogeneous(X):\n    X = np.asarray(X, float)\n    return np.hstack([X, np.zeros((X.shape[0], 1))])\n"
W_TP = "def transform_points(T, X):\n    return from_homogeneous(to_homogeneous(X) @ np.asarray(T, float))\n"
CROSS = "def line_through(p, q):\n    a, b = to_homogeneous(np.array([p, q], float))\n    return np.cross(a, b)\n"
# asks the proxy far more often than the cap allows
GREEDY = ("def transform_points(T, X):\n"
          "    for _ in range(5000):\n"
          "        to_homogeneous(X)\n"
          "    return from_homogeneous(to_homogeneous(X) @ np.asarray(T, float).T)\n")
CHAIN = {"ref": ({}, 6), "wrong_toh": ({"to_homogeneous": W_TOH}, 5), "wrong_tp": ({"transform_points": W_TP}, 4),
         "wrong_both": ({"to_homogeneous": W_TOH, "transform_points": W_TP}, 3),
         "cross_and_wrong_toh": ({"to_homogeneous": W_TOH, "line_through": CROSS}, 3),
         "greedy": ({"to_homogeneous": W_TOH, "transform_points": GREEDY}, 3)}


def grade(args):
    return subprocess.run([PY, "-m", "autograder", "grade"] + [str(a) for a in args], capture_output=True,
                          text=True, timeout=900)


def results(out):
    return {x["student"]: x for x in json.loads((out / "results.json").read_text())["results"]}


@pytest.fixture(scope="module")
def chain_run(tmp_path_factory):
    base = tmp_path_factory.mktemp("chain")
    course = chain.make_course(base / "course")
    rel = course / "notebooks" / chain.CHAPTER / ("%s.ipynb" % chain.CHAPTER)
    subs = base / "subs"
    for student, (answers, _score) in CHAIN.items():
        d = subs / student / chain.CHAPTER
        d.mkdir(parents=True)
        nbformat.write(chain.submission(answers, rel), str(d / ("%s.ipynb" % chain.CHAPTER)))
    r = grade([subs, "--out", base / "res", "--course-dir", course, "--jobs", 2] + FAST)
    assert r.returncode == 0, r.stderr
    return {"base": base, "course": course, "subs": subs, "res": results(base / "res")}


@needs_sandbox
def test_chain_scores(chain_run):
    got = {s: r["score"] for s, r in chain_run["res"].items()}
    assert got == {s: float(v[1]) for s, v in CHAIN.items()}, {
        s: {g: c["message"][:160] for g, c in r["cells"].items()} for s, r in chain_run["res"].items()}


@needs_sandbox
def test_chain_feedback_says_why(chain_run):
    cells = chain_run["res"]["wrong_toh"]["cells"]
    assert "fails on its own" in cells["test_transform_points"]["message"]
    assert "passes with the reference `to_homogeneous`" in cells["test_transform_points"]["message"]
    assert "passes with the reference `to_homogeneous`" in cells["test_line_through"]["message"]
    assert cells["test_transform_points"]["with_reference"] == ["to_homogeneous"]
    assert cells["test_to_homogeneous"]["points"] == 0 and "with_reference" not in cells["test_to_homogeneous"]
    # the autograded notebook (what feedback is made from) carries the same verdict
    nb = (chain_run["course"] / "autograded" / "wrong_toh" / chain.CHAPTER / ("%s.ipynb" % chain.CHAPTER)).read_text()
    assert "passes with the reference `to_homogeneous`" in nb
    # a later exercise wrong on its own is not rescued by the reference
    both = chain_run["res"]["wrong_both"]["cells"]["test_transform_points"]
    assert both["points"] == 0 and "with the reference `to_homogeneous` too" in both["message"]
    # the forbidden call of line_through is its own, not its dependency's
    cr = chain_run["res"]["cross_and_wrong_toh"]["cells"]["test_line_through"]
    assert cr["points"] == 0 and "numpy.cross" in cr["message"]
    # the proxy answers at most Task.proxy_cap calls per check
    greedy = chain_run["res"]["greedy"]["cells"]["test_transform_points"]
    assert greedy["points"] == 0 and "too many calls to the reference" in greedy["message"], greedy["message"]
    assert not chain_run["res"]["ref"]["tampering"]


@needs_sandbox
def test_chain_policy_none_and_no_proxies(chain_run, tmp_path):
    sub = tmp_path / "subs"
    shutil.copytree(chain_run["subs"] / "wrong_toh", sub / "wrong_toh")
    common = ["--course-dir", chain_run["course"], "--gradebook", tmp_path / "gb.db"] + FAST
    r = grade([sub, "--out", tmp_path / "none", "--dependency-credit", "none"] + common)
    assert r.returncode == 0, r.stderr
    x = results(tmp_path / "none")["wrong_toh"]
    assert x["score"] == 1.0 and "no credit" in x["cells"]["test_transform_points"]["message"]
    r = grade([sub, "--out", tmp_path / "half", "--dependency-credit", "partial"] + common)
    assert results(tmp_path / "half")["wrong_toh"]["score"] == 1.0 + 0.5 * 4
    r = grade([sub, "--out", tmp_path / "off", "--no-proxies"] + common)
    x = results(tmp_path / "off")["wrong_toh"]
    assert x["score"] == 1.0 and "fails on its own" not in x["cells"]["test_transform_points"]["message"]


@pytest.mark.parametrize("chapter", ["01_frames", "02_rotations"])
def test_cascade_share_on_real_chapters(chapter):
    ms = mutants.chapter_mutants(chapter, per_function=2)
    assert len(ms) >= 15
    rows = mutants.cascade(chapter, ms)
    before, after = mutants.share(rows, "lost_before"), mutants.share(rows, "lost_after")
    assert before >= 0.2, before         # judged as submitted, one mistake costs several exercises
    assert after < 0.05, [r for r in rows if r["lost_after"]]
    assert all(r["own_fails"] and r["own_fails_after"] for r in rows), "a wrong exercise passed"


@needs_sandbox
def test_cascade_in_the_sandbox_agrees(tmp_path):
    ch = "01_frames"
    course = tmp_path / "course"
    shutil.copytree(REPO / "solutions" / ch, course / "solutions" / ch)
    shutil.copytree(REPO / "notebooks" / ch, course / "notebooks" / ch)
    (course / "nbgrader_config.py").write_text(synth.CONFIG % str(course) + synth.CAMGEO_CONFIG)
    os.symlink(REPO / "camgeo", course / "camgeo")
    os.symlink(REPO / "data", course / "data")
    ms = mutants.chapter_mutants(ch, per_function=1)
    pick = [m for m in ms if m[0] in ("to_homogeneous", "make_rigid", "invert_rigid")]
    rows = {r["function"]: r for r in mutants.cascade(ch, pick)}
    assert all(rows[f]["lost_before"] for f in rows), rows
    rel = nbformat.read(str(course / "notebooks" / ch / ("%s.ipynb" % ch)), as_version=4)
    sol = mutants.solution_sources(nbformat.read(str(course / "solutions" / ch / ("%s.ipynb" % ch)), as_version=4))
    subs = tmp_path / "subs"
    for fn, mut in pick:
        nb = nbformat.from_dict(json.loads(json.dumps(rel)))
        for c in nb.cells:
            gid = (c.metadata.get("nbgrader") or {}).get("grade_id")
            if gid in sol:
                c.source = mut if gid == fn else sol[gid]
        (subs / fn / ch).mkdir(parents=True)
        nbformat.write(nb, str(subs / fn / ch / ("%s.ipynb" % ch)))
    r = grade([subs, "--out", tmp_path / "res", "--course-dir", course, "--jobs", 2, "--quiet", "--no-feedback"])
    assert r.returncode == 0, r.stderr
    res = results(tmp_path / "res")
    for fn, row in rows.items():
        cells = res[fn]["cells"]
        own = "test_" + fn
        assert cells[own]["points"] == 0, fn
        lost = sorted(g for g, c in cells.items() if g != own and c["points"] < c["max_points"])
        assert lost == [], (fn, {g: cells[g]["message"][:200] for g in lost})
        rescued = sorted(g for g, c in cells.items() if c.get("passes_with_reference"))
        assert rescued == sorted(row["lost_before"]), (fn, rescued, row["lost_before"])
