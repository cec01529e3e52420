// Requirement-driven tuning (control/tune.hpp) and requirements files (io/scenario.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "magadcs/design/tune.hpp"
#include "magadcs/error.hpp"
#include "magadcs/io/scenario.hpp"
#include "magadcs/reproduce/thesis.hpp"
#include "support.hpp"

namespace magadcs::control {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The measured figures against their definitions, recomputed here from the run itself: the
// peak moment per axis is the maximum |M_i| of the history, the mean power the trapezoidal mean
// of sum k_i M_i^2 (to 1e-12 relative: the same sums in another order), the settling time the
// first output time after the last sample at or above the angle.
TEST(Tune, FiguresFollowTheirDefinitions) {
  const reproduce::ThesisCase& c = reproduce::thesis_case("6.3.2-lqr-gg");
  sim::Scenario sc = reproduce::case_scenario(c, Conventions::physical, reproduce::RateReading::w_bo_degps);
  const DesignSpec spec = reproduce::case_spec(c, Conventions::physical);
  Requirements r;
  r.settle_orbits = 4.0;
  r.settle_angle_rad = 1.0 * kDeg;
  r.mean_power_W = 1.0;
  r.power_W_per_Am2sq = Eigen::Vector3d(10.0, 20.0, 30.0);
  r.floquet_radius_max = 0.9;
  const TuneFigures f = measure(sc, spec, r);
  const Design d = design(sc, spec);
  sc.duration_s = 5.0 * d.model.period_s();
  const sim::Result run = sim::simulate(sc, *make_controller(spec, d));
  Eigen::Vector3d peak = Eigen::Vector3d::Zero();
  double e = 0.0, last_above = 0.0;
  for (std::size_t k = 0; k < run.history.size(); ++k) {
    const sim::Sample& s = run.history[k];
    peak = peak.cwiseMax(s.M_applied_Am2.cwiseAbs());
    if (s.pointing_error_rad >= r.settle_angle_rad.value()) last_above = s.t_s + sc.output_step_s;
    if (k > 0) {
      const sim::Sample& p = run.history[k - 1];
      e += 0.5 * (s.t_s - p.t_s) *
           (r.power_W_per_Am2sq.dot(s.M_applied_Am2.cwiseAbs2()) + r.power_W_per_Am2sq.dot(p.M_applied_Am2.cwiseAbs2()));
    }
  }
  EXPECT_LT((f.peak_moment_Am2 - peak).norm(), 1e-15);
  EXPECT_NEAR(f.mean_power_W, e / sc.duration_s, 1e-12 * f.mean_power_W);
  EXPECT_NEAR(f.settle_time_s, last_above, 1e-9);
  EXPECT_NEAR(f.floquet_radius, d.floquet.spectral_radius, 1e-12);
  EXPECT_GT(f.settle_time_s, 2.0 * d.model.period_s());  // the run did start away from the target
}

// On HokieSat (the thesis's 6.3.2 LQR): requirements the start misses (settling to 1 deg within
// 4 orbits where eq. 6.6's design takes 4.5, and a Floquet radius of 0.45 where it has 0.55) are
// met after the search together with a peak moment of 3 mA m^2 per axis, each check's figure
// re-measured from the tuned spec; a requirement no design can meet (settling within 0.05
// orbits, 280 s from 14 deg with a few mA m^2) is reported as not met, by how much.
TEST(Tune, MeetsRequirementsOrSaysWhichNot) {
  const reproduce::ThesisCase& c = reproduce::thesis_case("6.3.2-lqr-gg");
  const sim::Scenario sc = reproduce::case_scenario(c, Conventions::physical, reproduce::RateReading::w_bo_degps);
  const DesignSpec spec = reproduce::case_spec(c, Conventions::physical);
  Requirements r;
  r.settle_orbits = 4.0;
  r.settle_angle_rad = 1.0 * kDeg;
  r.peak_moment_Am2 = Eigen::Vector3d::Constant(0.003);
  r.floquet_radius_max = 0.45;
  TuneOptions o;
  const TuneResult t = tune(sc, spec, r, o);
  ASSERT_EQ(t.checks.size(), 5u);
  EXPECT_GT(t.checks.front().start, 4.0);  // the start misses both
  EXPECT_GT(t.checks.back().start, 0.45);
  EXPECT_TRUE(t.all_met);
  const TuneFigures f = measure(sc, t.spec, r);
  EXPECT_NEAR(f.floquet_radius, t.checks.back().result, 1e-12);
  EXPECT_NEAR(f.settle_time_s / f.period_s, t.checks.front().result, 1e-12);
  std::cout << "[ measured ] tune HokieSat: settling " << t.checks.front().start << " -> " << t.checks.front().result
            << " orbits, radius " << t.checks.back().start << " -> " << t.checks.back().result << " in "
            << t.evaluations << " designs\n";

  TuneOptions few;
  few.max_evaluations = 15;
  Requirements impossible;
  impossible.settle_orbits = 0.05;
  impossible.settle_angle_rad = 1.0 * kDeg;
  const TuneResult n = tune(sc, spec, impossible, few);
  EXPECT_FALSE(n.all_met);
  ASSERT_EQ(n.checks.size(), 1u);
  EXPECT_GT(n.checks[0].result, 0.05);
}

TEST(Tune, BadRequirementsAndControllers) {
  Requirements none;
  test::expect_error([&] { validate(none); }, "requirements: none given");
  Requirements half;
  half.settle_orbits = 2.0;
  test::expect_error([&] { validate(half); }, "settle needs a time (within_orbits or within_s) and to_deg");
  Requirements both;
  both.settle_orbits = 2.0;
  both.settle_s = 100.0;
  both.settle_angle_rad = 0.01;
  test::expect_error([&] { validate(both); }, "contradict");
  Requirements rho;
  rho.floquet_radius_max = 1.2;
  test::expect_error([&] { validate(rho); }, "floquet_radius_max must be in (0, 1)");
  Requirements power;
  power.mean_power_W = 0.1;  // no coil constant
  test::expect_error([&] { validate(power); }, "mean_power.W_per_Am2_squared must be positive");
  const reproduce::ThesisCase& c = reproduce::thesis_case("6.3.2-lqr-gg");
  const sim::Scenario sc = reproduce::case_scenario(c, Conventions::physical, reproduce::RateReading::w_bo_degps);
  DesignSpec given = reproduce::case_spec(c, Conventions::physical);
  given.K = Mat36::Zero();
  Requirements ok;
  ok.floquet_radius_max = 0.5;
  test::expect_error([&] { (void)tune(sc, given, ok); },
                     {"tune: the controller must be of type pd, lqr or periodic_lqr", "not given gains K"});
  DesignSpec none_ctl;
  test::expect_error([&] { (void)tune(sc, none_ctl, ok); },
                     "tune: the controller must be of type pd, lqr or periodic_lqr");
}

// Requirements files: every key with its unit, errors naming file, line and key.
void expect_file_error(const std::string& text, int line, const std::string& key, const std::string& cause) {
  const std::string where = "r.yaml:" + std::to_string(line) + ": " + key;
  (void)test::expect_error([&] { (void)io::parse_requirements(text, "r.yaml"); }, {where, cause});
}

TEST(Requirements, FileLoadsAndRejectsBadInput) {
  const Requirements r = io::parse_requirements(
      "settle: {within_orbits: 3, to_deg: 2}\npeak_moment_Am2: [0.1, 0.2, 0.3]\n"
      "mean_power: {max_W: 0.5, W_per_Am2_squared: 12}\nfloquet_radius_max: 0.8\n",
      "r.yaml");
  EXPECT_EQ(*r.settle_orbits, 3.0);
  EXPECT_NEAR(*r.settle_angle_rad, 2.0 * kDeg, 1e-16);
  EXPECT_EQ((*r.peak_moment_Am2)[2], 0.3);
  EXPECT_EQ(r.power_W_per_Am2sq, Eigen::Vector3d::Constant(12.0));
  EXPECT_EQ(*r.floquet_radius_max, 0.8);
  expect_file_error("peak_moment_mAm2: 5\n", 1, "peak_moment_mAm2", "unknown key");
  expect_file_error("settle: {within_orbits: 3, to_deg: 2, within_s: 900}\n", 1, "settle.within_s", "contradict");
  expect_file_error("settle: {within_orbits: 3}\n", 1, "settle.to_deg", "required key is missing");
  expect_file_error("peak_moment_Am2: 0.1 A m^2\n", 1, "peak_moment_Am2", "is not a number");
  expect_file_error("floquet_radius_max: 1.5\n", 1, "floquet_radius_max", "below 1");
  expect_file_error("mean_power: {max_W: 0.5}\n", 1, "mean_power.W_per_Am2_squared", "required key is missing");
  expect_file_error("peak_moment_Am2: [0.1, -0.2, 0.3]\n", 1, "peak_moment_Am2", "positive");
  expect_file_error("{}\n", 1, "(top level)", "none given");
  test::expect_error([&] { (void)io::load_requirements("/nonexistent/r.yaml"); },
                     "/nonexistent/r.yaml: cannot open the requirements file");
  test::expect_error([&] { (void)io::load_requirements("/tmp"); },
                     "/tmp: is a folder, not a requirements file");
}

}  // namespace
}  // namespace magadcs::control
