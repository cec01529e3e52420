// A Sun and horizon camera (HokieSat's Earth-and-Sun cameras, App. A.3: a 67-deg field of
// view): the unit vectors to the Sun and to nadir, in body axes, where the camera sees them.
//
// The camera looks along the unit boresight c (body axes) with the field of view's half-angle
// alpha (half of the full angle the thesis quotes). With the Sun's unit direction s and the
// nadir direction d in body axes, the spacecraft at r from the Earth's centre and the Earth's
// angular radius rho = asin(R_E / r):
//  - the Sun is seen where angle(c, s) <= alpha and the spacecraft is not in umbra (Sun
//    fraction > 0);
//  - nadir is found from the horizon, which the camera sees where the Earth's limb, a circle
//    of angular radius rho about d, crosses the field of view: |angle(c, d) - rho| <= alpha,
//    and the spacecraft is not in umbra (a visible-light camera: the limb below an eclipsed
//    spacecraft is the night side's, and it reports nothing there).
// Each vector seen carries white noise perpendicular to it with sigma per axis [rad] (QUEST's
// measurement model, determination/wahba.hpp), from the run's seed (stream "camera").
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>

#include "magadcs/control/sensor_noise.hpp"

namespace magadcs::control {

struct VectorCameraSpec {
  Eigen::Vector3d boresight_body = Eigen::Vector3d::UnitZ();  // normalised here
  double fov_half_angle_rad = 0.5846852994181004;  // 33.5 deg: HokieSat's 67 deg full angle
  double sun_sigma_rad = 0.0;
  double nadir_sigma_rad = 0.0;
};

// Throws Error "camera.KEY: ..." for a zero or non-finite boresight, a field of view outside
// (0, 90] deg, negative or non-finite sigmas.
void validate(const VectorCameraSpec& spec);

struct CameraReading {
  std::optional<Eigen::Vector3d> sun_body;    // unit, where seen
  std::optional<Eigen::Vector3d> nadir_body;  // unit, where the horizon is seen
};

class VectorCamera {
 public:
  VectorCamera(const VectorCameraSpec& spec, std::uint64_t seed);
  // s_body: toward the Sun; nadir_body: toward the Earth's centre (neither need be unit);
  // r_m: the distance from the Earth's centre (above the Earth's radius 6378.137 km);
  // sun_fraction in [0, 1].
  CameraReading read(const Eigen::Vector3d& s_body, const Eigen::Vector3d& nadir_body, double r_m, double sun_fraction);
  [[nodiscard]] const VectorCameraSpec& spec() const { return spec_; }

 private:
  VectorCameraSpec spec_;
  RandomStream rng_;
  Eigen::Vector3d noisy(const Eigen::Vector3d& u, double sigma);
};

}  // namespace magadcs::control
