// Numerical propagation of the two-body problem (thesis eq. 3.12), optionally with the J2
// zonal term of the Earth's gravity, by an adaptive Runge-Kutta method (Boost.Odeint).
//
// Gravity potential with J2 (the zonal term n = 2 of the geopotential, e.g. Montenbruck and
// Gill, Satellite Orbits, 2000, sec. 3.2; P2(x) = (3x^2 - 1)/2):
//   V = mu/r [1 - J2 (Re/r)^2 P2(z/r)]
// and the acceleration a = grad V:
//   a = -mu r / r^3 - (3/2) J2 mu Re^2 / r^5 [x (1 - 5z^2/r^2), y (1 - 5z^2/r^2), z (3 - 5z^2/r^2)]
// The J2 field is axially symmetric, so it does not change as the Earth turns and the
// energy v^2/2 - V is conserved in ECI.
//
// The integration is done in canonical units: length L = |r0|, time T = sqrt(L^3 / mu) (1/2pi
// of a circular period at |r0|), so that position and velocity are both of order 1 and one
// absolute tolerance fits both. odeint's error test per component is
//   |err| <= atol + rtol (|x| + dt |dx/dt|)
// with atol = atol_m / L: atol_m holds for position in metres, and for velocity as
// atol_m / T in m/s (T is 806 s at the Earth's surface, 1.5e3 s at 7000 km).
#pragma once

#include <Eigen/Core>

#include <vector>

#include "magadcs/orbit/elements.hpp"

namespace magadcs::orbit {

enum class Integrator {
  rkf78,   // Runge-Kutta-Fehlberg 7(8), odeint runge_kutta_fehlberg78 (default: tight tolerances)
  dopri5,  // Dormand-Prince 5(4), odeint runge_kutta_dopri5
};

struct PropagatorOptions {
  bool j2 = false;       // add the J2 term (kJ2, kEarthEquatorialRadius_m)
  double rtol = 1e-12;   // relative tolerance per step
  double atol_m = 1e-6;  // absolute tolerance per step on position [m] (velocity: see above)
  Integrator integrator = Integrator::rkf78;
  double mu = kMuEarth_m3ps2;
};

// Acceleration [m/s^2] of the point mass mu, plus J2 when j2 (equations above). Throws Error
// for a non-finite or zero r_eci_m.
Eigen::Vector3d gravity_accel_eci(const Eigen::Vector3d& r_eci_m, bool j2, double mu = kMuEarth_m3ps2);
// The J2 part alone [m/s^2] (the perturbing acceleration of w_oi_o_radps(s, a_perturb)).
Eigen::Vector3d j2_accel_eci(const Eigen::Vector3d& r_eci_m, double mu = kMuEarth_m3ps2);
// Energy per unit mass v^2/2 - V [m^2/s^2], V as above with or without J2: the invariant of the
// numerical propagation.
double specific_energy_m2ps2(const State& s, bool j2, double mu = kMuEarth_m3ps2);

// The state dt_s seconds after s0 (negative: before). Throws Error for a non-finite s0 or dt_s,
// a zero position, negative or non-finite tolerances or ones below double precision
// (rtol + atol_m / |r0| < 1e-15), and when the step size collapses (the trajectory runs into
// the Earth's centre).
State propagate(const State& s0, double dt_s, const PropagatorOptions& opt = {});
// The states at each of times_s (seconds after s0, any order, negative allowed); the
// integration runs on from one requested time to the next, landing on each exactly.
std::vector<State> propagate(const State& s0, const std::vector<double>& times_s,
                             const PropagatorOptions& opt = {});

}  // namespace magadcs::orbit
