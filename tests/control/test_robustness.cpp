// The nonlinear capture angle (control/robustness.hpp), checked against physics:
//  - a torque-free spherical spacecraft on a circular orbit with w_bo(0) = 0 holds q_bo(0)
//    exactly (w_bi = w_oi is constant in body and in inertial axes), so its pointing error is the
//    initial angle for ever and the capture angle is the threshold to within the resolution;
//  - an undamped gravity-gradient-stable spacecraft (no control) librates with constant energy,
//    so it never settles below 1 deg from 5 deg: capture angle 0;
//  - an LQR design whose periodic linear loop is asymptotically stable (Floquet radius < 1)
//    converges from small errors (Lyapunov's indirect method, sec. 5.1.5), so its capture angle
//    is positive, and a converging angle's half converges too.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>

#include "magadcs/design/design.hpp"
#include "magadcs/design/robustness.hpp"
#include "magadcs/error.hpp"
#include "magadcs/field/loaders.hpp"
#include "magadcs/orbit/elements.hpp"
#include "support.hpp"

namespace magadcs::control {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The HokieSat orbit and epoch of sec. 6.1.1 on the thesis's own field table (Appendix B).
sim::Scenario hokiesat(const Eigen::Vector3d& inertia, double orbits) {
  sim::Scenario sc;
  sc.epoch = Epoch::parse("1999-07-27T02:51:34.6");
  sc.orbit0 = orbit::to_state({6764.44e3, 9.877e-4, 51.6 * kDeg, 356.9 * kDeg, 143.5 * kDeg, 216.6 * kDeg});
  sc.field.model = std::make_shared<field::FieldModel>(field::builtin_model("thesis-b1"));
  sc.spacecraft.inertia = Inertia::diagonal(inertia.x(), inertia.y(), inertia.z());
  const double a = 6764.44e3;
  sc.duration_s = orbits * 2.0 * std::numbers::pi * std::sqrt(a * a * a / sc.mu);
  sc.output_step_s = 20.0;
  // 1e-8 instead of the examples' 1e-10: the verdict "below 1 deg over the last quarter" needs
  // nowhere near 1e-10, and the runs are 3-4 times shorter (they also run under ASan).
  sc.integrator.rtol = 1e-8;
  sc.integrator.atol = 1e-10;
  return sc;
}

TEST(Robustness, TorqueFreeSphereCapturesExactlyBelowTheThreshold) {
  sim::Scenario sc = hokiesat({1.0, 1.0, 1.0}, 1.0);
  sc.orbit0 = orbit::to_state({6764.44e3, 0.0, 51.6 * kDeg, 356.9 * kDeg, 143.5 * kDeg, 216.6 * kDeg});
  sc.gravity_gradient = false;
  sc.duration_s = 1000.0;
  RobustnessOptions o;
  o.threshold_rad = 10.0 * kDeg;
  o.min_angle_rad = 2.0 * kDeg;
  o.resolution_rad = 0.25 * kDeg;
  const RobustnessResult r = capture_angle(sc, NoControl{}, o);
  ASSERT_EQ(r.axes.size(), 7u);
  for (const AxisCapture& a : r.axes) {
    // The bracket [capture, failure] holds the threshold: capture < 10 deg <= failure, and it is
    // no wider than the resolution. The pointing error stays at the initial angle to the
    // integrator's 1e-8 relative tolerance, far inside the 0.25 deg resolution.
    EXPECT_LT(a.capture_angle_rad, 10.0 * kDeg);
    EXPECT_GE(a.first_failure_rad, 10.0 * kDeg);
    EXPECT_LE(a.first_failure_rad - a.capture_angle_rad, o.resolution_rad + 1e-12);
    EXPECT_NEAR(a.axis.norm(), 1.0, 1e-15);
  }
  EXPECT_GT(r.capture_angle_rad, 9.75 * kDeg);
  EXPECT_EQ(r.threshold_rad, 10.0 * kDeg);
  // Per axis: min, max and the bisection from 178 deg down to 0.25 deg (10 halvings).
  EXPECT_EQ(r.simulations, 7 * (2 + 10));
}

TEST(Robustness, UndampedGravityGradientNeverConverges) {
  const sim::Scenario sc = hokiesat({1.0, 1.4, 0.6}, 20.0);
  RobustnessOptions o;
  o.threshold_rad = 1.0 * kDeg;
  o.resolution_rad = 20.0 * kDeg;
  const auto t0 = std::chrono::steady_clock::now();
  const RobustnessResult r = capture_angle(sc, NoControl{}, o);
  EXPECT_EQ(r.capture_angle_rad, 0.0);
  for (const AxisCapture& a : r.axes) {
    EXPECT_EQ(a.capture_angle_rad, 0.0);
    EXPECT_EQ(a.first_failure_rad, o.min_angle_rad);
    EXPECT_EQ(a.simulations, 1);  // the search stops at the failing smallest angle
  }
  EXPECT_EQ(r.simulations, 7);
  std::cout << "no control, 20 orbits: " << r.simulations << " runs, "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s\n";
}

DesignSpec lqr_spec() {
  DesignSpec spec;
  spec.kind = LawKind::lqr;
  Vec6 q;
  q << 1e-2, 1e-2, 1e-2, 1.0, 1.0, 1.0;
  spec.Q = q.asDiagonal();
  return spec;
}

struct LqrCase {
  sim::Scenario sc;
  DesignSpec spec;
  Design d;
  explicit LqrCase(double orbits)
      : sc(hokiesat({1.0, 1.4, 0.6}, orbits)), spec(lqr_spec()), d(design(sc, spec)) {}
};

TEST(Robustness, WellDampedLqrHasAPositiveCaptureAngle) {
  const LqrCase c(3.0);  // short enough that large errors do not settle in time: a real bracket
  ASSERT_TRUE(c.d.floquet.stable) << "spectral radius " << c.d.floquet.spectral_radius;
  const std::unique_ptr<Controller> k = make_controller(c.spec, c.d);
  RobustnessOptions o;
  o.threshold_rad = 1.0 * kDeg;
  o.resolution_rad = 10.0 * kDeg;
  const RobustnessResult r = capture_angle(c.sc, *k, o);
  std::cout << "LQR Q=diag(1e-2 x3, 1 x3), 3 orbits: capture angle " << r.capture_angle_rad / kDeg
            << " deg (axis " << r.weakest_axis << "), " << r.simulations << " runs, " << r.wall_time_s << " s\n";
  for (const AxisCapture& a : r.axes)
    std::cout << "  axis " << a.axis.transpose() << ": " << a.capture_angle_rad / kDeg << " deg, fails at "
              << a.first_failure_rad / kDeg << " deg\n";
  // Asymptotically stable linear periodic loop: 5 deg converges on every axis.
  EXPECT_GE(r.capture_angle_rad, o.min_angle_rad);
  EXPECT_LT(r.capture_angle_rad, std::numbers::pi);  // 3 orbits: not everything settles in time
  for (const AxisCapture& a : r.axes) {
    if (std::isfinite(a.first_failure_rad)) {
      EXPECT_LE(a.first_failure_rad - a.capture_angle_rad, o.resolution_rad);
    }
  }
  double weakest = std::numeric_limits<double>::infinity();
  for (const AxisCapture& a : r.axes) weakest = std::min(weakest, a.capture_angle_rad);
  EXPECT_EQ(r.capture_angle_rad, weakest);
  EXPECT_EQ(r.capture_angle_rad, r.axes[r.weakest_axis].capture_angle_rad);

  // Monotonicity sanity: the found angle converges and so does half of it, on the weakest axis
  // and on the strongest (these are fresh simulations, not the search's).
  const auto converges_at = [&](const Eigen::Vector3d& axis, double phi) {
    sim::Scenario sc = c.sc;
    sc.q_bo0 = Quaternion::from_axis_angle(axis, phi);
    return converged(sim::simulate(sc, *k), o.threshold_rad);
  };
  std::size_t strongest = 0;
  for (std::size_t i = 0; i < r.axes.size(); ++i)
    if (r.axes[i].capture_angle_rad > r.axes[strongest].capture_angle_rad) strongest = i;
  for (std::size_t i : {static_cast<std::size_t>(r.weakest_axis), strongest}) {
    const AxisCapture& a = r.axes[i];
    EXPECT_TRUE(converges_at(a.axis, a.capture_angle_rad)) << "axis " << i;
    EXPECT_TRUE(converges_at(a.axis, 0.5 * a.capture_angle_rad)) << "axis " << i;
    if (std::isfinite(a.first_failure_rad)) {
      EXPECT_FALSE(converges_at(a.axis, a.first_failure_rad)) << "axis " << i;
    }
  }
}

TEST(Robustness, ConvergedLooksAtTheLastQuarter) {
  sim::Result r;
  for (int i = 0; i <= 100; ++i) {
    sim::Sample s;
    s.t_s = i;
    s.pointing_error_rad = i < 75 ? 1.0 : 0.001;  // large until t = 75, small from 75 on
    r.history.push_back(s);
  }
  EXPECT_TRUE(converged(r, 0.01));
  r.history[75].pointing_error_rad = 0.02;  // t = 75 is in the last quarter
  EXPECT_FALSE(converged(r, 0.01));
  r.history[75].pointing_error_rad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(converged(r, 0.01));
}

void expect_error(const RobustnessOptions& o, const std::string& field) {
  sim::Scenario sc = hokiesat({1.0, 1.4, 0.6}, 0.01);
  (void)test::expect_error([&] { (void)capture_angle(sc, NoControl{}, o); }, field);
}

TEST(Robustness, BadInputNamesTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  RobustnessOptions o;
  o.axes.clear();
  expect_error(o, "axes");
  o = {};
  o.axes.push_back(Eigen::Vector3d::Zero());
  expect_error(o, "axes[7]");
  o = {};
  o.axes[0].x() = nan;
  expect_error(o, "axes[0]");
  o = {};
  o.initial_rates_radps.clear();
  expect_error(o, "initial_rates_radps");
  o = {};
  o.initial_rates_radps[0].y() = nan;
  expect_error(o, "initial_rates_radps[0]");
  for (double bad : {0.0, -1.0, nan}) {
    o = {};
    o.resolution_rad = bad;
    expect_error(o, "resolution_rad");
  }
  for (double bad : {0.0, -0.1, std::numbers::pi + 1e-9, nan}) {
    o = {};
    o.min_angle_rad = bad;
    expect_error(o, "min_angle_rad");
    o = {};
    o.max_angle_rad = bad;
    expect_error(o, "max_angle_rad");
  }
  o = {};
  o.min_angle_rad = 1.0;
  o.max_angle_rad = 0.5;
  expect_error(o, "min_angle_rad 1: above max_angle_rad");
  o = {};
  o.threshold_rad = -1e-3;
  expect_error(o, "threshold_rad");
  o = {};
  o.threads = 0;
  expect_error(o, "threads");
  // A bad scenario: sim::simulate's own error comes out of the worker threads.
  sim::Scenario sc = hokiesat({1.0, 1.4, 0.6}, 0.01);
  sc.duration_s = -1.0;
  test::expect_error([&] { (void)capture_angle(sc, NoControl{}, {}); },
                     "duration must be positive and finite");
  // converged
  test::expect_error([&] { (void)converged(sim::Result{}, 0.1); }, "converged: the history is empty");
  sim::Result one;
  one.history.resize(1);
  test::expect_error([&] { (void)converged(one, 0.0); },
                     {"converged: threshold_rad 0", "must be positive and finite"});
}

}  // namespace
}  // namespace magadcs::control
