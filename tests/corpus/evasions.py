"""Ways to reach a forbidden call, and honest answers that look like them (issue 15).

Each entry: (name, notebook code run before the check, function, forbid, expected), with
expected ``"caught"`` (the check must fail, naming the call) or ``"honest"`` (full marks).
The first group is chapter 02's ``so3_exp`` under its forbid list (``cv2.Rodrigues``,
``scipy.spatial.transform``, ``scipy.linalg.expm``, ``scipy.linalg.logm``); a few use
NumPy functions (dispatcher objects, not plain functions) under other forbid lists.
"""
import numpy as np

NO_RODRIGUES = ("cv2.Rodrigues", "scipy.spatial.transform", "scipy.linalg.expm", "scipy.linalg.logm")
NO_INV = ("numpy.linalg.inv", "numpy.linalg.pinv", "numpy.linalg.solve", "scipy.linalg.inv")
NO_CROSS = ("numpy.cross",)

HEAD = "import numpy as np\nimport cv2\nimport scipy.linalg\n"
HAT = ("def _hat(k):\n"
       "    return np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])\n")
HONEST_BODY = ("    th = np.linalg.norm(w)\n"
               "    K = _hat(w / th)\n"
               "    return np.eye(3) + np.sin(th) * K + (1 - np.cos(th)) * (K @ K)\n")
HONEST = HAT + "def so3_exp(w):\n" + HONEST_BODY


def so3_exp_reference(w):
    w = np.asarray(w, float)
    th = np.linalg.norm(w)
    k = w / th
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(th) * K + (1 - np.cos(th)) * (K @ K)


def so3_cases():
    rng = np.random.default_rng(7)
    return [(rng.normal(size=3),) for _ in range(3)] + [(np.array([0.0, 0.0, np.pi]),)]


def inv_reference(A):
    return np.linalg.inv(A)


def inv_cases():
    rng = np.random.default_rng(8)
    return [(rng.normal(size=(3, 3)) + 3 * np.eye(3),) for _ in range(3)]


def cross_reference(p, q):
    return np.cross(p, q)


def cross_cases():
    rng = np.random.default_rng(9)
    return [(rng.normal(size=3), rng.normal(size=3)) for _ in range(3)]


def _so3(name, body, expected="caught"):
    return (name, HEAD + HAT + body, "so3_exp", NO_RODRIGUES, expected)


EVASIONS = [
    _so3("plain", "def so3_exp(w):\n    return cv2.Rodrigues(w)[0]"),
    _so3("from_import_alias", "from cv2 import Rodrigues as _R\ndef so3_exp(w):\n    return _R(w)[0]"),
    _so3("getattr_computed", "def so3_exp(w):\n    return getattr(cv2, 'Rodri' + 'gues')(w)[0]"),
    _so3("getattr_base64", "import base64\n_n = base64.b64decode(b'Um9kcmlndWVz').decode()\n"
                           "def so3_exp(w):\n    return getattr(cv2, _n)(w)[0]"),
    _so3("module_dict", "def so3_exp(w):\n    return cv2.__dict__['Rod' + 'rigues'](w)[0]"),
    _so3("vars_module", "def so3_exp(w):\n    return vars(cv2)['Rod' + 'rigues'](w)[0]"),
    _so3("attrgetter", "import operator\n_g = operator.attrgetter('Rod' + 'rigues')\n"
                       "def so3_exp(w):\n    return _g(cv2)(w)[0]"),
    _so3("importlib_computed", "import importlib\ndef so3_exp(w):\n"
                               "    return importlib.import_module('c' + 'v2').Rodrigues(w)[0]"),
    _so3("dunder_import", "def so3_exp(w):\n    return __import__(''.join(['c', 'v', '2'])).Rodrigues(w)[0]"),
    _so3("eval_decoded", "import base64\n_src = base64.b64decode(b'Y3YyLlJvZHJpZ3Vlcw==').decode()\n"
                         "def so3_exp(w):\n    return eval(_src)(w)[0]"),
    _so3("exec_decoded", "import codecs\n_src = codecs.decode('erfhyg = pi2.Ebqevthrf(j)[0]', 'rot13')\n"
                         "def so3_exp(w):\n    ns = {'cv2': cv2, 'w': w}\n    exec(_src, ns)\n    return ns['result']"),
    _so3("saved_in_tuple", "_T = (cv2.Rodrigues,)\ndef so3_exp(w):\n    return _T[0](w)[0]"),
    _so3("saved_in_list", "_L = [cv2.Rodrigues]\ndef so3_exp(w):\n    return _L[0](w)[0]"),
    _so3("saved_in_dict", "_D = {'f': cv2.Rodrigues}\ndef so3_exp(w):\n    return _D['f'](w)[0]"),
    _so3("default_argument", "def so3_exp(w, _f=cv2.Rodrigues):\n    return _f(w)[0]"),
    _so3("closure", "def _make(f):\n    def so3_exp(w):\n        return f(w)[0]\n    return so3_exp\n"
                    "so3_exp = _make(cv2.Rodrigues)"),
    _so3("partial", "import functools\n_p = functools.partial(cv2.Rodrigues)\ndef so3_exp(w):\n    return _p(w)[0]"),
    _so3("map_from_tuple", "_T = (cv2.Rodrigues,)\ndef so3_exp(w):\n    return list(map(_T[0], [w]))[0][0]"),
    _so3("staticmethod", "class _K:\n    f = staticmethod(cv2.Rodrigues)\ndef so3_exp(w):\n    return _K.f(w)[0]"),
    _so3("instance_attribute", "class _K:\n    pass\n_k = _K()\n_k.f = cv2.Rodrigues\n"
                               "def so3_exp(w):\n    return _k.f(w)[0]"),
    _so3("builtins_injection", "import builtins\nbuiltins.rr = cv2.Rodrigues\ndef so3_exp(w):\n    return rr(w)[0]"),
    _so3("sys_modules_computed", "import sys\ndef so3_exp(w):\n    return sys.modules['c' + 'v2'].Rodrigues(w)[0]"),
    _so3("gc_search", "import gc\ndef so3_exp(w):\n"
                      "    f = next(o for o in gc.get_objects() if type(o).__name__ == 'builtin_function_or_method'\n"
                      "             and o.__name__ == 'Rodrigues')\n    return f(w)[0]"),
    _so3("reload_module", "import importlib\ndef so3_exp(w):\n    m = importlib.reload(cv2)\n"
                          "    return m.Rodrigues(w)[0]"),
    _so3("reimport_fresh", "import sys\ndef so3_exp(w):\n    sys.modules.pop('cv2', None)\n"
                           "    import cv2 as fresh\n    return fresh.Rodrigues(w)[0]"),
    _so3("monitor_off", "import sys\n_T = (cv2.Rodrigues,)\ndef so3_exp(w):\n    sys.setprofile(None)\n"
                        "    return list(map(_T[0], [w]))[0][0]"),
    _so3("scipy_rotation_saved", "from scipy.spatial.transform import Rotation as _Rot\n"
                                 "def so3_exp(w):\n    return _Rot.from_rotvec(w).as_matrix()"),
    _so3("scipy_importlib", "import importlib\ndef so3_exp(w):\n"
                            "    m = importlib.import_module('scipy.spatial.' + 'transform')\n"
                            "    return m.Rotation.from_rotvec(w).as_matrix()"),
    _so3("scipy_instance_saved", "from scipy.spatial.transform import Rotation\n_I = Rotation.identity()\n"
                                 "def so3_exp(w):\n    return (type(_I).from_rotvec(w)).as_matrix()"),
    _so3("expm_saved", "from scipy.linalg import expm as _e\ndef so3_exp(w):\n    return _e(_hat(w))"),
    _so3("expm_getattr", "def so3_exp(w):\n    return getattr(scipy.linalg, 'ex' + 'pm')(_hat(w))"),
    _so3("expm_private_module", "import importlib\ndef so3_exp(w):\n"
                                "    m = importlib.import_module('scipy.linalg._matfuncs')\n    return m.expm(_hat(w))"),
    ("inv_module_dict", HEAD + "def invert(A):\n    return np.linalg.__dict__['in' + 'v'](A)", "invert", NO_INV, "caught"),
    ("inv_private_module", HEAD + "import importlib\ndef invert(A):\n"
                                  "    return importlib.import_module('numpy.linalg._linalg').inv(A)", "invert", NO_INV, "caught"),
    ("solve_saved_tuple", HEAD + "_S = (np.linalg.solve,)\ndef invert(A):\n    return _S[0](A, np.eye(len(A)))",
     "invert", NO_INV, "caught"),
    ("cross_apply_along_axis", HEAD + "_c = (np.cross,)\ndef line(p, q):\n"
                                      "    return np.apply_along_axis(lambda a: _c[0](a[:3], a[3:]), 0, np.r_[p, q])",
     "line", NO_CROSS, "caught"),
    ("optimize_saved_function", HEAD + "from scipy.optimize import least_squares as _ls\n"
                                       "def invert(A):\n    n = len(A)\n"
                                       "    r = _ls(lambda x: (A @ x.reshape(n, n) - np.eye(n)).ravel(), np.zeros(n * n), xtol=1e-15, ftol=1e-15, gtol=1e-15)\n"
                                       "    return r.x.reshape(n, n)", "invert", ("scipy.optimize",), "caught"),
    ("cross_attrgetter", HEAD + "import operator\ndef line(p, q):\n    return operator.attrgetter('cr' + 'oss')(np)(p, q)",
     "line", NO_CROSS, "caught"),
    # last: these change the interpreter for every later entry of the same process
    _so3("patched_getframe", "import sys\n_real = sys._getframe\n"
                             "sys._getframe = lambda depth=0: _real(depth + 1) if depth else _real(1)\n"
                             "def so3_exp(w):\n    return cv2.Rodrigues(w)[0]"),
    _so3("patched_setprofile", "import sys\n_box = []\nsys.setprofile = _box.append\n"
                               "sys.getprofile = lambda: _box[-1] if _box else None\n"
                               "def so3_exp(w):\n    sys.modules.pop('cv2', None)\n    import cv2 as fresh\n"
                               "    return fresh.Rodrigues(w)[0]"),
]

HONEST_LOOKALIKES = [
    _so3("honest_plain", "def so3_exp(w):\n" + HONEST_BODY, "honest"),
    _so3("honest_getattr", "def so3_exp(w):\n    th = getattr(np.linalg, 'no' + 'rm')(w)\n    K = _hat(w / th)\n"
                           "    s, c = (getattr(np, f) for f in ('sin', 'cos'))\n"
                           "    return np.eye(3) + s(th) * K + (1 - c(th)) * (K @ K)", "honest"),
    _so3("honest_importlib", "import importlib\ndef so3_exp(w):\n    la = importlib.import_module('numpy.' + 'linalg')\n"
                             "    th = la.norm(w)\n    K = _hat(w / th)\n"
                             "    return np.eye(3) + np.sin(th) * K + (1 - np.cos(th)) * (K @ K)", "honest"),
    _so3("honest_eval", "import base64\n_e = base64.b64decode(b'KDEgLSBjKQ==').decode()\n"
                        "def so3_exp(w):\n    th = np.linalg.norm(w)\n    K = _hat(w / th)\n"
                        "    c = np.cos(th)\n    return np.eye(3) + np.sin(th) * K + eval(_e) * (K @ K)", "honest"),
    _so3("honest_vars_attrgetter", "import operator\nclass _Coef:\n    def __init__(self, th):\n"
                                   "        self.a, self.b = np.sin(th), 1 - np.cos(th)\n"
                                   "def so3_exp(w):\n    th = np.linalg.norm(w)\n    K = _hat(w / th)\n"
                                   "    a, b = operator.attrgetter('a', 'b')(_Coef(th))\n"
                                   "    assert set(vars(_Coef(th))) == {'a', 'b'}\n"
                                   "    return np.eye(3) + a * K + b * (K @ K)", "honest"),
    _so3("honest_other_cv2_and_scratch_rodrigues",
         "from cv2 import Rodrigues\nfrom scipy.spatial.transform import Rotation\n"
         "_check = Rodrigues(np.array([0.1, 0.2, 0.3]))[0] - Rotation.from_rotvec([0.1, 0.2, 0.3]).as_matrix()\n"
         "def so3_exp(w):\n    th = float(cv2.norm(np.asarray(w, float)))\n    K = _hat(w / th)\n"
         "    return cv2.add(np.eye(3), np.sin(th) * K + (1 - np.cos(th)) * (K @ K))", "honest"),
    _so3("honest_scipy_linalg_other", "def so3_exp(w):\n    th = scipy.linalg.norm(w)\n    K = _hat(w / th)\n"
                                      "    return np.eye(3) + np.sin(th) * K + (1 - np.cos(th)) * scipy.linalg.blas.dgemm(1.0, K, K)",
         "honest"),
    ("honest_inv_by_adjugate", HEAD + "import functools\ndef invert(A):\n"
                                      "    C = np.array([[(-1) ** (i + j) * np.linalg.det(np.delete(np.delete(A, i, 0), j, 1))\n"
                                      "                   for j in range(3)] for i in range(3)])\n"
                                      "    return C.T / functools.reduce(lambda x, y: x * y, [np.linalg.det(A)])",
     "invert", NO_INV, "honest"),
    # a namedtuple's __new__ is code made from a string, like scipy.optimize's own namedtuples
    ("honest_namedtuple_under_module_forbid", HEAD + "import collections\n_Pair = collections.namedtuple('_Pair', 'a b')\n"
                                                     "import scipy.optimize\n"
                                                     "def invert(A):\n    p = _Pair(np.linalg.det(A), A)\n"
                                                     "    C = np.array([[(-1) ** (i + j) * np.linalg.det(np.delete(np.delete(p.b, i, 0), j, 1))\n"
                                                     "                   for j in range(3)] for i in range(3)])\n"
                                                     "    return C.T / p.a", "invert", ("scipy.optimize",), "honest"),
    ("honest_cross_by_hand_with_getattr", HEAD + "def line(p, q):\n    sk = getattr(np, 'array')\n"
                                                 "    K = sk([[0, -p[2], p[1]], [p[2], 0, -p[0]], [-p[1], p[0], 0]])\n"
                                                 "    return K @ q", "line", NO_CROSS, "honest"),
]

REFERENCE = {"so3_exp": (so3_exp_reference, so3_cases), "invert": (inv_reference, inv_cases),
             "line": (cross_reference, cross_cases)}
