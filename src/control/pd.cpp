#include "magadcs/control/pd.hpp"

#include <cmath>

#include "magadcs/error.hpp"

namespace magadcs::control {

Eigen::Vector3d attitude_error(const Quaternion& q_bo) {
  const double n2 = q_bo.coeffs().squaredNorm();
  // unit already (the simulator's q_bo is) to rounding: skip the square root
  if (std::abs(n2 - 1.0) < 1e-14) return (q_bo.scalar() < 0.0 ? -2.0 : 2.0) * q_bo.coeffs().head<3>();
  const Quaternion q = q_bo.normalized();
  return (q.scalar() < 0.0 ? -2.0 : 2.0) * q.vec();
}

PdController::PdController(const Eigen::Matrix3d& Kp, const Eigen::Matrix3d& Kd, MomentLaw law, double period)
    : Kp_(Kp), Kd_(Kd), law_(law), period_(period) {
  if (!Kp.allFinite() || !Kd.allFinite()) throw Error("P-D controller: gains are not finite");
  if (!(period >= 0.0) || !std::isfinite(period))
    throw Error("P-D controller: sample period must be >= 0 and finite");
}

namespace {
// eq. 5.40; one body for demand() and command(), inline in both
inline Eigen::Vector3d pd_law(const Eigen::Matrix3d& Kp, const Eigen::Matrix3d& Kd, const Quaternion& q_bo,
                              const Eigen::Vector3d& w_bo) {
  return -(Kp * attitude_error(q_bo) + Kd * w_bo);
}
}  // namespace

Eigen::Vector3d PdController::demand(const Quaternion& q_bo, const Eigen::Vector3d& w_bo) const {
  return pd_law(Kp_, Kd_, q_bo, w_bo);
}

Eigen::Vector3d PdController::command(const Measurement& m) {
  const Eigen::Vector3d u = pd_law(Kp_, Kd_, m.q_bo, m.w_bo_radps);
  return law_ == MomentLaw::projection ? moment_from_torque(u, m.B_body_T)
                                       : moment_from_mapping(u, m.B_body_T);
}

}  // namespace magadcs::control
