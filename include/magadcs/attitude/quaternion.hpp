// The attitude quaternion of the thesis (sec. 3.2.2), the one quaternion type of magadcs.
//
// Convention: q = [q1 q2 q3 q4] with the vector part first and the scalar last (eq. 3.23),
// q = [a sin(Phi/2); cos(Phi/2)] for a rotation by Phi about the Euler axis a (eq. 3.36).
// matrix() is eq. 3.24,
//   R = (q4^2 - q.q) 1 + 2 q q^T - 2 q4 [q]x,
// which maps components in the reference frame to components in the body frame: for q_bo,
// v_b = R_bo v_o. Composition follows the matrices: R(a * b) = R(a) R(b), so
// q_bi = q_bo * q_oi. (This is the "passive", JPL/Shuster convention. Eigen's and Hamilton's
// quaternions are scalar-first and their toRotationMatrix() is the transpose, body -> reference:
// convert only at the edges with to_hamilton()/from_hamilton().)
// Kinematics (eq. 3.42): dq/dt = 1/2 [ [q]x + q4 1 ; -q^T ] w, with w the angular velocity of
// the body relative to the reference frame, in body components.
#pragma once

#include <Eigen/Core>

namespace magadcs {

class Quaternion {
 public:
  Quaternion() : v_(0.0, 0.0, 0.0, 1.0) {}  // identity
  Quaternion(double q1, double q2, double q3, double q4) : v_(q1, q2, q3, q4) {}
  explicit Quaternion(const Eigen::Vector4d& q1234) : v_(q1234) {}

  static Quaternion identity() { return {}; }
  // eq. 3.36; axis need not be normalised, but must not be zero or non-finite.
  static Quaternion from_axis_angle(const Eigen::Vector3d& axis, double angle_rad);
  // From a rotation matrix (reference -> body, as matrix()): Shepperd's method, which picks the
  // largest of q4^2, q1^2, q2^2, q3^2 to divide by (eq. 3.26-3.27 are its q4 branch), so it is
  // accurate for every rotation including 180 deg. Returns q4 >= 0.
  static Quaternion from_matrix(const Eigen::Matrix3d& R);
  // Hamilton scalar-first [w x y z] whose rotation matrix maps body -> reference (Eigen's
  // toRotationMatrix(), scipy's Rotation after reordering to scalar-last): the same four
  // numbers reordered, since that matrix is the transpose of eq. 3.24 (tested against Eigen).
  static Quaternion from_hamilton(const Eigen::Vector4d& wxyz);
  [[nodiscard]] Eigen::Vector4d to_hamilton() const;

  [[nodiscard]] const Eigen::Vector4d& coeffs() const { return v_; }  // [q1 q2 q3 q4]
  [[nodiscard]] Eigen::Vector3d vec() const { return v_.head<3>(); }
  [[nodiscard]] double scalar() const { return v_[3]; }
  [[nodiscard]] double norm() const { return v_.norm(); }
  // Throws Error for a zero or non-finite quaternion.
  [[nodiscard]] Quaternion normalized() const;
  [[nodiscard]] Quaternion conjugate() const { return {-v_[0], -v_[1], -v_[2], v_[3]}; }
  // The same rotation with q4 >= 0.
  [[nodiscard]] Quaternion canonical() const { return v_[3] < 0.0 ? Quaternion(-v_) : *this; }

  [[nodiscard]] Eigen::Matrix3d matrix() const;  // eq. 3.24 (of the normalised quaternion)
  // Rotation angle [rad, 0..pi] of the normalised quaternion: 2 atan2(|q|, |q4|).
  [[nodiscard]] double angle_rad() const;

  friend Quaternion operator*(const Quaternion& a, const Quaternion& b);  // R(a b) = R(a) R(b)

 private:
  Eigen::Vector4d v_;
};

Eigen::Matrix3d skew(const Eigen::Vector3d& v);  // eq. 3.25: skew(v) w = v x w

// eq. 3.42: the rate of q for the body rate w relative to q's reference frame (body axes).
Eigen::Vector4d quaternion_rate(const Eigen::Vector4d& q1234, const Eigen::Vector3d& w_radps);

// Euler angles of the 1-2-3 sequence (roll phi about 1, then pitch theta about the new 2, then
// yaw psi about the new 3): R = R3(psi) R2(theta) R1(phi) with Ri the elementary reference ->
// body rotations. theta in [-pi/2, pi/2]; at the singularity theta = +-pi/2, phi is set to 0.
Eigen::Vector3d euler123_from_matrix(const Eigen::Matrix3d& R);
Eigen::Matrix3d matrix_from_euler123(const Eigen::Vector3d& phi_theta_psi_rad);

}  // namespace magadcs
