#include "magadcs/attitude/quaternion.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "magadcs/error.hpp"

namespace magadcs {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;  // eq. 3.25
  return s;
}

Quaternion Quaternion::from_axis_angle(const Eigen::Vector3d& axis, double angle_rad) {
  const double n = axis.norm();
  if (!std::isfinite(n) || !std::isfinite(angle_rad)) throw Error("quaternion: axis or angle is not finite");
  if (n == 0.0) throw Error("quaternion: rotation axis is zero");
  const Eigen::Vector3d a = axis / n * std::sin(angle_rad / 2.0);  // eq. 3.36
  return {a.x(), a.y(), a.z(), std::cos(angle_rad / 2.0)};
}

Quaternion Quaternion::normalized() const {
  const double n = v_.norm();
  if (!std::isfinite(n)) throw Error("quaternion is not finite");
  if (n == 0.0) throw Error("quaternion is zero: it describes no rotation");
  return Quaternion(Eigen::Vector4d(v_ / n));
}

Eigen::Matrix3d Quaternion::matrix() const {
  // eq. 3.24 is homogeneous of degree 2 in q, so R(q/|q|) = R(q) / |q|^2: no square root.
  const double n2 = v_.squaredNorm();
  if (!std::isfinite(n2)) throw Error("quaternion is not finite");
  if (n2 == 0.0) throw Error("quaternion is zero: it describes no rotation");
  const double s = 1.0 / n2;
  const double q1 = v_[0], q2 = v_[1], q3 = v_[2], q4 = v_[3];
  const double d = (q4 * q4 - q1 * q1 - q2 * q2 - q3 * q3) * s;
  const double t = 2.0 * s;
  Eigen::Matrix3d R;
  R << d + t * q1 * q1, t * (q1 * q2 + q4 * q3), t * (q1 * q3 - q4 * q2),  //
      t * (q2 * q1 - q4 * q3), d + t * q2 * q2, t * (q2 * q3 + q4 * q1),   //
      t * (q3 * q1 + q4 * q2), t * (q3 * q2 - q4 * q1), d + t * q3 * q3;
  return R;
}

Quaternion Quaternion::from_matrix(const Eigen::Matrix3d& R) {
  if (!R.allFinite()) throw Error("rotation matrix is not finite");
  // From eq. 3.24: 4 q4^2 = 1 + tr R, 4 qi^2 = 1 + 2 R_ii - tr R, and the off-diagonal sums and
  // differences give the products; divide by the largest of the four (Shepperd 1978).
  const double tr = R.trace();
  const double d[4] = {1.0 + 2.0 * R(0, 0) - tr, 1.0 + 2.0 * R(1, 1) - tr, 1.0 + 2.0 * R(2, 2) - tr,
                       1.0 + tr};
  int k = 0;
  for (int i = 1; i < 4; ++i)
    if (d[i] > d[k]) k = i;
  Eigen::Vector4d q;
  const double s = std::sqrt(std::max(d[k], 0.0));  // = 2 |q_k|
  if (!(s > 0.0)) throw Error("rotation matrix is not a rotation");
  const double f = 0.5 / s;  // 1 / (4 |q_k|)
  switch (k) {
    case 3:  // eq. 3.26-3.27
      q << (R(1, 2) - R(2, 1)) * f, (R(2, 0) - R(0, 2)) * f, (R(0, 1) - R(1, 0)) * f, 0.5 * s;
      break;
    case 0:
      q << 0.5 * s, (R(0, 1) + R(1, 0)) * f, (R(0, 2) + R(2, 0)) * f, (R(1, 2) - R(2, 1)) * f;
      break;
    case 1:
      q << (R(0, 1) + R(1, 0)) * f, 0.5 * s, (R(1, 2) + R(2, 1)) * f, (R(2, 0) - R(0, 2)) * f;
      break;
    default:
      q << (R(0, 2) + R(2, 0)) * f, (R(1, 2) + R(2, 1)) * f, 0.5 * s, (R(0, 1) - R(1, 0)) * f;
      break;
  }
  // |q| = 1 to rounding for an orthonormal R; q4 >= 0 (q and -q are the same rotation)
  return Quaternion(q).canonical();
}

Quaternion Quaternion::from_hamilton(const Eigen::Vector4d& wxyz) {
  // Hamilton's matrix of [w x y z] (body -> reference, v_r = R_H v_b) is the transpose of
  // eq. 3.24 for the same four numbers (Shuster 1993, "A survey of attitude representations",
  // sec. 5): the same attitude, only reordered.
  return {wxyz[1], wxyz[2], wxyz[3], wxyz[0]};
}

Eigen::Vector4d Quaternion::to_hamilton() const { return {v_[3], v_[0], v_[1], v_[2]}; }

double Quaternion::angle_rad() const {
  const Quaternion u = normalized();
  return 2.0 * std::atan2(u.vec().norm(), std::abs(u.scalar()));
}

Quaternion operator*(const Quaternion& a, const Quaternion& b) {
  // R(a) R(b) for eq. 3.24: [a4 b + b4 a - a x b ; a4 b4 - a.b]
  const Eigen::Vector3d av = a.vec();
  const Eigen::Vector3d bv = b.vec();
  const Eigen::Vector3d v = a.scalar() * bv + b.scalar() * av - av.cross(bv);
  return {v.x(), v.y(), v.z(), a.scalar() * b.scalar() - av.dot(bv)};
}

Eigen::Vector4d quaternion_rate(const Eigen::Vector4d& q, const Eigen::Vector3d& w) {
  // eq. 3.42
  const double q1 = q[0], q2 = q[1], q3 = q[2], q4 = q[3];
  return 0.5 * Eigen::Vector4d(q4 * w.x() - q3 * w.y() + q2 * w.z(), q3 * w.x() + q4 * w.y() - q1 * w.z(),
                               -q2 * w.x() + q1 * w.y() + q4 * w.z(), -q1 * w.x() - q2 * w.y() - q3 * w.z());
}

Eigen::Vector3d euler123_from_matrix(const Eigen::Matrix3d& R) {
  // R = R3(psi) R2(theta) R1(phi), Ri the elementary reference -> body rotations, gives
  //   R(2,0) = sin(theta), R(2,1) = -cos(theta) sin(phi), R(2,2) = cos(theta) cos(phi),
  //   R(1,0) = -sin(psi) cos(theta), R(0,0) = cos(psi) cos(theta).
  if (!R.allFinite()) throw Error("rotation matrix is not finite");
  const double sin_theta = std::clamp(R(2, 0), -1.0, 1.0);
  const double theta = std::asin(sin_theta);
  if (std::abs(sin_theta) < 1.0 - 1e-12) {
    return {std::atan2(-R(2, 1), R(2, 2)), theta, std::atan2(-R(1, 0), R(0, 0))};
  }
  // theta = +-90 deg: only phi +- psi is defined; phi = 0 and R(0,1) = sin(psi), R(1,1) = cos(psi).
  return {0.0, theta, std::atan2(R(0, 1), R(1, 1))};
}

Eigen::Matrix3d matrix_from_euler123(const Eigen::Vector3d& a) {
  if (!a.allFinite()) throw Error("Euler angles are not finite");
  auto R1 = [](double x) {
    Eigen::Matrix3d m;
    m << 1, 0, 0, 0, std::cos(x), std::sin(x), 0, -std::sin(x), std::cos(x);
    return m;
  };
  auto R2 = [](double x) {
    Eigen::Matrix3d m;
    m << std::cos(x), 0, -std::sin(x), 0, 1, 0, std::sin(x), 0, std::cos(x);
    return m;
  };
  auto R3 = [](double x) {
    Eigen::Matrix3d m;
    m << std::cos(x), std::sin(x), 0, -std::sin(x), std::cos(x), 0, 0, 0, 1;
    return m;
  };
  return R3(a.z()) * R2(a.y()) * R1(a.x());
}

}  // namespace magadcs
