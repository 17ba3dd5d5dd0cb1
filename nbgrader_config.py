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

# The grader (python -m autograder grade): every setting is c.Autograder.<name> (README,
# "Configuration"); a command-line flag given beats this file. Limits of each sandboxed kernel:
# c.Autograder.cell_timeout = 60         # wall seconds per cell (--cell-timeout)
# c.Autograder.notebook_timeout = 300    # per notebook (--notebook-timeout)
# c.Autograder.check_timeout = 30        # per trusted check (--check-timeout)
# c.Autograder.memory_mb = 4096          # address space (--memory-mb)
# c.Autograder.jobs = 2                  # submissions graded at once (--jobs)
# c.Autograder.dependency_credit = "full"  # or "partial", "none", a fraction (--dependency-credit)
#
# What the kernels of this course see besides the Python installation: the shared helper package
# camgeo/ (at /opt/course/camgeo, on the kernel's path), data/ (the registry), and a copy of the
# real data to read instead of downloading: the host's mirror or download cache, named to the
# kernel by CAMGEO_DATA_MIRROR (camgeo.data copies from it; skipped when the folder is absent).
c.Autograder.helper_packages = ["camgeo"]
c.Autograder.data_dirs = ["data"]
c.Autograder.kernel_env = {"CAMGEO_DATA_CACHE": "/home/student/.cache/camgeo"}
c.Autograder.kernel_env_dirs = {
    "CAMGEO_DATA_MIRROR": (os.environ.get("CAMGEO_DATA_MIRROR") or os.environ.get("CAMGEO_DATA_CACHE")
                           or os.path.join(c.CourseDirectory.root, "data", "cache")),
}
# nbgrader's late penalty: "none" (late work is only flagged) or "zero" (late work scores 0).
c.LateSubmissionPlugin.penalty_method = "none"
