// What the simulated sensors share. See sensor_noise.hpp.
#include "magadcs/control/sensor_noise.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace magadcs::control {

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
