"""Audits of the trusted checks against the reference solutions (used by test_contracts.py and
test_check_coverage.py, and handy by hand: ``python tests/check_audit.py 03_dlt``).

- ``docstring_contracts(chapter)``: for every exercise function, the exception types its
  docstring says it raises and the numeric thresholds (``1e-10``, ``0.5 px``...) it states.
- ``branch_coverage(chapter)``: branch coverage (coverage.py) of the chapter's reference
  solution cells under every case its checks draw (contract cases and random cases of a few
  seeds), per function, with the branches no case reaches.
"""
from __future__ import annotations

import ast
import importlib.util
import pathlib
import re
import sys
import tempfile

import nbformat
import numpy as np

REPO = pathlib.Path(__file__).resolve().parent.parent
if str(REPO) not in sys.path:
    sys.path.insert(0, str(REPO))

from autograder import reference  # noqa: E402
from autograder.notebook import strip_magics  # noqa: E402

SEEDS = (0, 1, 2)
# A stated threshold: 1e-10, 1e-6, 1.5e-3 (scientific notation, as the course's docstrings write tolerances).
THRESHOLD = re.compile(r"(?<![\w.])(\d+(?:\.\d+)?e[-+]?\d+)(?![\w.])", re.I)
RAISES = re.compile(r"\b([A-Z][A-Za-z]*(?:Error|Exception))\b")


def chapters_with_checks():
    return sorted(p.parent.name for p in (REPO / "solutions").glob("[0-9][0-9]_*/checks.py")
                  if (p.parent / ("%s.ipynb" % p.parent.name)).is_file())


def _notebook(chapter):
    return nbformat.read(str(REPO / "solutions" / chapter / ("%s.ipynb" % chapter)), as_version=4)


def docstrings(chapter) -> dict:
    """{function name: docstring} of every function defined in a solution cell."""
    out = {}
    for cell in _notebook(chapter).cells:
        meta = cell.get("metadata", {}).get("nbgrader", {}) or {}
        if cell.cell_type != "code" or not meta.get("solution"):
            continue
        for node in ast.parse(strip_magics(cell.source)).body:
            if isinstance(node, ast.FunctionDef):
                out[node.name] = ast.get_docstring(node) or ""
    return out


def stated_raises(doc: str) -> set:
    """Exception types the docstring says the function raises (text after the first 'Raise')."""
    m = re.search(r"\braise", doc, re.I)
    return set(RAISES.findall(doc[m.start():])) if m else set()


def stated_thresholds(doc: str) -> set:
    return {t.lower() for t in THRESHOLD.findall(doc)}


def reference_raises(check, ref, contract) -> str | None:
    """Name of the exception type the reference raises on a contract case, or None."""
    try:
        getattr(ref, check.function)(*contract.args)
    except Exception as exc:  # noqa: BLE001
        return type(exc).__name__
    return None


def branch_coverage(chapter, seeds=SEEDS):
    """(percent, {function: [(line, target), ...] missing branches}, totals) for a chapter."""
    import coverage

    nb = _notebook(chapter)
    source = "\n\n".join(strip_magics(s) for s in reference.reference_cells(nb))
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="ref-cov-"))
    path = tmp / ("reference_%s.py" % chapter)
    path.write_text(source)
    cov = coverage.Coverage(branch=True, data_file=None, include=[str(path)])
    checks = reference.load_checks(chapter)
    cov.start()
    try:
        spec = importlib.util.spec_from_file_location("refcov_%s" % chapter, path)
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        for check in checks:
            fn = getattr(mod, check.function)
            for seed in seeds:
                for args in check.draw(np.random.default_rng(seed)):
                    try:
                        fn(*_copy(args))
                    except Exception:  # noqa: BLE001 - degenerate cases raise by design
                        pass
    finally:
        cov.stop()
    analysis = cov._analyze(str(path))  # noqa: SLF001 - the public API has no per-branch view
    numbers = analysis.numbers
    missing = analysis.missing_branch_arcs()
    # Attribute each missing branch to the function that contains its source line.
    spans = [(n.lineno, n.end_lineno, n.name) for n in ast.walk(ast.parse(source))
             if isinstance(n, ast.FunctionDef)]
    by_function: dict = {}
    for line, targets in missing.items():
        owner = min((s for s in spans if s[0] <= line <= s[1]), key=lambda s: s[1] - s[0],
                    default=(0, 0, "<module>"))[2]
        by_function.setdefault(owner, []).extend((line, t) for t in targets)
    total = numbers.n_branches
    hit = total - numbers.n_missing_branches
    percent = 100.0 * hit / total if total else 100.0
    return percent, by_function, {"branches": total, "covered": hit, "source": source}


def _copy(args):
    return tuple(a.copy() if isinstance(a, np.ndarray) else a for a in args)


if __name__ == "__main__":
    for ch in sys.argv[1:] or chapters_with_checks():
        pct, missing, tot = branch_coverage(ch)
        lines = tot["source"].splitlines()
        print("%s: %.1f%% of %d branches" % (ch, pct, tot["branches"]))
        for fn, arcs in sorted(missing.items()):
            for line, target in arcs:
                print("   %-28s line %4d -> %-5s %s" % (fn, line, target, lines[line - 1].strip()[:70]))
