#include "magadcs/orbit/earth_rotation.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <sstream>
#include <string>

#include "magadcs/error.hpp"
#include "magadcs/field/geodesy.hpp"

namespace magadcs::orbit {

double earth_rotation_angle_rad(const Epoch& epoch, double t_s, double dut1_s) {
  if (!std::isfinite(t_s)) {
    std::ostringstream m;
    m << "earth_rotation_angle_rad: t_s = " << t_s << " is not finite";
    throw Error(m.str());
  }
  return epoch.plus_seconds(t_s).gmst_rad(dut1_s);
}

Eigen::Vector3d eci_to_ecef_position(const Eigen::Vector3d& r_eci_m, double theta_g_rad) {
  return field::eci_to_ecef(r_eci_m, theta_g_rad);
}

Eigen::Vector3d eci_to_ecef_velocity(const Eigen::Vector3d& r_eci_m, const Eigen::Vector3d& v_eci_mps,
                                     double theta_g_rad, double w_E_radps) {
  const Eigen::Vector3d r_ecef = field::eci_to_ecef(r_eci_m, theta_g_rad);
  const Eigen::Vector3d w(0.0, 0.0, w_E_radps);
  return field::eci_to_ecef(v_eci_mps, theta_g_rad) - w.cross(r_ecef);
}

}  // namespace magadcs::orbit
