"""The course's conventions, declared once.

Every chapter uses these and only these; chapter 00 explains each one and checks it
against OpenCV and scipy. Changing a value here changes the meaning of every chapter,
which is why the tests pin them.
"""

import numpy as np

#: Vectors are columns in the maths (x' = R x). In code, a batch of N points is an
#: (N, d) array, one point per row, transformed by ``X @ R.T + t``.
VECTOR_LAYOUT = "column"
BATCH_AXIS = 0

#: Homogeneous coordinates carry their scale last: (x, y, 1), (X, Y, Z, 1).
HOMOGENEOUS_SCALE_INDEX = -1

#: Frame notation (Craig): ``R_AB`` is frame B seen from frame A, its columns are B's axes
#: written in A, and p_A = R_AB p_B + t_AB; T_AC = T_AB T_BC.
FRAME_NOTATION = "R_AB maps B coordinates to A coordinates"

#: Rotation matrices act on points (active): x' = R x moves the point in a fixed frame.
ROTATION_SENSE = "active"

#: All frames are right-handed: x cross y = z.
HANDEDNESS = "right"

#: Extrinsics map world to camera coordinates (OpenCV's rvec, tvec): X_c = R X_w + t.
EXTRINSICS = "world_to_camera"

#: The camera looks along +z; x points right and y points down in the image.
CAMERA_FORWARD = np.array([0.0, 0.0, 1.0])
CAMERA_RIGHT = np.array([1.0, 0.0, 0.0])
CAMERA_DOWN = np.array([0.0, 1.0, 0.0])

#: Pixel coordinates: u right, v down; the centre of the top-left pixel is (0, 0), so
#: integer coordinates are pixel centres (as in OpenCV). Pixel (i, j) = image[v, u].
PIXEL_CENTRE_OFFSET = 0.0

#: OpenCV's order of the distortion coefficients, applied in normalised coordinates.
DISTORTION_ORDER = ("k1", "k2", "p1", "p2", "k3")

#: Quaternions are (w, x, y, z), scalar first, with the Hamilton product.
#: scipy's Rotation uses (x, y, z, w).
QUATERNION_ORDER = ("w", "x", "y", "z")
SCIPY_QUATERNION_ORDER = ("x", "y", "z", "w")

#: Euler angles as in the lecture notes: R = Rz(gamma) @ Ry(beta) @ Rx(alpha), i.e. roll
#: alpha about x first, then pitch beta about y, then yaw gamma about z, all about the
#: fixed axes (scipy: ``Rotation.from_euler("xyz", [alpha, beta, gamma])``, lower case =
#: extrinsic, or equivalently ``from_euler("ZYX", [gamma, beta, alpha])``, intrinsic).
EULER_ORDER = "Rz @ Ry @ Rx"

#: Angles are radians in code. Rotation vectors are axis * angle, as ``cv2.Rodrigues``.
ANGLE_UNIT = "radian"

#: The intrinsic matrix uses Zhang's skew gamma: K = [[alpha, gamma, u0], [0, beta, v0], [0, 0, 1]].
#: The textbook's skew angle theta relates by gamma = -alpha cot(theta) and
#: beta_K = beta_textbook / sin(theta) (chapter 03 derives it).
INTRINSICS_LAYOUT = (("alpha", "gamma", "u0"), ("0", "beta", "v0"), ("0", "0", "1"))


def intrinsic_matrix(alpha, beta, u0, v0, gamma=0.0):
    """The 3x3 intrinsic matrix in the course's layout (see :data:`INTRINSICS_LAYOUT`).

    Parameters are in pixels (alpha, beta: focal lengths in pixel units; u0, v0: principal
    point; gamma: skew). Returns a float (3, 3) array.
    """
    return np.array([[alpha, gamma, u0], [0.0, beta, v0], [0.0, 0.0, 1.0]], dtype=float)
