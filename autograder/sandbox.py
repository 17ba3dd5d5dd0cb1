"""Run a Jupyter kernel inside a bubblewrap sandbox with resource caps.

The kernel runs as an unprivileged uid (one per worker slot), in fresh user,
pid, network, ipc, uts and cgroup namespaces (``bwrap --unshare-all``: no
network at all), with a root filesystem that holds only:

* ``/usr`` (system libraries), read-only, and /proc, /dev minimal;
* the Python installation and the virtual environment, read-only, bound from
  file descriptors the (root) launcher opened, so that the unprivileged kernel
  can use an interpreter that lives under a private directory such as /root;
* the course's helper packages at /opt/course (this course: ``camgeo/``) and its
  data folders, read-only, as ``c.Autograder`` configures them (:mod:`autograder.config`);
* a size-capped tmpfs HOME holding a copy of the submission's folder;
* the directory with the ZeroMQ ipc sockets (the only host path it can write).

Caps (``setrlimit`` in the launcher, inherited by bwrap and the kernel):
address space, CPU seconds, number of processes, file size, open files, no
core dumps.  Wall-time limits per cell and per notebook are enforced by the
executor (:mod:`autograder.execute`).
"""
from __future__ import annotations

import dataclasses
import json
import os
import pathlib
import shutil
import subprocess
import sys

# AUTOGRADER_BWRAP overrides where bubblewrap is (tests use it to simulate its absence)
BWRAP = os.environ.get("AUTOGRADER_BWRAP") or shutil.which("bwrap")
BASE_UID = 61000


@dataclasses.dataclass
class Limits:
    cpu_seconds: int = 300           # RLIMIT_CPU of each kernel process
    memory_bytes: int = 4 << 30      # RLIMIT_AS (address space)
    nproc: int = 96                  # RLIMIT_NPROC (threads count too)
    fsize_bytes: int = 64 << 20      # RLIMIT_FSIZE
    nofile: int = 256                # RLIMIT_NOFILE
    home_bytes: int = 256 << 20      # tmpfs size of the kernel's HOME
    cell_timeout: float = 60.0       # wall seconds per notebook cell
    notebook_timeout: float = 300.0  # wall seconds for the whole notebook
    check_timeout: float = 30.0      # wall seconds per trusted check (all its cases)
    output_bytes: int = 1 << 20      # output kept per cell; the rest is dropped
    kernel_start_timeout: float = 60.0

    def as_dict(self):
        return dataclasses.asdict(self)


def python_roots():
    """Directories the kernel's interpreter needs: prefix(es) of the interpreter and venv."""
    roots = {pathlib.Path(sys.prefix).resolve(), pathlib.Path(sys.base_prefix).resolve(),
             pathlib.Path(sys.exec_prefix).resolve(), pathlib.Path(sys.base_exec_prefix).resolve()}
    exe = pathlib.Path(sys.executable)
    # the venv's python is a symlink into the base installation
    try:
        roots.add(exe.resolve().parent.parent)
    except OSError:
        pass
    out = []
    for r in sorted(roots, key=lambda p: len(str(p))):
        if str(r).startswith("/usr") or r == pathlib.Path("/"):
            continue
        if any(str(r).startswith(str(o) + "/") for o in out):
            continue
        out.append(r)
    return out


HELPERS_MOUNT = "/opt/course"   # where the course's helper packages appear; on the kernel's PYTHONPATH


def default_ro_binds(helper_packages=(), data_dirs=()):
    """(source, dest) read-only binds: the Python installation, the course's helper packages
    (``c.Autograder.helper_packages``) and data folders; none of the course's by default."""
    binds = [(str(p), str(p)) for p in python_roots()]
    for pkg in map(pathlib.Path, helper_packages):
        real = str(pkg.resolve())
        binds.append((real, "%s/%s" % (HELPERS_MOUNT, pkg.name)))
        # an editable install of the package points at its real path: bind it there as well
        binds.append((real, real))
    for d in data_dirs:
        if d and pathlib.Path(d).is_dir():
            binds.append((str(pathlib.Path(d).resolve()), str(pathlib.Path(d).resolve())))
    seen, out = set(), []
    for b in binds:
        if b[1] not in seen:
            seen.add(b[1])
            out.append(b)
    return out


_AVAILABLE = None


def available() -> tuple[bool, str]:
    """Whether bubblewrap works here as an unprivileged user; (ok, reason)."""
    global _AVAILABLE
    if _AVAILABLE is not None:
        return _AVAILABLE
    if BWRAP is None or not os.access(BWRAP, os.X_OK):
        _AVAILABLE = (False, "bubblewrap (bwrap) is not installed: apt-get install -y bubblewrap")
        return _AVAILABLE
    if os.geteuid() != 0:
        # without root we cannot switch to a dedicated uid; still sandboxed by namespaces
        pass
    try:
        r = run_sandboxed([sys.executable, "-c", "import sys"], BASE_UID,
                          [(str(p), str(p)) for p in python_roots()], kernel_env("/home/student"),
                          Limits().as_dict(), timeout=30)
        ok = r.returncode == 0
        _AVAILABLE = (ok, "" if ok else "bubblewrap does not work here: %s" % (r.stderr.strip()[-300:]))
    except Exception as exc:  # noqa: BLE001
        _AVAILABLE = (False, "bubblewrap does not work here: %s" % exc)
    return _AVAILABLE


def run_sandboxed(argv, uid, binds, env, limits: dict, files=(), timeout=60) -> subprocess.CompletedProcess:
    """Run ``argv`` (trusted code: a probe, the font-list builder) through the launcher, in a
    sandbox with these binds, environment and limits; its output captured as text."""
    import tempfile
    tmp = tempfile.mkdtemp(prefix="ag-probe-")
    try:
        os.chmod(tmp, 0o711)
        cfg = {"uid": uid, "binds": [list(b) for b in binds], "limits": dict(limits),
               "files": [list(f) for f in files], "mnt": os.path.join(tmp, "mnt"), "argv": list(argv), "env": env}
        return subprocess.run([sys.executable, "-m", "autograder.launch", json.dumps(cfg)], capture_output=True,
                              text=True, timeout=timeout, cwd=tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _process_folder(prefix: str) -> str:
    """A folder of this process's own, removed when it exits (a forked pool worker skips atexit:
    multiprocessing's finaliser runs there too)."""
    import tempfile
    from multiprocessing import util as mp_util
    tmp = tempfile.mkdtemp(prefix=prefix)
    mp_util.Finalize(None, shutil.rmtree, args=(tmp,), kwargs={"ignore_errors": True}, exitpriority=1)
    os.chmod(tmp, 0o711)
    return tmp


def use_bwrap(path):
    """Grade with this bubblewrap (``c.Autograder.sandbox_executable``); the launchers this process
    starts read it from the environment."""
    global BWRAP, _AVAILABLE
    if path and path != BWRAP:
        BWRAP, _AVAILABLE = path, None
        os.environ["AUTOGRADER_BWRAP"] = path


def bwrap_argv(cfg: dict, fds: dict) -> list:
    """The bwrap command line for a launcher config; ``fds`` maps bind sources to open fds."""
    lim = cfg["limits"]
    home = cfg.get("home", "/home/student")
    a = [BWRAP, "--unshare-all", "--die-with-parent", "--new-session", "--clearenv",
         "--ro-bind", "/usr", "/usr",
         "--symlink", "usr/lib", "/lib", "--symlink", "usr/lib64", "/lib64",
         "--symlink", "usr/bin", "/bin", "--symlink", "usr/sbin", "/sbin",
         "--proc", "/proc", "--dev", "/dev",
         "--tmpfs", "/tmp", "--dir", "/etc"]
    for f in ("/etc/ld.so.cache", "/etc/localtime", "/etc/nsswitch.conf"):
        if os.path.exists(f):
            a += ["--ro-bind", f, f]
    a += ["--size", str(int(lim["home_bytes"])), "--tmpfs", "/home",
          "--dir", home, "--dir", cfg.get("cwd", home)]
    for src, dest in cfg["binds"]:
        a += ["--ro-bind", src, dest]
    for src, dest in cfg.get("rw_binds", []):
        a += ["--bind", src, dest]
    for src, dest in cfg.get("files", []):
        a += ["--file", str(fds[src]), dest]
    a += ["--chdir", cfg.get("cwd", home)]
    for k, v in cfg.get("env", {}).items():
        a += ["--setenv", k, v]
    a += ["--"] + list(cfg["argv"])
    return a


def kernel_env(home: str, extra=None) -> dict:
    env = {
        "HOME": home, "PATH": "%s:/usr/bin:/bin" % os.path.dirname(sys.executable),
        "LANG": "C.UTF-8", "MPLBACKEND": "Agg", "MPLCONFIGDIR": home + "/.mpl",
        "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
        "NUMEXPR_NUM_THREADS": "1", "PYTHONNOUSERSITE": "1", "PYTHONDONTWRITEBYTECODE": "1",
        "PYTHONPATH": HELPERS_MOUNT, "IPYTHONDIR": home + "/.ipython",
        "JUPYTER_PLATFORM_DIRS": "1", "TMPDIR": "/tmp",
    }
    for k in ("VIRTUAL_ENV",):
        if k in os.environ:
            env[k] = os.environ[k]
    env.update(extra or {})
    return env


# ------------------------------------------------------------------ matplotlib's font list
# Every sandboxed kernel has a fresh HOME, so matplotlib would build its font list (a scan of
# every font file) again at each notebook's first plot import: about a quarter of a second of
# each submission. It is built once per process instead, by trusted code in a sandbox with the
# kernels' binds and environment (so the font paths in it are the ones a kernel sees), and a
# copy goes into each kernel's MPLCONFIGDIR (``files`` of the launcher: a writable copy, which
# matplotlib may rebuild as it pleases). No matplotlib in the environment: no file, no harm.
_FONT_LIST_CODE = r'''
import json, os, sys
import matplotlib
import matplotlib.font_manager  # noqa: F401 - builds the list, as a notebook's first plot import would
d = matplotlib.get_cachedir()
names = sorted(n for n in os.listdir(d) if n.startswith("fontlist-v") and n.endswith(".json"))
if names:
    with open(os.path.join(d, names[-1]), encoding="utf-8") as f:
        sys.stdout.write(json.dumps({"name": names[-1], "text": f.read()}))
'''
_FONT_LISTS: dict = {}


def font_list_files(uid: int, binds, env: dict, limits: dict) -> list:
    """[(host file, path in the sandbox)]: matplotlib's font list for a kernel with these binds and
    environment, built on the first call of this process for them; [] when it cannot be built."""
    dest_dir = env.get("MPLCONFIGDIR")
    if not dest_dir:
        return []
    key = (os.getpid(), json.dumps([binds, env], sort_keys=True, default=str))
    if key not in _FONT_LISTS:
        _FONT_LISTS[key] = _build_font_list(uid, binds, env, limits, dest_dir)
    return list(_FONT_LISTS[key])


def _build_font_list(uid, binds, env, limits, dest_dir) -> list:
    import re
    try:
        r = run_sandboxed([sys.executable, "-c", _FONT_LIST_CODE], uid, binds, env, limits)
        built = json.loads(r.stdout) if r.returncode == 0 and r.stdout.strip() else {}
        name, text = built.get("name", ""), built.get("text", "")
        if not re.fullmatch(r"fontlist-v[\w.]+\.json", name):
            return []
        json.loads(text)
    except (OSError, ValueError, subprocess.SubprocessError, AttributeError):
        return []
    tmp = _process_folder("ag-fonts-")
    path = os.path.join(tmp, name)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    os.chmod(path, 0o644)
    return [(path, "%s/%s" % (dest_dir.rstrip("/"), name))]


# ------------------------------------------------------------------ fontconfig
# The sandbox's /etc has no fonts.conf: the grader writes one, with a prebuilt cache, and binds
# the folder read-only at /etc/fonts, so that plots draw text without "Fontconfig error" lines.
FONTS_CONF = """<?xml version="1.0"?>
<!DOCTYPE fontconfig SYSTEM "urn:fontconfig:fonts.dtd">
<!-- written by the autograder: fonts for the kernel's sandbox, whose /etc has no fonts.conf -->
<fontconfig>
  <dir>/usr/share/fonts</dir>
  <cachedir>%s</cachedir>
</fontconfig>
"""
FONTS_MOUNT = "/etc/fonts"


def fontconfig_dir(d: pathlib.Path):
    """(bind list, env) of folder ``d``, filled with fonts.conf and a prebuilt cache for the sandbox."""
    d = pathlib.Path(d)
    cache = d / "cache"
    cache.mkdir(parents=True, exist_ok=True)
    conf = d / "fonts.conf"
    conf.write_text(FONTS_CONF % (FONTS_MOUNT + "/cache"))
    fc = shutil.which("fc-cache")
    if fc and not any(cache.iterdir()):
        host = d / "build.conf"
        host.write_text(FONTS_CONF % cache)
        subprocess.run([fc, "-s"], env=dict(os.environ, FONTCONFIG_FILE=str(host)), capture_output=True, timeout=120)
    for p in [d] + list(d.rglob("*")):
        os.chmod(p, 0o755 if p.is_dir() else 0o644)
    return [(str(d), FONTS_MOUNT)], {"FONTCONFIG_FILE": FONTS_MOUNT + "/fonts.conf", "FONTCONFIG_PATH": FONTS_MOUNT}


_LOCAL_FONTCONFIG: dict = {}


def binds_on_this_machine(binds) -> list:
    """``binds`` for a worker on another machine: the fontconfig folder the grading machine wrote
    in its results folder is not there, so this process writes its own (once) and binds that.
    Every other bind must exist at the same path (the course checkout and its environment)."""
    out = []
    for src, dest in binds:
        if dest == FONTS_MOUNT and not os.path.isdir(src):
            if os.getpid() not in _LOCAL_FONTCONFIG:
                folder = pathlib.Path(_process_folder("ag-fontconfig-")) / "fontconfig"
                _LOCAL_FONTCONFIG[os.getpid()] = fontconfig_dir(folder)[0][0][0]
            src = _LOCAL_FONTCONFIG[os.getpid()]
        out.append((src, dest))
    return out
