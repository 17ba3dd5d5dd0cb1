"""Derivations cross the wire as expression trees and are judged in the grader's process.

What this protects: equivalent answers written differently pass (exactly where sympy can decide,
by substitution otherwise); wrong answers fail with the point where they differ and a word on
sign or scale; and no text of the student's is ever evaluated (names that look like code stay
names, heads outside the whitelist are refused).
"""
import sympy as sp

from autograder import symbolic, wire
from autograder.checks import symbolic as symbolic_check


def roundtrip(x):
    return wire.loads(wire.dumps(x))


def judge(expected, got, names, **kw):
    return symbolic_check(names, **kw)(roundtrip(expected), roundtrip(got), ())


th, tx, ty = sp.symbols("theta t_x t_y", real=True)


def test_equivalent_forms_pass_exactly():
    R = sp.Matrix([[sp.cos(th), -sp.sin(th)], [sp.sin(th), sp.cos(th)]])
    dR = R.diff(th)
    other = sp.Matrix([[-sp.sin(th), -sp.cos(th)], [sp.cos(th), -sp.sin(th)]])
    ok, msg = judge(dR, other, ("theta",))
    assert ok and "simplifies to zero" in msg
    ok, msg = judge((tx + ty) ** 2, tx ** 2 + 2 * tx * ty + ty ** 2, ("t_x", "t_y"))
    assert ok and "simplifies" in msg


def test_symbols_are_matched_by_name_whatever_their_assumptions():
    plain = sp.Symbol("theta")
    assert judge(sp.sin(th) ** 2, 1 - sp.cos(plain) ** 2, ("theta",))[0]


def test_wrong_answers_say_where_and_how():
    ok, msg = judge(sp.sin(th), -sp.sin(th), ("theta",))
    assert not ok and "right up to sign" in msg and "theta=" in msg and "expected" in msg
    ok, msg = judge(tx / 2, tx, ("t_x",))
    assert not ok and "constant factor 2" in msg
    ok, msg = judge(sp.Matrix([[tx, 0], [0, 1]]), sp.Matrix([[tx, 0], [1, 1]]), ("t_x",))
    assert not ok and "entry (1, 0)" in msg
    ok, msg = judge(sp.Matrix([tx, ty]), tx, ("t_x", "t_y"))
    assert not ok and "2x1 matrix" in msg


def test_unnamed_symbols_and_foreign_heads_are_refused():
    q = sp.Symbol("q")
    ok, msg = judge(tx, q, ("t_x",))
    assert not ok and "'q'" in msg and "t_x" in msg
    # A tree naming a head outside the whitelist (as a malicious kernel could send) is refused.
    evil = wire.Symbolic(("Apply", "__import__", (("Symbol", "os"),)))
    ok, msg = symbolic.compare(tx, evil, {"t_x": tx, "os": sp.Symbol("os")})
    assert not ok and "not an elementary operation" in msg
    huge = wire.Symbolic(("Apply", "Pow", (("Symbol", "t_x"), ("Integer", 10 ** 9))))
    ok, msg = symbolic.compare(tx, huge, {"t_x": tx})
    assert not ok and "power" in msg


def test_a_symbol_named_like_code_is_never_run(tmp_path):
    marker = tmp_path / "pwned"
    code = "__import__('pathlib').Path(%r).write_text('x')" % str(marker)
    name_is_code = sp.Symbol(code)
    ok, msg = judge(tx, name_is_code + tx - name_is_code, ("t_x",))
    assert ok  # the two cancel in sympy before transport: equal, and nothing ran
    ok, msg = judge(tx, tx + name_is_code, ("t_x",))
    assert not ok and "does not name" in msg
    ok, msg = symbolic.compare(tx, wire.Symbolic(("Symbol", code)), {code: sp.Symbol(code), "t_x": tx})
    assert not ok
    assert not marker.exists()


def test_transcendental_identities_fall_back_to_points_with_the_stated_risk():
    a = sp.Symbol("a", positive=True)
    lhs = sp.atan(a) + sp.atan(1 / a)
    ok, msg = symbolic_check(("a",), assumptions={"a": {"positive": True}})(roundtrip(sp.pi / 2), roundtrip(lhs), ())
    assert ok, msg


def test_malformed_trees_are_wire_errors():
    import pytest
    for bad in ('{"t":"ss","v":3}', '{"t":"sq","p":"1","q":"0"}', '{"t":"sm","r":2,"c":2,"v":[]}',
                '{"t":"se","f":"Add","a":"x"}', '{"t":"sc","v":"os"}'):
        with pytest.raises(wire.WireError):
            wire.loads(bad)
