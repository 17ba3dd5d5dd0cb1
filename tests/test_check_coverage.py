"""The trusted checks' cases reach the branches of the reference solutions.

A wrong answer that differs from the reference only in a branch no case reaches (a small-angle
Taylor switch, a degeneracy threshold) would keep its points. For every chapter, the cases of
all its checks (contract cases and the random cases of a few seeds), run through the reference,
must cover at least 95% of the reference's branches; every function with an unreached branch
must be named in the chapter's ``checks.UNREACHED_BRANCHES`` with the reason.
"""
import importlib.util

import pytest

from check_audit import REPO, branch_coverage, chapters_with_checks

MIN_PERCENT = 95.0


def _unreached_allowed(chapter) -> dict:
    path = REPO / "solutions" / chapter / "checks.py"
    spec = importlib.util.spec_from_file_location("cov_checks_%s" % chapter, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return dict(getattr(mod, "UNREACHED_BRANCHES", {}))


@pytest.mark.parametrize("chapter", chapters_with_checks())
def test_checks_reach_the_reference_branches(chapter):
    percent, missing, totals = branch_coverage(chapter)
    lines = totals["source"].splitlines()
    allowed = _unreached_allowed(chapter)
    unexplained = {fn: arcs for fn, arcs in missing.items() if fn not in allowed}
    detail = "\n".join("  %s: line %d -> %s  %s" % (fn, line, target, lines[line - 1].strip()[:60])
                       for fn, arcs in sorted(missing.items()) for line, target in arcs)
    assert percent >= MIN_PERCENT, "%s: %.1f%% of %d branches reached (< %.0f%%)\n%s" % (
        chapter, percent, totals["branches"], MIN_PERCENT, detail)
    assert not unexplained, ("%s: branches no case reaches, in functions not listed in "
                             "UNREACHED_BRANCHES:\n%s" % (chapter, detail))
