// Seeded random streams: every random number of a run, a sensor's noise or a campaign's
// dispersion, comes from its seed alone.
//
// SplitMix64 derives one stream per part (stream_seed), mt19937_64 (whose output the C++
// standard fixes) draws from it, and the uniform and normal variates are formed here rather
// than by std::uniform_real_distribution / std::normal_distribution (whose algorithms each
// standard library chooses), so a run is reproducible bit for bit on any platform with IEEE
// doubles.
#pragma once

#include <cstdint>
#include <random>

namespace magadcs {

// A 64-bit stream seed for part `stream` of a run with seed `seed` (SplitMix64 of the two):
// distinct streams for distinct parts, and no correlation between neighbouring seeds.
std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream);

class RandomStream {
 public:
  explicit RandomStream(std::uint64_t seed) : rng_(seed) {}
  // uniform in [0, 1), the top 53 bits of one draw
  double uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }
  // N(0, 1): Marsaglia & Bray's polar method on uniforms in (-1, 1) (draws in pairs)
  double normal();

 private:
  std::mt19937_64 rng_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace magadcs
