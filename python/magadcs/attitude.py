"""The attitude quaternion of the thesis (C++ magadcs/attitude/quaternion.hpp), as numpy arrays.

Convention: q = [q1 q2 q3 q4], vector part first and **scalar last** (eq. 3.23),
q = [a sin(Phi/2); cos(Phi/2)]. ``matrix(q)`` is eq. 3.24,
R = (q4^2 - q.q) 1 + 2 q q^T - 2 q4 [q]x, which maps reference-frame components to body
components: for q_bo, v_b = R_bo v_o ("passive", JPL/Shuster). Composition follows the
matrices: R(multiply(a, b)) = R(a) R(b).

Other libraries: Hamilton quaternions (Eigen, many others) are scalar-first, [w x y z], and
their rotation matrix is the **transpose** of eq. 3.24 (body -> reference): convert with
``to_scalar_first`` / ``from_scalar_first`` (the same four numbers reordered).
scipy.spatial.transform.Rotation takes scalar-last [x y z w] like magadcs, so
``Rotation.from_quat(q)`` accepts magadcs's numbers unchanged, but its ``as_matrix()`` is the
transpose of ``matrix(q)`` (tests/python checks both).

Every function takes one quaternion (4,) or many (N, 4) and answers in the same shape.
"""
from __future__ import annotations

from typing import Union

import numpy as np

from . import _core

_a = _core.attitude

ArrayLike = Union[np.ndarray, "list[float]"]


def _q(q: ArrayLike):
    arr = np.ascontiguousarray(q, dtype=float)
    if arr.ndim not in (1, 2) or arr.shape[-1] != 4:
        raise _core.Error(f"q: expected shape (4,) or (N, 4), got shape {arr.shape}")
    return arr.reshape(-1, 4), arr.ndim == 1


def _m(R: ArrayLike):
    arr = np.ascontiguousarray(R, dtype=float)
    if arr.ndim not in (2, 3) or arr.shape[-2:] != (3, 3):
        raise _core.Error(f"R: expected shape (3, 3) or (N, 3, 3), got shape {arr.shape}")
    return arr.reshape(-1, 3, 3), arr.ndim == 2


def _out(a: np.ndarray, single: bool) -> np.ndarray:
    return a[0] if single else a


def matrix(q: ArrayLike) -> np.ndarray:
    """Eq. 3.24 of the normalised q: reference -> body, (3, 3) or (N, 3, 3)."""
    qs, one = _q(q)
    return _out(_a.quaternion_matrix(qs), one)


def from_matrix(R: ArrayLike) -> np.ndarray:
    """The quaternion (q4 >= 0) of a reference -> body rotation matrix (Shepperd's method)."""
    Rs, one = _m(R)
    return _out(_a.quaternion_from_matrix(Rs), one)


def to_scalar_first(q: ArrayLike) -> np.ndarray:
    """magadcs [q1 q2 q3 q4] -> Hamilton [w x y z] (Eigen; matrix = transpose of eq. 3.24)."""
    qs, one = _q(q)
    return _out(_a.to_scalar_first(qs), one)


def from_scalar_first(wxyz: ArrayLike) -> np.ndarray:
    """Hamilton [w x y z] -> magadcs [q1 q2 q3 q4]."""
    qs, one = _q(wxyz)
    return _out(_a.from_scalar_first(qs), one)


def multiply(a: ArrayLike, b: ArrayLike) -> np.ndarray:
    """a * b with R(a b) = R(a) R(b) (e.g. q_bi = q_bo * q_oi); either may be one quaternion."""
    qa, one_a = _q(a)
    qb, one_b = _q(b)
    return _out(_a.quaternion_multiply(qa, qb), one_a and one_b)


def conjugate(q: ArrayLike) -> np.ndarray:
    """[-q1 -q2 -q3 q4]: the inverse rotation of a unit quaternion."""
    return np.asarray(q, dtype=float) * np.array([-1.0, -1.0, -1.0, 1.0])


def normalized(q: ArrayLike) -> np.ndarray:
    """q / |q| (magadcs.Error for a zero or non-finite quaternion)."""
    qs, one = _q(q)
    return _out(_a.quaternion_normalized(qs), one)


def angle_rad(q: ArrayLike) -> Union[float, np.ndarray]:
    """Rotation angle [rad, 0..pi]: 2 atan2(|q_vec|, |q4|)."""
    qs, one = _q(q)
    out = _a.quaternion_angle_rad(qs)
    return float(out[0]) if one else out


def from_axis_angle(axis: ArrayLike, angle_rad: ArrayLike) -> np.ndarray:
    """Eq. 3.36: [a sin(Phi/2); cos(Phi/2)] (axis need not be normalised, must not be zero)."""
    ax = np.ascontiguousarray(axis, dtype=float)
    one = ax.ndim == 1
    out = _a.quaternion_from_axis_angle(ax.reshape(-1, 3), np.ascontiguousarray(angle_rad, dtype=float).reshape(-1))
    return _out(out, one)


def euler123_from_matrix(R: ArrayLike) -> np.ndarray:
    """Roll, pitch, yaw [rad] of the 1-2-3 sequence, R = R3(psi) R2(theta) R1(phi)."""
    Rs, one = _m(R)
    return _out(_a.euler123_from_matrix(Rs), one)


def matrix_from_euler123(phi_theta_psi_rad: ArrayLike) -> np.ndarray:
    """R = R3(psi) R2(theta) R1(phi), reference -> body."""
    a = np.ascontiguousarray(phi_theta_psi_rad, dtype=float)
    one = a.ndim == 1
    return _out(_a.matrix_from_euler123(a.reshape(-1, 3)), one)


__all__ = ["matrix", "from_matrix", "to_scalar_first", "from_scalar_first", "multiply", "conjugate", "normalized",
           "angle_rad", "from_axis_angle", "euler123_from_matrix", "matrix_from_euler123"]
