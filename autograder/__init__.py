"""Sandboxed, parallel nbgrader grading backed by trusted checks.

``python -m autograder grade SUBMISSIONS --out RESULTS`` grades a class;
``autograder.reference.load(chapter)`` gives a chapter's reference functions;
``autograder.checks`` holds the trusted-check declarations used by
``solutions/<chapter>/checks.py``.
"""
__version__ = "0.1.0"
