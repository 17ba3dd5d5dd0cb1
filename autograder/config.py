"""The grader's one configuration: ``c.Autograder`` in the course's ``nbgrader_config.py``.

Every grading setting is a trait of :class:`Autograder`, a traitlets ``Configurable``, so
``c.Autograder.cell_timeout = 60`` in ``nbgrader_config.py`` works as nbgrader's own settings
do.  Precedence, highest first:

1. a command-line flag that is given (``--cell-timeout 10``); a flag not given changes nothing;
2. ``c.Autograder.*`` in the course's ``nbgrader_config.py``;
3. the defaults below, which grade any nbgrader course (no helper package, no data folders).

The course's folders come from nbgrader's ``CourseDirectory`` (``root``, ``source_directory``,
``release_directory``, ``autograded_directory``, ``feedback_directory``, ``course_id``,
``db_url``) read from the same file.  The file is read once per run (:func:`load`).
"""
from __future__ import annotations

import copy
import dataclasses
import difflib
import os
import pathlib
import shutil

from traitlets import Bool, Dict, Float, Integer, List, TraitError, Unicode, Union, default, validate
from traitlets.config import Config, Configurable

from .sandbox import Limits, kernel_env

CONFIG_FILE = "nbgrader_config.py"
_L = Limits()   # the kernel limits' defaults live in one place: sandbox.Limits
CREDIT_WORDS = ("full", "partial", "none")


class ConfigError(Exception):
    """The configuration cannot be used; the message says which setting and why."""


class Autograder(Configurable):
    """Settings of ``python -m autograder grade`` (``c.Autograder.<name>`` in nbgrader_config.py)."""

    # ---- limits of each sandboxed kernel (defaults: sandbox.Limits)
    cell_timeout = Float(_L.cell_timeout, help="Wall seconds per notebook cell (--cell-timeout).").tag(config=True)
    notebook_timeout = Float(
        _L.notebook_timeout, help="Wall seconds for a whole notebook (--notebook-timeout).").tag(config=True)
    check_timeout = Float(
        _L.check_timeout, help="Wall seconds per trusted check, all its cases (--check-timeout).").tag(config=True)
    kernel_start_timeout = Float(
        _L.kernel_start_timeout, help="Wall seconds a kernel may take to start.").tag(config=True)
    cpu_seconds = Integer(
        _L.cpu_seconds, help="CPU seconds of each kernel process, RLIMIT_CPU (--cpu-seconds).").tag(config=True)
    memory_mb = Integer(
        _L.memory_bytes >> 20, help="Address space of the kernel in MB, RLIMIT_AS (--memory-mb).").tag(config=True)
    nproc = Integer(_L.nproc, help="Processes and threads of the kernel's user, RLIMIT_NPROC.").tag(config=True)
    file_size_mb = Integer(
        _L.fsize_bytes >> 20, help="Largest file the kernel may write in MB, RLIMIT_FSIZE.").tag(config=True)
    open_files = Integer(_L.nofile, help="Open files of the kernel, RLIMIT_NOFILE.").tag(config=True)
    home_mb = Integer(
        _L.home_bytes >> 20, help="Size in MB of the kernel's HOME (a tmpfs with the submission).").tag(config=True)
    output_bytes = Integer(
        _L.output_bytes, help="Output kept per cell in bytes; the rest is dropped.").tag(config=True)

    # ---- how a class is graded
    jobs = Integer(1, help="Submissions graded at once: worker processes, or Dask workers of --cluster local "
                   "(--jobs).").tag(config=True)
    dependency_credit = Union(
        [Unicode(), Float()], default_value="full",
        help="Credit of an exercise that fails on its own but passes with the reference of the earlier exercise "
             "functions it calls: 'full', 'partial' (half), 'none', or a fraction in [0, 1] (--dependency-credit).",
    ).tag(config=True)
    proxies = Bool(True, help="Judge each exercise on its own with reference proxies for the earlier exercises "
                   "it calls (False: only as submitted; --no-proxies).").tag(config=True)
    proxy_cap = Integer(500, help="Reference calls answered per proxied check.").tag(config=True)
    similarity_threshold = Float(0.5, help="Report pairs of answers at least this similar, 0..1; 0 turns the "
                                 "similarity report off (--similarity-threshold).").tag(config=True)
    due_dates = Dict(
        value_trait=Unicode(),
        help="Chapter -> due time with its zone, in nbgrader's format ('2027-03-01 17:00:00 Europe/Paris').",
    ).tag(config=True)

    # ---- the sandbox, and what of this course the kernel sees
    sandbox_executable = Unicode(
        help="The bubblewrap executable (default: $AUTOGRADER_BWRAP, else bwrap on PATH).").tag(config=True)
    helper_packages = List(
        Unicode(), help="Python packages of the course the students import (folders, relative to the course "
        "root): each is bound read-only in the sandbox at /opt/course/<name>, which is on the kernel's path.",
    ).tag(config=True)
    data_dirs = List(
        Unicode(), help="Course data folders (relative to the course root) bound read-only at their own path; "
        "a folder that does not exist is skipped (--data-dir adds to them).",
    ).tag(config=True)
    kernel_env = Dict(value_trait=Unicode(), help="Environment variables of the kernel ({NAME: value}).").tag(
        config=True)
    kernel_env_dirs = Dict(
        value_trait=Unicode(), help="Host folders bound read-only into the sandbox and named to the kernel by a "
        "variable ({NAME: folder}, relative to the course root); one that does not exist is skipped and its "
        "variable not set.",
    ).tag(config=True)

    @default("sandbox_executable")
    def _bwrap_on_this_machine(self):
        return os.environ.get("AUTOGRADER_BWRAP") or shutil.which("bwrap") or ""

    @validate("cell_timeout", "notebook_timeout", "check_timeout", "kernel_start_timeout", "cpu_seconds",
              "memory_mb", "nproc", "file_size_mb", "open_files", "home_mb", "output_bytes", "jobs")
    def _positive(self, proposal):
        if proposal.value <= 0:
            raise TraitError("%s must be positive, not %r" % (proposal.trait.name, proposal.value))
        return proposal.value

    @validate("proxy_cap")
    def _not_negative(self, proposal):
        if proposal.value < 0:
            raise TraitError("proxy_cap must be 0 or more, not %r" % proposal.value)
        return proposal.value

    @validate("similarity_threshold")
    def _fraction(self, proposal):
        if not 0.0 <= proposal.value <= 1.0:
            raise TraitError("similarity_threshold must be in [0, 1], not %r" % proposal.value)
        return proposal.value

    @validate("dependency_credit")
    def _credit(self, proposal):
        v = proposal.value
        if isinstance(v, str) and v in CREDIT_WORDS:
            return v
        try:
            x = float(v)
        except ValueError:
            x = -1.0
        if not 0.0 <= x <= 1.0:
            raise TraitError("dependency_credit must be full, partial, none or a number in [0, 1], not %r" % v)
        return str(v)

    @validate("due_dates")
    def _dates(self, proposal):
        from nbgrader.utils import parse_utc
        for chapter, when in proposal.value.items():
            try:
                parse_utc(when)
            except Exception:  # noqa: BLE001 - dateutil raises several kinds
                raise TraitError("due_dates[%r]: %r is not a time in nbgrader's format "
                                 "('2027-03-01 17:00:00 Europe/Paris')" % (chapter, when)) from None
        return proposal.value

    @validate("kernel_env", "kernel_env_dirs")
    def _not_the_sandbox_own(self, proposal):
        own = set(kernel_env("/home/student"))
        clash = sorted(set(proposal.value) & own)
        if clash:
            raise TraitError("%s may not set %s: the sandbox sets it" % (proposal.trait.name, ", ".join(clash)))
        return proposal.value

    def limits(self):
        """The :class:`sandbox.Limits` of every kernel."""
        return Limits(cpu_seconds=self.cpu_seconds, memory_bytes=self.memory_mb << 20, nproc=self.nproc,
                      fsize_bytes=self.file_size_mb << 20, nofile=self.open_files, home_bytes=self.home_mb << 20,
                      cell_timeout=self.cell_timeout, notebook_timeout=self.notebook_timeout,
                      check_timeout=self.check_timeout, output_bytes=self.output_bytes,
                      kernel_start_timeout=self.kernel_start_timeout)


@dataclasses.dataclass(frozen=True)
class Course:
    """An nbgrader course: its folders (from ``CourseDirectory``) and its whole configuration."""

    root: pathlib.Path
    solutions: pathlib.Path      # CourseDirectory.source_directory
    release: pathlib.Path        # CourseDirectory.release_directory
    autograded: pathlib.Path     # CourseDirectory.autograded_directory
    feedback: pathlib.Path       # CourseDirectory.feedback_directory
    course_id: str
    db_url: str                  # CourseDirectory.db_url (default ROOT/gradebook.db)
    penalty_method: str          # LateSubmissionPlugin.penalty_method: none or zero
    config: Config               # everything nbgrader_config.py set, for nbgrader's own API

    def path(self, folder: str) -> pathlib.Path:
        """A folder named in the configuration: relative ones are under the course root."""
        return (self.root / os.path.expanduser(folder)).resolve()


def find_course(course_dir=None) -> pathlib.Path:
    """The course folder: ``--course-dir``, else the working folder when it holds nbgrader_config.py,
    else this repository."""
    if course_dir:
        return pathlib.Path(course_dir).resolve()
    if (pathlib.Path.cwd() / CONFIG_FILE).is_file():
        return pathlib.Path.cwd().resolve()
    return pathlib.Path(__file__).resolve().parent.parent


def read_file(folder: pathlib.Path) -> Config:
    """The folder's nbgrader_config.py as a traitlets Config (empty when there is none)."""
    from traitlets.config.loader import ConfigFileNotFound, PyFileConfigLoader
    try:
        return PyFileConfigLoader(CONFIG_FILE, path=str(folder)).load_config()
    except ConfigFileNotFound:
        return Config()
    except Exception as exc:  # noqa: BLE001 - any error of the course's Python file
        raise ConfigError("%s does not load: %s: %s" % (pathlib.Path(folder) / CONFIG_FILE,
                                                        type(exc).__name__, exc)) from None


def _check_names(cfg: Config):
    known = set(Autograder.class_trait_names(config=True))
    for name in cfg.get("Autograder", {}):
        if name not in known:
            near = difflib.get_close_matches(name, sorted(known), n=1)
            raise ConfigError("c.Autograder.%s is not a setting of the grader%s" % (
                name, " (did you mean %s?)" % near[0] if near else ""))


def settings(cfg: Config, overrides=None) -> Autograder:
    """:class:`Autograder` from the file's ``c.Autograder`` with ``overrides`` (the flags given) on top."""
    cfg = copy.deepcopy(cfg)
    if overrides:
        cfg.merge(Config({"Autograder": dict(overrides)}))
    _check_names(cfg)
    try:
        return Autograder(config=cfg)
    except TraitError as exc:
        raise ConfigError("invalid setting: %s (from c.Autograder in %s or a command-line flag)"
                          % (exc, CONFIG_FILE)) from None


def course(folder: pathlib.Path, cfg: Config) -> Course:
    """The course's folders from nbgrader's ``CourseDirectory``; the folder given is its root."""
    from nbgrader.coursedir import CourseDirectory
    cfg = copy.deepcopy(cfg)
    cfg.CourseDirectory.root = str(folder)
    cd = CourseDirectory(config=cfg)
    root = pathlib.Path(cd.root)
    method = cfg.get("LateSubmissionPlugin", {}).get("penalty_method", "none")
    return Course(root=root, solutions=root / cd.source_directory, release=root / cd.release_directory,
                  autograded=root / cd.autograded_directory, feedback=root / cd.feedback_directory,
                  course_id=cd.course_id or "default_course", db_url=cd.db_url,
                  penalty_method=method if method in ("none", "zero") else "none", config=cfg)


def load(course_dir=None, overrides=None) -> tuple[Course, Autograder]:
    """Read the course's nbgrader_config.py once: (its course, the grader's settings)."""
    folder = find_course(course_dir)
    cfg = read_file(folder)
    return course(folder, cfg), settings(cfg, overrides)
