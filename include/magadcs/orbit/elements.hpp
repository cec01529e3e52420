// Classical orbital elements and inertial state vectors of an elliptic Earth orbit (thesis
// sec. 3.1.1, after Bate, Mueller and White).
//
// Frame: ECI as in thesis sec. 3.1.2: x towards the vernal equinox, z along the Earth's spin
// axis (the frame that field::ecef_to_eci turns ECEF into by the sidereal angle). SI units.
//
// The elements (thesis sec. 3.1.1): a semi-major axis, e eccentricity (0 <= e < 1), i
// inclination (angle between z and h = r x v, eq. 3.13; 0..pi), raan right ascension of the
// ascending node Omega, argp argument of periapsis omega, nu true anomaly; the argument of
// latitude is u = omega + nu (eq. 3.17) and the true longitude l = Omega + u (eq. 3.18).
//
// Conventions where an element is undefined (thesis sec. 3.1.1, last paragraph):
//   - equatorial (sin i < kEquatorialTolerance, i.e. i = 0 or i = pi): there is no node;
//     raan = 0 and the node line is taken along +x, so that argp is the longitude of periapsis
//     and u is the true longitude, both measured from +x in the direction of motion (for i = pi
//     that is clockwise seen from +z);
//   - circular (e < kCircularTolerance): there is no periapsis; argp = 0 and nu is measured
//     from the node (nu = u), or from +x when the orbit is also equatorial (nu = l);
//     the eccentricity is reported as computed, not set to zero.
// With these conventions to_state(to_elements(s)) reproduces s for every elliptic state.
//
// Position and velocity from the elements (the conic eq. 3.15 in the orbit plane):
//   p = a (1 - e^2),  r = p / (1 + e cos nu)                                       (eq. 3.15)
//   r_eci = r (cos u N + sin u Q),  v_eci = sqrt(mu/p) (-(sin u + e sin omega) N
//                                                       + (cos u + e cos omega) Q)
// with N = (cos Omega, sin Omega, 0) the unit node vector and Q = h^ x N; h = |r x v|
// = sqrt(mu p) (eq. 3.13-3.14).
#pragma once

#include <Eigen/Core>

namespace magadcs::orbit {

// Earth's gravitational parameter GM including the atmosphere, WGS84 and EGM96 (NIMA TR8350.2,
// 3rd ed. 2000, table 3.1). The thesis uses 3.986032e5 km^3/s^2 (eq. 3.11), 7 ppm larger.
inline constexpr double kMuEarth_m3ps2 = 3.986004418e14;
// WGS84 semi-major axis (NIMA TR8350.2, table 3.1): the radius J2 is referred to, and the
// lowest perigee radius validate() accepts.
inline constexpr double kEarthEquatorialRadius_m = 6378137.0;
// Second zonal harmonic of EGM96 (Lemoine et al. 1998, NASA/TP-1998-206861): the normalised
// coefficient C20 = -0.484165371736e-3 gives J2 = -sqrt(5) C20 = 1.0826266836e-3.
inline constexpr double kJ2 = 1.08262668e-3;

// Below these, to_elements treats the orbit as circular / equatorial (conventions above).
inline constexpr double kCircularTolerance = 1e-11;    // on e
inline constexpr double kEquatorialTolerance = 1e-11;  // on sin i = |z x h| / |h|
// A state with |r x v| <= kRectilinearTolerance |r| |v| (r and v parallel to within rounding)
// has no orbit plane: to_elements, R_oi and w_oi_o_radps reject it.
inline constexpr double kRectilinearTolerance = 1e-12;

struct Elements {
  double a_m;       // semi-major axis
  double e;         // eccentricity, 0 <= e < 1
  double i_rad;     // inclination, 0..pi
  double raan_rad;  // right ascension of the ascending node Omega
  double argp_rad;  // argument of periapsis omega
  double nu_rad;    // true anomaly
};

struct State {
  Eigen::Vector3d r_eci_m;
  Eigen::Vector3d v_eci_mps;
};

// Throws Error naming the field for: non-finite values, e < 0 or e >= 1, a <= 0, and a perigee
// radius a (1 - e) below kEarthEquatorialRadius_m.
void validate(const Elements& el);
// Throws Error naming the field for: non-finite components of r_eci_m or v_eci_mps, r = 0.
void validate(const State& s);

// Position and velocity from the elements (equations above). Checks the elements' shape
// (finite, a > 0, 0 <= e < 1; Error naming the field) but not the Earth's radius: mu may be
// another body's. Angles may take any real value.
State to_state(const Elements& el, double mu = kMuEarth_m3ps2);

// The elements of an elliptic state, with the conventions above; angles raan, argp, nu in
// [0, 2pi), i in [0, pi]. a from vis-viva (a = 1 / (2/r - v^2/mu)), e from the eccentricity
// vector e = ((v^2 - mu/r) r - (r.v) v) / mu. Throws Error (naming r_eci_m / v_eci_mps) for a
// non-finite or zero position, zero angular momentum (rectilinear motion), or a state that is
// not elliptic (specific energy >= 0).
Elements to_elements(const State& s, double mu = kMuEarth_m3ps2);

// Orbital period T = 2 pi a^(3/2) / sqrt(mu) (eq. 3.16). Throws Error unless a > 0.
double period_s(double a_m, double mu = kMuEarth_m3ps2);
// The same for the orbit through a state (its semi-major axis from to_elements).
double period_s(const State& s, double mu = kMuEarth_m3ps2);
// Mean motion n = sqrt(mu / a^3), the orbital rate w_c of a circular orbit (eq. 3.44).
double mean_motion_radps(double a_m, double mu = kMuEarth_m3ps2);

// Two-body invariants: specific orbital energy v^2/2 - mu/r = -mu / (2a) (vis-viva) and the
// specific angular momentum h = r x v (eq. 3.13), |h| = sqrt(mu a (1 - e^2)).
double two_body_energy_m2ps2(const State& s, double mu = kMuEarth_m3ps2);
Eigen::Vector3d angular_momentum_m2ps(const State& s);

// 2pi-periodic reduction to [0, 2pi).
double wrap_two_pi(double angle_rad);

}  // namespace magadcs::orbit
