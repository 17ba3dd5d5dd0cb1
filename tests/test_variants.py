"""The same verdict under every seed, for sloppy and for honest answers (tests/variants/README.md).

Sloppy answers break one documented contract each and must fail their check under every seed;
honest answers written another way must pass under every seed; and a chapter's notebook must run
with the honest answers in place of the reference ones (demo cells assert only what every correct
answer satisfies).
"""
import ast
import importlib.util
import re

import nbformat
import pytest

from autograder import reference, trusted
from autograder.headless import HeadlessClient
from check_audit import REPO

SEEDS = ("a", "b", "c", "d", "e")
VARIANTS = sorted(p.stem for p in (REPO / "tests" / "variants").glob("[0-9][0-9]_*.py"))


def _variants(chapter):
    path = REPO / "tests" / "variants" / ("%s.py" % chapter)
    spec = importlib.util.spec_from_file_location("variants_%s" % chapter, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return list(getattr(mod, "SLOPPY", [])), list(getattr(mod, "HONEST", []))


def _function_name(source):
    defs = [n.name for n in ast.parse(source).body if isinstance(n, ast.FunctionDef)]
    assert len(defs) == 1, "a variant defines exactly one function, got %s" % defs
    return defs[0]


def _build(ref, source):
    ns = dict(vars(ref))
    exec(compile(source, "<variant>", "exec"), ns)
    return ns[_function_name(source)]


def _verdicts(chapter, source):
    ref = reference.load(chapter)
    name = _function_name(source)
    checks = [c for c in reference.load_checks(chapter) if c.function == name]
    assert checks, "%s: no trusted check grades %s" % (chapter, name)
    fn = _build(ref, source)
    return [trusted.check_against(c, ref, fn, seed=trusted.derive_seed(s, chapter, c.grade_id))[0]
            for c in checks for s in SEEDS]


def _params(kind):
    out = []
    for ch in VARIANTS:
        sloppy, honest = _variants(ch)
        for label, src in (sloppy if kind == "sloppy" else honest):
            out.append(pytest.param(ch, src, id="%s-%s" % (ch, re.sub(r"\W+", "_", label)[:60])))
    return out


@pytest.mark.parametrize("chapter,source", _params("sloppy"))
def test_sloppy_answer_fails_under_every_seed(chapter, source):
    verdicts = _verdicts(chapter, source)
    assert not any(verdicts), "caught under %d of %d seeds only" % (verdicts.count(False), len(verdicts))


@pytest.mark.parametrize("chapter,source", _params("honest"))
def test_honest_answer_passes_under_every_seed(chapter, source):
    verdicts = _verdicts(chapter, source)
    assert all(verdicts), "failed under %d of %d seeds" % (verdicts.count(False), len(verdicts))


@pytest.mark.notebook
@pytest.mark.parametrize("chapter", [c for c in VARIANTS if _variants(c)[1]])
def test_notebook_runs_with_honest_answers(chapter):
    honest = {}
    for _label, src in _variants(chapter)[1]:
        honest.setdefault(_function_name(src), src)
    path = REPO / "solutions" / chapter / ("%s.ipynb" % chapter)
    nb = nbformat.read(str(path), as_version=4)
    swapped = 0
    for cell in nb.cells:
        meta = cell.get("metadata", {}).get("nbgrader", {}) or {}
        if cell.cell_type == "code" and meta.get("solution"):
            names = [n.name for n in ast.parse(cell.source).body if isinstance(n, ast.FunctionDef)]
            if len(names) == 1 and names[0] in honest:
                cell.source = honest[names[0]]
                swapped += 1
    assert swapped, "no answer cell of %s was replaced" % chapter
    HeadlessClient(nb, timeout=120, kernel_name="python3",
                   resources={"metadata": {"path": str(path.parent)}}).execute()
