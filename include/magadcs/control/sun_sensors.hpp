// Coarse Sun sensors: cosine detectors on the spacecraft's panels (HokieSat's solar-panel Sun
// sensors, App. A.3; the photodiodes of CubeSats), and the Sun direction they give together.
//
// Detector i, with outward unit normal n_i (body axes), field of view half-angle alpha_i and
// the Sun's unit direction s (body axes), reads
//   y_i = f (1 + k_i) max(0, n_i.s) + e_i   where n_i.s >= cos(alpha_i), else e_i
// with f the fraction of the Sun's disc seen (1 in sunlight, 0 in umbra, between in penumbra:
// env/shadow.hpp), k_i the detector's scale error and e_i white noise (sigma, in units of the
// full-Sun reading); albedo is not modelled. Readings are clipped at 0 from below (a photodiode
// gives no negative current).
// The direction from the lit detectors (those reading above `threshold`): least squares on
// y = N s (the rows n_i^T of the lit detectors), s = (N^T N)^-1 N^T y, normalised; it needs
// three lit detectors whose normals are not coplanar, and with noise sigma its direction's
// covariance is sigma^2 (1 - s s^T) (N^T N)^-1 (1 - s s^T) / |s|^2 (first order), whose
// largest eigenvalue gives the observation's sigma for determination/wahba.hpp and the MEKF.
// Noise from the run's seed, stream "css".
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "magadcs/control/sensor_noise.hpp"

namespace magadcs::control {

struct SunDetector {
  Eigen::Vector3d normal_body;  // outward normal, body axes (normalised here)
  double fov_half_angle_rad = 1.5707963267948966;  // (0, pi/2]: pi/2 is a bare cosine detector
  double scale_error = 0.0;     // k_i, > -1
};

struct SunSensorSpec {
  std::vector<SunDetector> detectors;
  double noise_sigma = 0.0;  // per reading, units of the full-Sun reading
  double threshold = 0.0;    // a detector counts as lit above this reading
};

// Throws Error "sun_sensors.detectors[i].KEY: ..." for a zero or non-finite normal, a field of
// view outside (0, 90] deg, a scale error at or below -1; "sun_sensors.noise_sigma" or
// ".threshold" for negative or non-finite values; no detectors at all.
void validate(const SunSensorSpec& spec);

struct SunDirection {
  Eigen::Vector3d s_body;  // unit
  double sigma_rad;        // 1-sigma angle (largest axis of the covariance above); 0 without noise
  int lit;                 // detectors used
};

class SunSensors {
 public:
  SunSensors(const SunSensorSpec& spec, std::uint64_t seed);
  // The readings for the Sun's direction s_body (need not be unit) and seen fraction f in [0, 1].
  std::vector<double> read(const Eigen::Vector3d& s_body, double sun_fraction);
  // The Sun's direction from readings; nullopt (with `why` set, if given) in eclipse or where
  // fewer than three lit detectors with independent normals remain.
  std::optional<SunDirection> direction(const std::vector<double>& readings, std::string* why = nullptr) const;

 private:
  SunSensorSpec spec_;
  RandomStream rng_;
};

}  // namespace magadcs::control
