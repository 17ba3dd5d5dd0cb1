"""Run-time enforcement of an exercise's forbidden calls, inside the student's kernel.

Self-contained (standard library only): the harness sends this source into the kernel,
as it does :mod:`autograder.wire`.  For the duration of one trusted check,
:class:`Guard` makes every path to a forbidden callable or module fail the check:

1. **References are swapped.** Every dict, list, closure cell and default-argument tuple
   that the garbage collector knows to hold a forbidden object (module dictionaries of the
   library and of the notebook, ``builtins``, ``sys.modules``, instance and class
   dictionaries, lists of saved functions...) gets a tripwire in its place.  So a computed
   name, ``getattr``, ``vars(module)``, ``module.__dict__[...]``, ``operator.attrgetter``,
   ``eval`` of decoded text and references saved at import time all reach the tripwire.
2. **Forbidden modules are unimportable.** Their entries in ``sys.modules`` are swapped
   for tripwire modules and a finder first on ``sys.meta_path`` refuses them, so
   ``importlib.import_module``, ``__import__`` and a deleted-then-reimported module fail.
3. **Calls are watched.** A profile function (``sys.setprofile``) sees every call made from
   Python code: a C function with the forbidden one's name and docstring (a copy made by
   reloading the extension module), a Python frame running the forbidden function's code,
   or any code of a forbidden module's files fires the tripwire, whatever reference led
   there.  Calls that switch the monitor off (``sys.setprofile``, ``sys.settrace``,
   ``threading.setprofile``) fire it too.
4. **Held references are found.** Objects the student's function can reach (the globals
   its code names, closures, defaults, ``functools.partial``, bound methods, containers,
   instances of the notebook's classes) are searched, by identity, for forbidden objects
   left in places that cannot be swapped (a tuple, a partial, an instance of a forbidden
   class); one found fires.

A library may use a forbidden function internally on the student's behalf (NumPy's
``matrix_power`` calls ``inv``, the course's ``camgeo.scenes`` uses scipy's ``Rotation``): a
call is *internal*, and allowed, when the calling frame is code of an installed module (a
file under the interpreter's prefix or in a folder the kernel cannot write, run in that
module's own namespace) whose code names the forbidden object, as ``inv(a)`` or
``cv2.Rodrigues(r)`` do, or when it comes from within a forbidden module whose entry was
judged already; a library trampoline handed the function as an argument
(``np.apply_along_axis(np.cross, ...)``, ``map``) does not name it, so it fires.

Limits: code the student compiles under a library's file name and runs in that library
module's own namespace passes for library code; an allowed function that computes the
same thing (``np.linalg.matrix_power(A, -1)`` for ``inv``) is not a forbidden call (forbid
it too if it matters); interpreter state changed through ``ctypes`` is out of reach.

Everything is restored when the check ends.  What a tripwire fired is recorded even if
the student's code catches the exception: an attempt is a use.
"""
import gc as _gc
import os as _os
import sys as _sys
import types as _types

_PREFIXES = tuple(sorted({_os.path.realpath(p) + _os.sep for p in (
    _sys.prefix, _sys.base_prefix, _sys.exec_prefix, _sys.base_exec_prefix)}))
_FUNCS = (_types.FunctionType, _types.BuiltinFunctionType, type)


class ForbiddenCallError(RuntimeError):
    """Raised by a tripwire: the exercise's check forbids this call."""


def _library_roots():
    """The interpreter's prefixes and the read-only folders on sys.path (in the sandbox: the
    course's shared package camgeo), whose code the student cannot have written."""
    roots = set(_PREFIXES)
    for p in _sys.path:
        try:
            if p and _os.path.isdir(p) and not _os.access(p, _os.W_OK):
                roots.add(_os.path.realpath(p) + _os.sep)
        except (OSError, TypeError, ValueError):
            pass
    return tuple(sorted(roots))


_ROOTS = [_PREFIXES]


def _is_library_frame(frame):
    """Code of an installed module, run in that module's own namespace."""
    if frame is None:
        return False
    g = frame.f_globals
    name = g.get("__name__")
    mod = _sys.modules.get(name) if isinstance(name, str) else None
    if mod is None or name == "__main__" or getattr(mod, "__dict__", None) is not g:
        return False
    f = getattr(mod, "__file__", None)
    fn = frame.f_code.co_filename
    if not isinstance(f, str) or not fn:
        return False
    rf = _os.path.realpath(fn)
    if not _os.path.isfile(rf):
        return False
    if rf.startswith(_ROOTS[0]):
        return True
    d = _os.path.dirname(rf)
    ro = _READONLY.get(d)
    if ro is None:
        ro = _READONLY[d] = not _os.access(d, _os.W_OK) and not _os.access(rf, _os.W_OK)
    return ro


_READONLY = {}   # folder -> whether the kernel cannot write there (the course's shared package)


class _TripMixin:
    pass


def _trip_callable(guard, name, orig, names):
    class Tripwire(_TripMixin):
        __slots__ = ()

        def __call__(self, *a, **k):
            if not guard._armed or guard._internal(_sys._getframe(1), names):
                return orig(*a, **k)
            guard.fire(name)
            raise ForbiddenCallError("%s is forbidden in this exercise" % name)

        def __getattr__(self, attr):
            if not guard._armed or guard._internal(_sys._getframe(1), names):
                return getattr(orig, attr)
            guard.fire(name)
            raise ForbiddenCallError("%s is forbidden in this exercise" % name)

        def __repr__(self):
            return "<tripwire for %s>" % name

    Tripwire.__name__ = Tripwire.__qualname__ = "Tripwire"
    t = Tripwire()
    _ORIG[id(t)] = (t, orig)
    return t


_ORIG = {}   # id(tripwire) -> (tripwire, what it stands for), across checks


def _trip_module(guard, name, orig, names):
    class TripModule(_types.ModuleType, _TripMixin):
        def __getattr__(self, attr):
            if attr.startswith("__") and attr.endswith("__"):
                raise AttributeError(attr)
            if not guard._armed or guard._internal(_sys._getframe(1), names):
                return getattr(orig, attr)
            guard.fire(name if not attr else "%s.%s" % (name, attr))
            raise ForbiddenCallError("%s is forbidden in this exercise" % name)

    m = TripModule(orig.__name__)
    _ORIG[id(m)] = (m, orig)
    return m


class _Blocker:
    """A finder first on sys.meta_path that refuses the forbidden modules."""

    def __init__(self, guard, names):
        self.guard, self.names = guard, tuple(names)

    def find_spec(self, fullname, path=None, target=None):
        for n in self.names:
            if fullname == n or fullname.startswith(n + "."):
                self.guard.fire(n)
                raise ImportError("%s is forbidden in this exercise" % n)
        return None

    def find_module(self, fullname, path=None):  # pragma: no cover - old protocol
        self.find_spec(fullname, path)
        return None


def resolve(dotted):
    """(object, is_module) for a dotted name, importing its longest module prefix; None if absent."""
    import importlib
    parts = dotted.split(".")
    for i in range(len(parts), 0, -1):
        modname = ".".join(parts[:i])
        try:
            obj = importlib.import_module(modname)
        except Exception:  # noqa: BLE001 - not a module: try a shorter prefix
            continue
        try:
            for p in parts[i:]:
                obj = getattr(obj, p)
        except AttributeError:
            return None
        return obj, isinstance(obj, _types.ModuleType)
    return None


class Guard:
    """Arm with ``with Guard(forbid) as g:``; ``g.fired`` lists what fired, ``g.problems()``
    what was tampered with."""

    def __init__(self, forbid, function=None):
        self.forbid = tuple(forbid)
        self.function = function
        self.fired = []
        self.unarmed = []
        self._armed = False
        self._swaps = []          # (kind, holder, key, original, tripwire)
        self._targets = {}        # id -> (object, forbidden name)
        self._trips = {}          # id(original) -> tripwire
        self._c_keys = {}         # (qualname, doc) -> name, for C functions (reload-proof)
        self._codes = {}          # code key -> name, for Python functions
        self._code_ids = {}       # code object -> name
        self._dirs = ()           # (path prefix, name) of forbidden modules' files
        self._module_names = []
        self._names = {}          # id(original) -> names under which code may call it
        self._blocker = None
        self._prev_profile = None
        self._threading = None
        self._mods = {}

    # -------------------------------------------------------------- bookkeeping
    def fire(self, name):
        if name not in self.fired:
            self.fired.append(name)

    def _internal(self, frame, names):
        if self._dirs and self._inside_forbidden(frame):
            return True   # a forbidden module using its own parts: its entry point was judged
        if not _is_library_frame(frame):
            return False
        co = frame.f_code.co_names
        return any(n in co for n in names)

    # ----------------------------------------------------------------- targets
    def _collect(self):
        for dotted in self.forbid:
            r = resolve(dotted)
            if r is None:
                self.unarmed.append(dotted)
                continue
            obj, is_module = r
            if is_module:
                base = obj.__name__
                self._module_names.append(dotted)
                if base != dotted:
                    self._module_names.append(base)
                mods = [(k, m) for k, m in list(_sys.modules.items())
                        if isinstance(m, _types.ModuleType) and (k == base or k.startswith(base + "."))]
                dirs = []
                for k, m in mods:
                    self._add(m, dotted if k == base else "%s%s" % (dotted, k[len(base):]))
                    f = getattr(m, "__file__", None)
                    if isinstance(f, str):
                        d = _os.path.dirname(f) + _os.sep if hasattr(m, "__path__") else f
                        dirs.append((d, dotted))
                        real = _os.path.realpath(d.rstrip(_os.sep)) + (_os.sep if d.endswith(_os.sep) else "")
                        dirs.append((real, dotted))
                    for v in list(vars(m).values()):
                        mod = getattr(v, "__module__", None)
                        if isinstance(v, _FUNCS) and isinstance(mod, str) and (
                                mod == base or mod.startswith(base + ".")):
                            self._add(v, "%s.%s" % (dotted, getattr(v, "__qualname__", "?")))
                self._dirs += tuple(dirs)
            else:
                self._add(obj, dotted)

    def _add(self, obj, name):
        if id(obj) in self._targets:
            return
        if isinstance(obj, _TripMixin):
            # left behind by an earlier check (a module re-imported then): watched and swapped
            # like the original, which is watched too
            self._targets[id(obj)] = (obj, name)
            self._names[id(obj)] = {name.rsplit(".", 1)[-1]}
            real = _ORIG.get(id(obj), (None, None))[1]
            if real is not None and not isinstance(real, _TripMixin):
                self._add(real, name)
            return
        self._targets[id(obj)] = (obj, name)
        short = name.rsplit(".", 1)[-1]
        self._names[id(obj)] = {short, getattr(obj, "__name__", short) or short}
        if isinstance(obj, _types.BuiltinFunctionType):
            self._c_keys[(obj.__qualname__, obj.__doc__)] = name
        for fn in (obj, getattr(obj, "_implementation", None), getattr(obj, "__wrapped__", None)):
            code = getattr(fn, "__code__", None)   # NumPy's dispatchers wrap a Python function
            if isinstance(code, _types.CodeType):
                self._add_code(code, name)
        if isinstance(obj, type):
            for v in vars(obj).values():
                c = getattr(getattr(v, "__func__", v), "__code__", None)
                if isinstance(c, _types.CodeType):
                    self._add_code(c, name)

    def _add_code(self, code, name):
        # a code object from a real file is known by its place (a reloaded module makes new
        # code objects at the same place); one made from a string (a namedtuple's __new__,
        # "<string>" line 1, like every other) only by identity
        self._code_ids[code] = name
        if _os.path.isfile(code.co_filename):
            self._codes[(code.co_filename, code.co_name, code.co_firstlineno)] = name

    # ------------------------------------------------------------------- swaps
    def _trip_for(self, obj):
        t = self._trips.get(id(obj))
        if t is None:
            _o, name = self._targets[id(obj)]
            names = self._names[id(obj)]
            t = _trip_module(self, name, obj, names) if isinstance(obj, _types.ModuleType) else \
                _trip_callable(self, name, obj, names)
            self._trips[id(obj)] = t
        return t

    def _swap_all(self):
        # what a forbidden module defines (its classes, their methods) is watched by the profile
        # and by held(); swapping the module objects and the named functions is enough to turn
        # every lookup through a module into a tripwire, and keeps the heap scan short
        objs = [o for o, n in self._targets.values() if n in self.forbid or isinstance(o, _types.ModuleType)]
        if not objs:
            return
        mine = {id(self._targets), id(self._swaps), id(self._trips), id(self.__dict__), id(objs)}
        mine.update(id(t) for t in self._targets.values())
        mine.update(id(t) for t in _ORIG.values())
        frame = _sys._getframe()
        tuples, dicts = [], []
        for holder in _gc.get_referrers(*objs):
            if id(holder) in mine or holder is frame or isinstance(holder, _types.FrameType):
                continue
            if isinstance(holder, dict):
                dicts.append(holder)
            elif isinstance(holder, list):
                for i, v in enumerate(holder):
                    if id(v) in self._targets and v is self._targets[id(v)][0]:
                        t = self._trip_for(v)
                        holder[i] = t
                        self._swaps.append(("list", holder, i, v, t))
            elif isinstance(holder, _types.CellType):
                try:
                    v = holder.cell_contents
                except ValueError:
                    continue
                if id(v) in self._targets:
                    t = self._trip_for(v)
                    holder.cell_contents = t
                    self._swaps.append(("cell", holder, None, v, t))
            elif isinstance(holder, tuple):
                tuples.append(holder)
        del objs
        # a class's own dictionary must be changed through setattr (the type caches lookups);
        # only a dict with a "__module__" key that is no module's namespace can be one
        owners = {}
        maybe = [d for d in dicts if "__module__" in d and not _is_module_dict(d)]
        if maybe:
            for owner in _gc.get_referrers(*maybe):
                if isinstance(owner, type):
                    for d in maybe:
                        if _owns(owner, d):
                            owners[id(d)] = owner
        for d in dicts:
            for k, v in list(d.items()):
                if id(v) in self._targets and v is self._targets[id(v)][0]:
                    t = self._trip_for(v)
                    owner = owners.get(id(d))
                    if owner is not None and isinstance(k, str):
                        try:
                            setattr(owner, k, t)
                            self._swaps.append(("attr", owner, k, v, t))
                        except (TypeError, AttributeError):
                            pass
                        continue
                    d[k] = t
                    self._swaps.append(("dict", d, k, v, t))
                    if isinstance(k, str) and _is_module_dict(d):
                        self._names[id(v)].add(k)   # the name a library's code calls it by
        if tuples:
            ids = {id(t) for t in tuples}
            for fn in _gc.get_referrers(*tuples):
                if isinstance(fn, _types.FunctionType) and id(fn.__defaults__) in ids:
                    old = fn.__defaults__
                    new = tuple(self._trip_for(v) if id(v) in self._targets else v for v in old)
                    fn.__defaults__ = new
                    self._swaps.append(("defaults", fn, None, old, new))

    def _unswap(self):
        for kind, holder, key, orig, trip in reversed(self._swaps):
            try:
                if kind == "dict":
                    if holder.get(key) is trip:
                        holder[key] = orig
                elif kind == "attr":
                    setattr(holder, key, orig)
                elif kind == "list":
                    if key < len(holder) and holder[key] is trip:
                        holder[key] = orig
                    elif trip in holder:
                        holder[holder.index(trip)] = orig
                elif kind == "cell":
                    holder.cell_contents = orig
                elif kind == "defaults":
                    holder.__defaults__ = orig
            except Exception:  # noqa: BLE001 - restore what can be restored
                pass
        self._swaps = []
        # tripwires copied into a module imported during the check (from an extension's saved
        # dictionary) are put back too; any other copy left behind is harmless: a tripwire
        # whose guard is disarmed passes every call through
        back = {id(t): self._targets[i][0] for i, t in self._trips.items()}
        changed = {k: id(v) for k, v in list(_sys.modules.items())} != self._mods
        trips = list(self._trips.values()) if changed else []
        if trips:
            for holder in _gc.get_referrers(*trips):
                try:
                    if isinstance(holder, dict) and holder is not self._trips:
                        for k, v in list(holder.items()):
                            if id(v) in back:
                                holder[k] = back[id(v)]
                    elif isinstance(holder, list) and holder is not trips:
                        for i, v in enumerate(holder):
                            if id(v) in back:
                                holder[i] = back[id(v)]
                    elif isinstance(holder, _types.CellType) and id(holder.cell_contents) in back:
                        holder.cell_contents = back[id(holder.cell_contents)]
                except Exception:  # noqa: BLE001
                    pass

    # ----------------------------------------------------------------- monitor
    def _inside_forbidden(self, frame, depth=64):
        """Whether a forbidden module's code is on the stack below ``frame`` (inclusive)."""
        while frame is not None and depth > 0:
            if self._in_dirs(frame.f_code.co_filename):
                return True
            frame, depth = frame.f_back, depth - 1
        return False

    def _in_dirs(self, fn):
        for d, n in self._dirs:
            if fn == d or (d.endswith(_os.sep) and fn.startswith(d)):
                return n
        return None

    def _profile(self, frame, event, arg):
        if event == "c_call":
            if frame.f_code in _OWN_CODES:
                return   # the guard's own calls, or a tripwire that judged the call internal
            t = self._targets.get(id(arg))
            name = t[1] if t is not None and t[0] is arg else None
            if name is None and isinstance(arg, _types.BuiltinFunctionType):
                name = self._c_keys.get((arg.__qualname__, arg.__doc__))
                if name is None and self._watch_off(arg):
                    self.fire("a change of the grader's call monitor (%s)" % arg.__qualname__)
                    return
                if name is None and self._module_names:
                    mod = getattr(arg, "__module__", None) or getattr(getattr(arg, "__self__", None), "__name__", None)
                    if isinstance(mod, str):
                        for n in self._module_names:
                            if mod == n or mod.startswith(n + "."):
                                name = "%s.%s" % (n, arg.__qualname__)
                                break
            if name is not None and self._dirs and self._inside_forbidden(frame):
                return   # called from within a forbidden module: its entry point was judged already
            if name is not None and not self._internal(frame, {name.rsplit(".", 1)[-1]}):
                self.fire(name)
        elif event == "call":
            code = frame.f_code
            name = self._code_ids.get(code) or self._codes.get((code.co_filename, code.co_name, code.co_firstlineno))
            if name is None and self._dirs:
                name = self._in_dirs(code.co_filename)
            if name is not None:
                back = frame.f_back
                if back is not None and (back.f_code in _OWN_CODES or (self._dirs and self._inside_forbidden(back))):
                    return   # through a tripwire that judged the call internal, or from within a
                    # forbidden module (its entry point was judged already)
                if not self._internal(back, {code.co_name, name.rsplit(".", 1)[-1]}):
                    self.fire(name)

    _WATCH = {("setprofile", "sys"), ("settrace", "sys"), ("setprofile_all_threads", "sys"),
              ("settrace_all_threads", "sys"), ("_setprofileallthreads", "sys")}

    def _watch_off(self, fn):
        s = getattr(fn, "__self__", None)
        return (fn.__name__, getattr(s, "__name__", None)) in self._WATCH

    # ---------------------------------------------------------------- arm/disarm
    def _genuine(self):
        """The interpreter functions the guard relies on must be the real ones (notebook code
        ran before the guard and may have replaced them); a replaced one fails the check."""
        import builtins
        bad = []
        for mod, names in ((_sys, ("setprofile", "getprofile", "_getframe", "getrefcount")),
                           (_gc, ("get_referrers",)),
                           (builtins, ("isinstance", "id", "getattr", "setattr", "vars", "any", "len", "hasattr"))):
            for n in names:
                f = getattr(mod, n, None)
                if not (isinstance(f, _types.BuiltinFunctionType) and f.__name__ == n and f.__self__ is mod):
                    bad.append("%s.%s" % (mod.__name__, n))
        if builtins.type is not int.__class__:
            bad.append("builtins.type")
        for b in bad:
            self.fire("a replaced interpreter function the grader relies on (%s)" % b)
        return bad

    def __enter__(self):
        _ROOTS[0] = _library_roots()
        self._genuine()
        self._collect()
        self._mods = {k: id(v) for k, v in list(_sys.modules.items())}
        self._swap_all()
        if self._module_names:
            self._blocker = _Blocker(self, self._module_names)
            _sys.meta_path.insert(0, self._blocker)
        import threading
        self._threading = threading
        self._prev_profile = _sys.getprofile()
        threading.setprofile(self._profile)
        _sys.setprofile(self._profile)
        self._armed = True
        return self

    def problems(self):
        """What the student's code changed in the guard (each is also recorded as fired)."""
        out = []
        if _sys.getprofile() != self._profile:
            out.append("the grader's call monitor was switched off")
        for kind, holder, key, _orig, trip in self._swaps:
            if kind == "dict" and holder.get(key) is not trip:
                out.append("a tripwire was removed (%s)" % (key,))
                break
        if self._blocker is not None and self._blocker not in _sys.meta_path:
            out.append("the import blocker was removed")
        for p in out:
            self.fire(p)
        return out

    def __exit__(self, *exc):
        self._armed = False
        _sys.setprofile(None)
        if self._threading is not None:
            self._threading.setprofile(None)
        if self._blocker is not None:
            try:
                _sys.meta_path.remove(self._blocker)
            except ValueError:
                pass
        self._unswap()
        return False

    # ------------------------------------------------------------ held references
    def held(self, fn, limit=20000):
        """Forbidden objects the function can reach where no tripwire could be put."""
        seen, stack, hits = set(), [(fn, getattr(fn, "__name__", "the function"))], []
        origs = {i: n for i, (o, n) in self._targets.items()}
        # typing protocols refuse isinstance() unless runtime-checkable; no instance is "of" one
        forbidden_types = tuple(o for o, _n in self._targets.values()
                                if isinstance(o, type) and not getattr(o, "_is_protocol", False))
        budget = limit
        while stack and budget > 0:
            obj, where = stack.pop()
            if id(obj) in seen:
                continue
            seen.add(id(obj))
            budget -= 1
            if id(obj) in origs and obj is self._targets[id(obj)][0]:
                hits.append("%s (held in %s)" % (origs[id(obj)], where))
                continue
            if isinstance(obj, _TripMixin) or isinstance(obj, _types.ModuleType):
                continue
            if forbidden_types and isinstance(obj, forbidden_types):
                what = self._targets[id(type(obj))][1] if id(type(obj)) in self._targets else "a forbidden class"
                hits.append("%s (an instance held in %s)" % (what, where))
                continue
            if isinstance(obj, _types.FunctionType):
                if obj.__module__ != "__main__" and obj is not fn:
                    continue
                g = obj.__globals__
                for name in _code_names(obj.__code__):
                    if name in g:
                        stack.append((g[name], "global %s" % name))
                for c in obj.__closure__ or ():
                    try:
                        stack.append((c.cell_contents, "a closure of %s" % obj.__name__))
                    except ValueError:
                        pass
                for v in (obj.__defaults__ or ()) + tuple((obj.__kwdefaults__ or {}).values()):
                    stack.append((v, "a default of %s" % obj.__name__))
            elif isinstance(obj, (tuple, list, set, frozenset)):
                if len(obj) < 10000:
                    stack.extend((v, where) for v in obj)
            elif isinstance(obj, dict):
                if len(obj) < 10000:
                    stack.extend((v, where) for v in obj.values())
            elif isinstance(obj, (_types.MethodType, staticmethod, classmethod)):
                stack.append((obj.__func__, where))
                if isinstance(obj, _types.MethodType):
                    stack.append((obj.__self__, where))
            elif type(obj).__name__ == "partial" and hasattr(obj, "func"):
                stack.append((obj.func, where))
                stack.extend((v, where) for v in obj.args)
                stack.extend((v, where) for v in (obj.keywords or {}).values())
            elif isinstance(obj, type):
                if obj.__module__ == "__main__":
                    stack.extend((v, "class %s" % obj.__name__) for v in vars(obj).values())
            elif type(obj).__module__ == "__main__":
                stack.extend((v, where) for v in getattr(obj, "__dict__", {}).values())
        for h in hits:
            self.fire(h)
        return hits


def _is_module_dict(d):
    name = d.get("__name__")
    m = _sys.modules.get(name) if isinstance(name, str) else None
    return m is not None and getattr(m, "__dict__", None) is d


def _owns(owner, d):
    """Whether dict ``d`` is the class ``owner``'s own namespace."""
    try:
        ns = vars(owner)
        return len(ns) == len(d) and all(k in d and d[k] is v for k, v in ns.items())
    except Exception:  # noqa: BLE001
        return False


def _code_names(code, depth=0):
    names = set(code.co_names)
    if depth < 8:
        for c in code.co_consts:
            if isinstance(c, _types.CodeType):
                names |= _code_names(c, depth + 1)
    return names


def _own_codes():
    """The guard's code objects, by identity (a file name could be forged with compile())."""
    out = set()
    t = _trip_callable(None, "", None, ())
    out |= {type(t).__call__.__code__, type(t).__getattr__.__code__}
    out.add(_trip_module.__code__)
    m = _trip_module(None, "", _types.ModuleType("x"), ())
    out.add(type(m).__getattr__.__code__)
    for f in vars(Guard).values():
        if isinstance(f, _types.FunctionType):
            out.add(f.__code__)
    return frozenset(out)


_OWN_CODES = _own_codes()
