// The numerical propagator: against the closed-form two-body orbit, its own invariants, and the
// secular J2 theory.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "magadcs/error.hpp"
#include "magadcs/orbit/elements.hpp"
#include "magadcs/orbit/kepler.hpp"
#include "magadcs/orbit/propagator.hpp"
#include "support.hpp"

namespace magadcs::orbit {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> sample_times(double span_s, int n) {
  std::vector<double> t;
  for (int k = 1; k <= n; ++k) t.push_back(span_s * k / n);
  return t;
}

// Max position and velocity difference between KeplerOrbit and the numerical two-body
// propagator over 10 orbits, sampled 200 times an orbit.
struct Diff {
  double r_m;
  double v_mps;
};
Diff kepler_vs_numerical(const Elements& el, const PropagatorOptions& opt) {
  const KeplerOrbit orbit(el);
  const std::vector<double> t = sample_times(10.0 * orbit.period_s(), 2000);
  const std::vector<State> num = propagate(orbit.state(0.0), t, opt);
  Diff d{0.0, 0.0};
  for (std::size_t k = 0; k < t.size(); ++k) {
    const State ref = orbit.state(t[k]);
    d.r_m = std::max(d.r_m, (num[k].r_eci_m - ref.r_eci_m).norm());
    d.v_mps = std::max(d.v_mps, (num[k].v_eci_mps - ref.v_eci_mps).norm());
  }
  return d;
}

// Acceptance item: the closed-form and the numerical two-body solutions agree to 1 m over 10
// orbits. LEO: the HokieSat orbit (thesis sec. 6.1.1, 380 km, 51.6 deg) at e = 0.001; and
// e = 0.7 with the perigee at 500 km altitude (a = 22926 km, T = 9.6 h: 4 days). The 1 m is
// the brief's bound; the measured figures (docs/orbit.md) are far smaller with the default
// RKF78 at rtol 1e-12.
TEST(Propagator, KeplerAgreesOver10OrbitsLowEccentricity) {
  const Elements el{kEarthEquatorialRadius_m + 380e3, 0.001, 51.6 * kDeg, 0.5, 0.3, 0.1};
  const Diff d = kepler_vs_numerical(el, {});
  EXPECT_LT(d.r_m, 1.0);
  EXPECT_LT(d.v_mps, 1e-3);
  std::printf("[ measured ] e = 0.001, 10 orbits, RKF78: max |dr| = %.3g m, |dv| = %.3g m/s\n", d.r_m,
              d.v_mps);
}

TEST(Propagator, KeplerAgreesOver10OrbitsHighEccentricity) {
  const double rp = kEarthEquatorialRadius_m + 500e3;
  const Elements el{rp / 0.3, 0.7, 63.4 * kDeg, 1.0, 4.0, 2.0};
  const Diff d = kepler_vs_numerical(el, {});
  EXPECT_LT(d.r_m, 1.0);
  EXPECT_LT(d.v_mps, 1e-3);
  std::printf("[ measured ] e = 0.7, 10 orbits, RKF78: max |dr| = %.3g m, |dv| = %.3g m/s\n", d.r_m, d.v_mps);
}

// Dormand-Prince 5(4) at the same tolerances meets the same 1 m (with more steps).
TEST(Propagator, Dopri5AlsoAgrees) {
  PropagatorOptions opt;
  opt.integrator = Integrator::dopri5;
  for (double e : {0.001, 0.7}) {
    const double rp = kEarthEquatorialRadius_m + 500e3;
    const Elements el{rp / (1.0 - e), e, 63.4 * kDeg, 1.0, 4.0, 2.0};
    const Diff d = kepler_vs_numerical(el, opt);
    EXPECT_LT(d.r_m, 1.0) << e;
    std::printf("[ measured ] e = %.3g, 10 orbits, DOPRI5: max |dr| = %.3g m\n", e, d.r_m);
  }
}

// One call over 10 orbits (no intermediate output times to shorten the steps): the end point
// still meets 1 m, and loosening the tolerance loosens it (rtol 1e-8, atol 1 cm: metres), so
// the tolerance is what controls the error.
TEST(Propagator, ToleranceControlsTheError) {
  for (double e : {0.001, 0.7}) {
    const double rp = kEarthEquatorialRadius_m + 500e3;
    const KeplerOrbit orbit({rp / (1.0 - e), e, 63.4 * kDeg, 1.0, 4.0, 2.0});
    const double t = 10.0 * orbit.period_s();
    PropagatorOptions loose;
    loose.rtol = 1e-8;
    loose.atol_m = 1e-2;
    const double tight_m = (propagate(orbit.state(0.0), t).r_eci_m - orbit.state(t).r_eci_m).norm();
    const double loose_m = (propagate(orbit.state(0.0), t, loose).r_eci_m - orbit.state(t).r_eci_m).norm();
    EXPECT_LT(tight_m, 1.0) << e;
    EXPECT_GT(loose_m, 10.0 * tight_m) << e;
    std::printf(
        "[ measured ] e = %.3g, one call over 10 orbits: |dr| = %.3g m (rtol 1e-12), %.3g m (rtol 1e-8)\n", e,
        tight_m, loose_m);
  }
}

// Out and back: propagating one orbit forward then back returns to the start; a list of
// times (in any order) gives what separate calls give. Each leg carries the integration error
// of one orbit (~1e-4 m, see above): 1e-2 m.
TEST(Propagator, BackwardAndTimeLists) {
  const Elements el{kEarthEquatorialRadius_m + 700e3, 0.05, 98.0 * kDeg, 0.2, 0.4, 0.6};
  const State s0 = to_state(el);
  const double T = period_s(el.a_m);
  const State fwd = propagate(s0, T);
  const State back = propagate(fwd, -T);
  EXPECT_LT((back.r_eci_m - s0.r_eci_m).norm(), 1e-2);
  const std::vector<double> times = {0.5 * T, -0.3 * T, 0.0, 1.2 * T};
  const std::vector<State> list = propagate(s0, times);
  ASSERT_EQ(list.size(), times.size());
  for (std::size_t k = 0; k < times.size(); ++k) {
    const State one = propagate(s0, times[k]);
    EXPECT_LT((list[k].r_eci_m - one.r_eci_m).norm(), 1e-2) << k;
  }
  EXPECT_LT((list[2].r_eci_m - s0.r_eci_m).norm(), 1e-2);
  EXPECT_EQ(propagate(s0, 0.0).r_eci_m, s0.r_eci_m);
}

// The J2 acceleration is the gradient of the potential of specific_energy_m2ps2: central
// differences of V = v^2/2 - energy with a 1 m step (truncation ~ a''' h^2 / 6 ~ 1e-20 m/s^2,
// rounding of V ~ 6e7 m^2/s^2 x 1e-16 / 1 m ~ 1e-8 m/s^2; tolerance 1e-7 m/s^2 against a J2
// term of ~1e-2 m/s^2).
TEST(Propagator, GravityIsTheGradientOfThePotential) {
  for (const Eigen::Vector3d& r : {Eigen::Vector3d(7000e3, 0, 0), Eigen::Vector3d(3000e3, -4000e3, 5000e3),
                                   Eigen::Vector3d(100e3, 200e3, -6900e3)}) {
    auto V = [](const Eigen::Vector3d& x) {
      return -specific_energy_m2ps2({x, Eigen::Vector3d::Zero()}, true);
    };
    Eigen::Vector3d grad;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      d[k] = 1.0;
      grad[k] = (V(r + d) - V(r - d)) / 2.0;
    }
    EXPECT_LT((grad - gravity_accel_eci(r, true)).norm(), 1e-7);
    EXPECT_LT((gravity_accel_eci(r, true) - gravity_accel_eci(r, false) - j2_accel_eci(r)).norm(), 1e-15);
    EXPECT_NEAR(gravity_accel_eci(r, false).norm(), kMuEarth_m3ps2 / r.squaredNorm(), 1e-14);
  }
  // On the equator J2 pulls inwards by (3/2) J2 (Re/r)^2 of the central term.
  const Eigen::Vector3d r(7000e3, 0, 0);
  EXPECT_NEAR(j2_accel_eci(r).x() / gravity_accel_eci(r, false).x(),
              1.5 * kJ2 * std::pow(kEarthEquatorialRadius_m / 7000e3, 2), 1e-15);
}

// A 10-orbit J2 run of the HokieSat orbit (thesis sec. 6.1.1), osculating elements 100 times
// an orbit.
struct J2Run {
  Elements el0{};
  double T = 0.0;
  std::vector<double> t;
  std::vector<State> s;
};
J2Run j2_run(double i_deg) {
  J2Run run;
  run.el0 = {kEarthEquatorialRadius_m + 380e3, 0.001, i_deg * kDeg, 0.5, 0.3, 0.0};
  run.T = period_s(run.el0.a_m);
  run.t.assign(1001, 0.0);  // 0 and 100 times an orbit
  for (std::size_t k = 0; k < run.t.size(); ++k) run.t[k] = 10.0 * run.T * static_cast<double>(k) / 1000.0;
  PropagatorOptions opt;
  opt.j2 = true;
  run.s = propagate(to_state(run.el0), run.t, opt);
  return run;
}

// Secular nodal regression dOmega/dt = -(3/2) n J2 (Re/p)^2 cos i, the classical first-order
// rate (e.g. Vallado 4th ed., ch. 9; Curtis 3rd ed., ch. 4, effects of the Earth's oblateness).
// The osculating RAAN also carries short-period terms (twice the orbital frequency, amplitude
// measured 0.03 deg against a 3.2 deg drift over the 10 orbits at 51.6 deg, ~1 %), and the
// initial osculating elements that go into the formula differ from the mean elements the theory
// is written for by O(J2 (Re/p)^2) ~ 1e-3: together they leave a few tenths of a percent
// (measured +0.13..+0.45 %), inside the 2 % bound for both the least-squares slope and the end
// to end drift. Checked at 51.6 deg (HokieSat), 28.5 deg and 98 deg (retrograde: eastward).
TEST(PropagatorJ2, RaanDriftMatchesSecularTheory) {
  for (double i_deg : {51.6, 28.5, 98.0}) {
    const J2Run run = j2_run(i_deg);
    const double n = mean_motion_radps(run.el0.a_m);
    const double p = run.el0.a_m * (1 - run.el0.e * run.el0.e);
    const double rate = -1.5 * n * kJ2 * std::pow(kEarthEquatorialRadius_m / p, 2) * std::cos(run.el0.i_rad);
    // least-squares line through the unwrapped osculating RAAN
    std::vector<double> raan(run.t.size());
    double last = run.el0.raan_rad, unwrapped = last;
    for (std::size_t k = 0; k < run.t.size(); ++k) {
      const double now = to_elements(run.s[k]).raan_rad;
      unwrapped += std::remainder(now - last, 2.0 * M_PI);
      last = now;
      raan[k] = unwrapped;
    }
    double st = 0, so = 0, stt = 0, sto = 0;
    for (std::size_t k = 0; k < run.t.size(); ++k) {
      st += run.t[k];
      so += raan[k];
      stt += run.t[k] * run.t[k];
      sto += run.t[k] * raan[k];
    }
    const double N = static_cast<double>(run.t.size());
    const double fit = (N * sto - st * so) / (N * stt - st * st);
    const double intercept = (so - fit * st) / N;
    double wobble = 0.0;  // the short-period part: distance from the line
    for (std::size_t k = 0; k < run.t.size(); ++k) {
      wobble = std::max(wobble, std::abs(raan[k] - intercept - fit * run.t[k]));
    }
    const double end_to_end = (raan.back() - raan.front()) / run.t.back();
    EXPECT_NEAR(fit / rate, 1.0, 0.02) << i_deg;
    EXPECT_NEAR(end_to_end / rate, 1.0, 0.02) << i_deg;
    std::printf(
        "[ measured ] i = %.1f deg: dRAAN/dt theory %.6g deg/day, fitted %.6g (%+.3f %%), end to end %.6g "
        "(%+.3f %%); "
        "drift over 10 orbits %.4f deg, short-period wobble %.2g deg\n",
        i_deg, rate / kDeg * 86400, fit / kDeg * 86400, (fit / rate - 1) * 100, end_to_end / kDeg * 86400,
        (end_to_end / rate - 1) * 100, fit * run.t.back() / kDeg, wobble / kDeg);
  }
}

// The energy with the J2 potential is an invariant of the J2 equations: RKF78 at rtol 1e-12
// holds it to ~1e-13; bound 1e-10 relative (the brief's). The two-body energy alone is not
// conserved: it varies at the 1e-3 level (J2 (Re/r)^2 ~ 1e-3 of the potential), which shows the
// invariant test has teeth.
TEST(PropagatorJ2, EnergyWithJ2PotentialIsConserved) {
  const J2Run run = j2_run(51.6);
  const double e0 = specific_energy_m2ps2(run.s[0], true);
  const double k0 = specific_energy_m2ps2(run.s[0], false);
  double worst = 0.0, worst_two_body = 0.0;
  for (const State& s : run.s) {
    worst = std::max(worst, std::abs(specific_energy_m2ps2(s, true) / e0 - 1.0));
    worst_two_body = std::max(worst_two_body, std::abs(specific_energy_m2ps2(s, false) / k0 - 1.0));
  }
  EXPECT_LT(worst, 1e-10);
  EXPECT_GT(worst_two_body, 1e-5);
  // The angular momentum's z component is also conserved (the J2 field is axially symmetric).
  const double hz0 = angular_momentum_m2ps(run.s[0]).z();
  double worst_hz = 0.0;
  for (const State& s : run.s)
    worst_hz = std::max(worst_hz, std::abs(angular_momentum_m2ps(s).z() / hz0 - 1.0));
  EXPECT_LT(worst_hz, 1e-10);
  std::printf(
      "[ measured ] J2, 10 orbits: energy drift %.2g relative, h_z %.2g (two-body energy varies %.2g)\n",
      worst, worst_hz, worst_two_body);
}

TEST(OrbitBadInput, PropagateRejectsBadStateAndTime) {
  const State good = to_state({7000e3, 0.01, 1.0, 0.0, 0.0, 0.0});
  State s = good;
  s.r_eci_m.x() = kNaN;
  test::expect_error([&] { (void)propagate(s, 10.0); }, {"r_eci_m = (nan, 0, 0) m", "not finite"});
  s = good;
  s.r_eci_m.setZero();
  test::expect_error([&] { (void)propagate(s, 10.0); }, "r_eci_m");
  test::expect_error([&] { (void)propagate(good, kInf); }, "time");
  PropagatorOptions bad;
  bad.rtol = -1.0;
  test::expect_error([&] { (void)propagate(good, 10.0, bad); },
                     {"propagate: tolerances rtol = -1", "must be non-negative"});
  test::expect_error([&] { (void)gravity_accel_eci(Eigen::Vector3d::Zero(), true); },
                     "gravity_accel_eci: r_eci_m is zero");
  // radial fall into the centre (reached after ~1030 s): the step size collapses
  const State fall{Eigen::Vector3d(7000e3, 0, 0), Eigen::Vector3d::Zero()};
  test::expect_error([&] { (void)propagate(fall, 3000.0); }, "Earth's centre");
  // tolerances no double can meet are refused up front, not wandered through
  PropagatorOptions impossible;
  impossible.rtol = 0.0;
  impossible.atol_m = 1e-20;
  test::expect_error([&] { (void)propagate(good, 100.0, impossible); }, "below double precision");
}

}  // namespace
}  // namespace magadcs::orbit
