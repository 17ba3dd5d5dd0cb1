"""Single-mistake submissions generated from a real chapter (the cascade measure of issue 15).

A *mutant* is the chapter's reference solution with exactly one small mistake in one
exercise function: an arithmetic operator swapped (+/-, * and /), a number changed, a sign
dropped, a transpose dropped, a comparison flipped.  Only mutants that fail their own
exercise's trusted check are kept ("wrong on its own").  For each one :func:`cascade`
reports which *other* exercises lose points, as graded

* before: every exercise judged as submitted (the student's own earlier functions);
* after: an exercise that fails is judged again with the earlier exercise functions whose
  checks failed replaced by the reference (what the grader's dependency proxies do).

Everything here runs in-process on the trusted reference (no student code), so the whole
corpus of a chapter is measured in seconds; ``tests/test_cascade.py`` grades a sample of
the same mutants in the sandbox and checks the grader agrees.
"""
from __future__ import annotations

import ast
import copy
import signal

import nbformat

from autograder import reference, trusted
from autograder.notebook import nb_meta, strip_magics


def solution_sources(nb):
    """{function: source} of the solution cells, in notebook order."""
    return {nb_meta(c)["grade_id"]: c.source for c in nb.cells
            if c.cell_type == "code" and nb_meta(c).get("solution") and nb_meta(c).get("grade_id")}


class _Sites(ast.NodeVisitor):
    def __init__(self):
        self.sites = []

    def generic_visit(self, node):
        if isinstance(node, ast.BinOp) and type(node.op) in _SWAP:
            self.sites.append(("op", node))
        elif isinstance(node, ast.Constant) and type(node.value) in (int, float) and not isinstance(node.value, bool):
            self.sites.append(("num", node))
        elif isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
            self.sites.append(("neg", node))
        elif isinstance(node, ast.Attribute) and node.attr == "T":
            self.sites.append(("T", node))
        elif isinstance(node, ast.Compare) and len(node.ops) == 1 and type(node.ops[0]) in _CMP:
            self.sites.append(("cmp", node))
        super().generic_visit(node)


_SWAP = {ast.Add: ast.Sub, ast.Sub: ast.Add, ast.Mult: ast.Div, ast.Div: ast.Mult}
_CMP = {ast.Lt: ast.LtE, ast.LtE: ast.Lt, ast.Gt: ast.GtE, ast.GtE: ast.Gt}


class _Apply(ast.NodeTransformer):
    def __init__(self, k):
        self.k, self.i = k, -1

    def generic_visit(self, node):
        node = super().generic_visit(node)
        hit = (isinstance(node, ast.BinOp) and type(node.op) in _SWAP) or (
            isinstance(node, ast.Constant) and type(node.value) in (int, float)
            and not isinstance(node.value, bool)) or (
            isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub)) or (
            isinstance(node, ast.Attribute) and node.attr == "T") or (
            isinstance(node, ast.Compare) and len(node.ops) == 1 and type(node.ops[0]) in _CMP)
        if not hit:
            return node
        self.i += 1
        if self.i != self.k:
            return node
        if isinstance(node, ast.BinOp):
            node.op = _SWAP[type(node.op)]()
        elif isinstance(node, ast.Constant):
            node.value = node.value + 1 if node.value in (0, 1) or isinstance(node.value, int) else node.value * 1.5
        elif isinstance(node, ast.UnaryOp):
            return node.operand
        elif isinstance(node, ast.Attribute):
            return node.value
        elif isinstance(node, ast.Compare):
            node.ops = [_CMP[type(node.ops[0])]()]
        return node


def mutations(src):
    """Every one-site mutation of the function body's source (post-order, as ast.unparse writes it)."""
    tree = ast.parse(src)
    fn = next(n for n in tree.body if isinstance(n, ast.FunctionDef))
    body = fn.body[1:] if (fn.body and isinstance(fn.body[0], ast.Expr)
                           and isinstance(getattr(fn.body[0], "value", None), ast.Constant)) else fn.body
    n = 0
    for stmt in body:
        v = _Sites()
        v.visit(stmt)
        n += len(v.sites)
    for k in range(n):
        t = copy.deepcopy(tree)
        f = next(x for x in t.body if isinstance(x, ast.FunctionDef))
        doc = f.body[:1] if len(body) < len(f.body) else []
        ap = _Apply(k)
        f.body = doc + [ap.visit(s) for s in f.body[len(doc):]]
        ast.fix_missing_locations(t)
        yield ast.unparse(t)


def namespace(nb, replaced=None):
    """The reference cells of ``nb`` executed with ``replaced`` {function: source} swapped in."""
    replaced = replaced or {}
    ns = {"__name__": "__main__"}
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        m = nb_meta(cell)
        tags = cell.get("metadata", {}).get("tags", []) or []
        if "imports" in tags or m.get("solution"):
            src = replaced.get(m.get("grade_id"), cell.source) if m.get("solution") else cell.source
            exec(compile(strip_magics(src), "<mutant>", "exec"), ns)
    return ns


class _Slow(Exception):
    pass


def _alarm(*_a):
    raise _Slow()


def verdict(check, ref, fn, seed, seconds=20):
    """(ok, message) of ``fn`` on the check's cases; a function slower than ``seconds`` fails."""
    old = signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(seconds)
    try:
        return trusted.check_against(check, ref, fn, seed)
    except _Slow:
        return False, "too slow"
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def chapter_mutants(chapter, per_function=2, seed=1, sdir=None):
    """[(function, mutated source)]: up to ``per_function`` mutants per exercise that fail their own check."""
    nb = nbformat.read(str(reference.solutions_dir(sdir) / chapter / ("%s.ipynb" % chapter)), as_version=4)
    ref = reference.load(chapter, sdir)
    checks = {c.function: c for c in reference.load_checks(chapter, sdir)}
    out = []
    for fn, src in solution_sources(nb).items():
        if fn not in checks:
            continue
        kept = 0
        for mut in mutations(src):
            if kept >= per_function:
                break
            try:
                ns = namespace(nb, {fn: mut})
            except Exception:  # noqa: BLE001 - a mutant that does not even define the function
                continue
            ok, _msg = verdict(checks[fn], ref, ns[fn], seed, seconds=10)
            if not ok:
                out.append((fn, mut))
                kept += 1
    return out


def cascade(chapter, mutants, seed=1, sdir=None):
    """Per mutant: {function, lost_before: [...], lost_after: [...], own_fails: bool}."""
    nb = nbformat.read(str(reference.solutions_dir(sdir) / chapter / ("%s.ipynb" % chapter)), as_version=4)
    ref = reference.load(chapter, sdir)
    checks = reference.load_checks(chapter, sdir)
    rows = []
    for fn, mut in mutants:
        ns = namespace(nb, {fn: mut})
        own = {}
        for c in checks:
            own[c.grade_id] = verdict(c, ref, ns[c.function], seed)[0]
        after = dict(own)
        for i, c in enumerate(checks):
            if own[c.grade_id]:
                continue
            failed_before = [d.function for d in checks[:i] if not own[d.grade_id] and d.function != c.function]
            if not failed_before:
                continue
            saved = {d: ns[d] for d in failed_before}
            ns.update({d: getattr(ref, d) for d in failed_before})
            try:
                after[c.grade_id] = verdict(c, ref, ns[c.function], seed)[0]
            finally:
                ns.update(saved)
        mine = [c.grade_id for c in checks if c.function == fn]
        rows.append({"function": fn, "source": mut,
                     "own_fails": not all(own[g] for g in mine),
                     "own_fails_after": not all(after[g] for g in mine),
                     "lost_before": [g for g, v in own.items() if not v and g not in mine],
                     "lost_after": [g for g, v in after.items() if not v and g not in mine]})
    return rows


def share(rows, key):
    """Share of the mutants that lose points outside their own exercise."""
    return sum(bool(r[key]) for r in rows) / len(rows) if rows else 0.0
