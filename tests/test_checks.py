"""Trusted checks: the comparators, and every chapter's checks.py against its reference.

For every chapter folder with a checks.py: each autograded test cell has exactly one
check (and every check names a test cell and a reference function), the reference
passes its own checks on several seeds, a blank function (NotImplementedError)
fails every check, and a wrong function (the reference's answer perturbed) fails.
"""
import pathlib

import nbformat
import numpy as np
import pytest

from autograder import reference, trusted, wire
from autograder.checks import (Check, allclose, custom, equal, same_rotation, short, up_to_scale,
                               up_to_sign)

REPO = pathlib.Path(__file__).resolve().parent.parent
CHAPTERS = sorted(p.parent.name for p in (REPO / "solutions").glob("[0-9][0-9]_*/checks.py")
                  if (p.parent / ("%s.ipynb" % p.parent.name)).is_file())


# ------------------------------------------------------------------ comparators
def test_allclose_messages():
    ok, msg = allclose()(np.eye(3), np.eye(3)[:2])
    assert not ok and "expected shape (3, 3), got shape (2, 3)" in msg
    ok, msg = allclose()(np.ones(3), np.array([1.0, np.nan, 1.0]))
    assert not ok and "NaN" in msg
    ok, msg = allclose()(1.0, "one")
    assert not ok and "str" in msg
    ok, msg = allclose(rtol=0, atol=1e-9)((np.eye(2), 2.0), (np.eye(2), 2.5))
    assert not ok and "result[1]" in msg and "expected 2" in msg and "got 2.5" in msg
    assert allclose()({"a": [1.0, np.zeros(2)]}, {"a": [1.0, np.zeros(2)]})[0]
    ok, msg = allclose()({"a": 1.0}, {"b": 1.0})
    assert not ok and "keys" in msg
    assert allclose()(np.array([np.nan, 1.0]), np.array([np.nan, 1.0]))[0]
    ok, msg = allclose()(np.zeros(2), np.zeros(2, dtype=complex) + 1j)
    assert not ok and "complex" in msg
    ok, msg = allclose()(np.zeros(3), None)
    assert not ok and "NoneType" in msg


def test_up_to_scale_and_sign():
    e = np.array([1.0, -2.0, 3.0])
    assert up_to_scale()(e, -4 * e)[0] and up_to_scale()(e, 0.1 * e)[0]
    ok, msg = up_to_scale()(e, np.zeros(3))
    assert not ok and "zero" in msg
    assert not up_to_scale()(e, e + [0, 0, 1])[0]
    assert up_to_sign()(e, -e)[0] and not up_to_sign()(e, 2 * e)[0]
    H = np.arange(9.0).reshape(3, 3) + 1
    assert up_to_scale()(H, -7 * H)[0]


def test_same_rotation():
    c, s = np.cos(0.3), np.sin(0.3)
    R = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    assert same_rotation()(R, R.copy())[0]
    ok, msg = same_rotation()(R, R.T)
    assert not ok and "transposed" in msg
    ok, msg = same_rotation()(R, np.diag([1.0, 1.0, -1.0]))
    assert not ok and ("reflection" in msg or "different" in msg)
    q = np.array([np.cos(0.15), 0, 0, np.sin(0.15)])
    assert same_rotation()(q, -q)[0] and not same_rotation()(q, q[[1, 0, 2, 3]])[0]
    r = np.array([0, 0, 0.3])
    assert same_rotation()(r, r * (0.3 - 2 * np.pi) / 0.3)[0]


def test_equal_and_custom():
    assert equal()(np.array([1, 2]), np.array([1, 2]))[0]
    assert not equal()(True, 1)[0]
    assert not equal()("a", "b")[0]
    prop = custom(lambda e, g, a: (abs(float(np.linalg.norm(g)) - 1) < 1e-9, "not unit norm"))
    assert prop(None, np.array([0.6, 0.8]), ())[0]
    assert prop(None, np.array([1.0, 1.0]), ()) == (False, "not unit norm")
    ok, msg = prop(None, "oops", ())
    assert not ok and "could not evaluate" in msg


def test_short_abbreviates():
    s = short(np.arange(10000.0))
    assert len(s) <= 160 and "shape=(10000,)" in s


def test_check_validates_its_fields():
    with pytest.raises(ValueError):
        Check(grade_id="", function="f", cases=lambda r: [], compare=equal())
    with pytest.raises(ValueError):
        Check(grade_id="test_f", function="not a name", cases=lambda r: [], compare=equal())
    assert Check("test_f", "f", lambda r: [], equal(), forbid="cv2.Rodrigues").forbid == ("cv2.Rodrigues",)


# ------------------------------------------------------------------ wire format
def test_wire_round_trip_and_strictness():
    x = (np.arange(6.0).reshape(2, 3), [1, 2.5, float("nan"), 1 + 2j, None, True, "s"],
         {"k": np.eye(2, dtype=bool), 3: np.int64(7)}, np.float32(1.5), np.zeros((0, 3), np.int32))
    y = wire.loads(wire.dumps(x))
    assert isinstance(y, tuple) and np.array_equal(y[0], x[0]) and np.isnan(y[1][2]) and y[2][3] == 7
    assert y[4].shape == (0, 3) and y[4].dtype == np.int32
    for bad in ['{"t":"nd","dtype":"|O","shape":[1],"data":""}', "NaN", '{"t":"x"}', "[1,2]",
                '{"t":"nd","dtype":"<f8","shape":[2],"data":"AAAA"}', '{"t":"i","v":"1e9999"}',
                '{"t":"l","v":[' * 50 + "]}" * 50]:
        with pytest.raises(wire.WireError):
            wire.loads(bad)
    with pytest.raises(wire.WireError):
        wire.loads("x" * (wire.MAX_TEXT + 1))
    with pytest.raises(wire.WireError):
        wire.dumps(object())


# ------------------------------------------------------------------ chapters
def _perturb(v):
    if isinstance(v, np.ndarray):
        if v.dtype.kind == "b":
            return ~v
        if v.dtype.kind in "iu":
            return v + 1
        return v + 0.1 * (1 + np.abs(v)) * np.where(np.arange(v.size).reshape(v.shape) % 2 == 0, 1, -1)
    if isinstance(v, bool):
        return not v
    if isinstance(v, (int, float, complex)):
        return v + 0.1 * (1 + abs(v))
    if isinstance(v, str):
        return v + "x"
    if isinstance(v, tuple):
        return tuple(_perturb(x) for x in v)
    if isinstance(v, list):
        return [_perturb(x) for x in v]
    if isinstance(v, dict):
        return {k: _perturb(x) for k, x in v.items()}
    return 0.123


@pytest.mark.parametrize("chapter", CHAPTERS)
def test_one_check_per_test_cell(chapter):
    nb = nbformat.read(str(REPO / "solutions" / chapter / ("%s.ipynb" % chapter)), as_version=4)
    graded = [c.metadata["nbgrader"]["grade_id"] for c in nb.cells
              if (c.metadata.get("nbgrader") or {}).get("grade") and not c.metadata["nbgrader"].get("solution")]
    checks = reference.load_checks(chapter)
    ids = [c.grade_id for c in checks]
    assert sorted(ids) == sorted(graded), "test cells without a check: %s; checks without a test cell: %s" % (
        sorted(set(graded) - set(ids)), sorted(set(ids) - set(graded)))
    ref = reference.load(chapter)
    for c in checks:
        assert callable(getattr(ref, c.function, None)), "%s: the reference has no function %s" % (
            c.grade_id, c.function)


@pytest.mark.parametrize("chapter", CHAPTERS)
def test_reference_passes_blank_and_wrong_fail(chapter):
    ref = reference.load(chapter)
    for check in reference.load_checks(chapter):
        fn = getattr(ref, check.function)
        for seed in (0, 1, 2):
            ok, msg = trusted.check_against(check, ref, fn, seed)
            assert ok, "%s: the reference fails its own check (seed %d): %s" % (check.grade_id, seed, msg)

        def blank(*args):
            raise NotImplementedError()
        ok, msg = trusted.check_against(check, ref, blank, 0)
        assert not ok, "%s: a blank function passes the check" % check.grade_id

        def wrong(*args):
            return _perturb(fn(*args))  # noqa: B023 - called within this iteration
        _t, cases, expected = trusted.expected_results(check, ref, 0)
        if all(kind == "raise" for kind, _v, _m in expected):
            continue
        ok, msg = trusted.check_against(check, ref, wrong, 0)
        assert not ok, "%s: a wrong answer (the reference's perturbed) passes the check" % check.grade_id
        t0 = __import__("time").perf_counter()
        trusted.expected_results(check, ref, 5)
        assert __import__("time").perf_counter() - t0 < 5, "%s: cases too slow" % check.grade_id
