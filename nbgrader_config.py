"""nbgrader configuration: the repository root is the course directory.

`solutions/` is nbgrader's source directory (the single source of truth) and `notebooks/`
its release directory, so `nbgrader generate_assignment 01_frames` writes the student
notebook to notebooks/01_frames/.
"""
import os

c = get_config()  # noqa: F821  (injected by traitlets when nbgrader loads this file)

c.CourseDirectory.root = os.path.dirname(os.path.abspath(__file__))
c.CourseDirectory.course_id = "camera-geometry"
c.CourseDirectory.source_directory = "solutions"
c.CourseDirectory.release_directory = "notebooks"
# Trusted checks sit beside each chapter's notebook and must never reach students.
c.CourseDirectory.ignore = [
    ".ipynb_checkpoints", "*.pyc", "__pycache__", "feedback", "checks.py",
]

c.ClearSolutions.code_stub = {"python": "# YOUR CODE HERE\nraise NotImplementedError()"}
c.ClearSolutions.enforce_metadata = True
# Release notebooks carry no outputs, like the sources.
c.ClearOutput.enabled = True

# The exchange (nbgrader's release/fetch/submit between accounts of one machine) is not how this
# course hands out or collects work (the release is in the repository, submissions come from an
# LMS or a folder); it still gets a writable place inside the course, git-ignored, so that the
# formgrader and `nbgrader list` do not fail on the default /usr/local/share/nbgrader/exchange.
c.Exchange.root = os.path.join(c.CourseDirectory.root, "exchange")
try:
    os.makedirs(c.Exchange.root, exist_ok=True)
except OSError:  # a read-only checkout: the formgrader then says the exchange is unwritable
    pass

# Deadlines (README, "Deadlines and late work"): chapter -> due time with its time zone, in
# nbgrader's format ("2027-03-01 17:00:00 Europe/Paris" or "... UTC"). The grader writes each
# into the gradebook (nbgrader export shows it) and compares it with each submission's time:
# nbgrader's timestamp.txt in the submission folder, else the file's time in an LMS download.
c.Autograder.due_dates = {}
# nbgrader's late penalty: "none" (late work is only flagged) or "zero" (late work scores 0).
c.LateSubmissionPlugin.penalty_method = "none"
