#include "magadcs/orbit/propagator.hpp"

#include <algorithm>
#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <string>

#include "format.hpp"
#include "magadcs/error.hpp"

namespace magadcs::orbit {
namespace {

namespace odeint = boost::numeric::odeint;
using Vec6 = std::array<double, 6>;

// A safety net: an orbit takes tens of RKF78 steps at rtol 1e-12 (a few per output time when
// outputs are dense), a year of LEO orbits ~1e5-1e6. A trajectory diving into the singularity
// at r = 0 is caught earlier, when the step size stalls.
constexpr std::size_t kMaxSteps = 100'000'000;
// Tolerances below this (rtol + atol in canonical units, where |x| ~ 1) ask for less than the
// rounding of the state: the error estimate then alternates between rounding noise and exact
// zeros, and the step size wanders at ~1e-10 of an orbit instead of failing.
constexpr double kMinTolerance = 1e-15;
// The smallest step relative to max(1, |t|) in canonical units (1e-13 x 800..1500 s ~ 0.1 ns):
// a smaller one means the step size controller is stuck at a singularity.
constexpr double kMinRelativeStep = 1e-13;

using detail::num;

void check_r(const Eigen::Vector3d& r, const char* where) {
  if (!r.allFinite()) throw Error(std::string(where) + ": r_eci_m is not finite");
  if (r.squaredNorm() == 0.0) throw Error(std::string(where) + ": r_eci_m is zero (at the Earth's centre)");
}

// (3/2) J2 Re^2 / r^5 [x (1 - 5z^2/r^2), y (1 - 5z^2/r^2), z (3 - 5z^2/r^2)] times -mu; for any
// consistent units of length (Re and r) and mu.
Eigen::Vector3d j2_accel(const Eigen::Vector3d& r, double mu, double re) {
  const double r2 = r.squaredNorm();
  const double z2r2 = r.z() * r.z() / r2;
  const double k = -1.5 * kJ2 * mu * re * re / (r2 * r2 * std::sqrt(r2));
  return {k * r.x() * (1.0 - 5.0 * z2r2), k * r.y() * (1.0 - 5.0 * z2r2), k * r.z() * (3.0 - 5.0 * z2r2)};
}

// The equations of motion in canonical units (mu = 1, length |r0|): x = (r, v).
struct Rhs {
  bool j2;
  double re;  // kEarthEquatorialRadius_m in canonical length units
  void operator()(const Vec6& x, Vec6& dxdt, double /*t*/) const {
    const Eigen::Vector3d r(x[0], x[1], x[2]);
    const double rn = r.norm();
    Eigen::Vector3d a = -r / (rn * rn * rn);  // eq. 3.12
    if (j2) a += j2_accel(r, 1.0, re);
    dxdt = {x[3], x[4], x[5], a.x(), a.y(), a.z()};
  }
};

// Steps x from t to t_end with a controlled stepper, landing on t_end exactly; dt carries the
// step size suggestion from one call to the next.
template <class Stepper>
void integrate_to(Stepper& stepper, const Rhs& rhs, Vec6& x, double& t, double t_end, double& dt,
                  std::size_t& steps, double time_unit_s) {
  const double dir = t_end >= t ? 1.0 : -1.0;
  dt = std::copysign(std::abs(dt), dir);
  while (dir * (t_end - t) > 0.0) {
    const bool last = dir * (t + dt - t_end) >= 0.0;
    double h = last ? t_end - t : dt;
    const odeint::controlled_step_result res = stepper.try_step(rhs, x, t, h);
    if (res == odeint::success) {
      if (last) {
        t = t_end;
        if (std::abs(h) > std::abs(dt)) dt = h;  // a shortened last step says nothing smaller
      } else {
        dt = h;
      }
    } else {
      dt = h;
    }
    bool ok = std::isfinite(dt) && std::abs(dt) > kMinRelativeStep * std::max(1.0, std::abs(t));
    for (double xi : x) ok = ok && std::isfinite(xi);
    if (!ok || ++steps > kMaxSteps) {
      throw Error("propagate: the step size collapsed at t = " + num(t * time_unit_s) +
                  " s: the trajectory passes (nearly) through the Earth's centre");
    }
  }
}

class Propagation {
 public:
  Propagation(const State& s0, const PropagatorOptions& opt) : opt_(opt) {
    validate(s0);
    if (!(opt.mu > 0.0) || !std::isfinite(opt.mu))
      throw Error("propagate: mu = " + num(opt.mu) + " is not positive");
    if (!(opt.rtol >= 0.0) || !std::isfinite(opt.rtol) || !(opt.atol_m >= 0.0) ||
        !std::isfinite(opt.atol_m) || (opt.rtol == 0.0 && opt.atol_m == 0.0)) {
      throw Error("propagate: tolerances rtol = " + num(opt.rtol) + ", atol_m = " + num(opt.atol_m) +
                  " must be non-negative, finite and not both zero");
    }
    L_ = s0.r_eci_m.norm();
    T_ = std::sqrt(L_ * L_ * L_ / opt.mu);
    const double V = L_ / T_;
    x_ = {s0.r_eci_m.x() / L_,  s0.r_eci_m.y() / L_,  s0.r_eci_m.z() / L_,
          s0.v_eci_mps.x() / V, s0.v_eci_mps.y() / V, s0.v_eci_mps.z() / V};
    rhs_ = {opt.j2, kEarthEquatorialRadius_m / L_};
    atol_ = opt.atol_m / L_;
    if (atol_ + opt.rtol < kMinTolerance) {
      throw Error("propagate: tolerances rtol = " + num(opt.rtol) + ", atol_m = " + num(opt.atol_m) +
                  " are below double precision: rtol + atol_m / |r0| must be at least 1e-15");
    }
  }

  State at(double t_s) {
    if (!std::isfinite(t_s)) throw Error("propagate: time " + num(t_s) + " s is not finite");
    const double t_end = t_s / T_;
    if (opt_.integrator == Integrator::dopri5) {
      auto st = odeint::make_controlled(atol_, opt_.rtol, odeint::runge_kutta_dopri5<Vec6>());
      integrate_to(st, rhs_, x_, t_, t_end, dt_, steps_, T_);
    } else {
      auto st = odeint::make_controlled(atol_, opt_.rtol, odeint::runge_kutta_fehlberg78<Vec6>());
      integrate_to(st, rhs_, x_, t_, t_end, dt_, steps_, T_);
    }
    const double V = L_ / T_;
    return {Eigen::Vector3d(x_[0], x_[1], x_[2]) * L_, Eigen::Vector3d(x_[3], x_[4], x_[5]) * V};
  }

 private:
  PropagatorOptions opt_;
  double L_ = 1.0;
  double T_ = 1.0;
  Vec6 x_{};
  Rhs rhs_{};
  double atol_ = 0.0;
  double t_ = 0.0;
  double dt_ = 1e-2;  // first trial step, ~T/600 of a circular orbit at |r0|
  std::size_t steps_ = 0;
};

}  // namespace

Eigen::Vector3d j2_accel_eci(const Eigen::Vector3d& r_eci_m, double mu) {
  check_r(r_eci_m, "j2_accel_eci");
  return j2_accel(r_eci_m, mu, kEarthEquatorialRadius_m);
}

Eigen::Vector3d gravity_accel_eci(const Eigen::Vector3d& r_eci_m, bool j2, double mu) {
  check_r(r_eci_m, "gravity_accel_eci");
  const double rn = r_eci_m.norm();
  Eigen::Vector3d a = -mu * r_eci_m / (rn * rn * rn);  // eq. 3.12
  if (j2) a += j2_accel(r_eci_m, mu, kEarthEquatorialRadius_m);
  return a;
}

double specific_energy_m2ps2(const State& s, bool j2, double mu) {
  check_r(s.r_eci_m, "specific_energy_m2ps2");
  const double r = s.r_eci_m.norm();
  double V = mu / r;
  if (j2) {
    const double sz = s.r_eci_m.z() / r;
    const double q = kEarthEquatorialRadius_m / r;
    V *= 1.0 - kJ2 * q * q * 0.5 * (3.0 * sz * sz - 1.0);
  }
  return 0.5 * s.v_eci_mps.squaredNorm() - V;
}

State propagate(const State& s0, double dt_s, const PropagatorOptions& opt) {
  Propagation p(s0, opt);
  return p.at(dt_s);
}

std::vector<State> propagate(const State& s0, const std::vector<double>& times_s,
                             const PropagatorOptions& opt) {
  Propagation p(s0, opt);
  std::vector<State> out;
  out.reserve(times_s.size());
  for (double t : times_s) out.push_back(p.at(t));
  return out;
}

}  // namespace magadcs::orbit
