// The flight computer's magnetometer (docs/hardware_loop.md): what the flight software reads in
// place of the true field.
//
// A reading of the true field B (body axes) while the torquers carry the moment m is
//   x    = B + C m                        the field at the sensor: the coils' own field (C, as
//                                         flight teams measure it: T per A m^2 of moment)
//   y    = (I + diag(s)) R_sb x + b + n   scale factor s, misalignment R_sb (the sensor's axes
//                                         turned from the body's by the small angles phi),
//                                         bias b, white noise n
//   read = Q(clip(y, +-range))            saturation per axis, then quantisation to the LSB q
// The flight software takes the reading's axes for the body's. The bias is b0 plus a random
// walk, b(t_k) = b(t_(k-1)) + sigma_w sqrt(t_k - t_(k-1)) N(0, I). The noise is white with the
// density rho over the sensor's bandwidth, half its output rate: sigma = rho sqrt(1 / (2 T_s)).
// Random numbers come from the run's seed alone (sensor_noise.hpp), so a run is reproducible bit
// for bit on any platform with IEEE doubles.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>

#include "magadcs/control/sensor_noise.hpp"

namespace magadcs::control {

struct MagnetometerSpec {
  double noise_density_T_rtHz = 0.0;  // white noise density rho [T / sqrt(Hz)]
  double sample_period_s = 0.0;       // the sensor's output period T_s; 0: the flight computer's period
  Eigen::Vector3d bias_T = Eigen::Vector3d::Zero();  // b0, sensor axes
  double bias_walk_T_rts = 0.0;       // sigma_w of the bias's random walk [T / sqrt(s)]
  Eigen::Vector3d scale_factor = Eigen::Vector3d::Zero();      // s: the reading is (1 + s_i) x_i
  Eigen::Vector3d misalignment_rad = Eigen::Vector3d::Zero();  // phi: the sensor's axes are the body's turned by
                                                                // the rotation vector phi; R_sb maps body
                                                                // components to the sensor's (as eq. 3.24)
  double quantum_T = 0.0;             // q, the LSB; 0: not quantised
  double range_T = std::numeric_limits<double>::infinity();  // saturation per axis
  Eigen::Matrix3d coil_coupling_T_per_Am2 = Eigen::Matrix3d::Zero();  // C, body axes

  // No noise, bias, scale, misalignment, quantisation, saturation or coupling: the reading is B.
  [[nodiscard]] bool ideal() const;
};

// Throws Error naming the field for a negative or non-finite noise density, bias walk, quantum,
// sample period, a non-positive range, a scale factor at or below -1, a misalignment above
// 0.5 rad (these are small angles) or non-finite entries.
void validate(const MagnetometerSpec& spec);

// A stream of readings of one run.
class Magnetometer {
 public:
  // read_period_s: how often the flight computer reads it (its T_s when spec's is 0); seed: the
  // run's seed (the sensor's stream is derived from it).
  Magnetometer(const MagnetometerSpec& spec, double read_period_s, std::uint64_t seed);
  // The reading [T] at t (not before the last reading's time) of the true field B_body_T with the
  // torquers' moment m_coils_Am2 [A m^2, body axes].
  Eigen::Vector3d read(double t_s, const Eigen::Vector3d& B_body_T, const Eigen::Vector3d& m_coils_Am2);
  [[nodiscard]] const Eigen::Vector3d& bias_T() const { return bias_; }
  [[nodiscard]] double noise_sigma_T() const { return sigma_; }

 private:
  MagnetometerSpec spec_;
  Eigen::Matrix3d A_;  // (I + diag(s)) R_sb
  double sigma_;
  RandomStream rng_;
  Eigen::Vector3d bias_;
  double t_last_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace magadcs::control
