// The orbital (roll-pitch-yaw) frame of thesis sec. 3.2.1 and its motion.
//
//   o3 = -r / |r|        nadir: from the spacecraft towards the Earth's centre (yaw)
//   o2 = -h / |h|        opposite the orbit normal h = r x v (eq. 3.13) (pitch)
//   o1 = o2 x o3         completes the right-handed triad (roll); o1 = v / |v| on a circular
//                        orbit, and in general the local horizontal in the direction of motion
//
// R_oi is the rotation from ECI to the orbital frame, v_o = R_oi v_i (eq. 3.20 with b -> i,
// i -> o): its rows are o1, o2, o3 in ECI components. From the elements, with u = omega + nu
// the argument of latitude (eq. 3.17), it is eq. 3.22:
//   [ -su cO - cu ci sO   -su sO + cu ci cO   cu si ]
//   [ -si sO               si cO             -ci    ]
//   [ -cu cO + su ci sO   -cu sO - su ci cO  -su si ]
// (c = cos, s = sin, O = Omega). It holds for every orbit, with the element conventions of
// elements.hpp where Omega or omega is undefined.
//
// Angular velocity of the orbital frame relative to ECI in orbital components, w_oi_o, the
// vector of dR_oi/dt = -[w_oi_o]x R_oi. The frame turns about the orbit normal at the rate of
// the radius vector, |h| / r^2, and about the radius vector when a force out of the orbit
// plane turns the plane itself (a_W = a . h/|h| the out-of-plane perturbing acceleration):
//   w_oi_o = ( 0,  -|h| / r^2,  -r a_W / |h| )
// The o1 component is zero because o3 (the radius) moves in the orbit plane. For the two-body
// problem a_W = 0 and on a circular orbit |h| / r^2 = w_c = sqrt(mu/a^3) (eq. 3.44), so
// w_oi_o = -w_c o2 as in eq. 5.15. On an elliptic orbit the rate varies: |h| / r^2 = dnu/dt.
#pragma once

#include <Eigen/Core>

#include "magadcs/orbit/elements.hpp"

namespace magadcs::orbit {

// Eq. 3.22, u = argp + nu the argument of latitude.
Eigen::Matrix3d R_oi_from_elements(double i_rad, double raan_rad, double u_rad);
// The same from position and velocity (definition above). Throws Error for a non-finite
// state, r = 0, or zero angular momentum (no orbit plane).
Eigen::Matrix3d R_oi(const State& s);

// Two-body: (0, -|h| / r^2, 0) [rad/s]. Throws as R_oi.
Eigen::Vector3d w_oi_o_radps(const State& s);
// With a perturbing acceleration a_perturb_eci_mps2 [m/s^2] (anything besides the central
// -mu r / r^3, e.g. j2_accel_eci(r)): (0, -|h| / r^2, -r (a_perturb . h^) / |h|).
Eigen::Vector3d w_oi_o_radps(const State& s, const Eigen::Vector3d& a_perturb_eci_mps2);

}  // namespace magadcs::orbit
