// Floquet analysis (thesis sec. 5.2.3, eq. 5.46-5.48) against independent references: expm for a
// time-invariant A, closed-form monodromies (Markus-Yamabe; a rotating-frame construction),
// the Mathieu equation's transition curves, Liouville's formula with a quadrature of the test's
// own, and the adaptive RKF78 path against the fixed-step RK4 path.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "control/thesis_periodic.hpp"
#include "magadcs/design/floquet.hpp"
#include "magadcs/error.hpp"
#include "support.hpp"

namespace {

using namespace magadcs::control;
using magadcs_test::ThesisPeriodic;

double rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / b.norm(); }

FloquetOptions rkf78_tight() {
  FloquetOptions o;
  o.method = FloquetOptions::Method::rkf78;
  o.rtol = 1e-13;
  o.atol = 1e-15;
  return o;
}

// ---- time-invariant: X(T) = expm(A T) -------------------------------------------------------

TEST(FloquetTimeInvariant, MonodromyEqualsExpm) {
  // A = F - G0 K with G0 the thesis system's G at t = 0, held constant.
  const ThesisPeriodic s;
  const Mat63 G0 = s.G(0.0);
  const Mat36 K = ThesisPeriodic::K_thesis();
  const double T = s.period();
  const Mat6 A = s.F() - G0 * K;
  const Mat6 ref = (A * T).exp();
  const FloquetResult r = floquet(s.F(), [&](double) { return G0; }, K, 0.0, T);
  // 1e-10 relative (Frobenius): the automatic step targets 1e-10 with a conservative bound.
  EXPECT_LT(rel(r.monodromy, ref), 1e-10) << "steps " << r.steps << " estimate " << r.error_estimate;
  const FloquetResult r8 = floquet(s.F(), [&](double) { return G0; }, K, 0.0, T, rkf78_tight());
  // rtol 1e-13: accumulated over the span, well below 1e-10.
  EXPECT_LT(rel(r8.monodromy, ref), 1e-10) << "steps " << r8.steps;
  std::printf("[ measure  ] expm agreement: rk4 auto %.2e (%ld steps, estimate %.1e), rkf78 %.2e (%ld steps)\n",
              rel(r.monodromy, ref), r.steps, r.error_estimate, rel(r8.monodromy, ref), r8.steps);
}

TEST(FloquetTimeInvariant, GeneralSizeEqualsExpm) {
  // A random 4 x 4 with eigenvalues of order 1 over T = 3: growth and decay of e^{+-3}.
  Eigen::MatrixXd A(4, 4);
  A << -0.3, 1.0, 0.2, 0.0, -1.1, -0.2, 0.0, 0.4, 0.5, 0.0, 0.1, -0.7, 0.0, -0.3, 0.9, -0.5;
  const double T = 3.0;
  const Eigen::MatrixXd ref = (A * T).exp();
  const FloquetResultN r = floquet_general([&](double) { return A; }, 4, 0.0, T);
  EXPECT_LT(rel(r.monodromy, ref), 1e-10);  // the automatic step's target
  // Liouville against the exact integral T tr A (tr A constant here); 1e-10 as above.
  EXPECT_NEAR(r.trace_integral, T * A.trace(), 1e-13);
  EXPECT_LT(std::abs(r.monodromy.determinant() - std::exp(T * A.trace())) / std::exp(T * A.trace()), 1e-10);
}

// ---- closed forms -----------------------------------------------------------------------------

TEST(FloquetClosedForm, MarkusYamabeMultipliers) {
  // Markus-Yamabe: frozen eigenvalues (-1 +- i sqrt 7)/4 (stable for every fixed t), yet the
  // solutions are e^{t/2}(-cos t, sin t) and e^{-t}(sin t, cos t): X(2 pi) = diag(e^pi, e^-2pi).
  auto A = [](double t) {
    Eigen::MatrixXd a(2, 2);
    const double c = std::cos(t), s = std::sin(t);
    a << -1.0 + 1.5 * c * c, 1.0 - 1.5 * c * s, -1.0 - 1.5 * s * c, -1.0 + 1.5 * s * s;
    return a;
  };
  const Eigen::Matrix2d ref = Eigen::Vector2d(std::exp(M_PI), std::exp(-2.0 * M_PI)).asDiagonal();
  for (auto m : {FloquetOptions::Method::rk4, FloquetOptions::Method::rkf78}) {
    FloquetOptions o = m == FloquetOptions::Method::rk4 ? FloquetOptions{} : rkf78_tight();
    const FloquetResultN r = floquet_general(A, 2, 0.0, 2.0 * M_PI, o);
    // 1e-10 relative to ||X|| ~ e^pi: the step rule's target.
    EXPECT_LT(rel(r.monodromy, ref), 1e-10) << (m == FloquetOptions::Method::rk4 ? "rk4" : "rkf78");
    EXPECT_NEAR(r.multipliers(0).real(), std::exp(M_PI), 1e-10 * std::exp(M_PI));
    EXPECT_NEAR(r.multipliers(1).real(), std::exp(-2.0 * M_PI), 1e-10 * std::exp(M_PI));
    EXPECT_FALSE(r.stable);
    // tr A = -1/2 for all t: exp(-pi) = e^pi e^-2pi exactly.
    EXPECT_NEAR(r.trace_integral, -M_PI, 1e-12);
  }
}

TEST(FloquetClosedForm, RotatingFrameSixBySix) {
  // x = P(t) y with y' = B y and P(t) = exp(W t), W skew with rotation rates w, 2w, 3w in the
  // planes (1,2), (3,4), (5,6): P is T-periodic (T = 2 pi / w), so A(t) = W + P B P^T is
  // T-periodic and X(T) = P(T) e^{BT} P(0)^-1 = e^{BT}.
  const double w = 1.1e-3, T = 2.0 * M_PI / w;
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(6, 6);
  for (int k = 0; k < 3; ++k) {
    W(2 * k, 2 * k + 1) = -(k + 1) * w;
    W(2 * k + 1, 2 * k) = (k + 1) * w;
  }
  Eigen::MatrixXd B(6, 6);
  B << -2, 1, 0, 0.5, 0, 0, -1, -1, 0.3, 0, 0, 0, 0, 0.2, -0.5, 2, 0, 0.1, 0, 0, -2, -0.5, 0, 0, 0.4, 0, 0, 0, -1, 3,
      0, 0, 0, 0.1, -3, -1.5;
  B *= 2e-4;
  auto A = [&](double t) -> Eigen::MatrixXd {
    const Eigen::MatrixXd P = (W * t).exp();
    return W + P * B * P.transpose();
  };
  const Eigen::MatrixXd ref = (B * T).exp();
  const FloquetResultN r4 = floquet_general(A, 6, 0.0, T);
  const FloquetResultN r8 = floquet_general(A, 6, 0.0, T, rkf78_tight());
  EXPECT_LT(rel(r4.monodromy, ref), 1e-10);  // step rule's target
  EXPECT_LT(rel(r8.monodromy, ref), 1e-10);  // rtol 1e-13
  // Liouville: tr A = tr B.
  EXPECT_NEAR(r4.trace_integral, T * B.trace(), 1e-10 * std::abs(T * B.trace()));
}

// ---- Mathieu: x'' + (delta + eps cos t) x = 0 ----------------------------------------------------

Eigen::MatrixXd mathieu(double delta, double eps, double t) {
  Eigen::MatrixXd a(2, 2);
  a << 0.0, 1.0, -(delta + eps * std::cos(t)), 0.0;
  return a;
}

TEST(FloquetMathieu, TransitionCurvesOfTheFirstTongue) {
  // Transition curves from delta = 1/4 (perturbation expansion, e.g. Rand, Lecture Notes on
  // Nonlinear Vibrations, ch. 4): delta = 1/4 +- eps/2 - eps^2/8 -+ eps^3/32 + O(eps^4). With
  // eps = 0.1 the O(eps^4) remainder is ~1e-5, so 1e-3 either side of each curve is well
  // inside and outside the tongue: |tr X(2 pi)| > 2 inside (unstable), < 2 outside.
  const double eps = 0.1;
  const double upper = 0.25 + eps / 2 - eps * eps / 8 - eps * eps * eps / 32;
  const double lower = 0.25 - eps / 2 - eps * eps / 8 + eps * eps * eps / 32;
  auto trace_at = [&](double delta) {
    const FloquetResultN r = floquet_general([&](double t) { return mathieu(delta, eps, t); }, 2, 0.0, 2.0 * M_PI);
    // Hamiltonian, tr A = 0: det X = 1 (Liouville) to the step rule's 1e-10.
    EXPECT_NEAR(r.monodromy.determinant(), 1.0, 1e-10);
    EXPECT_NEAR(r.trace_integral, 0.0, 1e-14);
    return std::abs(r.monodromy.trace());
  };
  EXPECT_GT(trace_at(0.25), 2.0);
  EXPECT_GT(trace_at(upper - 1e-3), 2.0);
  EXPECT_LT(trace_at(upper + 1e-3), 2.0);
  EXPECT_GT(trace_at(lower + 1e-3), 2.0);
  EXPECT_LT(trace_at(lower - 1e-3), 2.0);
}

// ---- the thesis-like periodic loop -----------------------------------------------------------------

TEST(FloquetPeriodic, LiouvilleAgainstIndependentQuadrature) {
  const ThesisPeriodic s;
  const Mat36 K = ThesisPeriodic::K_thesis();
  const double T = s.period();
  const Mat6 F = s.F();
  // int tr (F - G K) dt by 5-point Gauss-Legendre on 200 panels (the integrand is a smooth
  // periodic function of u = w_c t; this is converged to rounding).
  const double ref = magadcs_test::gauss_legendre([&](double t) { return (F - s.G(t) * K).trace(); }, 0.0, T, 200);
  for (auto m : {FloquetOptions::Method::rk4, FloquetOptions::Method::rkf78}) {
    const FloquetResult r = floquet(F, s.G_fn(), K, 0.0, T, m == FloquetOptions::Method::rk4 ? FloquetOptions{} : rkf78_tight());
    std::complex<double> prod = 1.0;
    for (int i = 0; i < 6; ++i) prod *= r.multipliers(i);
    // det X = exp(int tr A): 1e-8 relative (the brief's bound; the monodromy is 1e-10-accurate).
    const double err = std::abs(prod - std::exp(ref)) / std::exp(ref);
    EXPECT_LT(err, 1e-8);
    EXPECT_NEAR(r.trace_integral, ref, 1e-10 * std::abs(ref));  // Simpson / integrated, vs G-L
    EXPECT_LT(r.liouville_rel_error, 1e-8);
    std::printf("[ measure  ] Liouville %s: |prod mu - exp(int tr A)| / exp = %.2e (int tr A = %.6f)\n",
                m == FloquetOptions::Method::rk4 ? "rk4" : "rkf78", err, ref);
  }
}

TEST(FloquetPeriodic, Rk4AutoAgreesWithRkf78) {
  const ThesisPeriodic s;
  const Mat36 K = ThesisPeriodic::K_thesis();
  const FloquetResult r4 = floquet(s.F(), s.G_fn(), K, 0.0, s.period());
  const FloquetResult r8 = floquet(s.F(), s.G_fn(), K, 0.0, s.period(), rkf78_tight());
  // 1e-8 relative: the brief's bound (RK4 auto targets 1e-10, RKF78 at rtol 1e-13).
  EXPECT_LT(rel(r4.monodromy, r8.monodromy), 1e-8);
  for (int i = 0; i < 6; ++i) EXPECT_LT(std::abs(r4.multipliers(i) - r8.multipliers(i)), 1e-8);
  EXPECT_NEAR(r4.spectral_radius, r8.spectral_radius, 1e-9);
  std::printf("[ measure  ] rk4 auto (%ld steps, h = %.3f s, estimate %.1e) vs rkf78 (%ld steps): %.2e rel, "
              "rho %.12f / %.12f\n",
              r4.steps, r4.step_s, r4.error_estimate, r8.steps, rel(r4.monodromy, r8.monodromy), r4.spectral_radius,
              r8.spectral_radius);
}

TEST(FloquetPeriodic, MultipliersSortedEigenvectorsAndVerdict) {
  const ThesisPeriodic s;
  const FloquetResult r = floquet(s.F(), s.G_fn(), ThesisPeriodic::K_thesis(), 0.0, s.period());
  for (int i = 0; i + 1 < 6; ++i) EXPECT_GE(std::abs(r.multipliers(i)), std::abs(r.multipliers(i + 1)));
  const Eigen::Matrix<std::complex<double>, 6, 6> X = r.monodromy.cast<std::complex<double>>();
  for (int j = 0; j < 6; ++j) {
    // X v = mu v to rounding of the eigen-solver (1e-12 relative to ||X||).
    EXPECT_LT((X * r.eigenvectors.col(j) - r.multipliers(j) * r.eigenvectors.col(j)).norm(), 1e-12 * X.norm());
    EXPECT_NEAR(r.eigenvectors.col(j).norm(), 1.0, 1e-14);
  }
  EXPECT_DOUBLE_EQ(r.spectral_radius, std::abs(r.multipliers(0)));
  EXPECT_EQ(r.stable, r.spectral_radius < 1.0);
  // Without control, the gravity-gradient F alone has multipliers on the unit circle (its
  // eigenvalues are imaginary for this inertia): exp(F T) has spectral radius 1.
  const FloquetResult r0 = floquet(s.F(), s.G_fn(), Mat36::Zero(), 0.0, s.period());
  EXPECT_NEAR(r0.spectral_radius, 1.0, 1e-9);
}

TEST(FloquetPeriodic, SeveralPeriodsArePowersOfOne) {
  // X(3T) = X(T)^3 for an exactly periodic A (Floquet); 1e-9 relative (three 1e-10 errors, the
  // cube amplifying by at most the condition of the product).
  const ThesisPeriodic s;
  const Mat36 K = ThesisPeriodic::K_thesis();
  FloquetOptions o3;
  o3.periods = 3;
  const FloquetResult r1 = floquet(s.F(), s.G_fn(), K, 100.0, s.period());
  const FloquetResult r3 = floquet(s.F(), s.G_fn(), K, 100.0, s.period(), o3);
  EXPECT_DOUBLE_EQ(r3.span_s, 3.0 * s.period());
  const Mat6 cube = r1.monodromy * r1.monodromy * r1.monodromy;
  EXPECT_LT(rel(r3.monodromy, cube), 1e-9);
  EXPECT_NEAR(r3.spectral_radius, std::pow(r1.spectral_radius, 3), 1e-9);
}

TEST(FloquetPeriodic, SampledInputAndGeneralPathsAgree) {
  const ThesisPeriodic s;
  const Mat36 K = ThesisPeriodic::K_thesis();
  const Mat6 F = s.F();
  const SampledInput G(s.G_fn(), 0.0, s.period(), 2.0);
  EXPECT_EQ(G.steps(), static_cast<long>(std::ceil(s.period() / 2.0)));
  const FloquetResult a = floquet(F, G, K);
  FloquetOptions o;
  o.step_s = 2.0;
  const FloquetResultN b =
      floquet_general([&](double t) -> Eigen::MatrixXd { return F - s.G(t) * K; }, 6, 0.0, s.period(), o);
  // Same steps, the sampled one through the second-order fast path: rounding only (1e-12).
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_LT(rel(a.monodromy, b.monodromy), 1e-12);
  // G-bar (eq. 5.39) by Simpson on the nodes against 5-point Gauss-Legendre; both converged:
  // 1e-12 relative to the largest entry.
  const Mat63 avg = G.average();
  for (int i = 3; i < 6; ++i)
    for (int j = 0; j < 3; ++j) {
      const double ref =
          magadcs_test::gauss_legendre([&](double t) { return s.G(t)(i, j); }, 0.0, s.period(), 200) / s.period();
      EXPECT_NEAR(avg(i, j), ref, 1e-12 * avg.cwiseAbs().maxCoeff());
    }
  EXPECT_TRUE(avg.topRows<3>().isZero(0.0));
}

TEST(FloquetPeriodic, GivenStepIsUsed) {
  const ThesisPeriodic s;
  FloquetOptions o;
  o.step_s = 5.0;
  const FloquetResult r = floquet(s.F(), s.G_fn(), ThesisPeriodic::K_thesis(), 0.0, s.period(), o);
  EXPECT_EQ(r.steps, static_cast<long>(std::ceil(s.period() / 5.0)));
  EXPECT_LE(r.step_s, 5.0);
  EXPECT_GT(r.error_estimate, 0.0);
}

// ---- bad input -------------------------------------------------------------------------------------

TEST(FloquetBadInput, ErrorsNameTheField) {
  const ThesisPeriodic s;
  const Mat6 F = s.F();
  const Mat36 K = ThesisPeriodic::K_thesis();
  const InputMatrixFn G = s.G_fn();
  const double T = s.period();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  magadcs::test::expect_error([&] { floquet(F, G, K, 0.0, 0.0); }, "period_s");
  magadcs::test::expect_error([&] { floquet(F, G, K, 0.0, -T); }, "period_s");
  magadcs::test::expect_error([&] { floquet(F, G, K, 0.0, nan); }, "period_s");
  magadcs::test::expect_error([&] { floquet(F, G, K, 0.0, inf); }, "period_s");
  magadcs::test::expect_error([&] { floquet(F, G, K, nan, T); }, "t0_s");
  FloquetOptions o;
  o.periods = 0;
  magadcs::test::expect_error([&] { floquet(F, G, K, 0.0, T, o); }, "periods");
  o = {};
  o.step_s = -1.0;
  magadcs::test::expect_error([&] { floquet(F, G, K, 0.0, T, o); }, "step_s");
  o.step_s = nan;
  magadcs::test::expect_error([&] { floquet(F, G, K, 0.0, T, o); }, "step_s");
  o = {};
  o.rk4_tolerance = 0.0;
  magadcs::test::expect_error([&] { floquet(F, G, K, 0.0, T, o); }, "rk4_tolerance");
  o = rkf78_tight();
  o.rtol = 0.0;
  magadcs::test::expect_error([&] { floquet(F, G, K, 0.0, T, o); }, "rtol");
  o = rkf78_tight();
  o.atol = -1.0;
  magadcs::test::expect_error([&] { floquet(F, G, K, 0.0, T, o); }, "atol");
  Mat6 Fb = F;
  Fb(3, 0) = nan;
  magadcs::test::expect_error([&] { floquet(Fb, G, K, 0.0, T); }, "F has");
  Mat36 Kb = K;
  Kb(1, 4) = inf;
  magadcs::test::expect_error([&] { floquet(F, G, Kb, 0.0, T); }, "K has");
  const InputMatrixFn Gb = [&](double t) {
    Mat63 g = s.G(t);
    if (t > 1000.0) g(4, 1) = nan;
    return g;
  };
  magadcs::test::expect_error([&] { floquet(F, Gb, K, 0.0, T); }, "G(t)");
  magadcs::test::expect_error([&] { floquet(F, Gb, K, 0.0, T, rkf78_tight()); }, "G(t)");
  magadcs::test::expect_error([&] { floquet(F, InputMatrixFn{}, K, 0.0, T); }, "G is empty");
  // SampledInput
  magadcs::test::expect_error([&] { SampledInput(G, 0.0, T, 0.0); }, "step_s");
  magadcs::test::expect_error([&] { SampledInput(G, 0.0, T, -2.0); }, "step_s");
  magadcs::test::expect_error([&] { SampledInput(G, 0.0, -T, 2.0); }, "period_s");
  magadcs::test::expect_error([&] { SampledInput(G, 0.0, T, 2.0, 0); }, "periods");
  magadcs::test::expect_error([&] { SampledInput(Gb, 0.0, T, 2.0); }, "G(t)");
  // a step this fine for the span (a loop too fast for it) was std::bad_alloc: a bounded table
  magadcs::test::expect_error([&] { SampledInput(G, 0.0, T, 1e-4); }, "more than the limit of 1e7");
  const SampledInput Gs(G, 0.0, T, 10.0);
  magadcs::test::expect_error([&] { floquet(Fb, Gs, K); }, "F has");
  magadcs::test::expect_error([&] { floquet(F, Gs, Kb); }, "K has");
  // general n
  auto A = [](double) { return Eigen::MatrixXd::Identity(2, 2); };
  magadcs::test::expect_error([&] { floquet_general(A, 0, 0.0, 1.0); }, "n must");
  magadcs::test::expect_error([&] { floquet_general(A, 3, 0.0, 1.0); }, "A(t)");
  magadcs::test::expect_error([&] { floquet_general(A, 2, 0.0, 0.0); }, "period_s");
  magadcs::test::expect_error(
      [&] {
        floquet_general([](double) { return Eigen::MatrixXd::Constant(2, 2, std::nan("")); }, 2, 0.0, 1.0);
      },
      "A(t)");
}

}  // namespace
