// What the simulated sensors share. See sensor_noise.hpp.
#include "magadcs/control/sensor_noise.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace magadcs::control {

std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream) {
  // SplitMix64 (Steele, Lea & Flood, OOPSLA 2014) of the seed, then of the result and the stream
  auto mix = [](std::uint64_t z) {
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  };
  return mix(mix(seed) ^ stream);
}

double NormalStream::operator()() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // Marsaglia & Bray (1964): a point uniform in the unit disc, from 53-bit uniforms in (-1, 1)
  double u, v, s;
  do {
    u = 2.0 * (static_cast<double>(rng_() >> 11) * 0x1.0p-53) - 1.0;
    v = 2.0 * (static_cast<double>(rng_() >> 11) * 0x1.0p-53) - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double f = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * f, has_spare_ = true;
  return u * f;
}

Eigen::Matrix3d sensor_axes(const Eigen::Vector3d& scale_factor, const Eigen::Vector3d& misalignment_rad) {
  Eigen::Matrix3d R_sb = Eigen::Matrix3d::Identity();
  const double phi = misalignment_rad.norm();
  if (phi > 0.0)  // Eigen's rotation matrix turns vectors; its transpose maps components (eq. 3.24)
    R_sb = Eigen::AngleAxisd(phi, misalignment_rad / phi).toRotationMatrix().transpose();
  return (Eigen::Vector3d::Ones() + scale_factor).asDiagonal() * R_sb;
}

Eigen::Vector3d saturate_and_quantise(Eigen::Vector3d y, double range, double quantum) {
  for (int i = 0; i < 3; ++i) {
    y[i] = std::clamp(y[i], -range, range);
    if (quantum > 0.0) y[i] = quantum * std::nearbyint(y[i] / quantum);
  }
  return y;
}

}  // namespace magadcs::control
