// Design and simulation for a full inertia tensor (products of inertia): a body whose principal
// axes are turned by a known rotation from its body axes is the diagonal body seen in other
// axes, so its design and its nonlinear run must be the diagonal ones turned.
#include <gtest/gtest.h>

#include <cmath>

#include "magadcs/design/design.hpp"
#include "magadcs/error.hpp"
#include "magadcs/field/loaders.hpp"
#include "magadcs/orbit/elements.hpp"
#include "magadcs/sim/simulator.hpp"
#include "support.hpp"

namespace magadcs::control {
namespace {

constexpr double kDeg = M_PI / 180.0;

sim::Scenario hokiesat(const Eigen::Matrix3d& I) {
  sim::Scenario sc;
  sc.epoch = Epoch::parse("1999-07-27T02:51:34.6");
  sc.orbit0 = orbit::to_state({6764.44e3, 9.877e-4, 51.6 * kDeg, 356.9 * kDeg, 143.5 * kDeg, 216.6 * kDeg});
  sc.field.dipole = field::DipoleField::tilted(field::builtin_model("thesis-b1").coefficients_at(1999.57));
  sc.spacecraft.inertia = Inertia(I);
  return sc;
}

DesignSpec lqr_spec() {
  DesignSpec s;
  s.kind = LawKind::lqr;
  s.Q.diagonal() << 1e-3, 1e-3, 1e-3, 1.0, 1.0, 1.0;  // eq. 6.6
  s.floquet.periods = 1;
  return s;
}

// The gains (on the state and moment in body axes) of the turned body equal the diagonal
// body's turned, R K diag(R^T, R^T), to 1e-9 relative, and the Floquet multipliers agree to
// 1e-9: both designs solve the same Riccati equation (F and G-bar from the principal moments
// recovered to ~1e-15 by the eigen-solver), so they differ by rounding amplified by the
// Riccati condition (~1e3 here), far below 1e-9; a frame mix-up (R^T for R) is O(1).
TEST(FullInertia, TurnedBodyDesignsToTheTurnedGains) {
  const Eigen::Vector3d J(1.0, 1.4, 0.6);
  for (const auto& [axis, deg] : {std::pair{Eigen::Vector3d(0.3, -0.5, 0.8), 25.0},
                                  std::pair{Eigen::Vector3d(1.0, 0.2, 0.1), 40.0},
                                  std::pair{Eigen::Vector3d(0.0, 0.0, 1.0), 5.0}}) {
    const Eigen::Matrix3d R = Quaternion::from_axis_angle(axis, deg * kDeg).matrix();
    const Design d0 = design(hokiesat(J.asDiagonal()), lqr_spec());
    const Design d1 = design(hokiesat(R * J.asDiagonal() * R.transpose()), lqr_spec());
    const Equilibrium& eq = d1.model.equilibrium();
    EXPECT_LT((eq.R_be - R).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NEAR(eq.offset_rad, deg * kDeg, 1e-12);
    const Mat36 K0 = gain_in_body_axes(d0.K, R), K1 = gain_in_body_axes(d1.K, eq.R_be);
    EXPECT_LT((K1 - K0).norm(), 1e-9 * K0.norm()) << deg;
    EXPECT_NEAR(d1.floquet.spectral_radius, d0.floquet.spectral_radius, 1e-9);
    // and the turned gain is not the plain one (the test can tell frames apart)
    EXPECT_GT((K1 - d0.K).norm(), 1e-2 * K0.norm());
  }
}

// The nonlinear runs: the turned body, started from the diagonal body's initial state turned
// (q_bo = q_be q_eo, w = R w), follows the diagonal body's motion turned, and settles at the
// equilibrium of the rotation (body axes 25 deg off the orbital axes). Both are integrated by
// Dormand-Prince at rtol 1e-11 with their own step sequences (the diagonal body through the
// diagonal Euler equations, eq. 3.35; the turned one through the full ones, eq. 3.34, and the
// controller through InEquilibriumFrame), so they agree to the integrators' global error:
// bound 1e-7 rad over two orbits (measured ~1e-9). With the controller left in body axes the
// turned body settles elsewhere, degrees away.
TEST(FullInertia, NonlinearRunSettlesAtTheTurnedEquilibrium) {
  const Eigen::Vector3d J(1.0, 1.4, 0.6);
  const Quaternion q_be = Quaternion::from_axis_angle(Eigen::Vector3d(0.3, -0.5, 0.8), 25.0 * kDeg);
  const Eigen::Matrix3d R = q_be.matrix();
  sim::Scenario s0 = hokiesat(J.asDiagonal());
  s0.q_bo0 = Quaternion::from_axis_angle(Eigen::Vector3d(1.0, 2.0, -1.0), 15.0 * kDeg);
  s0.w0_radps = Eigen::Vector3d(2e-4, -1e-4, 3e-4);
  s0.duration_s = 2.0 * orbit::period_s(s0.orbit0, s0.mu);
  s0.output_step_s = 60.0;
  s0.integrator.rtol = 1e-11;
  s0.integrator.atol = 1e-13;
  sim::Scenario s1 = s0;
  s1.spacecraft.inertia = Inertia(R * J.asDiagonal() * R.transpose());
  s1.q_bo0 = q_be * s0.q_bo0;
  s1.w0_radps = R * s0.w0_radps;
  DesignSpec spec = lqr_spec();
  spec.Q.diagonal() << 1e-2, 1e-2, 1e-2, 1.0, 1.0, 1.0;  // a little faster than eq. 6.6
  spec.floquet_check = false;
  const Design d0 = design(s0, spec), d1 = design(s1, spec);
  const sim::Result r0 = sim::simulate(s0, *make_controller(spec, d0));
  const sim::Result r1 = sim::simulate(s1, *make_controller(spec, d1));
  ASSERT_EQ(r0.history.size(), r1.history.size());
  double worst_q = 0.0, worst_m = 0.0, peak_m = 0.0;
  for (std::size_t k = 0; k < r0.history.size(); ++k) {
    const sim::Sample &a = r0.history[k], &b = r1.history[k];
    worst_q = std::max(worst_q, ((q_be * a.q_bo).conjugate() * b.q_bo).angle_rad());
    worst_m = std::max(worst_m, (R * a.M_applied_Am2 - b.M_applied_Am2).norm());
    peak_m = std::max(peak_m, a.M_applied_Am2.norm());
    EXPECT_NEAR(b.pointing_error_rad, a.pointing_error_rad, 1e-7);
  }
  EXPECT_LT(worst_q, 1e-7);
  EXPECT_LT(worst_m, 1e-6 * peak_m);
  std::cout << "[ measured ] turned body against the diagonal one: q " << worst_q << " rad, M " << worst_m / peak_m
            << " of the peak; final error " << r1.summary.final_error_rad / kDeg << " deg from the equilibrium, "
            << r1.summary.final_body_error_rad / kDeg << " deg of the body axes\n";
  // it settles: from 15 deg to under 1 deg of the equilibrium, while the body axes stay 25 deg off
  EXPECT_GT(r1.history.front().pointing_error_rad, 14.0 * kDeg);
  EXPECT_LT(r1.summary.final_error_rad, 1.0 * kDeg);
  EXPECT_NEAR(r1.summary.final_body_error_rad, 25.0 * kDeg, 1.0 * kDeg);
  // the controller left in body axes (identity equilibrium) does not hold the turned body there
  const sim::Result wrong = sim::simulate(s1, *make_controller(spec, d1.K_quaternion, Equilibrium{}));
  EXPECT_GT(((q_be).conjugate() * wrong.history.back().q_bo).angle_rad(), 2.0 * kDeg);
}

// A commanded attitude: the long axis along the orbit normal (90 deg about o1) of a diagonal
// body is a principal equilibrium (given to 4 digits); it designs on the permuted moments and the
// run settles there. One that is not an equilibrium is refused, naming the torque.
TEST(FullInertia, CommandedEquilibrium) {
  sim::Scenario sc = hokiesat(Eigen::Vector3d(1.0, 1.4, 0.6).asDiagonal());
  sc.q_bo_target = Quaternion(0.7071, 0.0, 0.0, 0.7071);
  const Equilibrium eq = sim::equilibrium(sc);
  EXPECT_NEAR(eq.offset_rad, 90.0 * kDeg, 1e-12);
  // e2 (pitch, along -orbit normal) is now body -z, e3 (nadir) is body y
  EXPECT_NEAR(eq.moments_kgm2[1], 0.6, 1e-15);
  EXPECT_NEAR(eq.moments_kgm2[2], 1.4, 1e-15);
  LinearModel m(sc);
  EXPECT_NEAR(m.sigma()[1], (1.4 - 1.0) / 0.6, 1e-14);
  sc.q_bo_target = Quaternion::from_axis_angle(Eigen::Vector3d::UnitX(), 45.0 * kDeg);
  test::expect_error([&] { (void)sim::equilibrium(sc); },
                     {"target attitude q_bo: not an equilibrium", "N m"});
}

}  // namespace
}  // namespace magadcs::control
