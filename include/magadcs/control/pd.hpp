// The P-D law of the thesis (eq. 5.40-5.41) with full 3x3 gain matrices:
//   u = -(Kp theta + Kd theta-dot),
// theta the attitude error of the body relative to the orbital frame and theta-dot its rate.
// Here theta = 2 sign(q4) q of q_bo (the small-angle Euler angles of sec. 5.1.3, exact to
// second order, and continuous through 180 deg of error), and theta-dot = w_bo.
// With MomentLaw::projection, u is a torque [N m] and Kp [N m/rad], Kd [N m s/rad]; with
// MomentLaw::mapping, u is the moment demand M~ [A m^2] (Kp [A m^2/rad], Kd [A m^2 s/rad]).
// Either way the result is made perpendicular to B (control/actuation.hpp).
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "magadcs/control/actuation.hpp"
#include "magadcs/control/controller.hpp"

namespace magadcs::control {

// The attitude error vector theta = 2 sign(q4) q (rad, small-angle Euler angles).
[[gnu::always_inline]] inline Eigen::Vector3d attitude_error(const Quaternion& q_bo) {
  const double n2 = q_bo.coeffs().squaredNorm();
  // unit already (the simulator's q_bo is) to rounding: skip the square root
  if (std::abs(n2 - 1.0) < 1e-14) return (q_bo.scalar() < 0.0 ? -2.0 : 2.0) * q_bo.coeffs().head<3>();
  const Quaternion q = q_bo.normalized();
  return (q.scalar() < 0.0 ? -2.0 : 2.0) * q.vec();
}

class PdController final : public Controller {
 public:
  // Throws Error for non-finite gains or a negative sample period.
  PdController(const Eigen::Matrix3d& Kp, const Eigen::Matrix3d& Kd, MomentLaw law,
               double sample_period_s = 0.0);
  [[nodiscard]] std::string name() const override { return "pd"; }
  Eigen::Vector3d command(const Measurement& m) override {
    return command(m.q_bo, m.w_bo_radps, m.B_body_T, m.B_body_T.squaredNorm());
  }
  // command() with |B|^2 given (inline, for the simulator's right-hand side).
  [[gnu::always_inline]] Eigen::Vector3d command(const Quaternion& q_bo, const Eigen::Vector3d& w_bo_radps,
                          const Eigen::Vector3d& B_body_T, double B2_T2) const {
    const Eigen::Vector3d u = demand(q_bo, w_bo_radps);
    return law_ == MomentLaw::projection ? moment_from_torque(u, B_body_T, B2_T2)
                                         : moment_from_mapping(u, B_body_T, B2_T2);
  }
  [[nodiscard]] double sample_period_s() const override { return period_; }
  [[nodiscard]] std::unique_ptr<Controller> clone() const override {
    return std::make_unique<PdController>(*this);
  }

  // command() for q_bo = a * inv_norm (a not yet normalised, inv_norm = 1/|a|), inline, for the
  // simulator's right-hand side: Kp theta is formed as (2 sign(a4) inv_norm) (Kp a), so that the
  // products with Kp wait for a alone, not for the square root and quotient of the norm.
  [[gnu::always_inline]] Eigen::Vector3d command_scaled(const Eigen::Vector4d& a, double inv_norm,
                                                        const Eigen::Vector3d& w_bo_radps,
                                                        const Eigen::Vector3d& B_body_T, double B2_T2) const {
    const double f = (a[3] < 0.0 ? -2.0 : 2.0) * inv_norm;  // theta = 2 sign(q4) q (attitude_error)
    // eq. 5.40 row by row: Eigen's product of the 3x3 by the 3-vector was measured slower here
    Eigen::Vector3d u;
    for (int i = 0; i < 3; ++i)
      u[i] = -(f * (Kp_(i, 0) * a[0] + Kp_(i, 1) * a[1] + Kp_(i, 2) * a[2]) +
               (Kd_(i, 0) * w_bo_radps[0] + Kd_(i, 1) * w_bo_radps[1] + Kd_(i, 2) * w_bo_radps[2]));
    return law_ == MomentLaw::projection ? moment_from_torque(u, B_body_T, B2_T2)
                                         : moment_from_mapping(u, B_body_T, B2_T2);
  }

  // The law's output before it is made perpendicular to B.
  [[nodiscard, gnu::always_inline]] Eigen::Vector3d demand(const Quaternion& q_bo, const Eigen::Vector3d& w_bo_radps) const {
    return -(Kp_ * attitude_error(q_bo) + Kd_ * w_bo_radps);  // eq. 5.40
  }

 private:
  Eigen::Matrix3d Kp_;
  Eigen::Matrix3d Kd_;
  MomentLaw law_;
  double period_;
};

}  // namespace magadcs::control
