// The Earth's rotation: the angle between ECI and ECEF, and ECI -> ECEF state conversion.
//
// The Earth rotation angle used here is Greenwich mean sidereal time theta_g (thesis sec.
// 3.1.2), evaluated by ERFA at each instant (Epoch::gmst_rad, IAU 2006) rather than by the
// linear law theta_g = theta_g0 + w_E (t - t0) (eq. 3.19), which it equals to first order.
// ECEF is ECI turned about z by theta_g (thesis eq. 2.25-2.27, field::eci_to_ecef). With GMST
// as theta_g, ECI is the frame of the mean equator and equinox of date (not J2000/GCRF: 0.36 deg
// of precession by 2026); nutation and polar motion are not applied.
#pragma once

#include <Eigen/Core>

#include "magadcs/time/epoch.hpp"

namespace magadcs::orbit {

// WGS84 mean angular velocity of the Earth (NIMA TR8350.2, table 3.1) [rad/s]: w_E of eq. 3.19.
// GMST itself advances at 7.2921158553e-5 rad/s (1.00273790935 turns per UT1 day).
inline constexpr double kEarthRotationRate_radps = 7.292115e-5;

// theta_g [rad, 0..2pi) at epoch + t_s (seconds of SI time, UTC not counting leap seconds as
// Epoch::plus_seconds), UT1 = UTC + dut1_s.
double earth_rotation_angle_rad(const Epoch& epoch, double t_s, double dut1_s = 0.0);

// ECI -> ECEF position: field::eci_to_ecef, a rotation about z by theta_g.
Eigen::Vector3d eci_to_ecef_position(const Eigen::Vector3d& r_eci_m, double theta_g_rad);
// ECI -> ECEF velocity, relative to the rotating Earth: v_ecef = R(theta_g) v_eci - w_E x r_ecef,
// w_E = (0, 0, w_E_radps).
Eigen::Vector3d eci_to_ecef_velocity(const Eigen::Vector3d& r_eci_m, const Eigen::Vector3d& v_eci_mps,
                                     double theta_g_rad, double w_E_radps = kEarthRotationRate_radps);

}  // namespace magadcs::orbit
