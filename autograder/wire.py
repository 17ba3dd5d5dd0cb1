"""Plain-data wire format between the grader and the sandboxed kernel.

Self-contained on purpose (imports only the standard library and numpy): the
grader sends this module's source into the kernel so that both ends speak the
same format.  Never pickle: every value is JSON with explicit tags, arrays are
base64 of their raw bytes with a whitelisted dtype and an explicit shape.

Supported values: None, bool, int, float (NaN/inf included), complex, str,
numpy arrays of bool/int/uint/float/complex dtype, numpy scalars (sent as the
matching Python number), and lists, tuples and dicts (str or int keys) of them.
A sympy expression or matrix (a derivation's answer) travels as its expression
tree of plain data, never as code; it decodes to a :class:`Symbolic` holding
nested tuples, which only ``autograder.symbolic`` turns back into sympy objects,
through a whitelist of constructors (no eval, sympify or parse_expr).

``decode`` is strict: it enforces caps on the text size, nesting depth, number
of nodes and array sizes, and rejects anything it does not know.
"""
import base64 as _b64
import json as _json

import numpy as _np

DTYPES = ("|b1", "|i1", "<i2", "<i4", "<i8", "|u1", "<u2", "<u4", "<u8",
          "<f2", "<f4", "<f8", "<c8", "<c16")
MAX_TEXT = 16 * 1024 * 1024
MAX_DEPTH = 32
MAX_NODES = 200_000
MAX_ARRAY_BYTES = 8 * 1024 * 1024


class WireError(ValueError):
    """Raised when a value cannot be encoded or a text is not valid wire data."""


class Symbolic:
    """A decoded sympy expression tree: nested tuples of plain data (see ``_sym_tree``).

    ``("Symbol", name)``, ``("Integer", n)``, ``("Rational", p, q)``, ``("Float", x)``,
    ``("Const", name)``, ``("Apply", head, (args...))``, ``("Undef", name, (args...))`` and
    ``("Matrix", rows, cols, (entries...))``.
    """
    __slots__ = ("tree",)

    def __init__(self, tree):
        self.tree = tree

    def __eq__(self, other):
        return isinstance(other, Symbolic) and other.tree == self.tree

    def __hash__(self):
        return hash(self.tree)

    def __repr__(self):
        return "Symbolic(%r)" % (self.tree,)


_SYM_CONSTANTS = ("Pi", "Exp1", "ImaginaryUnit", "EulerGamma", "Infinity", "NegativeInfinity",
                  "ComplexInfinity", "NaN")


def _is_sympy(obj):
    mod = getattr(type(obj), "__module__", "") or ""
    return mod == "sympy" or mod.startswith("sympy.") or (
        "AppliedUndef" in [c.__name__ for c in type(obj).__mro__])


def _sym_node(e, depth):
    if depth > MAX_DEPTH * 4:
        raise WireError("sympy expression nested too deeply")
    names = [c.__name__ for c in type(e).__mro__]
    if getattr(e, "is_Matrix", False):
        rows, cols = e.shape
        return {"t": "sm", "r": int(rows), "c": int(cols),
                "v": [_sym_node(x, depth + 1) for x in list(e)]}
    if getattr(e, "is_Symbol", False):
        return {"t": "ss", "v": str(e.name)}
    if getattr(e, "is_Integer", False):
        return {"t": "si", "v": str(int(e))}
    if getattr(e, "is_Rational", False):
        return {"t": "sq", "p": str(int(e.p)), "q": str(int(e.q))}
    if getattr(e, "is_Float", False):
        return {"t": "sf", "v": float(e).hex()}
    if type(e).__name__ in _SYM_CONSTANTS:
        return {"t": "sc", "v": type(e).__name__}
    args = [_sym_node(x, depth + 1) for x in e.args]
    if "AppliedUndef" in names:
        return {"t": "su", "f": str(type(e).__name__), "a": args}
    return {"t": "se", "f": type(e).__name__, "a": args}


def encode(obj, _depth=0):
    """Turn a plain-data Python object into a JSON-compatible structure."""
    if _depth > MAX_DEPTH:
        raise WireError("nested too deeply")
    if obj is None or isinstance(obj, (bool, str)):
        return obj
    if isinstance(obj, _np.bool_):
        return bool(obj)
    if isinstance(obj, (int, _np.integer)):
        return {"t": "i", "v": str(int(obj))}
    if isinstance(obj, (float, _np.floating)):
        return {"t": "f", "v": float(obj).hex()}
    if isinstance(obj, (complex, _np.complexfloating)):
        c = complex(obj)
        return {"t": "c", "re": c.real.hex(), "im": c.imag.hex()}
    if isinstance(obj, _np.ndarray):
        a = _np.ascontiguousarray(obj)
        if a.dtype.kind not in "biufc":
            raise WireError("array of dtype %s is not plain data" % a.dtype)
        a = a.astype(a.dtype.newbyteorder("<"), copy=False)
        if a.dtype.str not in DTYPES:
            raise WireError("array of dtype %s is not supported" % a.dtype)
        return {"t": "nd", "dtype": a.dtype.str, "shape": list(a.shape),
                "data": _b64.b64encode(a.tobytes()).decode("ascii")}
    if isinstance(obj, (list, tuple)):
        return {"t": "l" if isinstance(obj, list) else "u",
                "v": [encode(x, _depth + 1) for x in obj]}
    if isinstance(obj, dict):
        items = []
        for k, v in obj.items():
            if isinstance(k, bool) or not isinstance(k, (str, int, _np.integer)):
                raise WireError("dict key %r is not a str or int" % (k,))
            items.append([k if isinstance(k, str) else {"t": "i", "v": str(int(k))},
                          encode(v, _depth + 1)])
        return {"t": "d", "v": items}
    if _is_sympy(obj):
        return _sym_node(obj, _depth)
    raise WireError("a value of type %s is not plain data" % type(obj).__name__)


def dumps(obj):
    return _json.dumps(encode(obj), separators=(",", ":"), allow_nan=False)


def _reject_constant(name):
    raise WireError("bare %s is not allowed" % name)


class _Decoder:
    def __init__(self):
        self.nodes = 0
        self.array_bytes = 0

    def __call__(self, node, depth=0):
        self.nodes += 1
        if self.nodes > MAX_NODES:
            raise WireError("too many values")
        if depth > MAX_DEPTH:
            raise WireError("nested too deeply")
        if node is None or isinstance(node, (bool, str)):
            return node
        if not isinstance(node, dict) or not isinstance(node.get("t"), str):
            raise WireError("malformed value")
        t = node["t"]
        if t in ("ss", "si", "sq", "sf", "sc", "se", "su", "sm"):
            return Symbolic(self._sym(node, depth))
        try:
            if t == "i":
                if set(node) != {"t", "v"} or not isinstance(node["v"], str) or len(node["v"]) > 400:
                    raise WireError("malformed int")
                return int(node["v"])
            if t == "f":
                if set(node) != {"t", "v"} or not isinstance(node["v"], str) or len(node["v"]) > 40:
                    raise WireError("malformed float")
                return float.fromhex(node["v"])
            if t == "c":
                if set(node) != {"t", "re", "im"}:
                    raise WireError("malformed complex")
                return complex(float.fromhex(str(node["re"])), float.fromhex(str(node["im"])))
            if t == "nd":
                if set(node) != {"t", "dtype", "shape", "data"} or node["dtype"] not in DTYPES:
                    raise WireError("malformed or unsupported array")
                shape = node["shape"]
                if (not isinstance(shape, list) or len(shape) > 32
                        or not all(isinstance(s, int) and not isinstance(s, bool) and 0 <= s for s in shape)):
                    raise WireError("malformed array shape")
                dt = _np.dtype(node["dtype"])
                n = 1
                for s in shape:
                    n *= s
                if n * dt.itemsize > MAX_ARRAY_BYTES:
                    raise WireError("array too large")
                self.array_bytes += n * dt.itemsize
                if self.array_bytes > 4 * MAX_ARRAY_BYTES:
                    raise WireError("arrays too large in total")
                if not isinstance(node["data"], str):
                    raise WireError("malformed array data")
                raw = _b64.b64decode(node["data"].encode("ascii"), validate=True)
                if len(raw) != n * dt.itemsize:
                    raise WireError("array data does not match its shape")
                return _np.frombuffer(raw, dtype=dt).reshape(shape).astype(dt.newbyteorder("="))
            if t in ("l", "u"):
                if set(node) != {"t", "v"} or not isinstance(node["v"], list):
                    raise WireError("malformed sequence")
                seq = [self(x, depth + 1) for x in node["v"]]
                return seq if t == "l" else tuple(seq)
            if t == "d":
                if set(node) != {"t", "v"} or not isinstance(node["v"], list):
                    raise WireError("malformed dict")
                out = {}
                for item in node["v"]:
                    if not isinstance(item, list) or len(item) != 2:
                        raise WireError("malformed dict item")
                    k = item[0]
                    if isinstance(k, dict):
                        k = self(k, depth + 1)
                        if not isinstance(k, int) or isinstance(k, bool):
                            raise WireError("malformed dict key")
                    elif not isinstance(k, str):
                        raise WireError("malformed dict key")
                    out[k] = self(item[1], depth + 1)
                return out
        except WireError:
            raise
        except (TypeError, ValueError, KeyError, OverflowError) as exc:
            raise WireError("malformed value (%s)" % exc) from None
        raise WireError("unknown tag %r" % t)


def _sym_decode(self, node, depth):
    """The nested-tuple tree of a sympy node; strict like every other tag."""
    self.nodes += 1
    if self.nodes > MAX_NODES:
        raise WireError("too many values")
    if depth > MAX_DEPTH * 4 or not isinstance(node, dict):
        raise WireError("malformed sympy expression")
    t = node.get("t")

    def text(key, cap):
        v = node.get(key)
        if not isinstance(v, str) or len(v) > cap:
            raise WireError("malformed sympy expression")
        return v

    def children(key):
        v = node.get(key)
        if not isinstance(v, list):
            raise WireError("malformed sympy expression")
        return tuple(self._sym(x, depth + 1) for x in v)

    try:
        if t == "ss" and set(node) == {"t", "v"}:
            return ("Symbol", text("v", 200))
        if t == "si" and set(node) == {"t", "v"}:
            return ("Integer", int(text("v", 400)))
        if t == "sq" and set(node) == {"t", "p", "q"}:
            q = int(text("q", 400))
            if q <= 0:
                raise WireError("malformed rational")
            return ("Rational", int(text("p", 400)), q)
        if t == "sf" and set(node) == {"t", "v"}:
            return ("Float", float.fromhex(text("v", 40)))
        if t == "sc" and set(node) == {"t", "v"} and node["v"] in _SYM_CONSTANTS:
            return ("Const", node["v"])
        if t == "se" and set(node) == {"t", "f", "a"}:
            return ("Apply", text("f", 60), children("a"))
        if t == "su" and set(node) == {"t", "f", "a"}:
            return ("Undef", text("f", 200), children("a"))
        if t == "sm" and set(node) == {"t", "r", "c", "v"}:
            r, c = node["r"], node["c"]
            if not all(isinstance(n, int) and not isinstance(n, bool) and 0 <= n <= 1000 for n in (r, c)):
                raise WireError("malformed sympy matrix")
            entries = children("v")
            if len(entries) != r * c or any(e[0] == "Matrix" for e in entries):
                raise WireError("malformed sympy matrix")
            return ("Matrix", r, c, entries)
    except (TypeError, ValueError, OverflowError) as exc:
        if isinstance(exc, WireError):
            raise
        raise WireError("malformed sympy expression (%s)" % exc) from None
    raise WireError("malformed sympy expression")


_Decoder._sym = _sym_decode


def loads(text, max_text=MAX_TEXT):
    """Strictly parse wire text back into Python values (caps enforced)."""
    if not isinstance(text, str):
        raise WireError("wire data must be text")
    if len(text) > max_text:
        raise WireError("wire data too large (%d characters, cap %d)" % (len(text), max_text))
    try:
        node = _json.loads(text, parse_constant=_reject_constant)
    except WireError:
        raise
    except (ValueError, RecursionError) as exc:
        raise WireError("not valid JSON (%s)" % str(exc)[:100]) from None
    return _Decoder()(node)
