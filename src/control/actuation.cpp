#include "magadcs/control/actuation.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "magadcs/error.hpp"

namespace magadcs::control {
void throw_unusable_field(double b2) {
  if (!std::isfinite(b2)) throw Error("magnetic field is not finite: no moment can be computed");
  throw Error("magnetic field is zero: no magnetic moment can make a torque (eq. 4.13, 5.4)");
}

Eigen::Vector3d moment_from_torque(const Eigen::Vector3d& g, const Eigen::Vector3d& B) {
  return moment_from_torque(g, B, B.squaredNorm());
}

Eigen::Vector3d moment_from_mapping(const Eigen::Vector3d& Mt, const Eigen::Vector3d& B) {
  return moment_from_mapping(Mt, B, B.squaredNorm());
}

Eigen::Vector3d apply_limits(const Eigen::Vector3d& M, const MomentLimits& lim) {
  if (!M.allFinite()) throw Error("commanded magnetic moment is not finite");
  double scale = 1.0;
  Eigen::Vector3d out = M;
  for (int i = 0; i < 3; ++i) {
    const double mx = lim.max_Am2[i];
    if (!(mx > 0.0) || std::isinf(mx)) continue;
    if (lim.keep_direction) {
      if (std::abs(M[i]) > mx) scale = std::min(scale, mx / std::abs(M[i]));
    } else {
      out[i] = std::clamp(M[i], -mx, mx);
    }
  }
  return lim.keep_direction ? Eigen::Vector3d(M * scale) : out;
}

}  // namespace magadcs::control
