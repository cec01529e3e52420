// The multiplicative EKF (determination/mekf.hpp). References: eq. 3.42 integrated by RK4 in
// fine steps for the attitude propagation; the matrix exponential of the error dynamics
// (Eigen's MatrixFunctions) and Van Loan's integral for the covariance propagation; and, for
// the filter as a whole, its consistency over a Monte Carlo of a synthetic truth drawn from
// the model the filter assumes (the normalised estimation error squared against chi-square).
#include "magadcs/determination/mekf.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "support.hpp"

namespace magadcs::determination {
namespace {

Eigen::Vector3d gaussian3(std::mt19937_64& g) {
  std::normal_distribution<double> n(0.0, 1.0);
  return {n(g), n(g), n(g)};
}

// Wilson-Hilferty, as in test_wahba.cpp: relative error below 1e-3 at k >= 100
double chi2_quantile(double k, double z) {
  const double h = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - h + z * std::sqrt(h), 3.0);
}

TEST(Mekf, AttitudePropagationIsTheKinematicsOfEq342) {
  // RK4 on eq. 3.42 with 1000 steps over 2 s: its truncation, (|w| h)^5 a step, is below 1e-18;
  // its rounding, about one eps a step, ~2e-13. Bound 1e-12 rad (a sign or factor slip in the
  // propagation would show as 1e-1)
  std::mt19937_64 g(5);
  for (int c = 0; c < 50; ++c) {
    const Quaternion q0 = Quaternion(gaussian3(g).x(), gaussian3(g).y(), gaussian3(g).z(), 1.0).normalized();
    const Eigen::Vector3d w = gaussian3(g) * (c % 5 == 0 ? 1e-9 : 0.05);
    const double dt = 2.0;
    Eigen::Vector4d q = q0.coeffs();
    const int n = 1000;
    const double h = dt / n;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector4d k1 = quaternion_rate(q, w);
      const Eigen::Vector4d k2 = quaternion_rate(q + 0.5 * h * k1, w);
      const Eigen::Vector4d k3 = quaternion_rate(q + 0.5 * h * k2, w);
      const Eigen::Vector4d k4 = quaternion_rate(q + h * k3, w);
      q += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    const Quaternion exact = propagate_attitude(q0, w, dt);
    EXPECT_LT((Quaternion(q).normalized() * exact.conjugate()).angle_rad(), 1e-12) << c;
  }
}

TEST(Mekf, CovariancePropagationIsTheErrorDynamicsExponential) {
  // x' = F x + G eta, F = [ -[w]x  -1 ; 0 0 ], G = [ -1 0 ; 0 1 ]: Phi = expm(F dt) for any w;
  // Qd = int_0^dt expm(F s) G Q G^T expm(F s)^T ds (Van Loan 1978) exactly where w = 0, and
  // to O((|w| dt)^2) relative otherwise (the filter's Qd, Crassidis & Junkins).
  std::mt19937_64 g(11);
  for (double wscale : {0.0, 1e-6, 0.02, 0.3}) {
    const Eigen::Vector3d w_true = gaussian3(g) * wscale;
    const Eigen::Vector3d bias(1e-4, -2e-4, 5e-5);
    Matrix6d P0 = Matrix6d::Identity() * 1e-4;
    P0(0, 4) = P0(4, 0) = 2e-6;
    const GyroNoise noise{3e-4, 2e-6};
    Mekf f(Quaternion::identity(), bias, P0, noise);
    const double dt = 0.7;
    f.propagate(w_true + bias, dt);  // the rate the filter holds is w_true
    Matrix6d F = Matrix6d::Zero();
    F.topLeftCorner<3, 3>() = -skew(w_true);
    F.topRightCorner<3, 3>() = -Eigen::Matrix3d::Identity();
    const Matrix6d Phi = (F * dt).exp();
    // Van Loan: expm([ -F  GQG^T ; 0  F^T ] dt) = [ .  Phi^-1 Qd ; 0  Phi^T ]
    Matrix6d GQG = Matrix6d::Zero();
    GQG.topLeftCorner<3, 3>() = noise.sigma_v * noise.sigma_v * Eigen::Matrix3d::Identity();
    GQG.bottomRightCorner<3, 3>() = noise.sigma_u * noise.sigma_u * Eigen::Matrix3d::Identity();
    Eigen::Matrix<double, 12, 12> M = Eigen::Matrix<double, 12, 12>::Zero();
    M.topLeftCorner<6, 6>() = -F;
    M.topRightCorner<6, 6>() = GQG;
    M.bottomRightCorner<6, 6>() = F.transpose();
    const Eigen::Matrix<double, 12, 12> E = (M * dt).exp();
    const Matrix6d Qd = E.bottomRightCorner<6, 6>().transpose() * E.topRightCorner<6, 6>();
    const Matrix6d want = Phi * P0 * Phi.transpose() + Qd;
    const double rel = (f.P() - want).norm() / want.norm();
    const double Qrel = Qd.norm() / want.norm();
    // without process noise only Phi counts: exact to expm's own accuracy (1e-12 relative)
    Mekf quiet(Quaternion::identity(), bias, P0, GyroNoise{0.0, 0.0});
    quiet.propagate(w_true + bias, dt);
    const Matrix6d want_quiet = Phi * P0 * Phi.transpose();
    const double rel_quiet = (quiet.P() - want_quiet).norm() / want_quiet.norm();
    EXPECT_LT(rel_quiet, 1e-12) << "w " << wscale;
    // with it, the filter's Qd omits the rotation during the step: a relative error of order
    // (|w| dt)^2 of Qd's share of P (exact at w = 0)
    EXPECT_LT(rel, 1e-12 + Qrel * wscale * wscale * dt * dt) << "w " << wscale;
    std::printf("|w| %.0e rad/s: Phi P Phi^T vs expm %.1e, P vs expm + Van Loan %.1e relative (Qd share %.1e)\n",
                wscale, rel_quiet, rel, Qrel);
  }
}

// A synthetic truth drawn from the model the filter assumes: a body rate held over each gyro
// interval, the bias a random walk (sigma_u), the gyro the interval's mean of rate + bias plus
// white noise (sigma_v), two reference directions measured with QUEST's perpendicular noise.
struct FilterRun {
  std::vector<double> nees;        // per step
  Eigen::Matrix<double, 6, 1> final_error;
  Matrix6d final_P;
};

FilterRun run_filter(std::uint64_t seed, int steps, double dt, const GyroNoise& gyro, const Matrix6d& P0) {
  std::mt19937_64 g(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const Eigen::LLT<Matrix6d> L0(P0);
  Eigen::Matrix<double, 6, 1> z0;
  for (int i = 0; i < 6; ++i) z0[i] = n01(g);
  const Eigen::Matrix<double, 6, 1> e0 = L0.matrixL() * z0;
  Quaternion q = Quaternion(n01(g), n01(g), n01(g), n01(g)).normalized();
  Eigen::Vector3d b = e0.tail<3>();  // the true bias; the filter starts from 0
  // q_est = dq(-dtheta0) q_true: the filter's initial error is e0's attitude part
  const Eigen::Vector3d th0 = e0.head<3>();
  const Quaternion q_est0 = Quaternion::from_axis_angle(th0.norm() > 0 ? th0 : Eigen::Vector3d::UnitX(), -th0.norm()) * q;
  Mekf f(q_est0, Eigen::Vector3d::Zero(), P0, gyro);
  const Eigen::Vector3d sun = Eigen::Vector3d(1.0, 0.3, -0.2).normalized();
  const Eigen::Vector3d field = Eigen::Vector3d(-0.2, 0.5, 0.8).normalized();
  const int sub = 20;
  const double h = dt / sub;
  FilterRun out;
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    const Eigen::Vector3d w(0.02 * std::sin(1e-3 * t), 0.015 * std::cos(7e-4 * t), -0.001);
    Eigen::Vector3d bias_sum = Eigen::Vector3d::Zero();
    for (int j = 0; j < sub; ++j) {
      const Eigen::Vector3d b_next = b + gyro.sigma_u * std::sqrt(h) * gaussian3(g);
      bias_sum += 0.5 * (b + b_next) / sub;  // the interval's mean bias
      b = b_next;
    }
    const Eigen::Vector3d w_meas = w + bias_sum + gyro.sigma_v / std::sqrt(dt) * gaussian3(g);
    q = propagate_attitude(q, w, dt);
    f.propagate(w_meas, dt);
    for (auto [r, s] : {std::pair{sun, 2e-3}, std::pair{field, 8e-3}}) {
      const Eigen::Vector3d b0 = q.matrix() * r;
      Eigen::Vector3d e = s * gaussian3(g);
      e -= e.dot(b0) * b0;
      f.update({b0 + e, r, s});
    }
    const Eigen::Matrix<double, 6, 1> err = Mekf::error(q, b, f.q_br(), f.bias_radps());
    out.nees.push_back(err.dot(f.P().llt().solve(err)));
    out.final_error = err;
    out.final_P = f.P();
  }
  return out;
}

TEST(Mekf, ConsistentOverFiftyRuns) {
  // MEMS-class gyros (angle random walk 1e-4 rad/s^(1/2), 0.34 deg/sqrt(h); rate random walk
  // 1e-6 rad/s^(3/2)) at 1 Hz, a Sun sensor (2 mrad) and a magnetometer (8 mrad) each second,
  // 1500 s from 2 deg of attitude and 1e-3 rad/s (0.06 deg/s) of bias uncertainty. NEES averaged over the 50 runs at each step, against its two-sided 95 %
  // band chi-square(300)/50: a consistent filter is inside about 95 % of the time; the first-
  // order measurement model, the truncated Qd and the filter's linearisation make a fraction
  // of a percent of difference. Bound: 90 % of the steps inside, and the NEES over all steps
  // and runs within 5 % of its expectation 6 (its sampling spread here is under 1 %: 75 000
  // correlated values).
  const GyroNoise gyro{1e-4, 1e-6};
  Matrix6d P0 = Matrix6d::Zero();
  P0.topLeftCorner<3, 3>() = std::pow(2.0 * std::numbers::pi / 180.0, 2) * Eigen::Matrix3d::Identity();
  P0.bottomRightCorner<3, 3>() = std::pow(1e-3, 2) * Eigen::Matrix3d::Identity();
  const int runs = 50, steps = 1500;
  std::vector<FilterRun> all;
  for (int i = 0; i < runs; ++i) all.push_back(run_filter(1000 + i, steps, 1.0, gyro, P0));
  const double lo = chi2_quantile(6.0 * runs, -1.95996) / runs, hi = chi2_quantile(6.0 * runs, 1.95996) / runs;
  int inside = 0;
  double total = 0.0;
  for (int k = 0; k < steps; ++k) {
    double m = 0.0;
    for (const FilterRun& r : all) m += r.nees[k] / runs;
    total += m / steps;
    if (m >= lo && m <= hi) ++inside;
  }
  const double frac = static_cast<double>(inside) / steps;
  std::printf("NEES: %.1f %% of %d steps inside [%.3f, %.3f]; mean %.4f (6 expected)\n", 100.0 * frac, steps, lo, hi,
              total);
  EXPECT_GE(frac, 0.90);
  EXPECT_NEAR(total, 6.0, 0.3);
  // the bias: every run's final bias error within 3 sigma of its own covariance, per axis
  // (0.27 % of 150 axis-runs would be outside by chance: at most 2 allowed)
  int outside = 0;
  for (const FilterRun& r : all)
    for (int i = 3; i < 6; ++i)
      if (std::abs(r.final_error[i]) > 3.0 * std::sqrt(r.final_P(i, i))) ++outside;
  EXPECT_LE(outside, 2);
  // and it has converged: 3 sigma of the bias well below its initial 1e-3 rad/s
  EXPECT_LT(3.0 * std::sqrt(all[0].final_P(3, 3)), 1e-4);
}

TEST(Mekf, BadInputIsRefused) {
  const Matrix6d P0 = Matrix6d::Identity() * 1e-4;
  const GyroNoise gyro{1e-4, 1e-6};
  Matrix6d notpd = P0;
  notpd(2, 2) = -1e-4;
  test::expect_error([&] { Mekf(Quaternion::identity(), Eigen::Vector3d::Zero(), notpd, gyro); }, "not positive definite");
  Matrix6d asym = P0;
  asym(0, 1) = 1e-5;
  test::expect_error([&] { Mekf(Quaternion::identity(), Eigen::Vector3d::Zero(), asym, gyro); }, "not symmetric");
  Matrix6d nan = P0;
  nan(3, 3) = std::nan("");
  test::expect_error([&] { Mekf(Quaternion::identity(), Eigen::Vector3d::Zero(), nan, gyro); }, "not finite");
  test::expect_error([&] { Mekf(Quaternion::identity(), Eigen::Vector3d::Zero(), P0, {-1e-4, 1e-6}); },
                     {"sigma_v", "must be finite and >= 0"});
  test::expect_error([&] { Mekf(Quaternion::identity(), Eigen::Vector3d::Zero(), P0, {1e-4, std::numeric_limits<double>::infinity()}); }, "sigma_u");
  Mekf f(Quaternion::identity(), Eigen::Vector3d::Zero(), P0, gyro);
  test::expect_error([&] { f.propagate(Eigen::Vector3d::Zero(), 0.0); }, "time step 0 must be positive");
  test::expect_error([&] { f.propagate(Eigen::Vector3d(0.0, std::numeric_limits<double>::quiet_NaN(), 0.0), 1.0); }, "rate measurement is not finite");
  test::expect_error([&] { (void)f.update({Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 1e-3}); }, "zero");
  test::expect_error([&] { (void)f.update({Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitX(), 0.0}); },
                     "sigma_rad 0 must be positive");
  // a refused call leaves the filter as it was
  EXPECT_EQ(f.P(), P0);
}

}  // namespace
}  // namespace magadcs::determination
