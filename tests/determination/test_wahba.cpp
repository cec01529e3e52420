// Wahba's problem (determination/wahba.hpp): TRIAD, QUEST and Davenport's q-method.
// References: the true attitude of noise-free cases (the three must find it, and agree with
// each other); Eigen's symmetric eigen-solver is the q-method, independent of QUEST's Newton
// iteration and Gibbs vector and of TRIAD's triads; the covariances against the sample
// covariance of 10 000 noisy trials, within chi-square bounds of the trial count.
#include "magadcs/determination/wahba.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "support.hpp"

namespace magadcs::determination {
namespace {

Eigen::Vector3d gaussian3(std::mt19937_64& g) {
  std::normal_distribution<double> n(0.0, 1.0);
  return {n(g), n(g), n(g)};
}

Quaternion random_rotation(std::mt19937_64& g) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Quaternion(n(g), n(g), n(g), n(g)).normalized();  // uniform on SO(3)
}

// angle [rad] of the rotation taking b to a
double angle_between(const Quaternion& a, const Quaternion& b) { return (a * b.conjugate()).angle_rad(); }

// Wilson-Hilferty: the p-quantile of chi-square with k degrees of freedom from the normal
// quantile z_p; relative error below 1e-4 for k >= 1000, far inside the bounds used here.
double chi2_quantile(double k, double z) {
  const double h = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - h + z * std::sqrt(h), 3.0);
}

TEST(Wahba, NoiseFreeCasesGiveTheTrueAttitude) {
  // 3000 random attitudes (one in six within 1e-3..1e-9 rad of 180 deg, or exactly 180 deg,
  // where QUEST's Gibbs vector is unbounded), 2 to 8 random directions at least 0.1 rad
  // apart, sigmas over a decade (1 to 10 mrad, magnetometer to coarse Sun sensor), vectors of
  // any length. Bound 1e-12 rad: all three lose about eps / (smallest weight a_i) to rounding
  // (the gap between K's two largest eigenvalues scales with it; a_i >= 1/100 of the largest
  // here; measured worst: q-method 1.4e-13, QUEST 6e-14, TRIAD 2e-15), and the directions' separation adds 1/sin(0.1) at most.
  std::mt19937_64 g(20261222);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  double worst[3] = {0.0, 0.0, 0.0};
  for (int c = 0; c < 3000; ++c) {
    Quaternion q = random_rotation(g);
    if (c % 6 == 0) {
      const double off = (c % 12 == 0) ? 0.0 : std::pow(10.0, -3.0 - 6.0 * u01(g));
      q = Quaternion::from_axis_angle(gaussian3(g), std::numbers::pi - off);
    }
    const Eigen::Matrix3d A = q.matrix();
    const int n = 2 + c % 7;
    std::vector<VectorObservation> obs;
    while (static_cast<int>(obs.size()) < n) {
      const Eigen::Vector3d r = gaussian3(g).normalized();
      bool apart = true;
      for (const auto& o : obs) apart = apart && o.r_ref.normalized().cross(r).norm() > 0.1;
      if (!apart) continue;
      // unnormalised inputs of any length: the functions normalise
      obs.push_back({(A * r) * (0.1 + 10.0 * u01(g)), r * (0.1 + 10.0 * u01(g)), std::pow(10.0, -3.0 + 1.0 * u01(g))});
    }
    const AttitudeEstimate t = triad(obs[0], obs[1]);
    const AttitudeEstimate qu = quest(obs);
    const AttitudeEstimate qm = q_method(obs);
    worst[0] = std::max(worst[0], angle_between(t.q_br, q));
    worst[1] = std::max(worst[1], angle_between(qu.q_br, q));
    worst[2] = std::max(worst[2], angle_between(qm.q_br, q));
    ASSERT_LT(angle_between(qu.q_br, qm.q_br), 1e-12) << "case " << c;
    ASSERT_LT(angle_between(t.q_br, qm.q_br), 1e-12) << "case " << c;
    EXPECT_GE(qu.q_br.scalar(), 0.0);
    EXPECT_LT(qu.loss, 1e-24) << "case " << c;  // the loss of a perfect fit: rounding only
  }
  std::printf("noise-free, worst angle to the truth [rad]: triad %.2e quest %.2e q-method %.2e\n", worst[0],
              worst[1], worst[2]);
  for (double w : worst) EXPECT_LT(w, 1e-12);
}

TEST(Wahba, QuestLossIsDavenportsEigenvalueGap) {
  // with noise: L = lambda_0 - lambda_max; the q-method's estimate must have the smallest loss
  // among small perturbations of it (its optimality), and QUEST's the same loss to 1e-15.
  std::mt19937_64 g(7);
  for (int c = 0; c < 200; ++c) {
    const Quaternion q = random_rotation(g);
    std::vector<VectorObservation> obs;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d r = gaussian3(g).normalized();
      obs.push_back({q.matrix() * r + 0.02 * gaussian3(g), r, 0.01 * (i + 1)});
    }
    const AttitudeEstimate qm = q_method(obs);
    const AttitudeEstimate qu = quest(obs);
    EXPECT_NEAR(qu.loss, qm.loss, 1e-15);
    EXPECT_LT(angle_between(qu.q_br, qm.q_br), 1e-9);  // noisy: lambda_max's separation bounds it
    for (int k = 0; k < 6; ++k) {
      const Quaternion nudged = Quaternion::from_axis_angle(gaussian3(g), 1e-4) * qm.q_br;
      double L = 0.0;
      double total = 0.0;
      for (const auto& o : obs) total += 1.0 / (o.sigma_rad * o.sigma_rad);
      for (const auto& o : obs)
        L += 0.5 / (o.sigma_rad * o.sigma_rad * total) *
             (o.b_body.normalized() - nudged.matrix() * o.r_ref.normalized()).squaredNorm();
      EXPECT_GT(L, qm.loss);
    }
  }
}

// b = A r + noise perpendicular to A r with sigma per axis, normalised: QUEST's measurement model
VectorObservation noisy(const Eigen::Matrix3d& A, const Eigen::Vector3d& r, double sigma, std::mt19937_64& g) {
  const Eigen::Vector3d b0 = A * r;
  Eigen::Vector3d e = sigma * gaussian3(g);
  e -= e.dot(b0) * b0;
  return {(b0 + e).normalized(), r, sigma};
}

// The sample covariance of N errors against a predicted P: the summed NEES against chi-square
// with 3N degrees of freedom, and the variance along each of P's principal axes against
// chi-square with N, both two-sided at 99.9 % (z = 3.2905); the trials are seeded, so a pass
// is repeatable, and the bounds are what N trials can tell (about +-4.6 % on a variance).
void expect_consistent(const std::vector<Eigen::Vector3d>& err, const Eigen::Matrix3d& P, const char* what) {
  const double N = static_cast<double>(err.size());
  const Eigen::Matrix3d Pinv = P.inverse();
  double nees = 0.0;
  for (const auto& e : err) nees += e.dot(Pinv * e);
  const double z = 3.2905;
  EXPECT_GT(nees, chi2_quantile(3.0 * N, -z)) << what;
  EXPECT_LT(nees, chi2_quantile(3.0 * N, z)) << what;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(P);
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d axis = es.eigenvectors().col(k);
    double s = 0.0;
    for (const auto& e : err) s += std::pow(e.dot(axis), 2);
    const double ratio = s / es.eigenvalues()[k];  // ~ chi-square(N)
    EXPECT_GT(ratio, chi2_quantile(N, -z)) << what << " axis " << k;
    EXPECT_LT(ratio, chi2_quantile(N, z)) << what << " axis " << k;
    std::printf("%s: axis %d, sample/predicted variance %.4f (bounds %.4f..%.4f)\n", what, k, ratio / N,
                chi2_quantile(N, -z) / N, chi2_quantile(N, z) / N);
  }
  std::printf("%s: mean NEES %.4f (3 expected; bounds %.4f..%.4f)\n", what, nees / N, chi2_quantile(3 * N, -z) / N,
              chi2_quantile(3 * N, z) / N);
}

TEST(Wahba, CovariancesMatchTenThousandNoisyTrials) {
  // one geometry (three directions 40 and 75 deg apart, sigmas 1, 3 and 6 mrad: small enough
  // that the first-order model holds to ~sigma = 0.6 % of a variance), 10 000 noise draws
  std::mt19937_64 g(99);
  const Quaternion q = random_rotation(g);
  const Eigen::Matrix3d A = q.matrix();
  const Eigen::Vector3d r1(1.0, 0.0, 0.0);
  const Eigen::Vector3d r2(std::cos(0.7), std::sin(0.7), 0.0);
  const Eigen::Vector3d r3(std::cos(1.3), 0.2, std::sin(1.3));
  const double s[3] = {1e-3, 3e-3, 6e-3};
  std::vector<Eigen::Vector3d> e_quest, e_triad;
  Eigen::Matrix3d P_quest = Eigen::Matrix3d::Zero(), P_triad = Eigen::Matrix3d::Zero();
  const int N = 10000;
  for (int t = 0; t < N; ++t) {
    const std::vector<VectorObservation> obs = {noisy(A, r1, s[0], g), noisy(A, r2, s[1], g), noisy(A, r3, s[2], g)};
    const AttitudeEstimate qu = quest(obs);
    const AttitudeEstimate tr = triad(obs[0], obs[1]);
    // A_est = (1 - [dtheta]x) A_true to first order: dtheta = 2 vec(q_est q_true^-1)
    e_quest.push_back(2.0 * (qu.q_br * q.conjugate()).canonical().vec());
    e_triad.push_back(2.0 * (tr.q_br * q.conjugate()).canonical().vec());
    P_quest += qu.P_rad2 / N;  // the estimate's own b's: the mean over the draws
    P_triad += tr.P_rad2 / N;
  }
  expect_consistent(e_quest, P_quest, "quest");
  expect_consistent(e_triad, P_triad, "triad");
  // TRIAD ignores the third vector and the second's along-plane error: never better than QUEST
  EXPECT_GT(P_triad.trace(), P_quest.trace());
}

TEST(Wahba, BadInputIsRefusedNamingTheObservation) {
  const Eigen::Vector3d x(1.0, 0.0, 0.0), y(0.0, 1.0, 0.0);
  const VectorObservation good{x, x, 1e-3};
  const VectorObservation other{y, y, 1e-3};
  test::expect_error([&] { (void)quest(std::vector<VectorObservation>{good}); }, "two or more vector observations, got 1");
  test::expect_error([&] { (void)quest(std::vector<VectorObservation>{}); }, "got 0");
  test::expect_error([&] { (void)triad(good, {Eigen::Vector3d::Zero(), y, 1e-3}); }, {"observation 1", "b_body is zero"});
  test::expect_error([&] { (void)triad({x, Eigen::Vector3d(0.0, std::numeric_limits<double>::quiet_NaN(), 0.0), 1e-3}, other); },
                     {"observation 0", "r_ref is not finite"});
  for (double bad : {0.0, -1e-3, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()})
    test::expect_error([&] { (void)q_method(std::vector<VectorObservation>{good, {y, y, bad}}); },
                       {"observation 1", "sigma_rad", "is not positive"});
  // parallel and antiparallel directions determine no rotation about them
  test::expect_error([&] { (void)triad(good, {2.0 * x, x, 1e-3}); }, {"parallel", "b_body", "two independent directions"});
  test::expect_error([&] { (void)triad(good, {-x, -x, 1e-3}); }, "parallel");
  test::expect_error([&] { (void)quest(std::vector<VectorObservation>{good, {x, y, 1e-3}}); }, {"parallel", "b_body"});
  test::expect_error([&] { (void)quest(std::vector<VectorObservation>{good, {y, x, 1e-3}}); }, {"parallel", "r_ref"});
  const Eigen::Vector3d nearly(1.0, 1e-8, 0.0);
  test::expect_error([&] { (void)quest(std::vector<VectorObservation>{good, {nearly, nearly, 1e-3}, {-x, -x, 1e-3}}); },
                     "parallel");
  test::expect_error([&] { (void)wahba_covariance(std::vector<VectorObservation>{good, good}); }, "parallel");
  // just apart enough: accepted
  const Eigen::Vector3d apart(1.0, 1e-5, 0.0);
  EXPECT_NO_THROW((void)quest(std::vector<VectorObservation>{good, {apart, apart, 1e-3}}));
}

}  // namespace
}  // namespace magadcs::determination
