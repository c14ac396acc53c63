import numpy as np
import pytest

from designer.frames import (
    matrix_to_rpy,
    matrix_to_wxyz,
    matrix_to_xyzw,
    pose_to_transform,
    rpy_to_matrix,
    rpy_to_wxyz,
    transform_to_pose,
    wxyz_to_matrix,
    wxyz_to_xyzw,
    wxyz_vertical,
    xyzw_to_wxyz,
)


def test_rpy_order_is_rz_ry_rx():
    roll, pitch, yaw = 0.3, -0.2, 1.1
    Rx = np.array([[1, 0, 0], [0, np.cos(roll), -np.sin(roll)], [0, np.sin(roll), np.cos(roll)]])
    Ry = np.array(
        [[np.cos(pitch), 0, np.sin(pitch)], [0, 1, 0], [-np.sin(pitch), 0, np.cos(pitch)]]
    )
    Rz = np.array([[np.cos(yaw), -np.sin(yaw), 0], [np.sin(yaw), np.cos(yaw), 0], [0, 0, 1]])
    np.testing.assert_allclose(rpy_to_matrix([roll, pitch, yaw]), Rz @ Ry @ Rx, atol=1e-12)


def test_rpy_round_trip_vectorised():
    rng = np.random.default_rng(1)
    rpy = rng.uniform([-3, -1.5, -3], [3, 1.5, 3], size=(50, 3))
    np.testing.assert_allclose(matrix_to_rpy(rpy_to_matrix(rpy)), rpy, atol=1e-10)
    poses = np.concatenate([rng.normal(size=(50, 3)), rpy], axis=1)
    np.testing.assert_allclose(transform_to_pose(pose_to_transform(poses)), poses, atol=1e-10)


def test_quaternion_orders():
    R = rpy_to_matrix([0.0, 0.0, np.pi / 2])
    xyzw = matrix_to_xyzw(R)
    np.testing.assert_allclose(np.abs(xyzw), [0, 0, np.sqrt(0.5), np.sqrt(0.5)], atol=1e-12)
    wxyz = xyzw_to_wxyz(xyzw)
    assert abs(wxyz[0]) == abs(xyzw[3])
    np.testing.assert_allclose(wxyz_to_xyzw(wxyz), xyzw)


def test_closed_form_rotations_equal_scipy_to_1e12():
    """The closed-form ``Rz·Ry·Rx`` against scipy's Euler rotations, over random angles
    (gimbal lock and beyond ±π included) and any leading shape."""
    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(12)
    rpy = rng.uniform(-2 * np.pi, 2 * np.pi, size=(4, 250, 3))
    rpy[0, :10, 1] = np.pi / 2  # gimbal lock
    rpy[0, 10:20, 1] = -np.pi / 2
    rpy[1, :10] = 0.0
    expected = Rotation.from_euler("ZYX", rpy.reshape(-1, 3)[:, ::-1]).as_matrix()
    got = rpy_to_matrix(rpy)
    assert got.shape == (4, 250, 3, 3)
    np.testing.assert_allclose(got.reshape(-1, 3, 3), expected, rtol=0, atol=1e-12)
    assert rpy_to_matrix([0.1, 0.2, 0.3]).shape == (3, 3)
    np.testing.assert_allclose(
        rpy_to_matrix([0.1, 0.2, 0.3]),
        Rotation.from_euler("ZYX", [0.3, 0.2, 0.1]).as_matrix(),
        rtol=0,
        atol=1e-12,
    )


def test_transforms_are_homogeneous_with_scipy_rotations():
    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(3)
    poses = np.concatenate([rng.normal(size=(40, 3)), rng.uniform(-4, 4, (40, 3))], axis=1)
    T = pose_to_transform(poses)
    np.testing.assert_array_equal(T[:, 3], np.tile([0.0, 0.0, 0.0, 1.0], (40, 1)))
    np.testing.assert_array_equal(T[:, :3, 3], poses[:, :3])
    expected = Rotation.from_euler("ZYX", poses[:, :2:-1]).as_matrix()
    np.testing.assert_allclose(T[:, :3, :3], expected, rtol=0, atol=1e-12)


def test_closed_form_inverse_and_quaternions_equal_scipy():
    """:func:`matrix_to_rpy` against scipy's ``as_euler("ZYX")`` (gimbal lock included: roll 0,
    scipy's convention there), :func:`rpy_to_wxyz` and :func:`matrix_to_wxyz` against scipy's
    quaternions (up to sign), over random angles and any leading shape."""
    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(21)
    rpy = rng.uniform(-2 * np.pi, 2 * np.pi, size=(3, 200, 3))
    rpy[0, :10, 1] = np.pi / 2  # gimbal lock
    rpy[0, 10:20, 1] = -np.pi / 2
    R = rpy_to_matrix(rpy)
    scipy_rot = Rotation.from_matrix(R.reshape(-1, 3, 3))
    got = matrix_to_rpy(R)
    assert got.shape == (3, 200, 3)
    flat = got.reshape(-1, 3)
    locked = np.abs(np.abs(flat[:, 1]) - np.pi / 2) < 1e-6
    assert locked.sum() == 20
    with pytest.warns(UserWarning, match="Gimbal lock"):  # scipy says so and sets roll to 0
        expected = scipy_rot.as_euler("ZYX")[:, ::-1]
    np.testing.assert_allclose(flat[~locked], expected[~locked], rtol=0, atol=1e-12)
    np.testing.assert_allclose(flat[locked, 0], 0.0, atol=1e-12)
    # at gimbal lock the angles differ from scipy's but give the same rotation
    np.testing.assert_allclose(rpy_to_matrix(flat), R.reshape(-1, 3, 3), rtol=0, atol=1e-12)

    def same_up_to_sign(a, b):
        sign = np.sign(np.sum(a * b, axis=-1, keepdims=True))
        np.testing.assert_allclose(a * sign, b, rtol=0, atol=1e-12)

    expected_wxyz = xyzw_to_wxyz(scipy_rot.as_quat())
    wxyz = rpy_to_wxyz(rpy)
    assert wxyz.shape == (3, 200, 4)
    same_up_to_sign(wxyz.reshape(-1, 4), expected_wxyz)
    same_up_to_sign(np.array([matrix_to_wxyz(m) for m in R.reshape(-1, 3, 3)]), expected_wxyz)


def test_the_vertical_in_a_quaternions_frame_is_its_matrixs_third_row():
    rng = np.random.default_rng(3)
    for rpy in rng.uniform(-np.pi / 2, np.pi / 2, (20, 3)):
        q = rpy_to_wxyz(rpy)
        np.testing.assert_allclose(wxyz_vertical(q), wxyz_to_matrix(q)[2], atol=1e-12)
