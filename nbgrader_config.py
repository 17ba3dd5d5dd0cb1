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
