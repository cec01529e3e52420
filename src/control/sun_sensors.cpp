// Coarse Sun sensors. See sun_sensors.hpp.
#include "magadcs/control/sun_sensors.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "magadcs/error.hpp"

namespace magadcs::control {

void validate(const SunSensorSpec& s) {
  if (s.detectors.empty()) throw Error("sun_sensors.detectors: at least one detector is needed");
  for (std::size_t i = 0; i < s.detectors.size(); ++i) {
    const SunDetector& d = s.detectors[i];
    const std::string key = "sun_sensors.detectors[" + std::to_string(i) + "].";
    const double n = d.normal_body.norm();
    if (!std::isfinite(n) || n == 0.0) throw Error(key + "normal: must be a non-zero, finite vector");
    if (!(d.fov_half_angle_rad > 0.0 && d.fov_half_angle_rad <= 1.5707963267948966 + 1e-15))
      throw Error(key + "fov_half_angle: must be in (0, 90] deg (a detector with no field of view sees nothing)");
    if (!std::isfinite(d.scale_error) || d.scale_error <= -1.0) throw Error(key + "scale_error: must be finite and above -1");
  }
  if (!std::isfinite(s.noise_sigma) || s.noise_sigma < 0.0)
    throw Error("sun_sensors.noise_sigma: must be >= 0 and finite, not " + format_number(s.noise_sigma, 6));
  if (!std::isfinite(s.threshold) || s.threshold < 0.0)
    throw Error("sun_sensors.threshold: must be >= 0 and finite, not " + format_number(s.threshold, 6));
}

SunSensors::SunSensors(const SunSensorSpec& spec, std::uint64_t seed)
    : spec_(spec), rng_(stream_seed(seed, 0x637373ULL /* "css" */)) {
  validate(spec_);
  for (SunDetector& d : spec_.detectors) d.normal_body.normalize();
}

std::vector<double> SunSensors::read(const Eigen::Vector3d& s_body, double sun_fraction) {
  const double n = s_body.norm();
  if (!std::isfinite(n) || n == 0.0) throw Error("sun_sensors: the Sun's direction is zero or not finite");
  if (!(sun_fraction >= 0.0 && sun_fraction <= 1.0)) throw Error("sun_sensors: the Sun fraction must be in [0, 1]");
  const Eigen::Vector3d s = s_body / n;
  std::vector<double> y(spec_.detectors.size());
  for (std::size_t i = 0; i < y.size(); ++i) {
    const SunDetector& d = spec_.detectors[i];
    const double c = d.normal_body.dot(s);
    double v = c >= std::cos(d.fov_half_angle_rad) && c > 0.0 ? sun_fraction * (1.0 + d.scale_error) * c : 0.0;
    if (spec_.noise_sigma > 0.0) v += spec_.noise_sigma * rng_.normal();
    y[i] = std::max(v, 0.0);
  }
  return y;
}

std::optional<SunDirection> SunSensors::direction(const std::vector<double>& y, std::string* why) const {
  if (y.size() != spec_.detectors.size())
    throw Error("sun_sensors: " + std::to_string(y.size()) + " readings for " + std::to_string(spec_.detectors.size()) +
                " detectors");
  Eigen::Matrix3d NtN = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Nty = Eigen::Vector3d::Zero();
  int lit = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (!std::isfinite(y[i])) throw Error("sun_sensors: reading " + std::to_string(i) + " is not finite");
    if (y[i] <= spec_.threshold) continue;
    const Eigen::Vector3d& n = spec_.detectors[i].normal_body;
    NtN += n * n.transpose();
    Nty += n * y[i];
    ++lit;
  }
  const auto none = [&](const std::string& reason) -> std::optional<SunDirection> {
    if (why != nullptr) *why = reason;
    return std::nullopt;
  };
  if (lit == 0) return none("no detector is lit (eclipse, or the Sun outside every field of view)");
  // independent normals: N^T N well conditioned (its smallest eigenvalue against its largest)
  // (the closed form of a 3x3's eigenvalues: a tenth of the iterative solver's time, and exact
  // enough for a test at 1e-6)
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(NtN, Eigen::EigenvaluesOnly);
  if (lit < 3 || es.eigenvalues()[0] < 1e-6 * es.eigenvalues()[2])
    return none(std::to_string(lit) + " lit detector" + (lit == 1 ? "" : "s") +
                " without three independent normals: the direction is not determined");
  const Eigen::Matrix3d inv = NtN.inverse();
  const Eigen::Vector3d v = inv * Nty;
  const double vn = v.norm();
  if (!(vn > 0.0)) return none("the readings give no direction");
  const Eigen::Vector3d s = v / vn;
  const Eigen::Matrix3d Pperp = Eigen::Matrix3d::Identity() - s * s.transpose();
  const Eigen::Matrix3d C = spec_.noise_sigma * spec_.noise_sigma * Pperp * inv * Pperp / (vn * vn);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> ec;
  ec.computeDirect(C, Eigen::EigenvaluesOnly);
  const double sigma = std::sqrt(std::max(0.0, ec.eigenvalues()[2]));
  return SunDirection{s, sigma, lit};
}

}  // namespace magadcs::control
