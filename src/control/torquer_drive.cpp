// The torquers' drive. See torquer_drive.hpp.
#include "magadcs/control/torquer_drive.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "magadcs/error.hpp"

namespace magadcs::control {
namespace {

void require(bool ok, const std::string& key, const std::string& what) {
  if (!ok) throw Error("torquers." + key + ": " + what);
}

bool finite_limits(const MomentLimits& l) {
  return (l.max_Am2.array() > 0.0).all() && l.max_Am2.allFinite();
}

// int_a^b exp(-s / tau) ds for 0 <= a <= b (tau > 0), without cancellation for b - a << tau
double exp_integral(double tau, double a, double b) {
  return -tau * (a == 0.0 ? 1.0 : std::exp(-a / tau)) * std::expm1(-(b - a) / tau);
}

// After 40 time constants the transient is below 4.3e-18 of its size, under half an ulp of
// the moment: the exponential is skipped (the drive's hot path, twice per RK4 step)
constexpr double kSettled = 40.0;

}  // namespace

void validate(const TorquerSpec& s, const MomentLimits& limits) {
  require(s.time_constant_s.allFinite() && (s.time_constant_s.array() >= 0.0).all(), "time_constant_s",
          "must be >= 0 and finite on every axis (L / R of the coil; 0: a step)");
  require(s.pwm_levels >= 0 && s.pwm_levels <= (1 << 20), "pwm_levels",
          "must be a whole number 0..1048576 (0: not quantised), not " + std::to_string(s.pwm_levels));
  require(std::isfinite(s.duty) && s.duty > 0.0 && s.duty <= 1.0, "duty",
          "must be in (0, 1] (the fraction of the period after blanking the coils may be on), not " +
              format_number(s.duty, 6));
  require(std::isfinite(s.blanking_s) && s.blanking_s >= 0.0, "blanking_s",
          "must be >= 0 and finite, not " + format_number(s.blanking_s, 6));
  require(s.resistance_ohm.allFinite() && (s.resistance_ohm.array() >= 0.0).all(), "resistance_ohm",
          "must be >= 0 and finite on every axis");
  require(s.turns_area_m2.allFinite() && (s.turns_area_m2.array() >= 0.0).all(), "turns_area_m2",
          "must be >= 0 and finite on every axis (N A_c, the moment per ampere)");
  for (int i = 0; i < 3; ++i)
    require(!(s.resistance_ohm[i] > 0.0) || s.turns_area_m2[i] > 0.0, "turns_area_m2",
            "axis " + std::to_string(i + 1) + " has a resistance but no N A_c: the current, and so the power, "
            "needs the moment per ampere");
  if (s.pwm_levels > 0)
    require(finite_limits(limits), "pwm_levels",
            "a PWM drive's duty is relative to the full moment: give spacecraft.max_moment_Am2 on every axis");
  if (s.drive == DriveKind::linear && s.has_power())
    require(finite_limits(limits), "drive",
            "a linear drive draws V |i| from the supply V = I_f R of the full current I_f: give "
            "spacecraft.max_moment_Am2 (the full-scale moment) on every axis");
}

TorquerDrive::TorquerDrive(const TorquerSpec& spec, const MomentLimits& limits)
    : spec_(spec), dynamic_((spec.time_constant_s.array() > 0.0).any()) {
  validate(spec_, limits);
  for (int i = 0; i < 3; ++i)
    max_[i] = limits.max_Am2[i] > 0.0 ? limits.max_Am2[i] : std::numeric_limits<double>::infinity();
}

Eigen::Vector3d TorquerDrive::target(const Eigen::Vector3d& m) const {
  if (spec_.pwm_levels == 0) return m;
  Eigen::Vector3d t;
  const double n = spec_.pwm_levels;
  for (int i = 0; i < 3; ++i) t[i] = max_[i] * (std::nearbyint(m[i] / max_[i] * n) / n);
  return t;
}

Eigen::Vector3d TorquerDrive::quantise(const Eigen::Vector3d& m) {
  if (spec_.pwm_levels == 0 || spec_.quantisation == Quantisation::nearest) return target(m);
  Eigen::Vector3d t;
  const double n = spec_.pwm_levels;
  for (int i = 0; i < 3; ++i) {
    const double step = max_[i] / n;
    const double v = m[i] + residual_[i];
    t[i] = std::clamp(step * std::nearbyint(v / step), -max_[i], max_[i]);
    residual_[i] = std::clamp(v - t[i], -0.5 * step, 0.5 * step);  // no wind-up at full scale
  }
  return t;
}

void TorquerDrive::switch_to(double t_s, const Eigen::Vector3d& target_Am2) {
  m_switch_ = moment(t_s);
  t_switch_ = t_s;
  target_ = target_Am2;
}

Eigen::Vector3d TorquerDrive::moment(double t_s) const {
  if (!dynamic_) return target_;
  const double s = t_s - t_switch_;
  if (s == 0.0) return m_switch_;
  Eigen::Vector3d m;
  for (int i = 0; i < 3; ++i) {
    const double tau = spec_.time_constant_s[i];
    m[i] = tau > 0.0 && s < kSettled * tau ? target_[i] + (m_switch_[i] - target_[i]) * std::exp(-s / tau) : target_[i];
  }
  return m;
}

Eigen::Vector3d TorquerDrive::mean_moment(double t0_s, double t1_s) const {
  if (!dynamic_) return target_;
  const double a = t0_s - t_switch_, b = t1_s - t_switch_;
  if (!(b > a)) return moment(t0_s);
  Eigen::Vector3d m;
  for (int i = 0; i < 3; ++i) {
    const double tau = spec_.time_constant_s[i];
    m[i] = tau > 0.0 && a < kSettled * tau ? target_[i] + (m_switch_[i] - target_[i]) * exp_integral(tau, a, b) / (b - a)
                                           : target_[i];
  }
  return m;
}

// A linear drive's energy on axis i over [a, b] (offsets from the switch) when its moment
// crosses zero in the transient: R I_f / (N A) int |m| ds, split where m(s0) = 0.
double TorquerDrive::linear_energy_split(int i, double a, double b) const {
  const double NA = spec_.turns_area_m2[i], tau = spec_.time_constant_s[i], T = target_[i];
  const double D = m_switch_[i] - T;
  auto integral = [&](double lo, double hi) { return T * (hi - lo) + D * exp_integral(tau, lo, hi); };
  const double s0 = -tau * std::log(-T / D);
  const double I1 = s0 > a && s0 < b ? std::abs(integral(a, s0)) + std::abs(integral(s0, b)) : std::abs(integral(a, b));
  return spec_.resistance_ohm[i] * (max_[i] / NA) / NA * I1;
}

double TorquerDrive::energy_J(double t0_s, double t1_s) const { return integrate(t0_s, t1_s).energy_J; }

double TorquerDrive::moment_squared_integral(double t0_s, double t1_s) const {
  return integrate(t0_s, t1_s).m2_integral;
}

TorquerDrive::Interval TorquerDrive::integrate(double t0_s, double t1_s) const {
  Interval r;
  const double a = t0_s - t_switch_, b = t1_s - t_switch_, L = b - a;
  r.m_end = target_;
  if (!(L > 0.0)) {
    r.m_end = moment(t1_s);
    return r;
  }
  for (int i = 0; i < 3; ++i) {
    const double tau = spec_.time_constant_s[i], T = target_[i];
    double m2 = T * T * L, m1 = T * L;
    bool crossing = false;  // the moment changes sign in the transient (a linear drive's |m| splits)
    if (tau > 0.0 && a < kSettled * tau) {
      const double D = m_switch_[i] - T;
      // past 38 time constants e^(-L/tau) < 3.2e-17, under half an ulp of 1: expm1 is -1
      const double ea = a == 0.0 ? 1.0 : std::exp(-a / tau), em = L < 38.0 * tau ? std::expm1(-L / tau) : -1.0;
      const double e1 = -tau * ea * em;                          // int_a^b e^(-s/tau) ds
      const double e2 = -0.5 * tau * ea * ea * em * (2.0 + em);  // int_a^b e^(-2s/tau) ds
      m2 += 2.0 * T * D * e1 + D * D * e2;
      m1 += D * e1;
      r.m_end[i] = T + D * ea * (1.0 + em);
      crossing = T != 0.0 && -T / D > 0.0 && -T / D < 1.0;
    }
    r.m2_integral += m2;
    r.m1_integral[i] = m1;
    const double R = spec_.resistance_ohm[i], NA = spec_.turns_area_m2[i];
    if (!(R > 0.0)) continue;
    if (spec_.drive == DriveKind::pwm)
      r.energy_J += R / (NA * NA) * m2;  // i^2 R
    else
      r.energy_J += crossing ? linear_energy_split(i, a, b) : R * (max_[i] / NA) / NA * std::abs(m1);  // |i| I_f R
  }
  return r;
}

double TorquerDrive::power_W(const Eigen::Vector3d& m) const {
  double P = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double R = spec_.resistance_ohm[i];
    if (!(R > 0.0)) continue;
    const double current = m[i] / spec_.turns_area_m2[i];
    P += spec_.drive == DriveKind::pwm ? R * current * current
                                          : R * std::abs(current) * (max_[i] / spec_.turns_area_m2[i]);
  }
  return P;
}

Eigen::Vector3d TorquerDrive::duty_of(const Eigen::Vector3d& target) const {
  Eigen::Vector3d d;
  for (int i = 0; i < 3; ++i) d[i] = std::isfinite(max_[i]) ? target[i] / max_[i] : 0.0;
  return d;
}

}  // namespace magadcs::control
