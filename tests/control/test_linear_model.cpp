// The linear models of thesis sec. 5.1.3-5.1.6 against analytic fields and against the
// nonlinear simulator near equilibrium.
#include <gtest/gtest.h>

#include <cmath>

#include "magadcs/design/design.hpp"
#include "magadcs/design/linear_model.hpp"
#include "magadcs/error.hpp"
#include "magadcs/field/loaders.hpp"
#include "magadcs/orbit/elements.hpp"
#include "magadcs/sim/simulator.hpp"
#include "support.hpp"

namespace magadcs::control {
namespace {

constexpr double kDeg = M_PI / 180.0;

sim::Scenario scenario(double i_deg, double e = 0.0) {
  sim::Scenario sc;
  sc.epoch = Epoch::parse("1999-07-27T02:51:34.6");
  sc.orbit0 = orbit::to_state({6764.44e3, e, i_deg * kDeg, 356.9 * kDeg, 143.5 * kDeg, 216.6 * kDeg});
  sc.field.dipole = field::DipoleField::tilted(field::builtin_model("thesis-b1").coefficients_at(1999.57));
  sc.spacecraft.inertia = Inertia::diagonal(1.0, 1.4, 0.6);
  return sc;
}

// A centred axial dipole m = (0, 0, mz) k: along a circular orbit of inclination i, with u the
// argument of latitude, r^ = -o3 and m in orbital axes the third column of eq. 3.22 times mz, so
// B_o = (k mz / r^3) (-cos u sin i, cos i, -2 sin u sin i) (from eq. 2.46). Exactly periodic in u.
Eigen::Vector3d axial_B_o(double H0_T, double a_ref, double r, double i, double u) {
  const double k = a_ref * a_ref * a_ref * H0_T / (r * r * r);
  const double mz = -1.0;  // m along -z (g10 < 0)
  return k * mz * Eigen::Vector3d(-std::cos(u) * std::sin(i), std::cos(i), -2.0 * std::sin(u) * std::sin(i));
}

Eigen::Matrix3d G_lower(const Eigen::Vector3d& B, const Eigen::Matrix3d& I_inv, double half) {
  return -half / B.norm() * I_inv * skew(B) * skew(B);  // eq. 5.37
}

// F of eq. 5.18 entry by entry for a hand-computed sigma.
TEST(LinearModel, FMatchesEquation518) {
  const double wc = 1.1e-3;
  const Mat6 F = linear_F(1.0, 1.4, 0.6, wc);
  const double s1 = (1.4 - 0.6) / 1.0, s2 = (0.6 - 1.0) / 1.4, s3 = (1.0 - 1.4) / 0.6;
  EXPECT_DOUBLE_EQ(F(3, 0), -4 * wc * wc * s1);
  EXPECT_DOUBLE_EQ(F(3, 5), wc * (1 - s1));
  EXPECT_DOUBLE_EQ(F(4, 1), 3 * wc * wc * s2);
  EXPECT_DOUBLE_EQ(F(5, 2), wc * wc * s3);
  EXPECT_DOUBLE_EQ(F(5, 3), -wc * (1 + s3));
  EXPECT_TRUE((F.topRightCorner<3, 3>().isIdentity(0.0)));
  EXPECT_EQ((F.array() != 0.0).count(), 8);
}

// Inclined circular orbit in an axial dipole: G-bar (Gauss-Legendre over t through the orbit and
// field layers) against the average of the analytic B_o above by the trapezoidal rule in u (2000
// points: spectrally accurate for this periodic integrand, ~1e-15). Bound 1e-10 relative: the
// model's own quadrature target.
TEST(LinearModel, GBarMatchesAxialDipoleAverage) {
  for (double inc : {0.0, 30.0, 51.6, 97.0}) {
    sim::Scenario sc = scenario(inc);
    const field::CoefficientSet c = field::builtin_model("thesis-b1").coefficients_at(1999.57);
    sc.field.dipole = field::DipoleField::axial(c);
    const double H0 = sc.field.dipole->parameters().H0_T;
    for (StateForm form : {StateForm::quaternion, StateForm::euler}) {
      LinearModelOptions o;
      o.form = form;
      const LinearModel m(sc, o);
      const double half = form == StateForm::quaternion ? 0.5 : 1.0;
      Eigen::Matrix3d ref = Eigen::Matrix3d::Zero();
      const int n = 2000;
      for (int k = 0; k < n; ++k)
        ref += G_lower(axial_B_o(H0, 6371.2e3, 6764.44e3, inc * kDeg, 2 * M_PI * k / n),
                       sc.spacecraft.inertia.inverse(), half);
      ref /= n;
      const double err = (m.G_bar().bottomRows<3>() - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff();
      EXPECT_LT(err, 1e-10) << "i = " << inc;
      EXPECT_TRUE(m.G_bar().topRows<3>().isZero());
      EXPECT_LT(m.G_bar_error(), 1e-10 * ref.cwiseAbs().maxCoeff());
    }
  }
}

// Near equilibrium the linear time-varying model and the nonlinear simulator must agree: the
// difference is second order in the initial error (1e-4 rad here, so about 1e-4 relative).
// Gains strong enough that the control matters within the orbit (|G| Kd ~ w_c). This pins the
// signs of F, G(t) (eq. 5.37), the mapping (eq. 5.4 with eq. 5.5's sign, thesis-errata item 2)
// and the factor 1/2 (item 4) together: with the opposite mapping sign or without the 1/2 the
// runs part by tens of percent, which the second half of the test shows.
TEST(LinearModel, AgreesWithNonlinearNearEquilibrium) {
  for (StateForm form : {StateForm::quaternion, StateForm::euler}) {
    sim::Scenario sc = scenario(51.6);
    sc.q_bo0 = Quaternion::from_axis_angle(Eigen::Vector3d(0.3, -0.5, 0.8).normalized(), 1e-4);
    sc.w0_radps = Eigen::Vector3d(2e-8, -1e-8, 3e-8);
    sc.w0_frame = sim::RateFrame::body_orbit;
    sc.duration_s = orbit::period_s(6764.44e3);
    sc.output_step_s = 60.0;
    sc.integrator.rtol = 1e-11;
    sc.integrator.atol = 1e-14;
    DesignSpec spec;
    spec.kind = LawKind::pd;
    spec.form = form;
    spec.Kp = 0.5 * Eigen::Matrix3d::Identity();
    spec.Kd = 50.0 * Eigen::Matrix3d::Identity();
    const Design d = design(sc, spec);
    const sim::Result nl = sim::simulate(sc, *make_controller(spec, d));
    const sim::Result lin = simulate_linear(sc, d, LinearKind::ltv);
    ASSERT_EQ(nl.history.size(), lin.history.size());
    double amp = 0, diff = 0;
    for (std::size_t k = 0; k < nl.history.size(); ++k) {
      const Eigen::Vector3d a = nl.history[k].q_bo.canonical().vec(), b = lin.history[k].q_bo.canonical().vec();
      amp = std::max(amp, a.norm());
      diff = std::max(diff, (a - b).norm());
    }
    EXPECT_LT(diff / amp, 2e-3) << "form " << static_cast<int>(form);
    // the control acted: the response differs from the uncontrolled one by far more than that
    DesignSpec none = spec;
    none.kind = LawKind::none;
    const sim::Result free = simulate_linear(sc, design(sc, none), LinearKind::ltv);
    double dfree = 0;
    for (std::size_t k = 0; k < nl.history.size(); ++k)
      dfree = std::max(dfree, (nl.history[k].q_bo.canonical().vec() - free.history[k].q_bo.canonical().vec()).norm());
    EXPECT_GT(dfree / amp, 0.1);
    // the mapped moments agree too (the linear run maps with the reference field)
    double mamp = 0, mdiff = 0;
    for (std::size_t k = 0; k < nl.history.size(); ++k) {
      mamp = std::max(mamp, nl.history[k].M_applied_Am2.norm());
      mdiff = std::max(mdiff, (nl.history[k].M_applied_Am2 - lin.history[k].M_applied_Am2).norm());
    }
    EXPECT_LT(mdiff / mamp, 5e-3);
    // the history is bounded as sim::simulate's (an output step of 1e-6 s over a long run was
    // std::bad_alloc)
    sim::Scenario many = sc;
    many.duration_s = 1e9;
    many.output_step_s = 1e-6;
    test::expect_error([&] { (void)simulate_linear(many, d, LinearKind::ltv); },
                       "asks for 1e+15 history samples, more than the limit of 1e7");
  }
}

TEST(LinearModel, RejectsBadInput) {
  sim::Scenario sc = scenario(51.6);
  // a commanded attitude that is no equilibrium (30 deg of pitch): the torque it needs is named
  sim::Scenario off = sc;
  off.q_bo_target = Quaternion::from_axis_angle(Eigen::Vector3d::UnitY(), 30.0 * kDeg);
  test::expect_error([&] { LinearModel m(off); }, {"not an equilibrium", "N m"});
  LinearModelOptions o;
  o.orbits = 0;
  test::expect_error([&] { LinearModel(sc, o); }, "linear model: orbits must be >= 1 (got 0)");
  // a field that vanishes (eq. 5.4 divides by |B|)
  const LinearModel good(sc);
  test::expect_error([&] { (void)good.G_of_field(Eigen::Vector3d::Zero()); }, "eq. 5.4");
  // an orbit with no period
  sim::Scenario hyp = sc;
  hyp.orbit0.v_eci_mps *= 1.5;
  test::expect_error([&] { LinearModel m(hyp); }, "no period");
}

}  // namespace
}  // namespace magadcs::control
