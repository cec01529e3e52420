// The attitude filter's configuration (scenario key hardware.estimator): its first estimate and
// covariance and the noise it assumes. The filter itself: estimator.hpp (docs/determination.md).
#pragma once

#include <Eigen/Core>
#include <optional>

namespace magadcs::sim {

struct EstimatorSpec {
  // The first estimate: the true q_bi at t = 0 turned by this rotation vector [rad, body axes]
  // (q_est = dq(e) q_true), and its covariance's attitude block sigma per axis.
  Eigen::Vector3d initial_error_rad = Eigen::Vector3d::Zero();
  double attitude_sigma0_rad = 0.1;
  // With a gyro: the first bias estimate and its sigma [rad/s]. Gyro-less: the first rate
  // estimate's error (the true w_bi plus this) and its sigma.
  Eigen::Vector3d initial_rate_error_radps = Eigen::Vector3d::Zero();
  double rate_sigma0_radps = 1e-4;
  // Vector sigmas the filter uses [rad], 0: the sensor's own (above).
  double magnetometer_sigma_rad = 0.0;
  double sun_sensor_sigma_rad = 0.0;
  double camera_sigma_rad = 0.0;
  // The reference field's error as an angle [rad]: the flight model against the truth.
  double field_reference_sigma_rad = 0.0;
  // The filter's gyro noise model [rad/s^(1/2), rad/s^(3/2)]: the gyro's own unless set.
  std::optional<double> gyro_angle_random_walk_rad_rts, gyro_rate_random_walk_rad_s_rts;
  // Gyro-less: the random walk of the model's rate error [rad/s^(3/2)] (unmodelled torque over
  // the inertia), and the white noise on the propagated rate [rad/s^(1/2)].
  double rate_walk_radps_rts = 1e-6;
  double rate_noise_rad_rts = 1e-6;
};

// Throws Error "hardware.estimator.KEY: ..." for a non-positive or non-finite sigma0, negative
// or non-finite sigmas and walks, an initial error above pi.
void validate(const EstimatorSpec& spec);

}  // namespace magadcs::sim
