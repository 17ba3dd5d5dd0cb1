"""Chapter 08's helpers in camgeo: exact-size printable targets, the renderer, OpenCV's sample photos."""
import numpy as np
import pytest

from camgeo import data, render, targets


@pytest.mark.parametrize("paper", ["A4", "Letter"])
def test_target_pdfs_have_the_paper_size_and_the_board_fits(tmp_path, paper):
    w, h = targets.PAPER_MM[paper]
    for page in (targets.chessboard_pdf(tmp_path / "c.pdf", paper=paper),
                 targets.charuco_pdf(tmp_path / "a.pdf", paper=paper)):
        assert np.allclose(targets.pdf_page_size_mm(page["path"]), (h, w), atol=0.01)   # landscape
    with pytest.raises(ValueError):
        targets.chessboard_pdf(tmp_path / "big.pdf", square_mm=40.0, paper=paper)
    with pytest.raises(ValueError):
        targets.chessboard_pdf(tmp_path / "x.pdf", paper="A3")


def test_chessboard_squares_print_at_their_size(tmp_path):
    # the page drawn to pixels: the board's dark squares are 20 mm wide at the page's own scale
    page = targets.chessboard_pdf(tmp_path / "c.pdf", paper="A4")
    fig = page["figure"]
    fig.set_dpi(127)                                  # 5 px per mm
    fig.canvas.draw()
    img = np.asarray(fig.canvas.buffer_rgba())[..., 0]
    row = img[int(round((10.0 + 10.0 + 10.0) * 5))]      # through the middle of the first row of squares
    dark = (row < 128).astype(int)
    starts, ends = np.flatnonzero(np.diff(dark) == 1), np.flatnonzero(np.diff(dark) == -1)
    widths = (ends - starts[: len(ends)]) / 5.0
    assert len(widths) == 5 and np.allclose(widths, 20.0, atol=0.4), widths


def test_charuco_object_points_match_opencv_board():
    page_pts = np.asarray(targets.charuco_board().getChessboardCorners(), float)
    assert page_pts.shape == (24, 3) and np.allclose(page_pts[0], [27.0, 27.0, 0.0])


def test_rendered_corners_are_where_the_camera_puts_them():
    import cv2
    ps = render.chessboard_photo_set(seed=3, n=4)
    for img, truth, _kind in zip(ps.images, ps.corners, ps.kind):
        found, c = cv2.findChessboardCorners(img, ps.inner)
        assert found
        c = cv2.cornerSubPix(img, c, (5, 5), (-1, -1), (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_COUNT, 40, 1e-3))
        assert np.median(np.linalg.norm(c.reshape(-1, 2) - truth, axis=1)) < 0.1


def test_photo_set_is_seeded():
    a, b = render.chessboard_photo_set(seed=5, n=3), render.chessboard_photo_set(seed=5, n=3)
    assert all(np.array_equal(x, y) for x, y in zip(a.images, b.images))


def test_opencv_left_loads_through_the_registry():
    left = data.load_opencv_left()
    assert left.images.shape == (13, 480, 640) and left.images.dtype == np.uint8
    assert left.names[0] == "left01.jpg" and "left10.jpg" not in left.names
    assert left.opencv["camera_matrix"].shape == (3, 3) and left.opencv["distortion"].shape == (5,)
    assert np.isclose(left.opencv["rms"], 0.3926, atol=1e-4) and left.opencv["per_view_rms"].shape == (13,)
    registry = data.read_registry()
    assert all(("opencv_left", n) in registry for n in left.names + ("left_intrinsics.yml",))
