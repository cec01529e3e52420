// The Sun and horizon camera. See vector_camera.hpp.
#include "magadcs/control/vector_camera.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "magadcs/error.hpp"

namespace magadcs::control {
namespace {

constexpr double kEarthRadius_m = 6378137.0;  // WGS84 equatorial: the limb the camera sees
constexpr double kHalfPi = 1.5707963267948966;

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));  // accurate at every angle
}

}  // namespace

void validate(const VectorCameraSpec& s) {
  const double n = s.boresight_body.norm();
  if (!std::isfinite(n) || n == 0.0) throw Error("camera.boresight: must be a non-zero, finite vector");
  if (!(s.fov_half_angle_rad > 0.0 && s.fov_half_angle_rad <= kHalfPi + 1e-15))
    throw Error("camera.fov_half_angle: must be in (0, 90] deg (a camera with no field of view sees nothing)");
  for (auto [v, key] : {std::pair{s.sun_sigma_rad, "sun_sigma"}, std::pair{s.nadir_sigma_rad, "nadir_sigma"}})
    if (!std::isfinite(v) || v < 0.0) throw Error(std::string("camera.") + key + ": must be >= 0 and finite, not " + format_number(v, 6));
}

VectorCamera::VectorCamera(const VectorCameraSpec& spec, std::uint64_t seed)
    : spec_(spec), rng_(stream_seed(seed, 0x63616d657261ULL /* "camera" */)) {
  validate(spec_);
  spec_.boresight_body.normalize();
}

Eigen::Vector3d VectorCamera::noisy(const Eigen::Vector3d& u, double sigma) {
  if (sigma == 0.0) return u;
  Eigen::Vector3d e;
  for (int i = 0; i < 3; ++i) e[i] = sigma * rng_.normal();  // in order: arguments' order is unspecified
  e -= e.dot(u) * u;  // perpendicular: the direction's error, not its length's
  return (u + e).normalized();
}

CameraReading VectorCamera::read(const Eigen::Vector3d& s_body, const Eigen::Vector3d& nadir_body, double r_m,
                                 double sun_fraction) {
  const double ns = s_body.norm(), nd = nadir_body.norm();
  if (!std::isfinite(ns) || ns == 0.0 || !std::isfinite(nd) || nd == 0.0)
    throw Error("camera: the Sun or nadir direction is zero or not finite");
  if (!(r_m > kEarthRadius_m) || !std::isfinite(r_m))
    throw Error("camera: the spacecraft's distance " + format_number(r_m) + " m is not above the Earth's surface");
  if (!(sun_fraction >= 0.0 && sun_fraction <= 1.0)) throw Error("camera: the Sun fraction must be in [0, 1]");
  const Eigen::Vector3d& c = spec_.boresight_body;
  const Eigen::Vector3d s = s_body / ns, d = nadir_body / nd;
  CameraReading out;
  if (sun_fraction > 0.0 && angle_between(c, s) <= spec_.fov_half_angle_rad) out.sun_body = noisy(s, spec_.sun_sigma_rad);
  const double rho = std::asin(kEarthRadius_m / r_m);
  // a visible-light camera finds the limb only while the spacecraft is lit (above)
  if (sun_fraction > 0.0 && std::abs(angle_between(c, d) - rho) <= spec_.fov_half_angle_rad) out.nadir_body = noisy(d, spec_.nadir_sigma_rad);
  return out;
}

}  // namespace magadcs::control
