#include "magadcs/control/flight_computer.hpp"

#include <cmath>
#include <utility>

#include "magadcs/error.hpp"

namespace magadcs::control {

Eigen::Vector3d FlightFieldModel::eci_T(double t_s, const Eigen::Vector3d& r) const {
  const double th = theta0_rad + earth_rate_radps * t_s, c = std::cos(th), s = std::sin(th);
  const Eigen::Vector3d r_e(c * r.x() + s * r.y(), -s * r.x() + c * r.y(), r.z());  // ECI -> ECEF
  const double year = frozen_year ? *frozen_year : epoch_year + t_s / (365.25 * 86400.0);
  const Eigen::Vector3d B_e = model->ecef(year, r_e, options);
  return {c * B_e.x() - s * B_e.y(), s * B_e.x() + c * B_e.y(), B_e.z()};
}

FlightComputer::FlightComputer(std::unique_ptr<Controller> law, std::optional<FlightFieldModel> field,
                               std::optional<AttitudeEstimator> estimator, std::optional<DipoleEstimator> dipole)
    : law_(std::move(law)), field_(std::move(field)), estimator_(std::move(estimator)), dipole_(std::move(dipole)) {
  if (!law_) throw Error("flight computer: no law");
  if (field_ && !field_->model) throw Error("flight computer: the flight field model is empty");
}

Eigen::Vector3d FlightComputer::cycle(const FlightReadings& in) {
  const AttitudeReadings& s = in.sensors;
  // the flight software's model at the position it knows (in body axes by the attitude it
  // knows: the estimate's, or the ideal determination's)
  std::optional<Eigen::Vector3d> B_model_eci;
  if (field_) B_model_eci = field_->eci_T(s.t_s, s.r_eci_m);
  Measurement m;
  if (estimator_) {
    // the filter's reference field is the flight model's where there is one
    m = estimator_->cycle(s, B_model_eci);
  } else {
    if (!in.attitude)
      throw Error("flight computer: no attitude at t = " + format_number(s.t_s, 10) + " s (no filter)");
    const FlightReadings::Attitude& at = *in.attitude;
    m.t_s = s.t_s;
    m.q_bo = at.q_bo;
    m.w_bo_radps = at.w_bo_radps;
    m.w_bi_radps = at.w_bi_radps;
    m.B_body_T = s.B_body_T;
    if (B_model_eci) m.B_model_body_T = at.q_bi.matrix() * *B_model_eci;
  }
  m.dBdt_body_Tps = in.dBdt_body_Tps;
  if (!dipole_) return law_->command(m);
  dipole_->cycle(m.t_s, m.q_bo, m.w_bi_radps, s.B_body_T, s.r_eci_m);
  return law_->command(m) + dipole_->cancellation();
}

void FlightComputer::applied(const Eigen::Vector3d& m_Am2) {
  if (estimator_) estimator_->applied(m_Am2);
  if (dipole_) dipole_->applied(m_Am2);
}

}  // namespace magadcs::control
