"""Launcher run by the grader (as root or the instructor) that execs bubblewrap.

``python -m autograder.launch CONFIG_JSON [CONNECTION_FILE]``: while still
privileged, makes the bind sources reachable (private mount namespace), opens
the files to copy into the sandbox, makes the connection
file readable by the sandbox uid, sets the resource limits, drops to the
sandbox uid (when root), and execs bwrap.  ``{connection_file}`` in the config's
argv is replaced by CONNECTION_FILE.
"""
import ctypes
import json
import os
import resource
import signal
import sys

from autograder.sandbox import BWRAP, bwrap_argv


MS_BIND, MS_REC, MS_PRIVATE = 4096, 16384, 1 << 18
CLONE_NEWNS = 0x00020000
PR_SET_PDEATHSIG = 1


def _die_with_parent(parent):
    """SIGKILL this process (and bwrap, which it becomes) when the grading process dies.

    bwrap's own --die-with-parent is set only once it runs: a grader killed while this
    launcher prepares (a kernel started ahead, a worker killed mid-run) would otherwise leave
    a kernel behind. Set after the uid change, which clears it; exec keeps it.
    """
    ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    if parent and os.getppid() != parent:
        os._exit(1)


def _private_binds(cfg):
    """Make every bind source reachable by the unprivileged sandbox uid.

    The Python installation may live under a directory the sandbox uid cannot
    traverse (/root/.pyenv): in a private mount namespace of this launcher
    (the host's mount table is untouched) each source is bind-mounted onto
    ``cfg["mnt"]/<n>``, a path the uid can reach, and bwrap binds from there.
    """
    libc = ctypes.CDLL(None, use_errno=True)
    libc.mount.argtypes = [ctypes.c_char_p, ctypes.c_char_p, ctypes.c_char_p, ctypes.c_ulong, ctypes.c_void_p]
    if libc.unshare(CLONE_NEWNS) != 0:
        raise OSError(ctypes.get_errno(), "unshare(CLONE_NEWNS) failed")
    if libc.mount(b"none", b"/", None, MS_REC | MS_PRIVATE, None) != 0:
        raise OSError(ctypes.get_errno(), "making / private failed")
    mnt = cfg["mnt"]
    os.makedirs(mnt, mode=0o755, exist_ok=True)
    new, done = [], {}
    for src, dest in cfg["binds"]:
        if src not in done:
            target = os.path.join(mnt, str(len(done)))
            os.mkdir(target, 0o755)
            if libc.mount(src.encode(), target.encode(), None, MS_BIND | MS_REC, None) != 0:
                raise OSError(ctypes.get_errno(), "bind mount of %s failed" % src)
            done[src] = target
        new.append((done[src], dest))
    cfg["binds"] = new


def main(argv):
    cfg = json.loads(argv[0])
    conn = argv[1] if len(argv) > 1 else None
    if conn:
        cfg["argv"] = [conn if x == "{connection_file}" else x for x in cfg["argv"]]
    uid = int(cfg["uid"])
    fds = {}
    if os.geteuid() == 0 and cfg.get("mnt"):
        _private_binds(cfg)
    for src, _dest in cfg.get("files", []):
        if src not in fds:
            fds[src] = os.open(src, os.O_RDONLY | os.O_CLOEXEC)
    for fd in fds.values():
        os.set_inheritable(fd, True)
    if os.geteuid() == 0:
        for path in cfg.get("chown", []) + ([conn] if conn else []):
            os.chown(path, uid, uid)
    lim = cfg["limits"]
    caps = [(resource.RLIMIT_AS, lim["memory_bytes"]), (resource.RLIMIT_CPU, lim["cpu_seconds"]),
            (resource.RLIMIT_FSIZE, lim["fsize_bytes"]), (resource.RLIMIT_NOFILE, lim["nofile"]),
            (resource.RLIMIT_CORE, 0)]
    if os.geteuid() == 0:
        os.setgroups([])
        os.setgid(uid)
        os.setuid(uid)
        # counted per uid: meaningful only for the dedicated sandbox uid
        caps.append((resource.RLIMIT_NPROC, lim["nproc"]))
    for what, value in caps:
        resource.setrlimit(what, (int(value), int(value)))
    _die_with_parent(cfg.get("parent"))
    args = bwrap_argv(cfg, fds)
    os.execv(BWRAP, args)


if __name__ == "__main__":
    main(sys.argv[1:])
