// The sampled P-D with integral action. See pid.hpp.
#include "magadcs/control/pid.hpp"

#include <algorithm>
#include <cmath>

#include "magadcs/control/pd.hpp"
#include "magadcs/error.hpp"

namespace magadcs::control {

PidController::PidController(double kp, double kd, double integral_time_s, double integral_limit_rad, MomentLaw law,
                             double sample_period_s)
    : kp_(kp), kd_(kd), Ti_(integral_time_s), limit_rad_(integral_limit_rad), law_(law), period_(sample_period_s) {
  const auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  if (!positive(kp_) || !(std::isfinite(kd_) && kd_ >= 0.0)) throw Error("P-I-D controller: gains must be positive");
  if (!positive(Ti_)) throw Error("P-I-D controller: the integral time must be positive and finite");
  if (!positive(limit_rad_)) throw Error("P-I-D controller: the integral's limit must be positive and finite");
  if (!positive(period_)) throw Error("P-I-D controller: the integral is a sampled sum: give a sample period");
}

Eigen::Vector3d PidController::command(const Measurement& m) {
  const Eigen::Vector3d theta = attitude_error(m.q_bo);
  const Eigen::Vector3d u = -(kp_ * (theta + z_ / Ti_) + kd_ * m.w_bo_radps);
  const double z_max = limit_rad_ * Ti_;
  for (int i = 0; i < 3; ++i) z_[i] = std::clamp(z_[i] + theta[i] * period_, -z_max, z_max);
  const Eigen::Vector3d& B = m.pointing_field();
  const double B2 = B.squaredNorm();
  return law_ == MomentLaw::projection ? moment_from_torque(u, B, B2) : moment_from_mapping(u, B, B2);
}

}  // namespace magadcs::control
