// The magnetometer's reading. See magnetometer.hpp.
#include "magadcs/control/magnetometer.hpp"

#include <cmath>
#include <string>

#include "magadcs/error.hpp"

namespace magadcs::control {
namespace {

void require(bool ok, const std::string& key, const std::string& what) {
  if (!ok) throw Error("magnetometer." + key + ": " + what);
}

}  // namespace

bool MagnetometerSpec::ideal() const {
  return noise_density_T_rtHz == 0.0 && bias_T.isZero(0.0) && bias_walk_T_rts == 0.0 && scale_factor.isZero(0.0) &&
         misalignment_rad.isZero(0.0) && quantum_T == 0.0 && !std::isfinite(range_T) &&
         coil_coupling_T_per_Am2.isZero(0.0);
}

void validate(const MagnetometerSpec& s) {
  require(std::isfinite(s.noise_density_T_rtHz) && s.noise_density_T_rtHz >= 0.0, "noise_density",
          "must be >= 0 and finite (a noise density), not " + format_number(s.noise_density_T_rtHz, 6));
  require(std::isfinite(s.sample_period_s) && s.sample_period_s >= 0.0, "sample_period_s",
          "must be >= 0 and finite (0: the flight computer's period)");
  require(s.bias_T.allFinite(), "bias", "is not finite");
  require(std::isfinite(s.bias_walk_T_rts) && s.bias_walk_T_rts >= 0.0, "bias_walk",
          "must be >= 0 and finite (a random walk's density), not " + format_number(s.bias_walk_T_rts, 6));
  require(s.scale_factor.allFinite() && (s.scale_factor.array() > -1.0).all(), "scale_factor",
          "must be finite and above -1 on every axis (the reading is (1 + s) times the field)");
  require(s.misalignment_rad.allFinite() && s.misalignment_rad.norm() <= 0.5, "misalignment",
          "must be a small rotation: at most 0.5 rad (28.6 deg) in all");
  require(std::isfinite(s.quantum_T) && s.quantum_T >= 0.0, "quantum", "must be >= 0 and finite (0: not quantised)");
  require(s.range_T > 0.0 && !std::isnan(s.range_T), "range", "must be positive (omit it for no saturation)");
  require(s.coil_coupling_T_per_Am2.allFinite(), "coil_coupling", "is not finite");
}

Magnetometer::Magnetometer(const MagnetometerSpec& spec, double read_period_s, std::uint64_t seed)
    : spec_(spec), rng_(stream_seed(seed, 0x6d61676e6574ULL /* "magnet" */)), bias_(spec.bias_T) {
  validate(spec_);
  const double Ts = spec_.sample_period_s > 0.0 ? spec_.sample_period_s : read_period_s;
  if (spec_.noise_density_T_rtHz > 0.0 && !(Ts > 0.0))
    throw Error("magnetometer.noise_density: a noisy magnetometer needs a sampled flight computer "
                "(controller.sample_period_s > 0) or its own magnetometer.sample_period_s");
  sigma_ = spec_.noise_density_T_rtHz > 0.0 ? spec_.noise_density_T_rtHz * std::sqrt(1.0 / (2.0 * Ts)) : 0.0;
  A_ = sensor_axes(spec_.scale_factor, spec_.misalignment_rad);
}

Eigen::Vector3d Magnetometer::read(double t_s, const Eigen::Vector3d& B_body_T, const Eigen::Vector3d& m_coils_Am2) {
  if (spec_.bias_walk_T_rts > 0.0 && t_last_ == t_last_) {
    const double dt = t_s - t_last_;
    if (!(dt >= 0.0)) throw Error("magnetometer: read at t = " + format_number(t_s) + " s, before its last reading");
    const double k = spec_.bias_walk_T_rts * std::sqrt(dt);
    for (int i = 0; i < 3; ++i) bias_[i] += k * rng_.normal();
  }
  t_last_ = t_s;
  const Eigen::Vector3d x = B_body_T + spec_.coil_coupling_T_per_Am2 * m_coils_Am2;
  Eigen::Vector3d y = A_ * x + bias_;
  if (sigma_ > 0.0)
    for (int i = 0; i < 3; ++i) y[i] += sigma_ * rng_.normal();
  return saturate_and_quantise(y, spec_.range_T, spec_.quantum_T);
}

}  // namespace magadcs::control
