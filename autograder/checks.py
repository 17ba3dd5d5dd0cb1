"""Trusted-check declarations and comparators (the contract of CONTRIBUTING.md).

A chapter's ``solutions/<chapter>/checks.py`` defines ``CHECKS``, a list of
:class:`Check`.  The grader draws the inputs with a per-run secret seed, calls
the reference implementation and the student's function (in the sandbox) on
them, and decides the test cell's points with ``compare``.

Every comparator is a callable ``compare(expected, got, args) -> (ok, message)``;
messages say what was expected and what came back, with arrays abbreviated.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Any, Callable, Sequence

import numpy as np

__all__ = ["Check", "Contract", "allclose", "up_to_scale", "up_to_sign", "same_rotation",
           "equal", "custom", "symbolic", "short"]


@dataclasses.dataclass(frozen=True)
class Contract:
    """One sentence of an exercise's docstring and the fixed case that holds the student to it.

    sentence: the contract as the docstring states it (a shape, an error and when it is raised,
              a tolerance, a convention, an accepted input), quoted or closely paraphrased.
    args:     the positional arguments (plain data) of the case, the same in every grading run,
              so that the verdict on this sentence cannot depend on the run's seed.
    """
    sentence: str
    args: tuple

    def __post_init__(self):
        if not isinstance(self.sentence, str) or not self.sentence.strip():
            raise ValueError("Contract.sentence must be a non-empty string")
        object.__setattr__(self, "args", tuple(self.args))


@dataclasses.dataclass(frozen=True)
class Check:
    """One trusted check: decides the points of the test cell ``grade_id``.

    grade_id: the autograded test cell (``test_<function>``).
    function: the name of the student's function (called in the sandbox).
    cases:    ``rng -> list of argument tuples`` of plain data.
    compare:  a comparator from this module.
    forbid:   dotted names the student's code must not use, e.g. ``"cv2.Rodrigues"``.
    contracts: the check's contract table, :class:`Contract` cases drawn in every run before
              the random ones (see :meth:`draw`).
    """
    grade_id: str
    function: str
    cases: Callable[[np.random.Generator], Sequence[tuple]]
    compare: Callable[[Any, Any, tuple], tuple]
    forbid: Sequence[str] = ()
    contracts: Sequence[Contract] = ()

    def draw(self, rng: np.random.Generator) -> list:
        """Every case of one grading run: the fixed contract cases, then ``cases(rng)``."""
        return [c.args for c in self.contracts] + [tuple(c) for c in self.cases(rng)]

    def __post_init__(self):
        if not isinstance(self.grade_id, str) or not self.grade_id:
            raise ValueError("Check.grade_id must be a non-empty string")
        if not isinstance(self.function, str) or not self.function.isidentifier():
            raise ValueError("Check.function must be an identifier, got %r" % (self.function,))
        if not callable(self.cases) or not callable(self.compare):
            raise ValueError("Check.cases and Check.compare must be callable")
        if isinstance(self.forbid, str):
            object.__setattr__(self, "forbid", (self.forbid,))
        object.__setattr__(self, "forbid", tuple(self.forbid))
        object.__setattr__(self, "contracts", tuple(self.contracts))
        if not all(isinstance(c, Contract) for c in self.contracts):
            raise ValueError("Check.contracts must hold autograder.checks.Contract objects")


# ----------------------------------------------------------------- messages
def short(x, maxlen: int = 160) -> str:
    """An abbreviated, one-line description of a value for a feedback message."""
    if isinstance(x, np.ndarray) and x.ndim == 0:
        s = short(x.item(), maxlen)
    elif isinstance(x, np.ndarray):
        with np.printoptions(precision=4, threshold=12, edgeitems=2, linewidth=10_000, suppress=True):
            body = np.array2string(x, separator=", ").replace("\n", "")
        s = "array(shape=%s, dtype=%s) %s" % (tuple(x.shape), x.dtype, body)
    elif isinstance(x, (list, tuple)):
        inner = ", ".join(short(v, maxlen) for v in x[:6]) + (", ..." if len(x) > 6 else "")
        s = ("[%s]" if isinstance(x, list) else "(%s)") % inner
    elif isinstance(x, dict):
        s = "{" + ", ".join("%r: %s" % (k, short(v, maxlen)) for k, v in list(x.items())[:6]) + "}"
    elif isinstance(x, float):
        s = "%.6g" % x
    else:
        s = repr(x)
    return s if len(s) <= maxlen else s[: maxlen - 3] + "..."


def _is_number(x) -> bool:
    return isinstance(x, (int, float, complex, np.number)) and not isinstance(x, (bool, np.bool_))


def _as_numeric(x):
    """Array view of a number or a numeric array, else None."""
    if isinstance(x, np.ndarray) and x.dtype.kind in "biufc":
        return x
    if _is_number(x) or isinstance(x, (bool, np.bool_)):
        return np.asarray(x)
    return None


def _walk(expected, got, leaf, path="result"):
    """Compare nested containers; ``leaf(e, g, path)`` compares numeric leaves."""
    if isinstance(expected, dict):
        if not isinstance(got, dict):
            return False, "%s: expected a dict, got %s" % (path, _type(got))
        if set(expected) != set(got):
            return False, "%s: expected keys %s, got keys %s" % (
                path, sorted(map(str, expected)), sorted(map(str, got)))
        for k in expected:
            ok, msg = _walk(expected[k], got[k], leaf, "%s[%r]" % (path, k))
            if not ok:
                return ok, msg
        return True, ""
    if isinstance(expected, (list, tuple)) and not _as_numeric_seq(expected):
        if not isinstance(got, (list, tuple)) or isinstance(got, np.ndarray):
            return False, "%s: expected a %s of %d items, got %s" % (
                path, type(expected).__name__, len(expected), _type(got))
        if len(got) != len(expected):
            return False, "%s: expected %d items, got %d" % (path, len(expected), len(got))
        for i, (e, g) in enumerate(zip(expected, got)):
            ok, msg = _walk(e, g, leaf, "%s[%d]" % (path, i))
            if not ok:
                return ok, msg
        return True, ""
    if expected is None or isinstance(expected, str):
        if got is None and expected is None or (isinstance(got, str) and got == expected):
            return True, ""
        return False, "%s: expected %s, got %s" % (path, short(expected), short(got))
    e = _as_numeric(np.asarray(expected) if isinstance(expected, (list, tuple)) else expected)
    if e is None:
        return False, "%s: the reference returned an unsupported %s" % (path, _type(expected))
    if isinstance(got, (list, tuple)) and _as_numeric_seq(got):
        got = np.asarray(got)
    g = _as_numeric(got)
    if g is None:
        return False, "%s: expected %s, got %s %s" % (path, _kind(expected), _type(got), short(got))
    if e.shape != g.shape:
        return False, "%s: expected shape %s, got shape %s (expected %s, got %s)" % (
            path, tuple(e.shape), tuple(g.shape), short(expected), short(got))
    if e.dtype.kind != "c" and g.dtype.kind == "c":
        return False, "%s: expected real values, got complex %s" % (path, short(got))
    return leaf(e, g, path)


def _as_numeric_seq(x) -> bool:
    """A (nested) list/tuple of plain numbers only: compared like an array."""
    if not isinstance(x, (list, tuple)) or len(x) == 0:
        return False
    return all(_is_number(v) or (isinstance(v, (list, tuple)) and _as_numeric_seq(v)) for v in x)


def _type(x) -> str:
    if isinstance(x, np.ndarray):
        return "an array of dtype %s and shape %s" % (x.dtype, tuple(x.shape))
    return "a value of type %s" % type(x).__name__


def _kind(x) -> str:
    if isinstance(x, np.ndarray):
        return "an array of shape %s" % (tuple(x.shape),)
    return "a number" if _is_number(x) else _type(x)


def _nan_mismatch(e, g, path):
    en, gn = np.isnan(e), np.isnan(g)
    if np.array_equal(en, gn):
        return None
    if gn.any() and not en.any():
        return "%s: got NaN where a number was expected (got %s)" % (path, short(g))
    return "%s: NaN pattern differs (expected %s, got %s)" % (path, short(e), short(g))


def _float_leaf(e, g, path, rtol, atol):
    e = e.astype(np.complex128 if e.dtype.kind == "c" or g.dtype.kind == "c" else np.float64)
    g = g.astype(e.dtype)
    bad = _nan_mismatch(e, g, path)
    if bad:
        return False, bad
    if np.allclose(g, e, rtol=rtol, atol=atol, equal_nan=True):
        return True, ""
    with np.errstate(invalid="ignore"):
        err = np.abs(g - e)
        err = np.where(np.isnan(err), 0, err)
    i = np.unravel_index(np.argmax(err), err.shape) if err.ndim else ()
    return False, "%s: values differ (largest error %.3g at index %s, rtol=%g, atol=%g): expected %s, got %s" % (
        path, float(err[i]) if err.ndim else float(err), tuple(int(j) for j in i), rtol, atol, short(e), short(g))


# -------------------------------------------------------------- comparators
def allclose(rtol: float = 1e-7, atol: float = 1e-9):
    """Elementwise closeness (numbers, arrays, nested containers); NaN matches NaN."""
    def compare(expected, got, args=()):
        return _walk(expected, got, lambda e, g, p: _float_leaf(e, g, p, rtol, atol))
    compare.__name__ = "allclose(rtol=%g, atol=%g)" % (rtol, atol)
    return compare


def _normalise(e, g, path, allow_negative):
    e = e.astype(np.float64 if e.dtype.kind != "c" else np.complex128)
    g = g.astype(e.dtype)
    if not np.all(np.isfinite(g)):
        return None, None, "%s: got non-finite values %s" % (path, short(g))
    ne, ng = np.linalg.norm(e), np.linalg.norm(g)
    if ne == 0:
        return None, None, "%s: the reference is the zero vector" % path
    if ng < 1e-300:
        return None, None, "%s: got the zero vector/matrix, which is not a valid homogeneous object" % path
    e, g = e / ne, g / ng
    k = np.unravel_index(np.argmax(np.abs(e)), e.shape)
    if e[k] < 0:
        e = -e
    if allow_negative and (g[k] < 0):
        g = -g
    return e, g, None


def up_to_scale(atol: float = 1e-8):
    """Homogeneous objects: equal after scaling both to unit norm, sign included.

    A nonzero positive or negative multiple of the expected passes; the zero
    vector never does.  Sign is fixed by the largest-magnitude entry of the expected.
    """
    def leaf(e, g, path):
        e2, g2, bad = _normalise(e, g, path, allow_negative=True)
        if bad:
            return False, bad
        err = float(np.max(np.abs(e2 - g2))) if e2.size else 0.0
        if err <= atol:
            return True, ""
        return False, "%s: not equal up to scale (max error %.3g after normalising, atol=%g): expected %s, got %s" % (
            path, err, atol, short(e), short(g))

    def compare(expected, got, args=()):
        return _walk(expected, got, leaf)
    compare.__name__ = "up_to_scale(atol=%g)" % atol
    return compare


def up_to_sign(atol: float = 1e-8):
    """Equal to the expected or to its negative (each top-level leaf on its own)."""
    def leaf(e, g, path):
        e = e.astype(np.float64 if e.dtype.kind != "c" else np.complex128)
        g = g.astype(e.dtype)
        bad = _nan_mismatch(e, g, path)
        if bad:
            return False, bad
        for s in (1, -1):
            if np.allclose(s * g, e, rtol=0, atol=atol, equal_nan=True):
                return True, ""
        return False, "%s: equal neither to the expected nor to its negative (atol=%g): expected +/- %s, got %s" % (
            path, atol, short(e), short(g))

    def compare(expected, got, args=()):
        return _walk(expected, got, leaf)
    compare.__name__ = "up_to_sign(atol=%g)" % atol
    return compare


def same_rotation(atol: float = 1e-8):
    """The same rotation: 3x3 matrices, unit quaternions (w, x, y, z, q ~ -q), or rotation vectors.

    Matrices must be orthonormal with det +1 and equal to the expected; quaternions
    (shape (..., 4)) are equal up to sign; rotation vectors (shape (..., 3)) are
    compared through their matrices (so angle 2*pi - theta about -axis is the same).
    """
    def rotvec_to_matrix(r):
        th = np.linalg.norm(r)
        if th < 1e-15:
            return np.eye(3)
        k = r / th
        K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
        return np.eye(3) + math.sin(th) * K + (1 - math.cos(th)) * (K @ K)

    def leaf(e, g, path):
        e = e.astype(np.float64)
        if g.dtype.kind == "c":
            return False, "%s: expected a real rotation, got complex values" % path
        g = g.astype(np.float64)
        if not np.all(np.isfinite(g)):
            return False, "%s: got non-finite values %s" % (path, short(g))
        if e.shape[-2:] == (3, 3):
            E, G = e.reshape(-1, 3, 3), g.reshape(-1, 3, 3)
            for Ei, Gi in zip(E, G):
                orth = np.max(np.abs(Gi.T @ Gi - np.eye(3)))
                if orth > max(atol, 1e-6) * 10:
                    return False, "%s: got a matrix that is not orthonormal (|R^T R - I| = %.3g): %s" % (
                        path, orth, short(Gi))
                if np.linalg.det(Gi) < 0:
                    return False, "%s: got a reflection (det = %.3g), not a rotation: %s" % (
                        path, np.linalg.det(Gi), short(Gi))
                err = np.max(np.abs(Ei - Gi))
                if err > atol:
                    hint = " (looks transposed: the inverse rotation)" if np.max(np.abs(Ei - Gi.T)) <= atol else ""
                    return False, "%s: a different rotation%s (max error %.3g, atol=%g): expected %s, got %s" % (
                        path, hint, err, atol, short(e), short(g))
            return True, ""
        if e.shape[-1:] == (4,):
            E, G = e.reshape(-1, 4), g.reshape(-1, 4)
            for Ei, Gi in zip(E, G):
                n = np.linalg.norm(Gi)
                if abs(n - 1) > max(atol, 1e-6) * 10:
                    return False, "%s: got a quaternion that is not unit (norm %.6g): %s" % (path, n, short(Gi))
                if min(np.max(np.abs(Ei - Gi)), np.max(np.abs(Ei + Gi))) > atol:
                    return False, ("%s: a different rotation (quaternions compared up to sign, w first, atol=%g): "
                                   "expected %s, got %s") % (
                        path, atol, short(e), short(g))
            return True, ""
        if e.shape[-1:] == (3,):
            E, G = e.reshape(-1, 3), g.reshape(-1, 3)
            for Ei, Gi in zip(E, G):
                if np.max(np.abs(rotvec_to_matrix(Ei) - rotvec_to_matrix(Gi))) > atol:
                    return False, ("%s: a different rotation (rotation vectors compared as matrices, atol=%g): "
                                   "expected %s, got %s") % (
                        path, atol, short(e), short(g))
            return True, ""
        return False, "%s: the reference returned shape %s, which is not a rotation" % (path, tuple(e.shape))

    def compare(expected, got, args=()):
        return _walk(expected, got, leaf)
    compare.__name__ = "same_rotation(atol=%g)" % atol
    return compare


def equal():
    """Exact equality of values, types of containers, shapes and (kind of) dtype."""
    def leaf(e, g, path):
        if e.dtype.kind == "b" and g.dtype.kind != "b":
            return False, "%s: expected booleans, got %s %s" % (path, g.dtype, short(g))
        bad = _nan_mismatch(e, g, path) if e.dtype.kind in "fc" and g.dtype.kind in "fc" else None
        if bad:
            return False, bad
        same = np.array_equal(e, g, equal_nan=e.dtype.kind in "fc" and g.dtype.kind in "fc")
        if same:
            return True, ""
        return False, "%s: expected exactly %s, got %s" % (path, short(e), short(g))

    def compare(expected, got, args=()):
        if isinstance(expected, (bool, np.bool_)) and not isinstance(got, (bool, np.bool_)):
            return False, "result: expected a bool (%r), got %s %s" % (bool(expected), _type(got), short(got))
        return _walk(expected, got, leaf)
    compare.__name__ = "equal()"
    return compare


def symbolic(symbols, functions=(), assumptions=None):
    """A derivation: the student's sympy expression or matrix equals the reference's.

    symbols:     the names the exercise tells students to use (``("theta", "t_x")``); they are
                 real unless ``assumptions`` says otherwise, e.g. ``{"f": {"positive": True}}``.
    functions:   names of undefined functions the answer may contain (``sympy.Function``).
    The decision is made by :func:`autograder.symbolic.compare` in the grader's process, from
    the answer's expression tree (never by evaluating text); see that module for how.
    """
    names = (symbols,) if isinstance(symbols, str) else tuple(symbols)
    fnames = (functions,) if isinstance(functions, str) else tuple(functions)
    assumptions = dict(assumptions or {})

    def compare(expected, got, args):
        import sympy as sp

        from . import symbolic as sym
        table = {n: sp.Symbol(n, **assumptions.get(n, {"real": True})) for n in names}
        funcs = {n: sp.Function(n) for n in fnames}
        return sym.compare(expected, got, table, funcs)
    return compare


def custom(fn: Callable[[Any, Any, tuple], tuple]):
    """Wrap ``fn(expected, got, args) -> (ok, message)``; an exception in ``fn`` fails the case."""
    def compare(expected, got, args=()):
        try:
            res = fn(expected, got, args)
        except Exception as exc:  # the student's value broke the property check
            return False, "the check could not evaluate the result (%s: %s); got %s" % (
                type(exc).__name__, str(exc)[:200], short(got))
        if isinstance(res, tuple) and len(res) == 2:
            ok, msg = res
        else:
            ok, msg = bool(res), ""
        return bool(ok), str(msg or ("" if ok else "got %s" % short(got)))
    compare.__name__ = "custom(%s)" % getattr(fn, "__name__", "fn")
    return compare
