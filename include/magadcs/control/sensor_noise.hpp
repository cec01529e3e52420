// What the simulated sensors share (magnetometer.hpp, gyro.hpp): seeded random streams, the
// axes of a sensor (scale factor and misalignment) and its saturation and quantisation.
//
// Random numbers come from the run's seed alone: SplitMix64 derives one stream per part of a
// run, mt19937_64 (whose output the C++ standard fixes) draws from it, and Marsaglia's polar
// method is written here rather than std::normal_distribution (whose algorithm each standard
// library chooses), so a run is reproducible bit for bit on any platform with IEEE doubles.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>

namespace magadcs::control {

// A 64-bit stream seed for part `stream` of a run with seed `seed` (SplitMix64 of the two):
// distinct streams for distinct parts, and no correlation between neighbouring seeds.
std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream);

// N(0, 1) draws: Marsaglia & Bray's polar method on 53-bit uniforms of mt19937_64.
class NormalStream {
 public:
  explicit NormalStream(std::uint64_t seed) : rng_(seed) {}
  double operator()();

 private:
  std::mt19937_64 rng_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// (1 + diag(s)) R_sb: a sensor's reading of a body vector x is this times x, with R_sb the
// rotation by the small rotation vector phi, mapping body components to the sensor's (as eq.
// 3.24), and s its scale factors.
Eigen::Matrix3d sensor_axes(const Eigen::Vector3d& scale_factor, const Eigen::Vector3d& misalignment_rad);

// Per axis: clipped to +-range, then rounded to a multiple of quantum (0: not quantised).
Eigen::Vector3d saturate_and_quantise(Eigen::Vector3d y, double range, double quantum);

}  // namespace magadcs::control
