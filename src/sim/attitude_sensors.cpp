#include "magadcs/sim/attitude_sensors.hpp"

#include "magadcs/env/shadow.hpp"

namespace magadcs::sim {

AttitudeSensors::AttitudeSensors(const std::optional<control::GyroSpec>& gyro,
                                 const std::optional<control::SunSensorSpec>& sun_sensors,
                                 const std::optional<control::VectorCameraSpec>& camera, const Epoch& epoch,
                                 double duration_s, double sun_step_s, parts::Shadow shadow,
                                 std::uint64_t seed)
    : shadow_(shadow) {
  if (gyro) gyro_.emplace(*gyro, seed);
  if (sun_sensors) sun_sensors_.emplace(*sun_sensors, seed);
  if (camera) camera_.emplace(*camera, seed);
  if (sun_sensors || camera) sun_track_.emplace(epoch, duration_s + 60.0, sun_step_s);
}

void AttitudeSensors::read(const SensedTruth& truth, control::AttitudeReadings& out) {
  if (gyro_) out.gyro_w_bi_radps = gyro_->read(truth.t_s, truth.w_bi_radps);
  if (!sun_track_) return;
  const Eigen::Vector3d r_sun = sun_track_->r_eci_m(truth.t_s);
  const Eigen::Vector3d s_eci = (r_sun - truth.r_eci_m).normalized();
  double f = 1.0;  // the Sun's disc seen; as sim/parts/sun.hpp: no shadow on the Sun's side
  if (shadow_ != parts::Shadow::none && truth.r_eci_m.dot(r_sun) < 0.0)
    f = shadow_ == parts::Shadow::cylindrical ? env::shadow_fraction_cylindrical(truth.r_eci_m, r_sun)
                                              : env::shadow_fraction_conical(truth.r_eci_m, r_sun);
  const Eigen::Matrix3d R_bi = truth.q_bi.matrix();
  const Eigen::Vector3d s_body = R_bi * s_eci;
  if (sun_sensors_) out.sun_sensor_currents = sun_sensors_->read(s_body, f);
  if (camera_)
    out.camera = camera_->read(s_body, R_bi * (-truth.r_eci_m.normalized()), truth.r_eci_m.norm(), f);
}

Eigen::Vector3d AttitudeSensors::gyro_bias_radps() const {
  return gyro_ ? gyro_->bias_radps() : Eigen::Vector3d::Zero();
}

EstimateRecord estimate_record(const control::AttitudeEstimator& estimator, const Quaternion& q_bi_true,
                               const Eigen::Vector3d& w_bi_true_radps,
                               const Eigen::Vector3d& gyro_bias_radps) {
  EstimateRecord rec;
  if (!estimator.started()) return rec;
  const determination::Mekf& f = estimator.filter();
  const bool gyro = !estimator.gyro_less();
  const Quaternion q_est = f.q_br().canonical();
  rec.q_bi_est = q_est;
  rec.vectors = estimator.vectors();
  // gyro-less, the bias states carry the model rate's error (zero after each update): its truth
  // is the rate estimate's error
  const Eigen::Vector3d b_true =
      gyro ? gyro_bias_radps : Eigen::Vector3d(estimator.rate_estimate_radps() - w_bi_true_radps);
  const Eigen::Matrix<double, 6, 1> x = determination::Mekf::error(q_bi_true, b_true, q_est, f.bias_radps());
  const determination::Matrix6d& P = f.P();
  rec.attitude_error_rad = x.head<3>();
  rec.attitude_3sigma_rad = 3.0 * P.diagonal().head<3>().cwiseSqrt();
  rec.bias_3sigma_radps = 3.0 * P.diagonal().tail<3>().cwiseSqrt();
  rec.bias_est_radps = gyro ? f.bias_radps() : Eigen::Vector3d::Zero();
  rec.bias_error_radps = gyro ? Eigen::Vector3d(x.tail<3>()) : Eigen::Vector3d::Zero();
  rec.rate_error_radps = w_bi_true_radps - estimator.rate_estimate_radps();
  rec.nees = x.dot(P.ldlt().solve(x));
  return rec;
}

}  // namespace magadcs::sim
