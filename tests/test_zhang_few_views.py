"""Chapter 07's calibrate_zhang on real photographs with few views (issue 17).

OpenCV's 13 sample chessboard photos (left01-left14, 9 x 6 inner corners, 640 x 480), read from
the data mirror. On 3-view subsets Zhang's closed form finds no real camera in about 7 % of the
triples (and converges outside the image in a few more); the reference then starts again from the
image centre. Every such triple must now calibrate, sanely, to a fit at least as good as OpenCV's
zero-skew one (the skew model has one parameter more). Only the triples that need the fallback are
calibrated here (the closed form is cheap to test for all 286), to keep the test fast.
"""
import itertools
import os
import pathlib

import numpy as np
import pytest

from autograder import reference

cv2 = pytest.importorskip("cv2")
SIZE = (640, 480)


@pytest.fixture(scope="module")
def left_views():
    folder = pathlib.Path(os.environ.get("CAMGEO_DATA_MIRROR", "")) / "opencv_left"
    files = sorted(folder.glob("left*.jpg"))
    if len(files) != 13:
        pytest.skip("OpenCV's left*.jpg photos are not in the data mirror (%s)" % folder)
    obs = []
    for f in files:
        img = cv2.imread(str(f), cv2.IMREAD_GRAYSCALE)
        ok, c = cv2.findChessboardCorners(img, (9, 6))
        assert ok, f.name
        c = cv2.cornerSubPix(img, c, (11, 11), (-1, -1), (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 30, 1e-3))
        obs.append(c.reshape(-1, 2))
    model = np.array([[x, y] for y in range(6) for x in range(9)], float)
    return model, np.array(obs, float)


def _closed_form_fails(ref, Hs, zero_skew):
    try:
        A = ref.intrinsics_from_b(ref.solve_b(Hs, zero_skew=zero_skew))
    except ValueError:
        return True
    return not (0 <= A[0, 2] <= SIZE[0] - 1 and 0 <= A[1, 2] <= SIZE[1] - 1)


@pytest.mark.parametrize("n_views,zero_skew", [(3, False), (2, True)])
def test_few_views_calibrate_where_the_closed_form_fails(left_views, n_views, zero_skew):
    ref = reference.load("07_zhang")
    model, obs = left_views
    Hs = np.array([ref.refine_homography(ref.homography_dlt(model, m), model, m) for m in obs])
    hard = [idx for idx in itertools.combinations(range(len(obs)), n_views)
            if _closed_form_fails(ref, Hs[list(idx)], zero_skew)]
    assert len(hard) >= (10 if n_views == 3 else 3), "the data no longer shows the closed form failing (%d)" % len(hard)
    obj = np.column_stack([model, np.zeros(len(model))]).astype(np.float32)
    problems = []
    for idx in hard:
        c = ref.calibrate_zhang(model, obs[list(idx)], zero_skew=zero_skew, image_size=SIZE)
        A = c["A"]
        cv_rms = cv2.calibrateCamera([obj] * n_views, [obs[i].astype(np.float32) for i in idx], SIZE, None, None,
                                     flags=cv2.CALIB_FIX_K3 | cv2.CALIB_ZERO_TANGENT_DIST)[0]
        if not (0 <= A[0, 2] <= SIZE[0] - 1 and 0 <= A[1, 2] <= SIZE[1] - 1):
            problems.append("%s: principal point (%.1f, %.1f) outside the image" % (idx, A[0, 2], A[1, 2]))
        # with skew (3 views) the fit can only be better than OpenCV's; with zero skew, the same model
        limit = 1.0 + 1e-6 if not zero_skew else 1.15
        if c["rms"] > limit * cv_rms:
            problems.append("%s: RMS %.4f px against OpenCV's %.4f px" % (idx, c["rms"], cv_rms))
    assert not problems, "\n".join(problems)
