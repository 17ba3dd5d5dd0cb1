"""Trusted checks of chapter 06 (analytical photogrammetry, Levenberg-Marquardt).

One check per autograded test cell. The expected values come from the reference solution;
the Levenberg-Marquardt and calibration checks also compare the minimum reached with
MINPACK's (``scipy.optimize.least_squares(method="lm")``), computed here in the grader.
Cases are seeded random cameras and targets like the notebook's ``random_problem``.

``CONTRACTS`` is the contract table of every check: fixed cases drawn in every grading run before
the random ones, one per docstring sentence that states a contract (Rodrigues at 0, 1e-12, either
side of its 1e-8 switch, 1e-6, 1e-4, pi; depths between 0 and 1; the DLT's 1e-8 ratios just inside
and outside, at scales 1e-3 and 1e3). Levenberg-Marquardt is graded on Algorithm 3.16's damping and
cost sequences, not only on the minimum it reaches (a wrong gain ratio reaches it too).
Every branch of the reference is reached (tests/test_check_coverage.py); no UNREACHED_BRANCHES.
"""
import cv2
import numpy as np
import scipy.optimize

from autograder.checks import Check, Contract, allclose, custom, equal, same_rotation, short, symbolic
from camgeo.scenes import look_at, random_points_in_box

NO_SOLVERS = ("scipy.optimize",)


# ------------------------------------------------------------------ trusted helpers
def _problem(rng, n=30, noise=0.5, skew=True):
    """Random camera xi (11,), points X (n, 3), pixels uv (n, 2): as the notebook's random_problem."""
    alpha = rng.uniform(600.0, 1200.0)
    beta = alpha * rng.uniform(0.95, 1.05)
    gamma = rng.uniform(-2.0, 2.0) if skew else 0.0
    u0, v0 = rng.uniform(280.0, 360.0), rng.uniform(200.0, 280.0)
    direction = rng.normal(size=3)
    direction /= np.linalg.norm(direction)
    up = np.cross(direction, rng.normal(size=3))
    R, t = look_at(rng.uniform(2.5, 4.0) * direction, rng.normal(scale=0.05, size=3), up=up)
    rvec = cv2.Rodrigues(R)[0].ravel()
    X = random_points_in_box(rng, n, [-0.5] * 3, [0.5] * 3)
    K0 = np.array([[alpha, 0.0, u0], [0.0, beta, v0], [0.0, 0.0, 1.0]])
    uv = cv2.projectPoints(X, rvec, t, K0, None)[0].reshape(-1, 2)
    uv[:, 0] += gamma * (uv[:, 1] - v0) / beta
    uv += rng.normal(scale=noise, size=uv.shape)
    return np.r_[alpha, beta, gamma, u0, v0, rvec, t], X, uv


def _perturb(rng, xi, scale=1.0):
    return xi + scale * np.r_[rng.normal(scale=[30, 30, 2, 10, 10]), rng.normal(scale=0.05, size=3),
                              rng.normal(scale=0.1, size=3)]


def _residuals(xi, X, uv):
    """Predicted minus measured pixels, interleaved; independent of the student's code."""
    xi = np.asarray(xi, float)
    K = np.array([[xi[0], xi[2], xi[3]], [0.0, xi[1], xi[4]], [0.0, 0.0, 1.0]])
    Xc = np.asarray(X, float) @ cv2.Rodrigues(xi[5:8])[0].T + xi[8:11]
    if np.any(Xc[:, 2] <= 0):
        raise ValueError("point behind the camera")
    p = Xc @ K.T
    return (p[:, :2] / p[:, 2:3] - np.asarray(uv, float)).ravel()


def _cost(xi, X, uv):
    f = _residuals(xi, X, uv)
    return 0.5 * float(f @ f)


def _minpack(xi0, X, uv):
    return scipy.optimize.least_squares(_residuals, np.asarray(xi0, float), args=(X, uv), method="lm",
                                        xtol=1e-15, ftol=1e-15, gtol=1e-15)


def _jacobian(xi, X):
    """Central-difference Jacobian of the residuals (good to ~7 digits: enough for standard deviations)."""
    xi = np.asarray(xi, float)
    cols = []
    for k in range(xi.size):
        e = np.zeros(xi.size)
        e[k] = 1e-6 * max(1.0, abs(xi[k]))
        cols.append((_residuals(xi + e, X, np.zeros((len(X), 2))) - _residuals(xi - e, X, np.zeros((len(X), 2)))) / (2 * e[k]))
    return np.column_stack(cols)


def _std(xi, X, uv):
    """Standard deviations of the parameters at the minimum xi: sqrt(diag(sigma^2 (J^T J)^-1))."""
    J, f = _jacobian(xi, X), _residuals(xi, X, uv)
    sigma2 = f @ f / (J.shape[0] - J.shape[1])
    return np.sqrt(np.diag(sigma2 * np.linalg.inv(J.T @ J)))


def _same_minimum(x, x_ref, X, uv):
    """Parameters equal to the reference minimum within 1e-3 of their standard deviations."""
    tol = 1e-3 * _std(x_ref, X, uv) + 1e-9 * np.abs(x_ref)
    err = np.abs(np.asarray(x, float) - x_ref)
    if np.all(err <= tol):
        return True, ""
    k = int(np.argmax(err / tol))
    return False, "parameter %d differs from the minimum by %.3g standard deviations (tolerance 1e-3): expected %s, got %s" % (
        k, float(err[k] / tol[k] * 1e-3), short(x_ref), short(np.asarray(x, float)))


def _as_vector(got, n):
    g = np.asarray(got, dtype=float)
    if g.shape != (n,):
        raise ValueError("expected a vector of shape (%d,), got shape %s" % (n, g.shape))
    if not np.all(np.isfinite(g)):
        raise ValueError("got non-finite values")
    return g


# ------------------------------------------------------------------ cases
def _cases_rodrigues(rng):
    cases = [(rng.normal(size=3),) for _ in range(6)]
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    cases += [(np.zeros(3),), (1e-12 * axis,), ((np.pi - 1e-9) * axis,), (np.pi * axis,), (list(2.5 * axis),)]
    return cases


def _cases_xi(rng):
    cases = [(_problem(rng)[0],) for _ in range(4)]
    xi = _problem(rng)[0]
    xi[5:8] = 0.0
    cases += [(xi,), (list(_problem(rng)[0]),), (np.zeros(10),)]
    return cases


def _cases_project(rng):
    cases = []
    for n in (1, 7, 25):
        xi, X, _ = _problem(rng, n=n)
        cases.append((xi, X))
    xi, X, _ = _problem(rng, n=5)
    C = -cv2.Rodrigues(xi[5:8])[0].T @ xi[8:]          # the camera centre: depth 0
    cases.append((xi, np.vstack([X, 2 * C])))          # a point behind the camera
    return cases


def _cases_residuals(rng):
    return [_problem(rng, n=n) for n in (1, 6, 30)]


def _cases_jacobian(rng):
    cases = [_problem(rng, n=n)[:2] for n in (3, 12)]
    xi, X, _ = _problem(rng, n=10)
    xi[5:8] = 0.0
    xi[8:] = [0.0, 0.0, 4.0]
    cases.append((xi, X))
    return cases


def _cases_dM(rng):
    cases = [(_problem(rng)[0],) for _ in range(4)]
    xi = _problem(rng)[0]
    xi[5:8] = 0.0
    cases += [(xi,), (np.zeros(12),)]
    return cases


def _cases_gn(rng):
    cases = []
    for n in (8, 30):
        xi, X, uv = _problem(rng, n=n)
        cases.append((_perturb(rng, xi, 0.3), X, uv))
    xi, X, uv = _problem(rng, n=20, noise=0.0)
    cases.append((xi, X, uv))                           # at the exact solution: h = 0
    return cases


def _cases_lm(rng):
    cases = []
    for n in (20, 40):
        xi, X, uv = _problem(rng, n=n)
        cases.append((_perturb(rng, xi), X, uv))
    xi, X, uv = _problem(rng, n=30)
    cases.append((_perturb(rng, xi), X, uv, 1e-6))      # another tau
    return cases


def _cases_dlt(rng):
    cases = [_problem(rng, n=n, noise=0.0)[1:] for n in (6, 15, 40)]
    cases.append(_problem(rng, n=40, noise=0.5)[1:])
    xi, X, uv = _problem(rng, n=5, noise=0.0)
    cases.append((X, uv))                               # too few points
    xi, X, uv = _problem(rng, n=20, noise=0.0)
    cases.append((np.column_stack([X[:, :2], np.zeros(20)]), uv))      # coplanar
    return cases


def _cases_calibrate(rng):
    cases = [_problem(rng, n=n)[1:] for n in (25, 50)]
    xi, X, uv = _problem(rng, n=20)
    cases.append((np.column_stack([X[:, :2], np.ones(20)]), uv))       # coplanar
    return cases


def _cases_cov(rng):
    cases = []
    for n in (8, 40):
        xi, X, uv = _problem(rng, n=n)
        cases.append((xi, X, uv))
    xi, X, uv = _problem(rng, n=5)
    cases.append((xi, X, uv))                           # 2N = 10 <= 11 parameters
    return cases


# ------------------------------------------------------------------ comparators
def _numeric_jacobian_close(expected, got, args):
    e = np.asarray(expected, float)
    g = np.asarray(got, dtype=float)
    if g.shape != e.shape:
        return False, "expected shape %s (2N rows, 11 columns), got %s" % (e.shape, g.shape)
    scale = np.abs(e).max(axis=0) + 1e-3
    err = np.abs(g - e) / scale
    if np.all(np.isfinite(err)) and err.max() <= 1e-5:
        return True, ""
    k = int(np.nanargmax(err.max(axis=0))) if np.any(np.isfinite(err)) else 0
    return False, "column %d differs by %.3g relative to its size (tolerance 1e-5): expected %s, got %s" % (
        k, float(np.nanmax(err)), short(e[:, k]), short(g[:, k]))


def _lm_trace_length(e_cost):
    """Entries of the reference trace that every correct Algorithm 3.16 reproduces: the iterations
    while the cost is above (1 + 1e-3) times its final value, and the one after. Later, at rounding
    level, accept/reject decisions depend on how the linear systems are solved."""
    far = np.flatnonzero(e_cost > (1 + 1e-3) * e_cost[-1])
    return min(len(e_cost), int(far[-1]) + 2 if far.size else 1)


def _lm_trace_mismatch(cost, mu, e_cost, e_mu, n):
    """First iteration (< n) where the student's F or mu leaves the reference's, as a message."""
    if len(cost) < n:
        return "stopped after %d iterations; Algorithm 3.16 is still far from the minimum there (it takes %d)" % (
            len(cost) - 1, len(e_cost) - 1)
    for k in range(n):
        if not (np.isclose(cost[k], e_cost[k], rtol=1e-8, atol=0) and np.isclose(mu[k], e_mu[k], rtol=1e-6, atol=0)):
            return ("iteration %d: F = %.10g and mu = %.6g, Algorithm 3.16 gives F = %.10g and mu = %.6g. Check mu0 = "
                    "tau max diag(J^T J), the gain ratio rho = (F(x) - F(x + h)) / (h^T (mu h - g) / 2) with F = |f|^2 / 2, "
                    "mu *= max(1/3, 1 - (2 rho - 1)^3) and nu = 2 after an accepted step (rho > 0), mu *= nu and nu *= 2 "
                    "after a rejected one" % (k, cost[k], mu[k], e_cost[k], e_mu[k]))
    return None


def _lm_result(expected, got, args):
    xi0, X, uv = args[:3]
    if not isinstance(got, (tuple, list)) or len(got) != 2 or not isinstance(got[1], dict):
        return False, "return a pair (xi, info) with info a dict; got %s" % short(got)
    x = _as_vector(got[0], 11)
    info = got[1]
    need = {"cost", "mu", "iterations", "stop"}
    if set(info) != need:
        return False, "info must have exactly the keys %s, got %s" % (sorted(need), sorted(map(str, info)))
    cost, mu = np.asarray(info["cost"], float), np.asarray(info["mu"], float)
    k = int(info["iterations"])
    if cost.shape != (k + 1,) or mu.shape != (k + 1,):
        return False, "info['cost'] and info['mu'] need iterations + 1 = %d entries, got %d and %d" % (
            k + 1, cost.size, mu.size)
    if not np.isclose(cost[0], _cost(xi0, X, uv), rtol=1e-9):
        return False, "info['cost'][0] must be F(xi0) = |f|^2 / 2 = %.8g, got %.8g" % (_cost(xi0, X, uv), cost[0])
    if np.any(np.diff(cost) > 1e-12 * cost[0]):
        return False, "the cost increased during the iterations: accept a step only if rho > 0"
    F = _cost(x, X, uv)
    if not np.isclose(cost[-1], F, rtol=1e-9):
        return False, "info['cost'][-1] = %.8g is not the cost of the returned xi (%.8g)" % (cost[-1], F)
    e_x, e_info = expected
    e_cost, e_mu = np.asarray(e_info["cost"], float), np.asarray(e_info["mu"], float)
    if e_info["iterations"] == 0:                       # stopped before the first iteration
        if k != 0 or info["stop"] != e_info["stop"] or not np.allclose(x, e_x, rtol=0, atol=0):
            return False, "expected no iteration (stop %r) and the start returned unchanged; got %d iterations, stop %r" % (
                e_info["stop"], k, info["stop"])
        if not np.isclose(mu[0], e_mu[0], rtol=1e-9):
            return False, "mu0 must be tau * max diag(J^T J) = %.8g, got %.8g" % (e_mu[0], mu[0])
        return True, ""
    ref = _minpack(xi0, X, uv)
    if e_cost[-1] > ref.cost * (1 + 1e-8):
        # the case stops Algorithm 3.16 early (kmax, a large eps2): the whole run must be the reference's
        bad = _lm_trace_mismatch(cost, mu, e_cost, e_mu, len(e_cost))
        if bad:
            return False, bad
        if k != e_info["iterations"] or info["stop"] != e_info["stop"]:
            return False, "expected %d iterations and stop %r, got %d and %r" % (
                e_info["iterations"], e_info["stop"], k, info["stop"])
        if not np.allclose(x, e_x, rtol=1e-7, atol=1e-9):
            return False, "after %d iterations expected xi = %s, got %s" % (k, short(e_x), short(x))
        return True, ""
    # a converging run: the same iterations as Algorithm 3.16 while far from the minimum, then MINPACK's minimum
    bad = _lm_trace_mismatch(cost, mu, e_cost, e_mu, _lm_trace_length(e_cost))
    if bad:
        return False, bad
    if F > ref.cost * (1 + 1e-8):
        return False, "the cost at your result, %.10g, is above MINPACK's minimum %.10g (stop %r after %d iterations)" % (
            F, ref.cost, info["stop"], k)
    ok, msg = _same_minimum(x, ref.x, X, uv)
    if not ok:
        return False, "MINPACK's minimum: " + msg
    if info["stop"] not in ("gradient", "step"):
        return False, "a converged run should stop on the gradient or step test, got stop %r" % (info["stop"],)
    return True, ""


def _dlt_result(expected, got, args):
    X, uv = args
    e = np.asarray(expected, float)
    g = _as_vector(got, 11)
    if g[0] <= 0 or g[1] <= 0:
        return False, "alpha and beta must be positive, got %s" % short(g[:2])
    try:
        f_g = _residuals(g, X, uv)
    except ValueError:
        return False, "the points are behind the camera %s: fix the sign of M (det of its left 3x3 > 0)" % short(g)
    rms_e, rms_g = np.sqrt(np.mean(_residuals(e, X, uv) ** 2)), np.sqrt(np.mean(f_g ** 2))
    if rms_e < 1e-6:                                    # noise-free: the DLT is exact and unique
        ok = (np.allclose(g[:5], e[:5], rtol=1e-6, atol=1e-5) and np.allclose(g[8:], e[8:], rtol=1e-6, atol=1e-7)
              and np.allclose(cv2.Rodrigues(g[5:8])[0], cv2.Rodrigues(e[5:8])[0], atol=1e-7))
        return ok, "" if ok else "noise-free data: expected %s, got %s" % (short(e), short(g))
    # noisy data: other normalisations give other (equally valid) estimates; ask for a comparable fit
    if rms_g <= 1.2 * rms_e + 0.05:
        return True, ""
    return False, "the DLT estimate reprojects with RMS %.3f px, the reference with %.3f px" % (rms_g, rms_e)


def _calibrate_result(expected, got, args):
    X, uv = args
    e = np.asarray(expected, float)
    g = _as_vector(got, 11)
    F_e, F_g = _cost(e, X, uv), _cost(g, X, uv)
    if F_g > F_e * (1 + 1e-8):
        return False, "the cost at your result, %.10g, is above the minimum %.10g" % (F_g, F_e)
    ok, msg = _same_minimum(g, e, X, uv)
    return ok, "" if ok else "not the minimum reached from the DLT start: " + msg


def _covariance_result(expected, got, args):
    e_cov, e_sigma = expected
    if not isinstance(got, (tuple, list)) or len(got) != 2:
        return False, "return a pair (cov, sigma); got %s" % short(got)
    g_cov = np.asarray(got[0], float)
    g_sigma = float(np.asarray(got[1], float))
    if not np.isclose(g_sigma, e_sigma, rtol=1e-9):
        hint = " (divided by 2N instead of 2N - 11?)" if np.isclose(g_sigma, e_sigma * np.sqrt((len(args[1]) * 2 - 11) / (2 * len(args[1]))), rtol=1e-6) else ""
        return False, "sigma: expected %.8g, got %.8g%s" % (e_sigma, g_sigma, hint)
    if g_cov.shape != (11, 11):
        return False, "cov must be 11x11, got shape %s" % (g_cov.shape,)
    d = np.sqrt(np.diag(e_cov))
    err = np.abs(g_cov - e_cov) / np.outer(d, d)       # scale-free: relative to the standard deviations
    if np.all(np.isfinite(err)) and err.max() <= 1e-6:
        return True, ""
    return False, "cov differs from sigma^2 (J^T J)^-1 by %.3g (relative to the standard deviations)" % float(np.nanmax(err))



# ------------------------------------------------------------------ contract tables (fixed cases)
# Drawn in every grading run before the random cases (autograder.checks.Contract): the verdict on
# each documented sentence does not depend on the run's seed. Built once, from fixed seeds.
def _fixed_problem(seed, n=30, noise=0.5):
    return _problem(np.random.default_rng(seed), n=n, noise=noise)


def _pixels(xi, X):
    """Exact pixels of X under xi (trusted, as _residuals)."""
    return _residuals(xi, X, np.zeros((len(X), 2))).reshape(-1, 2)


_AXIS = np.array([2.0, -1.0, 0.5]) / np.linalg.norm([2.0, -1.0, 0.5])
_XI_ORIGIN = np.array([800.0, 780.0, 0.0, 320.0, 240.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])   # camera at the world origin
_XI_A, _X_A, _UV_A = _fixed_problem(6001, n=12)
_XI_0 = _XI_A.copy()
_XI_0[5:8] = 0.0
_XI_0[8:] = [0.0, 0.0, 4.0]

# Levenberg-Marquardt: a start where the damping sequence matters (rejections in a row, mu falling by
# the floor 1/3, intermediate gain ratios), and one where trial steps put points behind the camera.
_XI_LM, _X_LM, _UV_LM = _fixed_problem(616, n=30)


def _start_around(xi, turn, f=650.0):
    C = -cv2.Rodrigues(xi[5:8])[0].T @ xi[8:]
    eye = cv2.Rodrigues(np.array([0.0, 0.0, turn]))[0] @ C
    R, t = look_at(eye, np.zeros(3), up=(0.0, 0.0, 1.0))
    return np.r_[f, f, 0.0, 320.0, 240.0, cv2.Rodrigues(R)[0].ravel(), t]


_LM_TURNED = _start_around(_XI_LM, 1.0)                 # two rejections in a row early on
_LM_BEHIND = _start_around(_XI_LM, 0.7)                 # with tau = 1e-6: trial points behind the camera
_LM_RESET = _start_around(_XI_LM, 0.7, f=400.0)         # rejections, acceptances, a rejection: nu is reset to 2

# The DLT: noise-free and noisy targets, a plane, a plane plus one point, and the same next to the
# stated 1e-8 (the leave-one-out ratio s_4 / s_1 is ~2.4 times the thickness eps given to the plane).
_XI_D, _X_D, _ = _fixed_problem(606, n=20, noise=0.0)
_NRM = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
_JIT = np.random.default_rng(6061).normal(size=19)


def _plane_plus_one(eps, noise=0.0):
    Y = _X_D.copy()
    Y[:19] = Y[:19] - np.outer(Y[:19] @ _NRM, _NRM) + eps * np.outer(_JIT, _NRM)
    return Y, _pixels(_XI_D, Y) + noise * np.random.default_rng(6062).normal(size=(20, 2))


def _scaled(case, s):
    """Target coordinates times s (the camera's t times s): the same pixels, the same degeneracy."""
    return (s * case[0], case[1])


_DLT_INSIDE = _plane_plus_one(1e-8)                     # leave-one-out s_4 ~ 2.4e-8 s_1 > 1e-8 s_1
_DLT_OUTSIDE = _plane_plus_one(3e-9, noise=0.5)         # s_4 ~ 7e-9 s_1 <= 1e-8 s_1, noisy pixels
_X_FLAT = np.column_stack([_X_D[:, :2], np.full(20, 0.2)])


def _twisted_cubic_through_centre(n=12):
    """Points C + s u + s^2 v + s^3 w on a twisted cubic through the camera centre C (chapter 03)."""
    C = -cv2.Rodrigues(_XI_D[5:8])[0].T @ _XI_D[8:]
    u, v, w = -C / 2.0, np.array([0.2, -0.3, 0.1]), np.array([-0.05, 0.1, 0.15])
    s = np.linspace(0.6, 1.4, n)
    return C + np.outer(s, u) + np.outer(s**2, v) + np.outer(s**3, w)


_X_CUBIC = _twisted_cubic_through_centre()
_X_COV, _UV_COV = _fixed_problem(6006, n=6)[1:]

CONTRACTS = {
    "rodrigues": [
        Contract("equal to cv2.Rodrigues to 1e-12: angle 0 gives the identity", (np.zeros(3),)),
        Contract("equal to cv2.Rodrigues to 1e-12 at angle 1e-12 (below the small-angle switch)", (1e-12 * _AXIS,)),
        Contract("the series below the switch |rvec| < 1e-8: angle 0.9e-8, to 1e-12", (0.9e-8 * _AXIS,)),
        Contract("just above the switch |rvec| < 1e-8: angle 1.1e-8, the closed form, to 1e-12", (1.1e-8 * _AXIS,)),
        Contract("at the switch 1e-8 itself, to 1e-12", (1e-8 * _AXIS,)),
        Contract("equal to cv2.Rodrigues to 1e-12 at angle 1e-6", (1e-6 * _AXIS,)),
        Contract("equal to cv2.Rodrigues to 1e-12 at angle 1e-4", (1e-4 * _AXIS,)),
        Contract("equal to cv2.Rodrigues to 1e-12 at angle 5e-4 (a series used up to here would be off by ~2e-11)", (5e-4 * _AXIS,)),
        Contract("equal to cv2.Rodrigues to 1e-12 at angle 5e-3", (5e-3 * _AXIS,)),
        Contract("equal to cv2.Rodrigues to 1e-12 at angle pi", (np.pi * _AXIS,)),
        Contract("active rotation, radians: a quarter turn about +z", (np.array([0.0, 0.0, np.pi / 2]),)),
        Contract("accepts exactly 3 numbers as a (3, 1) column", (np.array([[0.3], [-1.1], [0.7]]),)),
        Contract("accepts a list of 3 numbers", ([0.3, -1.1, 0.7],)),
        Contract("ValueError unless rvec holds exactly 3 numbers (2)", (np.array([0.1, 0.2]),)),
        Contract("ValueError unless rvec holds exactly 3 numbers (4)", (np.array([0.1, 0.2, 0.3, 0.4]),)),
        Contract("ValueError unless rvec holds exactly 3 numbers (a 2x3 array)", (np.ones((2, 3)),)),
    ],
    "projection_matrix": [
        Contract("M = K [R | t] with K = [[alpha, gamma, u0], [0, beta, v0], [0, 0, 1]]", (_XI_A,)),
        Contract("r = 0 gives R = I", (_XI_0,)),
        Contract("accepts a list", (list(_XI_A),)),
        Contract("ValueError if xi does not have shape (11,) (10 numbers)", (np.zeros(10),)),
        Contract("ValueError if xi does not have shape (11,) (12 numbers)", (np.zeros(12),)),
    ],
    "project_params": [
        Contract("(N, 2) pixels, u right, v down", (_XI_A, _X_A)),
        Contract("a single point gives shape (1, 2)", (_XI_A, _X_A[:1])),
        Contract("every depth > 0 is accepted, also 0 < depth < 1 (depth 0.5)", (_XI_ORIGIN, np.array([[0.1, 0.2, 0.5], [-0.3, 0.1, 2.0]]))),
        Contract("every depth > 0 is accepted (depth 1e-3)", (_XI_ORIGIN, np.array([[1e-4, -2e-4, 1e-3]]))),
        Contract("ValueError if a point has depth m3 . P <= 0: depth exactly 0", (_XI_ORIGIN, np.array([[0.1, 0.2, 2.0], [0.1, 0.2, 0.0]]))),
        Contract("ValueError if a point has depth m3 . P <= 0: depth -0.5", (_XI_ORIGIN, np.array([[0.1, 0.2, -0.5], [0.1, 0.2, 2.0]]))),
        Contract("ValueError if xi has the wrong shape", (np.zeros(10), _X_A)),
    ],
    "reprojection_residuals": [
        Contract("f = predicted - measured, interleaved (u1, v1, u2, v2, ...), shape (2N,)", (_XI_A, _X_A, _UV_A)),
        Contract("Raises ValueError like project_params (a point behind the camera)", (_XI_ORIGIN, np.array([[0.1, 0.2, -1.0]]), np.zeros((1, 2)))),
    ],
    "numeric_jacobian": [
        Contract("central differences, row 2i = d u_i / d xi, row 2i + 1 = d v_i / d xi", (_XI_A, _X_A)),
        Contract("parameter k is perturbed by +/- step * max(1, |xi_k|) (step = 1e-4)", (_XI_A, _X_A, 1e-4)),
        Contract("at r = 0", (_XI_0, _X_A)),
    ],
    "projection_matrix_derivatives": [
        Contract("D[k] = dM / dxi_k, shape (11, 3, 4)", (_XI_A,)),
        Contract("at r = 0: dR / dr_k = [e_k]x", (_XI_0,)),
        Contract("ValueError if xi does not have shape (11,)", (np.zeros(12),)),
    ],
    "analytic_jacobian": [
        Contract("the exact (2N, 11) Jacobian, rows interleaved as numeric_jacobian", (_XI_A, _X_A)),
        Contract("at r = 0", (_XI_0, _X_A)),
        Contract("Raises ValueError if a point is on or behind the camera (depth 0)", (_XI_ORIGIN, np.array([[0.1, 0.2, 1.0], [0.3, 0.1, 0.0]]))),
        Contract("depth 0.5 is in front of the camera", (_XI_ORIGIN, np.array([[0.1, 0.2, 0.5], [0.3, 0.1, 3.0]]))),
    ],
    "gauss_newton_step": [
        Contract("the least-squares solution of J h = -f (a rough start)", (_start_around(_XI_LM, 0.2, f=700.0), _X_LM, _UV_LM)),
        Contract("zero at the exact solution", (_XI_D, _X_D, _pixels(_XI_D, _X_D))),
    ],
    "levenberg_marquardt": [
        Contract("Algorithm 3.16 iteration by iteration: the damping sequence mu (rejections in a row: mu *= nu, "
                 "nu *= 2) and the costs, then MINPACK's minimum", (_LM_TURNED, _X_LM, _UV_LM)),
        Contract("a trial point behind the camera has F = +inf and is rejected (tau = 1e-6)",
                 (_LM_BEHIND, _X_LM, _UV_LM, 1e-6)),
        Contract("nu = 2 again after an accepted step: a rejection after rejections and acceptances multiplies mu by 2",
                 (_LM_RESET, _X_LM, _UV_LM)),
        Contract("kmax caps the iterations: 5 iterations of Algorithm 3.16, stop 'kmax'",
                 (_LM_TURNED, _X_LM, _UV_LM, 1e-3, 1e-8, 1e-12, 5)),
        Contract("kmax = 0 returns the start, with cost F(xi0) and mu0 = tau max diag(J^T J)",
                 (_LM_TURNED, _X_LM, _UV_LM, 1e-3, 1e-8, 1e-12, 0)),
        Contract("the gradient test ||g||_inf <= eps1 is done before the first iteration",
                 (_LM_TURNED, _X_LM, _UV_LM, 1e-3, 1e30)),
        Contract("the step test ||h|| <= eps2 (||x|| + eps2) stops the loop (eps2 = 1e-3)",
                 (_LM_TURNED, _X_LM, _UV_LM, 1e-3, 1e-8, 1e-3)),
        Contract("Raises ValueError if a target point is behind the camera at xi0",
                 (_XI_ORIGIN, np.array([[0.1, 0.2, 2.0], [0.3, -0.1, 1.5], [0.0, 0.1, -1.0]] * 4), np.zeros((12, 2)))),
    ],
    "dlt_initial_guess": [
        Contract("noise-free data give the camera back, alpha, beta > 0", (_X_D, _pixels(_XI_D, _X_D))),
        Contract("N = 6 points, the minimum, are accepted", (_X_D[:6], _pixels(_XI_D, _X_D[:6]))),
        Contract("ValueError if N < 6 (5 points)", (_X_D[:5], _pixels(_XI_D, _X_D[:5]))),
        Contract("ValueError if more than one singular value <= 1e-8 times the largest: coplanar points",
                 (_X_FLAT, _pixels(_XI_D, _X_FLAT))),
        Contract("ValueError for coplanar points with noisy pixels (the plane's null vectors survive noise, <= 1e-8)",
                 (_X_FLAT, _pixels(_XI_D, _X_FLAT) + np.random.default_rng(6063).normal(scale=0.5, size=(20, 2)))),
        Contract("ValueError if more than one singular value <= 1e-8 times the largest: a twisted cubic through the centre",
                 (_X_CUBIC, _pixels(_XI_D, _X_CUBIC))),
        Contract("ValueError if all points but one lie on a plane (s_4 <= 1e-8 s_1 for the others), noisy pixels",
                 _plane_plus_one(0.0, noise=0.5)),
        Contract("no error when the others have s_4 ~ 2.4e-8 s_1, just above 1e-8 s_1", _DLT_INSIDE),
        Contract("ValueError when the others have s_4 ~ 7e-9 s_1 <= 1e-8 s_1 (noisy pixels)", _DLT_OUTSIDE),
        Contract("the test s_4 <= 1e-8 s_1 is on normalised coordinates: target scaled by 1e-3, s_4 ~ 2.4e-8 s_1, no error",
                 _scaled(_DLT_INSIDE, 1e-3)),
        Contract("the test s_4 <= 1e-8 s_1 is on normalised coordinates: target scaled by 1e3, s_4 ~ 2.4e-8 s_1, no error",
                 _scaled(_DLT_INSIDE, 1e3)),
        Contract("the test s_4 <= 1e-8 s_1 is on normalised coordinates: target scaled by 1e3, s_4 ~ 7e-9 s_1, ValueError",
                 _scaled(_DLT_OUTSIDE, 1e3)),
        Contract("the test s_4 <= 1e-8 s_1 is on normalised coordinates: target scaled by 1e-3, s_4 ~ 7e-9 s_1, ValueError",
                 _scaled(_DLT_OUTSIDE, 1e-3)),
        Contract("noise-free data at scale 1e-3 give the camera back", _scaled((_X_D, _pixels(_XI_D, _X_D)), 1e-3)),
    ],
    "calibrate": [
        Contract("DLT start refined by Levenberg-Marquardt: the minimum", (_X_LM, _UV_LM)),
        Contract("Raises ValueError like dlt_initial_guess: coplanar target", (_X_FLAT, _pixels(_XI_D, _X_FLAT))),
        Contract("Raises ValueError like dlt_initial_guess: all points but one on a plane", _plane_plus_one(0.0, noise=0.5)),
    ],
    "parameter_covariance": [
        Contract("cov = sigma^2 (J^T J)^-1, sigma = sqrt(|f|^2 / (2N - 11))", (_XI_A, _X_A, _UV_A)),
        Contract("2N = 12 > 11: accepted (one degree of freedom)", (_fixed_problem(6006, n=6)[0], _X_COV, _UV_COV)),
        Contract("Raises ValueError if 2N <= 11 (N = 5)", (_fixed_problem(6006, n=6)[0], _X_COV[:5], _UV_COV[:5])),
    ],
}

CHECKS = [
    Check("test_rodrigues", "rodrigues", _cases_rodrigues, same_rotation(atol=1e-12),
          forbid=("cv2.Rodrigues",),
          contracts=CONTRACTS['rodrigues']),
    Check("test_projection_matrix", "projection_matrix", _cases_xi, allclose(rtol=1e-10, atol=1e-8),
          contracts=CONTRACTS['projection_matrix']),
    Check("test_project_params", "project_params", _cases_project, allclose(rtol=1e-10, atol=1e-8),
          contracts=CONTRACTS['project_params']),
    Check("test_reprojection_residuals", "reprojection_residuals", _cases_residuals, allclose(rtol=1e-10, atol=1e-8),
          contracts=CONTRACTS['reprojection_residuals']),
    Check("test_numeric_jacobian", "numeric_jacobian", _cases_jacobian, custom(_numeric_jacobian_close),
          contracts=CONTRACTS['numeric_jacobian']),
    # exact derivatives: tight enough that finite differences (errors ~1e-7 on entries ~1e3) fail
    Check("test_projection_matrix_derivatives", "projection_matrix_derivatives", _cases_dM,
          allclose(rtol=1e-11, atol=1e-9),
          contracts=CONTRACTS['projection_matrix_derivatives']),
    Check("test_analytic_jacobian", "analytic_jacobian", _cases_jacobian, allclose(rtol=1e-11, atol=1e-9),
          contracts=CONTRACTS['analytic_jacobian']),
    Check("test_gauss_newton_step", "gauss_newton_step", _cases_gn, allclose(rtol=1e-6, atol=1e-8),
          contracts=CONTRACTS['gauss_newton_step']),
    Check("test_levenberg_marquardt", "levenberg_marquardt", _cases_lm, custom(_lm_result), forbid=NO_SOLVERS,
          contracts=CONTRACTS['levenberg_marquardt']),
    Check("test_dlt_initial_guess", "dlt_initial_guess", _cases_dlt, custom(_dlt_result),
          contracts=CONTRACTS['dlt_initial_guess']),
    Check("test_calibrate", "calibrate", _cases_calibrate, custom(_calibrate_result), forbid=NO_SOLVERS,
          contracts=CONTRACTS['calibrate']),
    Check("test_parameter_covariance", "parameter_covariance", _cases_cov, custom(_covariance_result),
          contracts=CONTRACTS['parameter_covariance']),
]


# ------------------------------------------------ derivations (graded symbolically) and quick checks
# A derivation's answer is a sympy object; it crosses the wire as an expression tree and is compared
# with the reference's in the grader's process (autograder.symbolic), as a function of the symbols
# the exercise names, with the exercise's assumptions. A quick check has one case and one answer.
CHECKS += [
    Check(grade_id="test_derive_translation_jacobian", function="derive_translation_jacobian",
          cases=lambda rng: [()],
          compare=symbolic(symbols=("alpha", "beta", "gamma", "u0", "v0", "X", "Y", "Z", "t1", "t2", "t3"))),
    Check(grade_id="test_derive_gain_ratio", function="derive_gain_ratio",
          cases=lambda rng: [()],
          compare=symbolic(symbols=("x", "c", "mu"), assumptions={"mu": {"positive": True}})),
    Check(grade_id="test_derive_gauss_newton_step", function="derive_gauss_newton_step",
          cases=lambda rng: [()], compare=symbolic(symbols=("x1", "x2"))),
    Check(grade_id="test_quick_behind_camera", function="quick_behind_camera",
          cases=lambda rng: [()], compare=equal()),
    Check(grade_id="test_quick_residual_count", function="quick_residual_count",
          cases=lambda rng: [()], compare=equal()),
    Check(grade_id="test_quick_noise_double", function="quick_noise_double",
          cases=lambda rng: [()], compare=equal()),
]
