#include "magadcs/field/accuracy.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "magadcs/error.hpp"

namespace magadcs::field {

ShellError shell_error(const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& approx,
                       const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& reference, double r_m,
                       int points) {
  if (points < 1) throw Error("shell_error: points must be >= 1");
  if (!(r_m > 0.0) || !std::isfinite(r_m)) throw Error("shell_error: radius must be positive and finite");
  ShellError e{0.0, 0.0, 0.0};
  double sum2 = 0.0;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < points; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / points;
    const double s = std::sqrt(1.0 - z * z);
    const double lon = golden * i;
    const Eigen::Vector3d r = r_m * Eigen::Vector3d(s * std::cos(lon), s * std::sin(lon), z);
    const Eigen::Vector3d b = reference(r);
    const Eigen::Vector3d a = approx(r);
    const double em = std::abs(a.norm() - b.norm()) / b.norm();
    e.max_magnitude = std::max(e.max_magnitude, em);
    sum2 += em * em;
    e.max_angle_rad = std::max(e.max_angle_rad, std::atan2(a.cross(b).norm(), a.dot(b)));
  }
  e.rms_magnitude = std::sqrt(sum2 / points);
  return e;
}

}  // namespace magadcs::field
