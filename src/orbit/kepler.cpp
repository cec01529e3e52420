#include "magadcs/orbit/kepler.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "format.hpp"
#include "magadcs/error.hpp"

namespace magadcs::orbit {
namespace {

using detail::num;

void check_e(double e, const char* where) {
  if (!(e >= 0.0 && e < 1.0)) throw Error(std::string(where) + ": e = " + num(e) + " is outside 0 <= e < 1");
}

void check_angle(double x, const char* where, const char* name) {
  if (!std::isfinite(x)) throw Error(std::string(where) + ": " + name + " = " + num(x) + " is not finite");
}

// Splits x into a multiple of 2pi and a remainder in [-pi, pi]: x = turns + reduced exactly
// in floating point for the stored 2pi (std::remainder is exact).
struct Reduced {
  double reduced;
  double turns;
};
Reduced reduce(double x) {
  const double rr = std::remainder(x, 2.0 * M_PI);
  return {rr, x - rr};
}

// E in [0, pi] for M in [0, pi]: f(E) = E - e sin E - M is increasing (f' = 1 - e cos E >=
// 1 - e > 0), f(M) = -e sin M <= 0 and f(min(pi, M + e)) >= 0, so the root is bracketed.
double solve_reduced(double M, double e) {
  if (e == 0.0 || M == 0.0 || M == M_PI) return M;
  double lo = M;
  double hi = std::min(M_PI, M + e);
  double E = std::clamp(M + 0.85 * e, lo, hi);  // Danby's starter for M >= 0
  for (int k = 0; k < 100; ++k) {
    const double se = e * std::sin(E);
    const double ce = e * std::cos(E);
    const double f = E - se - M;
    if (f == 0.0) return E;
    if (f > 0.0) {
      hi = E;
    } else {
      lo = E;
    }
    const double fp = 1.0 - ce;
    const double fpp = se;
    double E_new = E - f / (fp - 0.5 * f * fpp / fp);  // Halley
    if (!(E_new > lo && E_new < hi)) E_new = 0.5 * (lo + hi);
    const double dE = E_new - E;
    E = E_new;
    if (std::abs(dE) <= 1e-15 || hi - lo <= 4e-16 * std::max(1.0, E)) break;
  }
  return E;
}

}  // namespace

double solve_kepler(double M, double e) {
  check_e(e, "solve_kepler");
  check_angle(M, "solve_kepler", "mean anomaly");
  const Reduced m = reduce(M);
  const double E = solve_reduced(std::abs(m.reduced), e);
  return std::copysign(E, m.reduced) + m.turns;
}

double true_from_eccentric(double E, double e) {
  check_e(e, "true_from_eccentric");
  check_angle(E, "true_from_eccentric", "eccentric anomaly");
  const Reduced x = reduce(E);
  const double h = 0.5 * x.reduced;  // |h| <= pi/2: cos h >= 0, the atan2 stays on the branch
  return 2.0 * std::atan2(std::sqrt(1.0 + e) * std::sin(h), std::sqrt(1.0 - e) * std::cos(h)) + x.turns;
}

double eccentric_from_true(double nu, double e) {
  check_e(e, "eccentric_from_true");
  check_angle(nu, "eccentric_from_true", "true anomaly");
  const Reduced x = reduce(nu);
  const double h = 0.5 * x.reduced;
  return 2.0 * std::atan2(std::sqrt(1.0 - e) * std::sin(h), std::sqrt(1.0 + e) * std::cos(h)) + x.turns;
}

double true_from_mean(double M, double e) { return true_from_eccentric(solve_kepler(M, e), e); }

double mean_from_true(double nu, double e) {
  const Reduced x = reduce(eccentric_from_true(nu, e));
  return x.reduced - e * std::sin(x.reduced) + x.turns;  // Kepler's equation
}

KeplerOrbit::KeplerOrbit(const Elements& at_epoch, double mu) : el_(at_epoch), mu_(mu), n_(0.0), M0_(0.0) {
  validate(at_epoch);
  if (!(mu > 0.0) || !std::isfinite(mu)) throw Error("KeplerOrbit: mu = " + num(mu) + " is not positive");
  n_ = orbit::mean_motion_radps(el_.a_m, mu_);
  M0_ = mean_from_true(el_.nu_rad, el_.e);
}

double KeplerOrbit::true_anomaly(double t_s) const {
  if (!std::isfinite(t_s)) throw Error("KeplerOrbit: t_s = " + num(t_s) + " is not finite");
  return true_from_mean(mean_anomaly(t_s), el_.e);
}

State KeplerOrbit::state(double t_s) const {
  Elements el = el_;
  el.nu_rad = true_anomaly(t_s);
  return to_state(el, mu_);
}

double KeplerOrbit::period_s() const { return orbit::period_s(el_.a_m, mu_); }

}  // namespace magadcs::orbit
