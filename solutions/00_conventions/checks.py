"""Trusted checks of chapter 00 (conventions): its three quick checks.

Chapter 00 is a reading chapter; its only graded cells are "predict before you read" questions whose
answer is a letter. Each check calls the student's function once (it takes no argument) and compares
the letter exactly with the reference's.
"""
from autograder.checks import Check, equal


def _no_arguments(rng):
    """A quick check takes no input: one call, the same in every run."""
    return [()]


# The quick checks' functions have no branches (tests/test_check_coverage.py).
UNREACHED_BRANCHES = {}

CHECKS = [Check("test_%s" % name, name, _no_arguments, equal())
          for name in ("quick_batch_times_r", "quick_active_passive", "quick_camera_centre")]
