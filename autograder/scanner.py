"""The static scan for forbidden calls: which dotted names the student's code uses, and where.

The early signal only: the run-time guard in the kernel (:mod:`autograder.tripwire`) decides;
a forbidden name the guard could not arm falls back on this scan (:mod:`autograder.job`).
"""
from __future__ import annotations

import ast
import functools

from .notebook import nb_meta, strip_magics


def _canon(name: str) -> str:
    for short, full in (("np.", "numpy."), ("sp.", "scipy."), ("plt.", "matplotlib.pyplot.")):
        if name.startswith(short):
            return full + name[len(short):]
    return name


class _Scanner(ast.NodeVisitor):
    def __init__(self, aliases):
        self.aliases = aliases   # local name -> dotted
        self.uses = []           # (dotted, lineno)

    def dotted(self, node):
        if isinstance(node, ast.Name):
            return self.aliases.get(node.id, node.id)
        if isinstance(node, ast.Attribute):
            base = self.dotted(node.value)
            return base + "." + node.attr if base else None
        if isinstance(node, ast.Call):
            f = self.dotted(node.func)
            if f in ("importlib.import_module", "__import__", "builtins.__import__") and node.args and \
                    isinstance(node.args[0], ast.Constant) and isinstance(node.args[0].value, str):
                return node.args[0].value
            if f in ("getattr", "builtins.getattr") and len(node.args) >= 2 and \
                    isinstance(node.args[1], ast.Constant) and isinstance(node.args[1].value, str):
                base = self.dotted(node.args[0])
                return base + "." + node.args[1].value if base else None
        if isinstance(node, ast.Subscript):
            base = self.dotted(node.value)
            key = node.slice
            if base == "sys.modules" and isinstance(key, ast.Constant) and isinstance(key.value, str):
                return key.value
            if base and base.endswith("__dict__") and isinstance(key, ast.Constant) and isinstance(key.value, str):
                return base[: -len(".__dict__")] + "." + key.value
        return None

    def visit_Import(self, node):
        for a in node.names:
            if a.asname:
                self.aliases[a.asname] = a.name

    def visit_ImportFrom(self, node):
        if node.module and not node.level:
            for a in node.names:
                self.aliases[a.asname or a.name] = node.module + "." + a.name

    def visit_Assign(self, node):
        d = self.dotted(node.value)
        if d and "." in d or (d and isinstance(node.value, ast.Call)):
            for t in node.targets:
                if isinstance(t, ast.Name):
                    self.aliases[t.id] = d
        self.generic_visit(node)

    def visit_Attribute(self, node):
        d = self.dotted(node)
        if d:
            self.uses.append((d, node.lineno))
        self.generic_visit(node)

    def visit_Call(self, node):
        d = self.dotted(node)
        if d:
            self.uses.append((d, node.lineno))
        f = self.dotted(node.func)
        if f in ("exec", "eval", "builtins.exec", "builtins.eval") and node.args and \
                isinstance(node.args[0], ast.Constant) and isinstance(node.args[0].value, str):
            try:
                inner = ast.parse(node.args[0].value)
                self.visit(inner)
            except SyntaxError:
                pass
        self.generic_visit(node)

    def visit_Name(self, node):
        if node.id in self.aliases:
            self.uses.append((self.aliases[node.id], node.lineno))

    def visit_Subscript(self, node):
        d = self.dotted(node)
        if d:
            self.uses.append((d, node.lineno))
        self.generic_visit(node)


def cell_uses(nb):
    """Per code cell, the dotted names it uses [(name, line)], aliases followed across cells."""
    # the scan asks once per check: parse and walk each notebook once (callers only read)
    return dict(_cell_uses(tuple((cell.cell_type, cell.source) for cell in nb.cells)))


@functools.lru_cache(maxsize=64)
def _cell_uses(cells):
    aliases = {"np": "numpy", "plt": "matplotlib.pyplot"}
    out = {}
    for idx, (cell_type, source) in enumerate(cells):
        if cell_type != "code":
            continue
        try:
            tree = ast.parse(strip_magics(source))
        except SyntaxError:
            out[idx] = []
            continue
        scanner = _Scanner(aliases)
        scanner.visit(tree)
        out[idx] = [(_canon(u), line) for u, line in scanner.uses]
    return out


class AuthorCells:
    """The author's code cells (source and release): exempt from the forbidden-call scan."""

    def __init__(self, *nbs):
        self.sources = set()
        self.uses_by_id = {}
        for nb in nbs:
            uses = cell_uses(nb)
            for idx, c in enumerate(nb.cells):
                if c.cell_type == "code" and not nb_meta(c).get("solution"):
                    self.sources.add(c.source.strip())
                    if c.get("id"):
                        self.uses_by_id.setdefault(c["id"], set()).update(u for u, _ in uses.get(idx, []))


# Calls through which code can reach a name the scan cannot follow statically.
_DYNAMIC_CALLS = {"globals", "locals", "vars", "eval", "exec", "compile", "getattr", "setattr",
                  "__import__", "importlib.import_module", "importlib.__import__"}


@functools.lru_cache(maxsize=4096)
def _parse(src):
    # cached: one tree per distinct source, shared by the checks of a notebook (never mutated)
    try:
        return ast.parse(strip_magics(src))
    except SyntaxError:
        return None


@functools.lru_cache(maxsize=4096)   # trees come from the _parse cache: keyed by identity
def _defined_names(tree) -> set:
    """Names a cell binds at module level (defs, classes, imports, assignments)."""
    names = set()

    def visit(node, top):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            if top:
                names.add(node.name)
            return  # names bound inside a body are local to it
        if isinstance(node, (ast.Import, ast.ImportFrom)) and top:
            names.update((a.asname or a.name).split(".")[0] for a in node.names)
        if isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store) and top:
            names.add(node.id)
        if isinstance(node, ast.Lambda):
            return
        for child in ast.iter_child_nodes(node):
            visit(child, top)

    for stmt in tree.body:
        visit(stmt, True)
    return names


@functools.lru_cache(maxsize=4096)   # trees come from the _parse cache: keyed by identity
def _loaded_names(tree) -> set:
    return {n.id for n in ast.walk(tree) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Load)}


def _root_name(node):
    while isinstance(node, (ast.Attribute, ast.Subscript)):
        node = node.value
    return node.id if isinstance(node, ast.Name) else None


def _module_names(trees) -> set:
    """Names bound to imported objects, or to attribute chains of them, anywhere in the notebook."""
    names = {"sys", "builtins"}
    for tree in trees:
        for node in ast.walk(tree):
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                names.update((a.asname or a.name).split(".")[0] for a in node.names)
    for _ in range(3):  # m = np.linalg; k = m ... (aliases of aliases)
        for tree in trees:
            for node in ast.walk(tree):
                if isinstance(node, ast.Assign) and _root_name(node.value) in names and \
                        isinstance(node.value, (ast.Name, ast.Attribute, ast.Subscript)):
                    names.update(t.id for t in node.targets if isinstance(t, ast.Name))
    return names


@functools.lru_cache(maxsize=64)
def _notebook_module_names(sources) -> frozenset:
    return frozenset(_module_names([t for t in map(_parse, sources) if t is not None]))


@functools.lru_cache(maxsize=4096)   # trees come from the _parse cache: keyed by identity
def _is_dynamic(tree, modules=frozenset({"sys", "builtins"})) -> bool:
    """Whether a cell reaches names by means the static scan cannot follow.

    Dynamic lookups (globals(), getattr with a computed name, eval/exec of a non-literal)
    and patches of an imported object (``np.linalg.solve = ...``, ``sys.modules[...] = ...``),
    which change what any other cell's calls do. ``modules`` are the names bound to imported
    objects (:func:`_module_names`); assigning into an array (``X[:, 2] = 0``) is not a patch.
    """
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            func = node.func
            name = func.id if isinstance(func, ast.Name) else (
                func.attr if isinstance(func, ast.Attribute) and func.attr == "import_module" else None)
            if name == "import_module":
                name = "importlib.import_module"
            if name in _DYNAMIC_CALLS:
                literal = [isinstance(a, ast.Constant) and isinstance(a.value, str) for a in node.args]
                if name in ("getattr", "setattr"):
                    if name == "setattr" or len(literal) < 2 or not literal[1]:
                        return True
                elif name in ("globals", "locals", "vars") or not (literal and literal[0]):
                    return True
        if isinstance(node, (ast.Assign, ast.AugAssign, ast.AnnAssign, ast.Delete)):
            targets = node.targets if isinstance(node, (ast.Assign, ast.Delete)) else [node.target]
            for target in targets:
                for part in ast.walk(target):
                    if isinstance(part, (ast.Attribute, ast.Subscript)):
                        root = _root_name(part)
                        if root is None or root in modules:
                            return True
        if isinstance(node, ast.Name) and node.id in ("__builtins__", "builtins"):
            return True
    return False


def exercise_scope(nb, function, candidates):
    """The cells among ``candidates`` whose code ``function`` can reach; None means all of them.

    Starts from the cells that define ``function`` and adds, transitively, the cells that
    define a name they use. Cells that patch shared objects are always in scope, and any
    dynamic lookup in scope widens it to every candidate, so a forbidden call cannot hide
    behind an alias the scan cannot follow.
    """
    trees = {i: _parse(nb.cells[i].source) for i in candidates}
    trees = {i: t for i, t in trees.items() if t is not None}
    defines = {i: _defined_names(t) for i, t in trees.items()}
    modules = _notebook_module_names(tuple(c.source for c in nb.cells if c.cell_type == "code"))
    dynamic = {i for i, t in trees.items() if _is_dynamic(t, modules)}
    scope = {i for i in trees if function in defines[i]} | dynamic
    frontier = set(scope)
    while frontier:
        wanted = set().union(*(_loaded_names(trees[i]) for i in frontier))
        frontier = {i for i in trees if i not in scope and defines[i] & wanted}
        scope |= frontier
    if scope & dynamic:
        return None
    return scope


def _scanned_cells(nb, authors: AuthorCells) -> dict:
    """{cell index: names its author's version already uses} of the cells the scan reads:
    solution cells (nothing allowed) and code cells the student added or edited."""
    out = {}
    for idx, cell in enumerate(nb.cells):
        if cell.cell_type != "code":
            continue
        meta = nb_meta(cell)
        if meta.get("solution"):
            out[idx] = set()
        elif not (meta.get("locked") or meta.get("grade") or cell.source.strip() in authors.sources):
            out[idx] = authors.uses_by_id.get(cell.get("id"), set())
    return out


def forbidden_hits(nb, authors: AuthorCells, forbid, function=None):
    """Map forbidden dotted name -> ['cell N line L', ...] where the student's code uses it.

    Scanned: solution cells and cells the student added or edited; with ``function``,
    only those of them that the exercise's function can reach (:func:`exercise_scope`).
    In an edited author cell (same cell id) only uses the author's version does not have
    count. Import statements alone are not uses; calls through aliases, from-imports,
    attribute chains, getattr/importlib/__import__/sys.modules with string literals
    and exec/eval of string literals are.
    """
    if not forbid:
        return {}
    canon = {f: _canon(f) for f in forbid}
    uses = cell_uses(nb)
    scanned = _scanned_cells(nb, authors)
    scope = exercise_scope(nb, function, list(scanned)) if function else None
    hits = {}
    for idx, allowed in scanned.items():
        if scope is not None and idx not in scope:
            continue
        for u, line in uses.get(idx, []):
            if u in allowed:
                continue
            for f, cf in canon.items():
                if u == cf or u.startswith(cf + "."):
                    hits.setdefault(f, []).append("cell %d line %d" % (idx, line))
    return {f: sorted(set(v)) for f, v in hits.items()}
