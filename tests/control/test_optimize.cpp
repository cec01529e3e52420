// Q optimisation (thesis sec. 5.2.4, 6.5, 7.3) on the thesis-like periodic system of
// thesis_periodic.hpp: Q0 = diag(1e-3, 1e-3, 1e-3, 1, 1, 1) (eq. 6.6), R = I. The results are
// judged with references independent of the optimiser's own evaluations: the final gain's
// monodromy from the adaptive RKF78 path, the closed loop of the averaged model, and the
// constraint function itself.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "control/thesis_periodic.hpp"
#include "magadcs/design/floquet.hpp"
#include "magadcs/design/optimize.hpp"
#include "magadcs/error.hpp"
#include "support.hpp"

namespace {

using namespace magadcs::control;
using magadcs_test::ThesisPeriodic;

QProblem thesis_problem() {
  const ThesisPeriodic s;
  QProblem p;
  p.F = s.F();
  p.G = s.G_fn();
  p.period_s = s.period();
  p.G_bar = SampledInput(p.G, 0.0, p.period_s, 1.0).average();  // eq. 5.39
  p.q0_diag << 1e-3, 1e-3, 1e-3, 1.0, 1.0, 1.0;                  // eq. 6.6
  return p;
}

// The monodromy's cost by the independent adaptive path (RKF78, rtol 1e-12).
double rkf78_cost(const QProblem& p, const Mat36& K) {
  FloquetOptions o;
  o.method = FloquetOptions::Method::rkf78;
  o.rtol = 1e-12;
  o.atol = 1e-14;
  return multiplier_cost(floquet(p.F, p.G, K, p.t0_s, p.period_s, o));
}

TEST(QOptimizeLqr, GainStabilisesTheAveragedModel) {
  // K = R^-1 G-bar^T S (eq. 5.44, errata item 3): F - G-bar K is Hurwitz (the CARE's defining
  // property), checked with the test's own eigen-solver.
  const QProblem p = thesis_problem();
  const Mat36 K = lqr_gain(p.F, p.G_bar, p.q0_diag, p.R);
  const Eigen::EigenSolver<Mat6> es(p.F - p.G_bar * K);
  for (int i = 0; i < 6; ++i) EXPECT_LT(es.eigenvalues()(i).real(), 0.0);
}

TEST(QOptimizeNelderMead, LowersTheThesisCostAndKeepsQPositive) {
  const QProblem p = thesis_problem();
  QOptimizeOptions o;
  int calls = 0, last = 0;
  bool increasing = true;
  o.progress = [&](const QProgress& pr) {
    ++calls;
    increasing = increasing && pr.evaluations > last;
    last = pr.evaluations;
  };
  const QOptimizeResult r = optimize_q_nelder_mead(p, o);
  EXPECT_LT(r.cost, r.cost0);
  EXPECT_LT(r.floquet.spectral_radius, r.floquet0.spectral_radius);
  for (int i = 0; i < 6; ++i) EXPECT_GT(r.q_diag(i), 0.0);
  EXPECT_EQ(r.q0_diag, p.q0_diag);
  EXPECT_GT(r.evaluations, 10);
  EXPECT_LE(r.evaluations, o.max_evaluations);
  EXPECT_EQ(calls, r.evaluations);
  EXPECT_TRUE(increasing);
  // The costs against the independent RKF78 monodromy of the same gains: 1e-8 absolute (RK4
  // auto targets 1e-10 relative to ||X|| ~ 1 on X, so each |mu_i| is good to about that and
  // J = sum |mu_i|^2 <= 6 to about 1e-9; relative to a J near 0 that says nothing).
  EXPECT_NEAR(r.cost, rkf78_cost(p, r.K), 1e-8);
  EXPECT_NEAR(r.cost0, rkf78_cost(p, r.K0), 1e-8);
  // The reported gain is the LQR gain of the reported Q.
  EXPECT_LT((r.K - lqr_gain(p.F, p.G_bar, r.q_diag, p.R)).norm(), 1e-12 * r.K.norm());
  std::printf("[ measure  ] Nelder-Mead: J %.6g -> %.6g, rho %.6g -> %.6g, %d evaluations (%s)\n", r.cost0,
              r.cost, r.floquet0.spectral_radius, r.floquet.spectral_radius, r.evaluations, r.stop_reason.c_str());
  std::printf("[ measure  ] q = %.4g %.4g %.4g %.4g %.4g %.4g\n", r.q_diag(0), r.q_diag(1), r.q_diag(2), r.q_diag(3),
              r.q_diag(4), r.q_diag(5));
}

TEST(QOptimizeNelderMead, StopsAtMaxEvaluations) {
  const QProblem p = thesis_problem();
  QOptimizeOptions o;
  o.max_evaluations = 15;
  const QOptimizeResult r = optimize_q_nelder_mead(p, o);
  EXPECT_EQ(r.evaluations, 15);
  EXPECT_EQ(r.stop_reason, "max_evaluations reached");
  EXPECT_LE(r.cost, r.cost0 * (1.0 + 1e-12));  // the best seen includes the start
}

TEST(QOptimizeEigenvector, LowersTheSpectralRadius) {
  const QProblem p = thesis_problem();
  EigenvectorOptions o;
  o.max_iterations = 40;
  const QOptimizeResult r = optimize_q_eigenvector(p, o);
  EXPECT_GT(r.iterations, 0);
  EXPECT_LT(r.floquet.spectral_radius, r.floquet0.spectral_radius);
  for (int i = 0; i < 6; ++i) EXPECT_GT(r.q_diag(i), 0.0);
  // The radius by the independent RKF78 path agrees (1e-9 absolute: rho <= 1 and both paths
  // are 1e-10-accurate).
  FloquetOptions o8;
  o8.method = FloquetOptions::Method::rkf78;
  o8.rtol = 1e-12;
  o8.atol = 1e-14;
  EXPECT_NEAR(floquet(p.F, p.G, r.K, 0.0, p.period_s, o8).spectral_radius, r.floquet.spectral_radius, 1e-9);
  std::printf("[ measure  ] eigenvector method: rho %.6f -> %.6f, %d accepted changes, %d evaluations (%s)\n",
              r.floquet0.spectral_radius, r.floquet.spectral_radius, r.iterations, r.evaluations,
              r.stop_reason.c_str());
}

TEST(QOptimizeConstrained, RespectsTheGainLimit) {
  // c(K) = max |K_ij|, limited to 1.2 times the start's: the unconstrained optimum lies beyond
  // it (checked), so the constraint is active.
  const QProblem p = thesis_problem();
  const GainConstraintFn c = [](const Mat36& K) { return K.cwiseAbs().maxCoeff(); };
  const double limit = 1.2 * c(lqr_gain(p.F, p.G_bar, p.q0_diag, p.R));
  const QOptimizeResult free = optimize_q_nelder_mead(p);
  EXPECT_GT(c(free.K), limit);
  const QOptimizeResult r = optimize_q_constrained(p, c, limit);
  // c evaluated by the test on the returned K; 1e-9 relative: NLopt's constraint tolerance.
  EXPECT_LE(c(r.K), limit * (1.0 + 1e-9));
  EXPECT_DOUBLE_EQ(r.constraint, c(r.K));
  EXPECT_DOUBLE_EQ(r.constraint0, c(r.K0));
  EXPECT_LT(r.cost, r.cost0);
  EXPECT_GE(r.cost, free.cost * (1.0 - 1e-6));  // a constrained optimum cannot beat the free one by much
  EXPECT_NEAR(r.cost, rkf78_cost(p, r.K), 1e-8);  // absolute, as in the Nelder-Mead test
  std::printf("[ measure  ] constrained: max|K| %.3f (limit %.3f, free %.3f), J %.6f -> %.6f (free %.6f), %d evals\n",
              c(r.K), limit, c(free.K), r.cost0, r.cost, free.cost, r.evaluations);
}

TEST(QOptimizeBadInput, ErrorsNameTheField) {
  const QProblem good = thesis_problem();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  QProblem p = good;
  p.q0_diag(2) = -1.0;
  magadcs::test::expect_error([&] { optimize_q_nelder_mead(p); }, "q0_diag(2)");
  p = good;
  p.q0_diag(5) = nan;
  magadcs::test::expect_error([&] { optimize_q_eigenvector(p); }, "q0_diag(5)");
  p = good;
  p.F(3, 0) = nan;
  magadcs::test::expect_error([&] { optimize_q_nelder_mead(p); }, "F has");
  p = good;
  p.G_bar(4, 1) = nan;
  magadcs::test::expect_error([&] { optimize_q_nelder_mead(p); }, "G_bar");
  p = good;
  p.R(0, 0) = nan;
  magadcs::test::expect_error([&] { optimize_q_nelder_mead(p); }, "R has");
  p = good;
  p.G = nullptr;
  magadcs::test::expect_error([&] { optimize_q_nelder_mead(p); }, "G is empty");
  p = good;
  p.period_s = 0.0;
  magadcs::test::expect_error([&] { optimize_q_nelder_mead(p); }, "period_s");
  p = good;
  p.periods = 0;
  magadcs::test::expect_error([&] { optimize_q_nelder_mead(p); }, "periods");
  // A starting Q whose Riccati equation has no stabilising solution: no input at all.
  p = good;
  p.G_bar.setZero();
  magadcs::test::expect_error([&] { optimize_q_nelder_mead(p); }, "starting Q");
  QOptimizeOptions o;
  o.max_evaluations = 0;
  magadcs::test::expect_error([&] { optimize_q_nelder_mead(good, o); }, "max_evaluations");
  o = {};
  o.initial_step = 0.0;
  magadcs::test::expect_error([&] { optimize_q_nelder_mead(good, o); }, "initial_step");
  o = {};
  o.rk4_tolerance = -1.0;
  magadcs::test::expect_error([&] { optimize_q_nelder_mead(good, o); }, "rk4_tolerance");
  o = {};
  o.step_margin = 0.5;
  magadcs::test::expect_error([&] { optimize_q_nelder_mead(good, o); }, "step_margin");
  o = {};
  o.xtol_log = nan;
  magadcs::test::expect_error([&] { optimize_q_nelder_mead(good, o); }, "xtol_log");
  o = {};
  o.infeasible_cost = 0.0;
  magadcs::test::expect_error([&] { optimize_q_nelder_mead(good, o); }, "infeasible_cost");
  EigenvectorOptions e;
  e.factor = 1.0;
  magadcs::test::expect_error([&] { optimize_q_eigenvector(good, e); }, "factor");
  e = {};
  e.min_factor = 0.9;
  magadcs::test::expect_error([&] { optimize_q_eigenvector(good, e); }, "min_factor");
  e = {};
  e.max_iterations = 0;
  magadcs::test::expect_error([&] { optimize_q_eigenvector(good, e); }, "max_iterations");
  const GainConstraintFn c = [](const Mat36& K) { return K.norm(); };
  magadcs::test::expect_error([&] { optimize_q_constrained(good, GainConstraintFn{}, 1.0); }, "constraint");
  magadcs::test::expect_error([&] { optimize_q_constrained(good, c, nan); }, "limit");
  Vec6 q = good.q0_diag;
  q(0) = 0.0;
  magadcs::test::expect_error([&] { lqr_gain(good.F, good.G_bar, q, good.R); }, "q_diag(0)");
}

}  // namespace

namespace {

PdGainProblem pd_problem(bool full) {
  const QProblem q = thesis_problem();
  PdGainProblem p;
  p.F = q.F;
  p.G = q.G;
  p.period_s = q.period_s;
  p.Kp0 = 1e-4 * Eigen::Matrix3d::Identity();  // eq. 6.5 (sec. 6.3.1)
  p.Kd0 = 5e-3 * Eigen::Matrix3d::Identity();
  p.full = full;
  p.gain_scale = 2.0;  // the quaternion form: theta = 2 q
  return p;
}

Mat36 pd_model_gain(const Eigen::Matrix3d& Kp, const Eigen::Matrix3d& Kd) {
  Mat36 K;
  K << Kp, Kd;
  return 2.0 * K;
}

}  // namespace

// The P-D gain search (sec. 7.3) on the thesis's periodic model: the diagonal search keeps the
// off-diagonal entries at zero, both lower the thesis's cost from the start of eq. 6.5, and the
// reported cost is that of an independent Runge-Kutta-Fehlberg 7(8) monodromy of the returned
// gains at rtol 1e-12 (to 1e-6 relative: the search's RK4 at the final tolerance 1e-10 and the
// adaptive method agree to ~1e-9; a transposed or mis-scaled gain is off by O(1)). The full
// search, which starts from the diagonal optimum, ends at or below it.
TEST(PdOptimize, DiagonalAndFullGainsLowerTheCost) {
  QOptimizeOptions o;
  o.max_evaluations = 1500;
  o.initial_step = 0.3;
  const PdOptimizeResult d = optimize_pd_gains(pd_problem(false), o);
  const PdOptimizeResult f = optimize_pd_gains(pd_problem(true), o);
  const QProblem q = thesis_problem();
  for (const PdOptimizeResult* r : {&d, &f}) {
    EXPECT_LT(r->cost, 0.5 * r->cost0);
    EXPECT_NEAR(r->cost, rkf78_cost(q, pd_model_gain(r->Kp, r->Kd)), 1e-6 * r->cost);
    EXPECT_NEAR(r->cost0, rkf78_cost(q, pd_model_gain(r->Kp0, r->Kd0)), 1e-6 * r->cost0);
    EXPECT_LE(r->evaluations, 2 * o.max_evaluations + 2);
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (i != j) {
        EXPECT_EQ(d.Kp(i, j), 0.0);
        EXPECT_EQ(d.Kd(i, j), 0.0);
      }
  EXPECT_LE(f.cost, d.cost * (1.0 + 1e-9));
  EXPECT_GT((f.Kp - f.Kp.diagonal().asDiagonal().toDenseMatrix()).norm(), 0.0);  // it used them
  std::cout << "[ measured ] P-D search, thesis gg case: cost " << d.cost0 << " -> " << d.cost << " (diagonal, radius "
            << d.floquet.spectral_radius << ", " << d.evaluations << " evaluations), " << f.cost << " (full, radius "
            << f.floquet.spectral_radius << ", " << f.evaluations << " evaluations)\n";
}

TEST(PdOptimize, BadInput) {
  magadcs::test::expect_error(
      [] {
        PdGainProblem p = pd_problem(true);
        p.Kp0(0, 0) = std::nan("");
        (void)optimize_pd_gains(p);
      },
      "Kp0");
  magadcs::test::expect_error(
      [] {
        PdGainProblem p = pd_problem(true);
        p.Kd0.setZero();
        (void)optimize_pd_gains(p);
      },
      "non-zero diagonal");
  magadcs::test::expect_error(
      [] {
        PdGainProblem p = pd_problem(false);
        p.gain_scale = 0.0;
        (void)optimize_pd_gains(p);
      },
      "gain_scale");
  magadcs::test::expect_error(
      [] {
        PdGainProblem p = pd_problem(false);
        p.period_s = -1.0;
        (void)optimize_pd_gains(p);
      },
      "period_s");
}
