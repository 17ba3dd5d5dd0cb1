"""The shared package: conventions are pinned and agree with the libraries; helpers behave."""

import cv2
import matplotlib
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from camgeo import conventions as conv
from camgeo import plotting, scenes

matplotlib.use("Agg")


def test_conventions_are_the_declared_ones():
    # Changing one of these silently changes every chapter: this test makes it loud.
    assert conv.VECTOR_LAYOUT == "column" and conv.ROTATION_SENSE == "active"
    assert conv.EXTRINSICS == "world_to_camera" and conv.HANDEDNESS == "right"
    assert conv.DISTORTION_ORDER == ("k1", "k2", "p1", "p2", "k3")
    assert conv.QUATERNION_ORDER == ("w", "x", "y", "z")
    np.testing.assert_array_equal(conv.CAMERA_FORWARD, [0, 0, 1])
    assert conv.PIXEL_CENTRE_OFFSET == 0.0


def test_camera_frame_is_right_handed():
    np.testing.assert_array_equal(np.cross(conv.CAMERA_RIGHT, conv.CAMERA_DOWN), conv.CAMERA_FORWARD)


def test_intrinsic_matrix_layout_matches_opencv_projection():
    K = conv.intrinsic_matrix(800.0, 780.0, 320.0, 240.0, gamma=0.0)
    X = np.array([[0.1, -0.2, 2.0]])
    uv, _ = cv2.projectPoints(X, np.zeros(3), np.zeros(3), K, None)
    expected = (K @ X[0])[:2] / X[0, 2]
    np.testing.assert_allclose(uv.reshape(2), expected, atol=1e-9)


def test_euler_order_is_rz_ry_rx_as_scipy_extrinsic_xyz():
    a, b, g = 0.3, -0.4, 1.1
    Rx = Rotation.from_rotvec([a, 0, 0]).as_matrix()
    Ry = Rotation.from_rotvec([0, b, 0]).as_matrix()
    Rz = Rotation.from_rotvec([0, 0, g]).as_matrix()
    np.testing.assert_allclose(Rz @ Ry @ Rx, Rotation.from_euler("xyz", [a, b, g]).as_matrix(), atol=1e-12)
    np.testing.assert_allclose(Rz @ Ry @ Rx, Rotation.from_euler("ZYX", [g, b, a]).as_matrix(), atol=1e-12)


def test_scipy_quaternions_are_scalar_last():
    q_xyzw = Rotation.from_rotvec([0, 0, np.pi / 2]).as_quat()
    np.testing.assert_allclose(q_xyzw, [0, 0, np.sqrt(0.5), np.sqrt(0.5)], atol=1e-12)


def test_random_rotation_is_seeded_and_proper():
    R1 = scenes.random_rotation(scenes.make_rng(7))
    R2 = scenes.random_rotation(scenes.make_rng(7))
    np.testing.assert_array_equal(R1, R2)
    np.testing.assert_allclose(R1 @ R1.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(R1) == pytest.approx(1.0)


def test_look_at_points_the_optical_axis_at_the_target():
    eye, target = np.array([3.0, -2.0, 1.5]), np.array([0.2, 0.1, 0.0])
    R, t = scenes.look_at(eye, target)
    assert np.linalg.det(R) == pytest.approx(1.0)
    np.testing.assert_allclose(R @ eye + t, 0, atol=1e-12)  # the camera centre maps to 0
    Xc = R @ target + t
    np.testing.assert_allclose(Xc[:2], 0, atol=1e-12)
    assert Xc[2] > 0, "the target must be in front of the camera (+z)"
    up_in_camera = R @ np.array([0, 0, 1.0])
    assert up_in_camera[1] < 0, "world up must point up in the image (-y in camera)"
    with pytest.raises(ValueError):
        scenes.look_at([0, 0, 5], [0, 0, 0], up=[0, 0, 1])


def test_planar_grid_and_box():
    grid = scenes.planar_grid(2, 3, 0.5)
    assert grid.shape == (6, 3) and np.all(grid[:, 2] == 0)
    np.testing.assert_allclose(grid[:3, 0], [0, 0.5, 1.0])
    X = scenes.random_points_in_box(scenes.make_rng(1), 100, [-1, -2, 3], [1, 2, 4])
    assert X.shape == (100, 3) and X[:, 2].min() >= 3 and X[:, 2].max() <= 4


def test_camera_frustum_starts_at_the_camera_centre():
    K = conv.intrinsic_matrix(500.0, 500.0, 319.5, 239.5)
    corners = plotting.camera_frustum_corners(K, (640, 480), depth=2.0)
    np.testing.assert_allclose(corners[:, 2], 2.0)
    # symmetric principal point: the frustum is symmetric about the optical axis
    np.testing.assert_allclose(corners[0, :2], -corners[2, :2])
    R, t = scenes.look_at([1.0, 2.0, 3.0], [0.0, 0.0, 0.0])
    ax = plotting.axes3d(title="smoke")
    plotting.draw_camera(ax, K, R, t, (640, 480), depth=0.5, label="cam")
    plotting.draw_points3d(ax, np.zeros((3, 3)))
    plotting.set_equal_3d(ax)
    first_ray = ax.lines[0].get_data_3d()
    np.testing.assert_allclose(np.array(first_ray)[:, 0], [1.0, 2.0, 3.0], atol=1e-12)
    fig, axes = plotting.panels(2, ["a", "b"], image_axes=True)
    assert len(axes) == 2 and axes[0].yaxis_inverted()
