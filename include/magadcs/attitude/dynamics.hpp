// Rigid-body attitude dynamics and the environmental torques of the thesis (sec. 3.3-3.4).
#pragma once

#include <Eigen/Core>
#include <string>

namespace magadcs {

// A validated inertia matrix [kg m^2] about the mass centre, in body axes.
class Inertia {
 public:
  // Throws Error naming `what` when I is not finite, not symmetric (to 1e-9 of its largest
  // entry), not positive definite, or its principal moments break the triangle inequality
  // (J1 + J2 >= J3 for every ordering, to 1e-9 relative) that every real body satisfies.
  explicit Inertia(const Eigen::Matrix3d& I_kgm2, const std::string& what = "inertia");
  static Inertia diagonal(double I1, double I2, double I3) {
    return Inertia(Eigen::Vector3d(I1, I2, I3).asDiagonal().toDenseMatrix());
  }
  [[nodiscard]] const Eigen::Matrix3d& matrix() const { return I_; }
  [[nodiscard]] const Eigen::Matrix3d& inverse() const { return I_inv_; }
  [[nodiscard]] bool is_diagonal() const { return diagonal_; }

 private:
  Eigen::Matrix3d I_;
  Eigen::Matrix3d I_inv_;
  bool diagonal_ = false;
};

// Euler's equations with a full inertia matrix (eq. 3.34):
//   dw/dt = I^-1 (g - w x (I w)),  w = w_bi in body axes, g the total torque [N m].
Eigen::Vector3d angular_acceleration(const Inertia& I, const Eigen::Vector3d& w_bi_radps,
                                     const Eigen::Vector3d& torque_body_Nm);

// Gravity-gradient torque (eq. 3.43): 3 (mu / r^3) o3 x (I o3), with o3 the nadir unit vector in
// body axes (third column of R_bo). For a circular orbit mu / r^3 = w_c^2 (eq. 3.44); this takes
// the true mu / r^3 so that it holds on elliptic orbits too.
Eigen::Vector3d gravity_gradient_torque(const Inertia& I, const Eigen::Vector3d& o3_body,
                                        double mu_over_r3_ps2);

// Magnetic torque (eq. 3.45, 4.8): M x B, M [A m^2] and B [T] in the same axes.
inline Eigen::Vector3d magnetic_torque(const Eigen::Vector3d& M_Am2, const Eigen::Vector3d& B_T) {
  return {M_Am2.y() * B_T.z() - M_Am2.z() * B_T.y(), M_Am2.z() * B_T.x() - M_Am2.x() * B_T.z(),
          M_Am2.x() * B_T.y() - M_Am2.y() * B_T.x()};
}

}  // namespace magadcs
