// The residual dipole's estimate. See dipole_estimator.hpp.
#include "magadcs/control/dipole_estimator.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "magadcs/error.hpp"

namespace magadcs::control {
void validate(const DipoleEstimatorSpec& s) {
  if (!(std::isfinite(s.time_constant_s) && s.time_constant_s >= 0.0))
    throw Error("hardware.dipole_estimator.time_constant_s: must be >= 0 and finite (0: no forgetting)");
  if (!(std::isfinite(s.max_rate_radps) && s.max_rate_radps > 0.0))
    throw Error("hardware.dipole_estimator.max_rate_degps: must be positive and finite");
  if (!(std::isfinite(s.min_time_s) && s.min_time_s >= 0.0))
    throw Error("hardware.dipole_estimator.min_time_s: must be >= 0 and finite");
}

DipoleEstimator::DipoleEstimator(const DipoleEstimatorSpec& spec, const DipoleEstimatorModel& model)
    : spec_(spec), model_(model) {
  validate(spec_);
  if (!(model_.on_fraction > 0.0 && model_.on_fraction <= 1.0))
    throw Error("dipole estimator: the coils' on-fraction must be in (0, 1]");
}

void DipoleEstimator::cycle(double t_s, const Quaternion& q_bo, const Eigen::Vector3d& w_bi,
                            const Eigen::Vector3d& B_body_T, const Eigen::Vector3d& r_eci_m) {
  const double r2 = r_eci_m.squaredNorm();
  const Eigen::Vector3d o3 = q_bo.matrix().col(2);  // nadir in body axes (third column of R_bo)
  const Point now{t_s, w_bi, B_body_T,
                  gravity_gradient_torque(model_.inertia, o3, model_.mu_m3ps2 / (r2 * std::sqrt(r2)))};
  const Eigen::Matrix3d& J = model_.inertia.matrix();
  if (last_ && w_bi.norm() < spec_.max_rate_radps && last_->w.norm() < spec_.max_rate_radps) {
    const double dt = t_s - last_->t_s;
    if (dt > 0.0) {
      const Eigen::Vector3d w = 0.5 * (w_bi + last_->w), B = 0.5 * (B_body_T + last_->B);
      const Eigen::Vector3d known =
          -w.cross(J * w) + 0.5 * (now.g_gg + last_->g_gg) + (model_.on_fraction * m_applied_).cross(B);
      const Eigen::Vector3d y = J * (w_bi - last_->w) - dt * known;
      const Eigen::Matrix3d H = -dt * skew(B);  // eq. 3.25: skew(B) m = B x m
      const double forget = spec_.time_constant_s > 0.0 ? std::exp(-dt / spec_.time_constant_s) : 1.0;
      A_ = forget * A_ + H.transpose() * H;
      b_ = forget * b_ + H.transpose() * y;
      used_s_ += dt;
    }
  }
  last_ = now;
}

std::optional<Eigen::Vector3d> DipoleEstimator::estimate() const {
  if (used_s_ < spec_.min_time_s || !(A_.trace() > 0.0)) return std::nullopt;
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(A_, Eigen::EigenvaluesOnly).eigenvalues();
  if (!(ev.minCoeff() >= 0.2 * ev.mean())) return std::nullopt;
  return A_.ldlt().solve(b_);
}

Eigen::Vector3d DipoleEstimator::cancellation() const {
  if (!spec_.compensate) return Eigen::Vector3d::Zero();
  const std::optional<Eigen::Vector3d> e = estimate();
  return e ? Eigen::Vector3d(-*e / model_.on_fraction) : Eigen::Vector3d::Zero();
}

}  // namespace magadcs::control
