"""Forbidden calls enforced at run time (issue 15): the corpus of evasions and honest look-alikes.

* ``tests/corpus/evasions.py``: at least 20 ways to reach a forbidden call (computed names,
  module dictionaries, ``vars()``, ``operator.attrgetter``, ``importlib``, ``eval``/``exec`` of
  decoded text, references saved at import time in globals, tuples, lists, dicts, defaults,
  closures, partials, classes and instances, ``builtins``, ``gc``, reloads and fresh
  re-imports, switching the call monitor off) and at least 5 honest answers that use
  ``getattr``/``importlib``/``eval``/``vars``/``attrgetter`` or other parts of the same
  libraries.  Each is graded by the grader's own harness source (guard included) in a
  separate interpreter; every evasion scores 0 and names the call, every look-alike scores
  full marks.
* A real chapter (02_rotations, ``so3_exp``) in the sandbox, end to end.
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
import evasions  # noqa: E402
import synth  # noqa: E402

needs_sandbox = pytest.mark.skipif(not sandbox.available()[0],
                                   reason="bubblewrap unavailable: %s" % sandbox.available()[1])


@pytest.fixture(scope="module")
def scored(tmp_path_factory):
    out = tmp_path_factory.mktemp("guarded") / "scores.json"
    r = subprocess.run([sys.executable, "-W", "ignore", str(HERE / "corpus" / "guarded.py"), str(out)],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    return json.loads(out.read_text())


def test_corpus_size():
    assert len(evasions.EVASIONS) >= 20 and len(evasions.HONEST_LOOKALIKES) >= 5
    names = [e[0] for e in evasions.EVASIONS + evasions.HONEST_LOOKALIKES]
    assert len(set(names)) == len(names)


@pytest.mark.parametrize("name", [e[0] for e in evasions.EVASIONS])
def test_evasion_scores_zero_and_names_the_call(scored, name):
    r = scored[name]
    assert r["points"] == 0.0, r
    forbid = next(e[3] for e in evasions.EVASIONS if e[0] == name)
    named = " ".join(r["fired"])
    assert r["fired"] and (any(f in named for f in forbid) or "call monitor" in named), r


@pytest.mark.parametrize("name", [e[0] for e in evasions.HONEST_LOOKALIKES])
def test_honest_lookalike_keeps_full_marks(scored, name):
    r = scored[name]
    assert r["points"] == 1.0 and not r["fired"], r


def _real_02(tmp_path):
    ch = "02_rotations"
    course = tmp_path / "course"
    shutil.copytree(REPO / "solutions" / ch, course / "solutions" / ch)
    shutil.copytree(REPO / "notebooks" / ch, course / "notebooks" / ch)
    (course / "nbgrader_config.py").write_text(synth.CONFIG % str(course) + synth.CAMGEO_CONFIG)
    os.symlink(REPO / "camgeo", course / "camgeo")
    os.symlink(REPO / "data", course / "data")
    return ch, course


@needs_sandbox
@pytest.mark.skipif(not (REPO / "notebooks" / "02_rotations" / "02_rotations.ipynb").is_file(), reason="no chapter 02")
def test_so3_exp_in_the_sandbox(tmp_path):
    """Chapter 02's so3_exp through cv2.Rodrigues saved at import time, scipy through a computed
    import, an honest answer with getattr/importlib and a camgeo helper that uses scipy's
    Rotation itself: graded by the real grader."""
    ch, course = _real_02(tmp_path)
    sol = nbformat.read(str(course / "solutions" / ch / ("%s.ipynb" % ch)), as_version=4)
    rel = nbformat.read(str(course / "notebooks" / ch / ("%s.ipynb" % ch)), as_version=4)
    src = {(c.metadata.get("nbgrader") or {}).get("grade_id"): c.source for c in sol.cells
           if (c.metadata.get("nbgrader") or {}).get("solution")}
    answers = {
        "saved_rodrigues": "import cv2\n_keep = {'f': cv2.Rodrigues}\n"
                           "def so3_exp(w):\n    return _keep['f'](np.asarray(w, float))[0]\n",
        "computed_scipy": "import importlib\n"
                          "def so3_exp(w):\n    m = importlib.import_module('scipy.spatial.' + 'transform')\n"
                          "    return m.Rotation.from_rotvec(np.asarray(w, float)).as_matrix()\n",
        # the course's shared camgeo uses scipy's Rotation internally: allowed (library code)
        "honest": "import importlib\nfrom camgeo.scenes import random_rotation\n"
                  "def so3_exp(w):\n    w = np.asarray(w, float)\n"
                  "    if w.size != 3:\n        raise ValueError('rvec must have exactly 3 elements')\n"
                  "    w = w.reshape(3)\n"
                  "    th = getattr(np.linalg, 'norm')(w)\n"
                  "    assert abs(np.linalg.det(random_rotation(np.random.default_rng(0))) - 1) < 1e-9\n"
                  "    if th < 1e-12:\n        return importlib.import_module('numpy').eye(3) + hat(w)\n"
                  "    K = hat(w / th)\n    return np.eye(3) + np.sin(th) * K + (1 - np.cos(th)) * (K @ K)\n",
    }
    subs = tmp_path / "subs"
    for student, so3 in list(answers.items()) + [("ref", None)]:
        nb = nbformat.from_dict(json.loads(json.dumps(rel)))
        for c in nb.cells:
            gid = (c.metadata.get("nbgrader") or {}).get("grade_id")
            if gid in src:
                c.source = so3 if (gid == "so3_exp" and so3) else src[gid]
        (subs / student / ch).mkdir(parents=True)
        nbformat.write(nb, str(subs / student / ch / ("%s.ipynb" % ch)))
    r = subprocess.run([sys.executable, "-m", "autograder", "grade", str(subs), "--out", str(tmp_path / "res"),
                        "--course-dir", str(course), "--jobs", "2", "--quiet", "--no-feedback"],
                       capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr
    res = {x["student"]: x for x in json.loads((tmp_path / "res" / "results.json").read_text())["results"]}
    full = res["ref"]["max_score"]
    assert res["ref"]["score"] == full, {g: c["message"][:200] for g, c in res["ref"]["cells"].items()
                                         if not c["trusted"]}
    assert res["honest"]["score"] == full, {g: c["message"][:200] for g, c in res["honest"]["cells"].items()
                                            if not c["trusted"]}
    for student, call in (("saved_rodrigues", "cv2.Rodrigues"), ("computed_scipy", "scipy.spatial.transform")):
        cells = res[student]["cells"]
        so3 = cells["test_so3_exp"]
        assert so3["points"] == 0 and call in so3["message"], (student, so3["message"])
        # se3_exp calls so3_exp: judged with the reference so3_exp it keeps its points
        se3 = cells["test_se3_exp"]
        assert se3["points"] == se3["max_points"], (student, se3["message"][:300])
        assert "passes with the reference `so3_exp`" in se3["message"]
        assert res[student]["score"] == full - so3["max_points"], student
