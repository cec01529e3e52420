// A three-axis rate gyro (the thesis's QRS11, App. A.3; MEMS gyros of CubeSats): what the
// attitude filter reads in place of the true body rate.
//
// The reading at t_k of the true rate w (body axes, relative to inertial space) is
//   y_k   = (1 + diag(s)) R_sb (w_k + (b_k + b_(k-1))/2) + n_k
//   read  = Q(clip(y_k, +-range))           saturation per axis, then the LSB q
// with the bias a random walk b_k = b_(k-1) + sigma_u sqrt(dt) N(0, 1) (rate random walk
// sigma_u [rad/s^(3/2)]) from b_0, and n_k white with variance
//   sigma_v^2 / dt + sigma_u^2 dt / 12    (dt = t_k - t_(k-1), the output period)
// per axis: the mean over the output interval of the angle random walk sigma_v [rad/s^(1/2)]
// and of the bias's walk within it (the discrete gyro model of Crassidis & Junkins, ch. 7,
// whose Allan variance is sigma_v^2 / tau + sigma_u^2 tau / 3, IEEE Std 952). Scale factor s,
// misalignment R_sb, saturation and quantisation as the magnetometer's (sensor_noise.hpp).
// The noise streams come from the run's seed (stream "gyro").
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>

#include "magadcs/control/sensor_noise.hpp"

namespace magadcs::control {

struct GyroSpec {
  double angle_random_walk_rad_rts = 0.0;  // sigma_v [rad/s^(1/2)] (= rad/s/sqrt(Hz))
  double rate_random_walk_rad_s_rts = 0.0;  // sigma_u [rad/s^(3/2)]
  Eigen::Vector3d bias_radps = Eigen::Vector3d::Zero();  // b_0, body axes
  Eigen::Vector3d scale_factor = Eigen::Vector3d::Zero();
  Eigen::Vector3d misalignment_rad = Eigen::Vector3d::Zero();
  double quantum_radps = 0.0;  // 0: not quantised
  double range_radps = std::numeric_limits<double>::infinity();  // saturation per axis
  double sample_period_s = 0.0;  // the output period dt (> 0)

  [[nodiscard]] bool ideal() const;  // no noise, bias, scale, misalignment, quantum or range
};

// Throws Error "gyro.KEY: ..." for negative or non-finite noise densities, quantum or sample
// period, a sample period of 0, a non-positive range, a scale factor at or below -1, a
// misalignment above 0.5 rad, non-finite entries.
void validate(const GyroSpec& spec);

class Gyro {
 public:
  Gyro(const GyroSpec& spec, std::uint64_t seed);
  // The reading [rad/s] at t_s (after the last reading's time; the first reading starts the
  // bias walk) of the true body rate w_bi_radps.
  Eigen::Vector3d read(double t_s, const Eigen::Vector3d& w_bi_radps);
  [[nodiscard]] const Eigen::Vector3d& bias_radps() const { return bias_; }  // b_k
  // The white noise's sigma per axis at the output period [rad/s]
  [[nodiscard]] double noise_sigma_radps() const { return sigma_; }

 private:
  GyroSpec spec_;
  Eigen::Matrix3d A_;
  double sigma_;
  RandomStream rng_;
  Eigen::Vector3d bias_;
  double t_last_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace magadcs::control
