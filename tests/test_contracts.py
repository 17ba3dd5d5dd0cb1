"""Every contract an exercise's docstring states is held by a fixed case of its trusted check.

A check's ``contracts`` are drawn in every grading run (``Check.draw``), so the verdict on a
documented behaviour never depends on the run's seed. This module fails when a docstring names
an exception type that no contract case makes the reference raise, or states a threshold
(``1e-10``) that fewer than two contract cases (just inside, just outside) are about.
"""
import pytest

from autograder import reference, wire
from check_audit import (chapters_with_checks, docstrings, reference_raises, stated_raises,
                         stated_thresholds)

CHAPTERS = chapters_with_checks()


@pytest.mark.parametrize("chapter", CHAPTERS)
def test_every_stated_contract_has_a_fixed_case(chapter):
    ref = reference.load(chapter)
    docs = docstrings(chapter)
    problems = []
    for check in reference.load_checks(chapter):
        doc = docs.get(check.function, "")
        raised = {reference_raises(check, ref, c) for c in check.contracts} - {None}
        for exc in sorted(stated_raises(doc)):
            if exc not in raised:
                problems.append("%s: the docstring says it raises %s, but no contract case of %s "
                                "makes the reference raise it" % (check.function, exc, check.grade_id))
        for t in sorted(stated_thresholds(doc)):
            about = [c for c in check.contracts if t in c.sentence.lower()]
            if len(about) < 2:
                problems.append("%s: the docstring states the threshold %s; %s has %d contract "
                                "case(s) naming it (need one just inside and one just outside)"
                                % (check.function, t, check.grade_id, len(about)))
    assert not problems, "\n".join(problems)


@pytest.mark.parametrize("chapter", CHAPTERS)
def test_contract_cases_are_plain_data(chapter):
    for check in reference.load_checks(chapter):
        for c in check.contracts:
            wire.loads(wire.dumps(list(c.args)))
