#include "magadcs/control/pd.hpp"

#include <cmath>

#include "magadcs/error.hpp"

namespace magadcs::control {

Eigen::Vector3d attitude_error(const Quaternion& q_bo) {
  const double n2 = q_bo.coeffs().squaredNorm();
  // unit already (the simulator's q_bo is) to rounding: skip the square root
  const Quaternion q = std::abs(n2 - 1.0) < 1e-14 ? q_bo : q_bo.normalized();
  return (q.scalar() < 0.0 ? -2.0 : 2.0) * q.vec();
}

PdController::PdController(const Eigen::Matrix3d& Kp, const Eigen::Matrix3d& Kd, MomentLaw law, double period)
    : Kp_(Kp), Kd_(Kd), law_(law), period_(period) {
  if (!Kp.allFinite() || !Kd.allFinite()) throw Error("P-D controller: gains are not finite");
  if (!(period >= 0.0) || !std::isfinite(period))
    throw Error("P-D controller: sample period must be >= 0 and finite");
}

Eigen::Vector3d PdController::demand(const Quaternion& q_bo, const Eigen::Vector3d& w_bo) const {
  return -(Kp_ * attitude_error(q_bo) + Kd_ * w_bo);  // eq. 5.40
}

Eigen::Vector3d PdController::command(const Measurement& m) {
  const Eigen::Vector3d u = demand(m.q_bo, m.w_bo_radps);
  return law_ == MomentLaw::projection ? moment_from_torque(u, m.B_body_T)
                                       : moment_from_mapping(u, m.B_body_T);
}

}  // namespace magadcs::control
