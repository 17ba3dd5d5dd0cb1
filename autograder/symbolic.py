"""Derivations graded symbolically, in the grader's process, without running student text.

A derivation exercise returns a sympy expression or matrix. It crosses the wire as its
expression tree of plain data (``autograder.wire.Symbolic``); :func:`build` turns that tree
back into sympy objects through an explicit table of constructors, so nothing the student
wrote is ever evaluated here: no ``eval``, ``sympify`` or ``parse_expr``, and a symbol name
is only a name.

:func:`compare` decides whether two expressions are equal as functions of the exercise's
symbols:

1. *Exactly where sympy can*: a difference that is a rational function of the symbols is
   brought to one fraction (``cancel``); it is zero or it is not.  For other expressions
   ``simplify`` of the difference is tried, under a time limit.
2. *Otherwise by substitution*: the difference is evaluated at random points with 40-digit
   arithmetic.  A difference of analytic functions that is not identically zero vanishes only
   on a set of measure zero, so a point drawn from a continuous distribution exposes it with
   probability one; what is left is the numerical tolerance (a relative 1e-25), which a
   genuinely different answer would have to meet at every one of the points.
   A verdict reached this way says so in its message.

When they differ, the message gives a point where they do, expected against got, and says if
the answer is right up to sign or up to a constant factor.
"""
from __future__ import annotations

import contextlib
import random
import signal
import threading

import sympy as sp

from .wire import Symbolic

__all__ = ["SymbolicError", "build", "compare", "describe"]

MAX_NODES = 20_000
MAX_INT_DIGITS = 60
MAX_EXPONENT = 64
SIMPLIFY_SECONDS = 5.0
POINTS = 8
DIGITS = 40
RTOL = 1e-25

# The only constructors a tree may name.  Each is a sympy class or function taking
# expressions; none evaluates text.
HEADS = {
    "Add": sp.Add, "Mul": sp.Mul, "Pow": sp.Pow,
    "sin": sp.sin, "cos": sp.cos, "tan": sp.tan, "cot": sp.cot, "sec": sp.sec, "csc": sp.csc,
    "asin": sp.asin, "acos": sp.acos, "atan": sp.atan, "acot": sp.acot, "atan2": sp.atan2,
    "sinh": sp.sinh, "cosh": sp.cosh, "tanh": sp.tanh,
    "exp": sp.exp, "log": sp.log, "Abs": sp.Abs, "sign": sp.sign,
    "re": sp.re, "im": sp.im, "conjugate": sp.conjugate, "Min": sp.Min, "Max": sp.Max,
}
CONSTANTS = {
    "Pi": sp.pi, "Exp1": sp.E, "ImaginaryUnit": sp.I, "EulerGamma": sp.EulerGamma,
    "Infinity": sp.oo, "NegativeInfinity": -sp.oo, "ComplexInfinity": sp.zoo, "NaN": sp.nan,
}


class SymbolicError(ValueError):
    """The tree is not an expression the exercise accepts (the message says why)."""


def build(value, symbols: dict, functions: dict | None = None):
    """The sympy object of a decoded tree, with the exercise's own symbols.

    symbols:   ``{name: sympy.Symbol}``; a name outside it is refused, so an answer written
               in other letters is told which ones the exercise names.
    functions: ``{name: sympy.Function}`` for undefined functions an exercise allows.
    """
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return sp.nsimplify(value) if isinstance(value, float) else sp.Integer(value)
    if not isinstance(value, Symbolic):
        raise SymbolicError("expected a sympy expression, got %s" % type(value).__name__)
    count = [0]
    return _build(value.tree, symbols, functions or {}, count)


def _build(node, symbols, functions, count):
    count[0] += 1
    if count[0] > MAX_NODES:
        raise SymbolicError("the expression has more than %d nodes" % MAX_NODES)
    kind = node[0]
    if kind == "Symbol":
        if node[1] not in symbols:
            raise SymbolicError("uses the symbol %r, which the exercise does not name (it names %s)"
                                % (node[1], ", ".join(sorted(symbols)) or "none"))
        return symbols[node[1]]
    if kind == "Integer":
        if len(str(abs(node[1]))) > MAX_INT_DIGITS:
            raise SymbolicError("an integer with more than %d digits" % MAX_INT_DIGITS)
        return sp.Integer(node[1])
    if kind == "Rational":
        if max(len(str(abs(node[1]))), len(str(node[2]))) > MAX_INT_DIGITS:
            raise SymbolicError("a rational with more than %d digits" % MAX_INT_DIGITS)
        return sp.Rational(node[1], node[2])
    if kind == "Float":
        return sp.Float(node[1])
    if kind == "Const":
        return CONSTANTS[node[1]]
    if kind == "Matrix":
        _, rows, cols, entries = node
        return sp.Matrix(rows, cols, [_build(e, symbols, functions, count) for e in entries])
    if kind == "Undef":
        if node[1] not in functions:
            raise SymbolicError("uses the function %r, which the exercise does not name" % node[1])
        return functions[node[1]](*[_build(a, symbols, functions, count) for a in node[2]])
    if kind == "Apply":
        head = HEADS.get(node[1])
        if head is None:
            raise SymbolicError("uses %r, which is not an elementary operation or function" % node[1])
        args = [_build(a, symbols, functions, count) for a in node[2]]
        if head is sp.Pow and args[1].is_Integer and abs(int(args[1])) > MAX_EXPONENT:
            raise SymbolicError("an integer power above %d" % MAX_EXPONENT)
        return head(*args)
    raise SymbolicError("malformed expression")


@contextlib.contextmanager
def _time_limit(seconds):
    """Raise TimeoutError after ``seconds`` (main thread only; elsewhere no limit)."""
    if threading.current_thread() is not threading.main_thread() or not hasattr(signal, "setitimer"):
        yield
        return

    def _alarm(_sig, _frame):
        raise TimeoutError

    old = signal.signal(signal.SIGALRM, _alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def _entries(x):
    return list(x) if getattr(x, "is_Matrix", False) else [x]


def _shape(x):
    return tuple(x.shape) if getattr(x, "is_Matrix", False) else ()


def _sample(symbols, rng):
    """A random point: positive symbols in (0.2, 2), others in (-2, 2) away from 0."""
    point = {}
    for s in symbols:
        v = rng.uniform(0.2, 2.0)
        if not (s.is_positive or s.is_nonnegative) and rng.random() < 0.5:
            v = -v
        point[s] = sp.Float(v, DIGITS)
    return point


def _value(expr, point):
    v = sp.N(expr.subs(point), DIGITS)
    return complex(v) if v.is_number and v.is_finite else None


def _exactly_zero(diff, syms):
    """True/False when sympy can decide that ``diff`` is identically zero, else None."""
    try:
        with _time_limit(SIMPLIFY_SECONDS):
            if diff.is_rational_function(*syms):
                return sp.cancel(sp.together(diff)) == 0
            simplified = sp.simplify(diff)
            if simplified == 0:
                return True
            if simplified.is_rational_function(*syms):
                return False
    except TimeoutError:
        return None
    return None


def _fmt(z):
    return ("%.6g" % z.real) if abs(z.imag) <= 1e-12 * max(1.0, abs(z.real)) else "%.6g%+.6gj" % (z.real, z.imag)


def _point_text(point):
    return ", ".join("%s=%.4g" % (s, float(v)) for s, v in sorted(point.items(), key=lambda kv: str(kv[0])))


def compare(expected, got, symbols: dict, functions: dict | None = None, seed: int = 0):
    """(ok, message): is the student's tree ``got`` the same function as ``expected``?

    ``expected`` and ``got`` are decoded trees (or sympy objects for ``expected``).
    """
    try:
        e = expected if isinstance(expected, sp.Basic) else build(expected, symbols, functions)
        g = build(got, symbols, functions)
    except SymbolicError as exc:
        return False, str(exc)
    if _shape(e) != _shape(g):
        return False, "expected %s, got %s" % (describe(e), describe(g))
    syms = sorted(set(symbols.values()), key=str)
    rng = random.Random(seed)
    points = [_sample(syms, rng) for _ in range(POINTS)]
    how = []
    for idx, (ee, gg) in enumerate(zip(_entries(e), _entries(g))):
        where = "" if not _shape(e) else "entry %s: " % (divmod(idx, _shape(e)[1]),)
        diff = ee - gg
        exact = _exactly_zero(diff, syms)
        if exact is True:
            how.append("exact")
            continue
        bad = _first_difference(ee, gg, points)
        if bad is None and exact is None:
            how.append("points")
            continue
        if bad is None:  # sympy says nonzero but every point agrees: find a point that shows it
            bad = _first_difference(ee, gg, [_sample(syms, rng) for _ in range(4 * POINTS)])
            if bad is None:
                how.append("points")
                continue
        point, ve, vg = bad
        return False, "%s%s at %s: expected %s, got %s%s" % (
            where, "differs", _point_text(point) or "(no symbols)", _fmt(ve) if ve is not None else "undefined",
            _fmt(vg) if vg is not None else "undefined", _relation(e, g, points))
    if "points" in how:
        return True, ("equal at %d random points to a relative 1e-25 (sympy could not simplify the "
                      "difference to zero; a false pass needs a different function that agrees at "
                      "every point)" % POINTS)
    return True, "equal (the difference simplifies to zero)"


def _first_difference(e, g, points):
    for point in points:
        ve, vg = _value(e, point), _value(g, point)
        if ve is None and vg is None:
            continue
        if ve is None or vg is None or abs(ve - vg) > RTOL * max(1.0, abs(ve)):
            return point, ve, vg
    return None


def _relation(e, g, points):
    """', but right up to sign' / ', but right up to a factor c' when that holds."""
    ratios = []
    for point in points:
        for ee, gg in zip(_entries(e), _entries(g)):
            ve, vg = _value(ee, point), _value(gg, point)
            if ve is None or vg is None:
                return ""
            if abs(ve) < 1e-20:
                if abs(vg) > 1e-20:
                    return ""
                continue
            ratios.append(vg / ve)
    if not ratios or any(abs(r - ratios[0]) > 1e-15 * max(1.0, abs(ratios[0])) for r in ratios):
        return ""
    c = ratios[0]
    if abs(c + 1) < 1e-15:
        return " (right up to sign)"
    if abs(c) > 1e-15:
        return " (right up to a constant factor %s)" % _fmt(c)
    return ""


def describe(x) -> str:
    if getattr(x, "is_Matrix", False):
        return "a %dx%d matrix" % x.shape
    return "a scalar expression"
