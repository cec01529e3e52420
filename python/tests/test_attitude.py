"""The scalar-last quaternion and its converters against scipy.spatial.transform.Rotation."""
import numpy as np
import pytest

from magadcs import attitude

Rotation = pytest.importorskip("scipy.spatial.transform").Rotation


def random_q(n, seed=3):
    q = np.random.default_rng(seed).normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=1)[:, None]


def test_matrix_is_the_transpose_of_scipys():
    # scipy's quaternion is scalar-last like magadcs's, but its as_matrix() is the active
    # (body -> reference) matrix: the transpose of eq. 3.24. Rounding only: 1e-14 absolute.
    q = random_q(1000)
    np.testing.assert_allclose(attitude.matrix(q), np.transpose(Rotation.from_quat(q).as_matrix(), (0, 2, 1)),
                               rtol=0, atol=1e-14)


def test_scalar_first_converters():
    q = random_q(100)
    wxyz = attitude.to_scalar_first(q)
    np.testing.assert_array_equal(wxyz, q[:, [3, 0, 1, 2]])  # the same numbers reordered
    np.testing.assert_array_equal(attitude.from_scalar_first(wxyz), q)
    # a Hamilton quaternion's matrix (scipy from [x y z w] = wxyz reordered) is body -> reference
    R_h = Rotation.from_quat(wxyz[:, [1, 2, 3, 0]]).as_matrix()
    np.testing.assert_allclose(np.transpose(R_h, (0, 2, 1)), attitude.matrix(q), rtol=0, atol=1e-14)


def test_composition_round_trips_and_axis_angle():
    a, b = random_q(50, 1), random_q(50, 2)
    np.testing.assert_allclose(attitude.matrix(attitude.multiply(a, b)), attitude.matrix(a) @ attitude.matrix(b),
                               rtol=0, atol=1e-14)
    # R(q) then q(R): the same rotation (q4 >= 0 from from_matrix)
    q = random_q(200)
    back = attitude.from_matrix(attitude.matrix(q))
    np.testing.assert_allclose(back, q * np.sign(q[:, 3])[:, None], rtol=0, atol=1e-14)
    # axis-angle: scipy's rotation vector of the same rotation (passive: the inverse's)
    axis = np.array([[1.0, 2.0, -0.5]])
    qa = attitude.from_axis_angle(axis, [0.7])
    rv = Rotation.from_quat(qa).as_rotvec()
    np.testing.assert_allclose(rv[0], 0.7 * axis[0] / np.linalg.norm(axis[0]), rtol=0, atol=1e-14)
    assert attitude.angle_rad(qa[0]) == pytest.approx(0.7, abs=1e-14)
    # Euler 1-2-3 round trip
    ang = np.array([0.1, -0.4, 2.0])
    np.testing.assert_allclose(attitude.euler123_from_matrix(attitude.matrix_from_euler123(ang)), ang, atol=1e-14)


def test_near_identity():
    q = np.array([1e-9, -2e-9, 3e-9, 1.0])
    q = q / np.linalg.norm(q)
    np.testing.assert_allclose(attitude.matrix(q), Rotation.from_quat(q).as_matrix().T, atol=1e-15)
