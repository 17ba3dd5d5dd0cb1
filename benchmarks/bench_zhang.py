"""Chapter 07's reference calibration against ``cv2.calibrateCamera`` on Zhang's data.

Not a timed test.  On Zhang's five views (published points, ``camgeo.data.load_zhang1998``):

1. the chapter's reference ``calibrate_zhang`` (extracted from the solution notebook by
   ``autograder.reference``: normalised DLT + ML homographies, closed form, linear k1 k2,
   complete ML refinement with MINPACK's Levenberg-Marquardt), with skew and with zero skew;
2. ``cv2.calibrateCamera`` with ``CALIB_FIX_K3 | CALIB_ZERO_TANGENT_DIST`` (the same model
   as Zhang's without skew).

Accuracy: every parameter against Zhang's published result (his file, six digits) and the
RMS reprojection error (per point, Euclidean); the zero-skew reference against OpenCV.
Time: the best and median of ``--repeat`` runs each; the ratio reference / OpenCV is printed.

Usage: ``python benchmarks/bench_zhang.py [--repeat 10] [--json out.json]``
(with the data mirror: ``CAMGEO_DATA_MIRROR=/path/to/data python benchmarks/bench_zhang.py``).
"""
from __future__ import annotations

import argparse
import json
import pathlib
import statistics
import sys
import time

import numpy as np

REPO = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

import cv2  # noqa: E402

from autograder import reference  # noqa: E402
from camgeo import data  # noqa: E402

NAMES = ("alpha", "beta", "gamma", "u0", "v0", "k1", "k2")


def params(A, k):
    return dict(zip(NAMES, (A[0, 0], A[1, 1], A[0, 1], A[0, 2], A[1, 2], k[0], k[1])))


def timed(fn, repeat):
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return out, min(times), statistics.median(times)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=10)
    ap.add_argument("--json", type=pathlib.Path)
    args = ap.parse_args(argv)

    zhang = data.load_zhang1998(images=False)
    ref = reference.load("07_zhang")
    M, obs, pub = zhang.model, zhang.observed, zhang.published

    ours, t_ours, t_ours_med = timed(lambda: ref.calibrate_zhang(M, obs), args.repeat)
    ours0, t_zs, t_zs_med = timed(lambda: ref.calibrate_zhang(M, obs, zero_skew=True), args.repeat)
    objp = [np.column_stack([M, np.zeros(len(M))]).astype(np.float32)] * len(obs)
    imgp = [o.astype(np.float32) for o in obs]
    flags = cv2.CALIB_FIX_K3 | cv2.CALIB_ZERO_TANGENT_DIST
    (cv_rms, K, dist, _r, _t), t_cv, t_cv_med = timed(
        lambda: cv2.calibrateCamera(objp, imgp, (640, 480), None, None, flags=flags), args.repeat)
    dist = dist.ravel()

    p_ours, p_zs = params(ours["A"], ours["k"]), params(ours0["A"], ours0["k"])
    p_cv = params(K, dist[:2])
    print("Zhang's data, 5 views x 256 points; times: best (median) of %d runs" % args.repeat)
    print("%-6s %12s %12s %14s %12s" % ("", "published", "reference", "ref. 0 skew", "OpenCV"))
    for n in NAMES:
        print("%-6s %12.6g %12.6g %14.6g %12.6g" % (n, pub[n], p_ours[n], p_zs[n], p_cv[n]))
    print("%-6s %12s %12.5f %14.5f %12.5f" % ("RMS px", "0.335", ours["rms"], ours0["rms"], cv_rms))
    worst_pub = max(abs(p_ours[n] - pub[n]) / max(abs(pub[n]), 1e-12) for n in NAMES)
    worst_cv = max(abs(p_zs[n] - p_cv[n]) for n in ("alpha", "beta", "u0", "v0"))
    print("reference vs Zhang's published: largest relative difference %.2e" % worst_pub)
    print("reference (zero skew) vs OpenCV: largest difference %.2e px in fx, fy, cx, cy" % worst_cv)
    print("time: reference %.1f ms (%.1f), zero skew %.1f ms (%.1f), OpenCV %.1f ms (%.1f)"
          % (1e3 * t_ours, 1e3 * t_ours_med, 1e3 * t_zs, 1e3 * t_zs_med, 1e3 * t_cv, 1e3 * t_cv_med))
    ratio = t_ours / t_cv
    print("ratio reference / OpenCV (best times): %.1f" % ratio)
    if args.json:
        args.json.write_text(json.dumps({
            "published": {n: pub[n] for n in NAMES}, "reference": p_ours, "reference_zero_skew": p_zs,
            "opencv": p_cv, "rms": {"reference": ours["rms"], "reference_zero_skew": ours0["rms"], "opencv": cv_rms},
            "seconds": {"reference": t_ours, "reference_zero_skew": t_zs, "opencv": t_cv}, "ratio": ratio,
        }, indent=2, default=float))
    return 0


if __name__ == "__main__":
    sys.exit(main())
