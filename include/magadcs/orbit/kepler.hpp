// Kepler's equation and analytic two-body propagation (thesis sec. 3.1.1: the two-body
// equation 3.12 is solved by the conic 3.15 traversed at the rate of Kepler's second law).
//
//   mean anomaly      M = M0 + n t,  n = sqrt(mu / a^3)                  (eq. 3.16, 3.44)
//   Kepler's equation M = E - e sin E   (E eccentric anomaly)
//   true anomaly      tan(nu/2) = sqrt((1+e)/(1-e)) tan(E/2)
//
// Anomalies keep their revolution count: true_from_mean(M + 2pi k) = true_from_mean(M) + 2pi k
// and likewise for the other conversions, so that nu(t) is continuous over many orbits.
// Valid for 0 <= e < 1 (Error otherwise).
#pragma once

#include "magadcs/orbit/elements.hpp"

namespace magadcs::orbit {

// The eccentric anomaly E with E - e sin E = M, for any real M and 0 <= e < 1 (e = 0.999
// included). Reduced to |M| <= pi, started at M + 0.85 e sign(M) (Danby 1988, Fundamentals of
// Celestial Mechanics, sec. 6.6) and refined by Halley's method inside the bracket
// [|M|, min(pi, |M| + e)] (bisection where a step leaves it), to |dE| <= 1e-15. Residual
// |E - e sin E - M| is below 1e-14 for |M| <= 4 pi (tests/orbit/test_kepler.cpp).
double solve_kepler(double mean_anomaly_rad, double e);

double true_from_eccentric(double E_rad, double e);
double eccentric_from_true(double nu_rad, double e);
double true_from_mean(double M_rad, double e);
double mean_from_true(double nu_rad, double e);

// Two-body motion from elements at epoch (t = 0), in closed form. Immutable value type.
class KeplerOrbit {
 public:
  // validate(at_epoch) first (the perigee must clear the Earth's equatorial radius), and mu
  // must be positive and finite; Error otherwise.
  explicit KeplerOrbit(const Elements& at_epoch, double mu = kMuEarth_m3ps2);

  // ECI position and velocity t_s seconds after epoch (negative t_s is before it).
  [[nodiscard]] State state(double t_s) const;
  // True anomaly at t_s, continuous in t (not reduced to 0..2pi).
  [[nodiscard]] double true_anomaly(double t_s) const;
  [[nodiscard]] double mean_anomaly(double t_s) const { return M0_ + n_ * t_s; }
  [[nodiscard]] double period_s() const;
  [[nodiscard]] double mean_motion_radps() const { return n_; }
  [[nodiscard]] double mu() const { return mu_; }
  [[nodiscard]] const Elements& elements() const { return el_; }

 private:
  Elements el_;
  double mu_;
  double n_;
  double M0_;
};

}  // namespace magadcs::orbit
