// The periodic LQR in the loop: the gain table's interpolation, the design on every thesis LQR
// case, and the nonlinear loop against the linear periodic one near equilibrium.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "magadcs/control/periodic_lqr.hpp"
#include "magadcs/design/design.hpp"
#include "magadcs/error.hpp"
#include "magadcs/orbit/elements.hpp"
#include "magadcs/reproduce/thesis.hpp"
#include "support.hpp"

namespace magadcs::control {
namespace {

GainTable table_of(double t0, double h, int n, const std::function<double(double)>& f) {
  std::vector<GainTable::Gain> K(static_cast<std::size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) {
    K[static_cast<std::size_t>(k)].setConstant(f(t0 + k * h));
    K[static_cast<std::size_t>(k)](2, 5) = -2.0 * f(t0 + k * h);
  }
  return {t0, h, std::move(K)};
}

// Catmull-Rom: exact for quadratics away from the wrap (its tangents are the central
// differences, exact for quadratics), to rounding (1e-12 relative); on a periodic function the
// error is O(h^3) of its third derivative: sin(2 pi t / T) with 100 nodes per period is within
// (2 pi / 100)^3 / 12 ~ 2e-5 (the bound of the cubic Hermite with O(h^2) tangents); the table
// repeats with its span, and t before t0 wraps too.
TEST(GainTable, InterpolatesQuadraticsExactlyAndWrapsPeriodically) {
  const auto quad = [](double t) { return 0.3 + 0.01 * t - 2e-4 * t * t; };
  const GainTable q = table_of(5.0, 2.0, 50, quad);
  for (double t = 7.0; t < 5.0 + 2.0 * 49; t += 0.37) {
    EXPECT_NEAR(q.at(t)(0, 0), quad(t), 1e-12 * (1.0 + std::abs(quad(t)))) << t;
    EXPECT_NEAR(q.at(t)(2, 5), -2.0 * quad(t), 2e-12 * (1.0 + std::abs(quad(t)))) << t;
  }
  const double T = 5000.0;
  const auto wave = [T](double t) { return std::sin(2.0 * M_PI * t / T); };
  const GainTable w = table_of(100.0, T / 100, 100, wave);
  double worst = 0.0;
  for (double t = -7000.0; t < 12000.0; t += 13.7) worst = std::max(worst, std::abs(w.at(t)(1, 1) - wave(t)));
  EXPECT_LT(worst, 2e-5);
  EXPECT_GT(worst, 1e-9);  // it is an interpolation, not the function
  EXPECT_NEAR(w.span_s(), T, 1e-9);
  EXPECT_NEAR(w.mean()(0, 0), 0.0, 1e-12);
  test::expect_error([&] { GainTable(0.0, 1.0, {GainTable::Gain::Zero()}); },
                     "gain table: needs at least 2 nodes (got 1)");
  test::expect_error(
      [&] {
        GainTable(0.0, 0.0, {GainTable::Gain::Zero(), GainTable::Gain::Zero()});
      },
      "gain table: the step must be positive and finite");
  std::vector<GainTable::Gain> bad(3, GainTable::Gain::Zero());
  bad[1](0, 0) = std::nan("");
  test::expect_error([&] { GainTable(0.0, 1.0, bad); }, "gain table: the gain at node 1 is not finite");
}

// Every LQR case of the thesis (physical conventions): the periodic design is Floquet-stable,
// including I618 with Q = I where the constant-coefficient design is not (radius 74.7-131); the
// loop's radius with the interpolated gain table matches the periodic Riccati solver's own
// closed-loop radius to 1e-3 relative plus 1e-6 (the table's interpolation at 10 s nodes moves
// the fast I618 designs' radii of ~2e-3 by up to 7.6e-7, the others by under 1e-6 relative;
// against the unit circle that is nothing). The nonlinear runs are in docs/control.md's table.
TEST(PeriodicLqr, EveryThesisCaseIsFloquetStable) {
  int n = 0;
  for (const reproduce::ThesisCase& c : reproduce::thesis_cases()) {
    if (c.kind != LawKind::lqr) continue;
    const sim::Scenario sc = reproduce::case_scenario(c, Conventions::physical, reproduce::RateReading::w_bo_degps);
    DesignSpec spec = reproduce::case_spec(c, Conventions::physical);
    DesignSpec constant = spec;
    spec.kind = LawKind::periodic_lqr;
    const Design p = design(sc, spec);
    EXPECT_TRUE(p.floquet.stable) << c.id << ": " << p.floquet.spectral_radius;
    EXPECT_NEAR(p.floquet.spectral_radius, p.periodic->spectral_radius, 1e-3 * p.periodic->spectral_radius + 1e-6)
        << c.id;
    const Design k = design(sc, constant);
    std::cout << "[ measured ] " << c.id << ": radius constant " << k.floquet.spectral_radius << ", periodic "
              << p.floquet.spectral_radius << " (solver " << p.periodic->spectral_radius << ")\n";
    if (c.id == "6.5.2-I618-Q1") {
      EXPECT_GT(k.floquet.spectral_radius, 10.0);
    }
    ++n;
  }
  EXPECT_GE(n, 7);
}

// Near equilibrium the nonlinear loop with the periodic LQR follows the linear periodic loop
// (eq. 5.48 with K(t)): from 1e-3 rad on a circular orbit, over one orbit, to 2e-3 of the
// response's size (second-order terms of 1e-3 rad and the table's interpolation; with the table
// shifted by half a period the moments part by more than 5 %).
TEST(PeriodicLqr, NonlinearFollowsTheLinearLoopNearEquilibrium) {
  const reproduce::ThesisCase& c = reproduce::thesis_case("6.3.2-lqr-gg");
  sim::Scenario sc = reproduce::case_scenario(c, Conventions::physical, reproduce::RateReading::w_bo_degps);
  // a circular orbit: on the thesis's e = 9.9e-4 the eccentricity forces pitch by ~2e-3 rad,
  // which the circular-orbit F does not model (errata 9)
  orbit::Elements el = orbit::to_elements(sc.orbit0, sc.mu);
  el.e = 0.0;
  sc.orbit0 = orbit::to_state(el, sc.mu);
  sc.q_bo0 = Quaternion::from_axis_angle(Eigen::Vector3d(0.3, -0.5, 0.8), 1e-3);
  sc.w0_radps = Eigen::Vector3d(2e-7, -1e-7, 3e-7);
  sc.w0_frame = sim::RateFrame::body_orbit;
  sc.output_step_s = 60.0;
  sc.integrator.rtol = 1e-11;
  sc.integrator.atol = 1e-14;
  DesignSpec spec = reproduce::case_spec(c, Conventions::physical);
  spec.kind = LawKind::periodic_lqr;
  spec.floquet_check = false;
  const Design d = design(sc, spec);
  sc.duration_s = d.model.period_s();
  const sim::Result nl = sim::simulate(sc, *make_controller(spec, d));
  const sim::Result lin = simulate_linear(sc, d, LinearKind::ltv);
  ASSERT_EQ(nl.history.size(), lin.history.size());
  double amp = 0, diff = 0, mamp = 0, mdiff = 0;
  for (std::size_t k = 0; k < nl.history.size(); ++k) {
    const Eigen::Vector3d a = nl.history[k].q_bo.canonical().vec(), b = lin.history[k].q_bo.canonical().vec();
    amp = std::max(amp, a.norm());
    diff = std::max(diff, (a - b).norm());
    mamp = std::max(mamp, nl.history[k].M_applied_Am2.norm());
    mdiff = std::max(mdiff, (nl.history[k].M_applied_Am2 - lin.history[k].M_applied_Am2).norm());
  }
  EXPECT_LT(diff / amp, 2e-3);
  EXPECT_LT(mdiff / mamp, 5e-3);
  // the table matters: the same loop with the gain shifted by half a period differs
  std::vector<GainTable::Gain> shifted = d.K_table_quaternion->nodes();
  std::rotate(shifted.begin(), shifted.begin() + static_cast<long>(shifted.size() / 2), shifted.end());
  const PeriodicLqrController wrong(std::make_shared<GainTable>(d.K_table->t0_s(), d.K_table->step_s(), shifted),
                                    spec.law);
  const sim::Result w = sim::simulate(sc, wrong);
  double wdiff = 0;
  for (std::size_t k = 0; k < w.history.size(); ++k)
    wdiff = std::max(wdiff, (w.history[k].M_applied_Am2 - lin.history[k].M_applied_Am2).norm());
  EXPECT_GT(wdiff / mamp, 0.05);
  std::cout << "[ measured ] periodic LQR, nonlinear vs linear near equilibrium: q " << diff / amp << ", M "
            << mdiff / mamp << " (shifted table: M " << wdiff / mamp << ")\n";
}

TEST(PeriodicLqr, BadInput) {
  const reproduce::ThesisCase& c = reproduce::thesis_case("6.3.2-lqr-gg");
  const sim::Scenario sc = reproduce::case_scenario(c, Conventions::physical, reproduce::RateReading::w_bo_degps);
  DesignSpec spec = reproduce::case_spec(c, Conventions::physical);
  spec.kind = LawKind::periodic_lqr;
  spec.gain_step_s = 0.0;
  test::expect_error([&] { (void)design(sc, spec); }, "gain_step_s must be positive");
  spec.gain_step_s = 10.0;
  spec.K = Mat36::Zero();
  test::expect_error([&] { (void)design(sc, spec); },
                     "a periodic LQR is designed from Q and R, not given gains K");
  spec.K.reset();
  test::expect_error([&] { (void)make_controller(spec, Mat36::Zero(), Equilibrium{}); },
                     "make_controller: a periodic LQR needs its design's gain table");
  test::expect_error([&] { PeriodicLqrController(nullptr, MomentLaw::mapping); },
                     "periodic LQR controller: no gain table");
}

}  // namespace
}  // namespace magadcs::control
