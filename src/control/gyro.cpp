// The rate gyro's reading. See gyro.hpp.
#include "magadcs/control/gyro.hpp"

#include <cmath>
#include <string>

#include "magadcs/error.hpp"

namespace magadcs::control {
namespace {

void require(bool ok, const std::string& key, const std::string& what) {
  if (!ok) throw Error("gyro." + key + ": " + what);
}

}  // namespace

bool GyroSpec::ideal() const {
  return angle_random_walk_rad_rts == 0.0 && rate_random_walk_rad_s_rts == 0.0 && bias_radps.isZero(0.0) &&
         scale_factor.isZero(0.0) && misalignment_rad.isZero(0.0) && quantum_radps == 0.0 && !std::isfinite(range_radps);
}

void validate(const GyroSpec& s) {
  require(std::isfinite(s.angle_random_walk_rad_rts) && s.angle_random_walk_rad_rts >= 0.0, "angle_random_walk",
          "must be >= 0 and finite, not " + format_number(s.angle_random_walk_rad_rts, 6));
  require(std::isfinite(s.rate_random_walk_rad_s_rts) && s.rate_random_walk_rad_s_rts >= 0.0, "rate_random_walk",
          "must be >= 0 and finite, not " + format_number(s.rate_random_walk_rad_s_rts, 6));
  require(s.bias_radps.allFinite(), "bias", "is not finite");
  require(s.scale_factor.allFinite() && (s.scale_factor.array() > -1.0).all(), "scale_factor",
          "must be finite and above -1 on every axis (the reading is (1 + s) times the rate)");
  require(s.misalignment_rad.allFinite() && s.misalignment_rad.norm() <= 0.5, "misalignment",
          "must be a small rotation: at most 0.5 rad (28.6 deg) in all");
  require(std::isfinite(s.quantum_radps) && s.quantum_radps >= 0.0, "quantum", "must be >= 0 and finite (0: not quantised)");
  require(s.range_radps > 0.0 && !std::isnan(s.range_radps), "range", "must be positive (omit it for no saturation)");
  require(std::isfinite(s.sample_period_s) && s.sample_period_s > 0.0, "sample_period_s",
          "must be positive and finite (the gyro's output period), not " + format_number(s.sample_period_s, 6));
}

Gyro::Gyro(const GyroSpec& spec, std::uint64_t seed)
    : spec_(spec), rng_(stream_seed(seed, 0x6779726fULL /* "gyro" */)), bias_(spec.bias_radps) {
  validate(spec_);
  const double dt = spec_.sample_period_s, v = spec_.angle_random_walk_rad_rts, u = spec_.rate_random_walk_rad_s_rts;
  sigma_ = std::sqrt(v * v / dt + u * u * dt / 12.0);
  A_ = sensor_axes(spec_.scale_factor, spec_.misalignment_rad);
}

Eigen::Vector3d Gyro::read(double t_s, const Eigen::Vector3d& w_bi_radps) {
  if (!std::isfinite(t_s) || !w_bi_radps.allFinite()) throw Error("gyro: read of a non-finite time or rate");
  // the bias over the output interval: its mean (b_(k-1) + b_k)/2; the first reading has none
  Eigen::Vector3d mean_bias = bias_;
  if (t_last_ == t_last_) {
    const double dt = t_s - t_last_;
    if (!(dt > 0.0)) throw Error("gyro: read at t = " + format_number(t_s) + " s, not after its last reading");
    if (spec_.rate_random_walk_rad_s_rts > 0.0) {
      const double k = spec_.rate_random_walk_rad_s_rts * std::sqrt(dt);
      const Eigen::Vector3d previous = bias_;
      for (int i = 0; i < 3; ++i) bias_[i] += k * rng_.normal();
      mean_bias = 0.5 * (previous + bias_);
    }
  }
  t_last_ = t_s;
  Eigen::Vector3d y = A_ * (w_bi_radps + mean_bias);
  if (sigma_ > 0.0)
    for (int i = 0; i < 3; ++i) y[i] += sigma_ * rng_.normal();
  return saturate_and_quantise(y, spec_.range_radps, spec_.quantum_radps);
}

}  // namespace magadcs::control
