// The rate gyro (control/gyro.hpp). References: the Allan variance of angle and rate random
// walk, sigma_v^2 / tau + sigma_u^2 tau / 3 (IEEE Std 952-1997, annex C), against the overlapping
// Allan variance of a long record; the misalignment through the thesis's own eq. 3.24
// (Quaternion::matrix), independent of the Eigen path the sensor uses.
#include "magadcs/control/gyro.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "magadcs/attitude/quaternion.hpp"
#include "support.hpp"

namespace magadcs::control {
namespace {

TEST(Gyro, AllanVarianceOfItsRandomWalks) {
  // 2^20 readings at 1 s of a body at rest: MEMS-like sigma_v = 2e-4 rad/s^(1/2) and
  // sigma_u = 3e-6 rad/s^(3/2), whose terms cross at tau = sqrt(3) sigma_v / sigma_u = 115 s.
  // The overlapping estimate at tau = m dt from N samples scatters by about
  // sqrt(2 / (N/m)) relative (fewer independent clusters at long tau); bound 4 of those.
  GyroSpec s;
  s.angle_random_walk_rad_rts = 2e-4;
  s.rate_random_walk_rad_s_rts = 3e-6;
  s.sample_period_s = 1.0;
  Gyro g(s, 42);
  const int N = 1 << 20;
  std::vector<double> theta(N + 1, 0.0);  // the integrated angle of axis 2 [rad]
  for (int k = 0; k < N; ++k) theta[k + 1] = theta[k] + g.read(k * 1.0, Eigen::Vector3d::Zero())[1] * 1.0;
  for (int m : {1, 4, 16, 64, 256, 1024}) {
    const double tau = m * 1.0;
    double sum = 0.0;
    const int terms = N + 1 - 2 * m;
    for (int k = 0; k < terms; ++k) sum += std::pow(theta[k + 2 * m] - 2.0 * theta[k + m] + theta[k], 2);
    const double avar = sum / (2.0 * tau * tau * terms);
    const double want = s.angle_random_walk_rad_rts * s.angle_random_walk_rad_rts / tau +
                        s.rate_random_walk_rad_s_rts * s.rate_random_walk_rad_s_rts * tau / 3.0;
    const double tol = 4.0 * std::sqrt(2.0 / (static_cast<double>(N) / m));
    std::printf("tau %5.0f s: Allan variance %.4e, IEEE 952 %.4e, ratio %.4f (bound +-%.3f)\n", tau, avar, want,
                avar / want, tol);
    EXPECT_NEAR(avar / want, 1.0, tol) << "tau " << tau;
  }
}

TEST(Gyro, ScaleMisalignmentBiasSaturationQuantum) {
  GyroSpec s;
  s.sample_period_s = 0.1;
  s.bias_radps = Eigen::Vector3d(1e-3, -2e-3, 5e-4);
  s.scale_factor = Eigen::Vector3d(0.01, -0.02, 0.005);
  s.misalignment_rad = Eigen::Vector3d(2e-3, -1e-3, 4e-3);
  Gyro g(s, 1);
  const Eigen::Vector3d w(0.05, -0.1, 0.02);
  // eq. 3.24's matrix of the rotation by phi maps body components to the sensor's
  const Eigen::Matrix3d R_sb = Quaternion::from_axis_angle(s.misalignment_rad, s.misalignment_rad.norm()).matrix();
  const Eigen::Vector3d want = (Eigen::Vector3d::Ones() + s.scale_factor).asDiagonal() * R_sb * (w + s.bias_radps);
  // the two matrices are built along different paths: a few eps of rounding apart
  EXPECT_LT((g.read(0.0, w) - want).norm(), 4e-16 * want.norm());
  EXPECT_LT((g.read(0.1, w) - want).norm(), 4e-16 * want.norm());  // no walk: the bias stays
  // QRS11-like range 10 deg/s (0.1745 rad/s) and a 1e-4 rad/s LSB
  s = GyroSpec{};
  s.sample_period_s = 0.1;
  s.range_radps = 0.1745;
  s.quantum_radps = 1e-4;
  Gyro q(s, 1);
  const Eigen::Vector3d y = q.read(0.0, Eigen::Vector3d(0.3, -0.5, 0.012345));
  EXPECT_DOUBLE_EQ(y[0], 0.1745);
  EXPECT_DOUBLE_EQ(y[1], -0.1745);
  EXPECT_NEAR(y[2], 0.0123, 1e-15);
}

TEST(Gyro, TheBiasWalksAndTheSeedFixesIt) {
  GyroSpec s;
  s.sample_period_s = 1.0;
  s.rate_random_walk_rad_s_rts = 1e-5;
  s.angle_random_walk_rad_rts = 1e-4;
  Gyro a(s, 7), b(s, 7), c(s, 8);
  bool differs = false;
  for (int k = 0; k < 100; ++k) {
    const Eigen::Vector3d ya = a.read(k, Eigen::Vector3d::Zero());
    EXPECT_EQ(ya, b.read(k, Eigen::Vector3d::Zero()));
    differs = differs || ya != c.read(k, Eigen::Vector3d::Zero());
  }
  EXPECT_TRUE(differs);
  // 10 000 s of walk: the bias's spread sigma_u sqrt(t) = 1e-3 rad/s; 4000 gyros' final biases
  std::vector<double> finals;
  for (int i = 0; i < 4000; ++i) {
    Gyro w(s, 1000 + i);
    for (int k = 0; k <= 100; ++k) (void)w.read(100.0 * k, Eigen::Vector3d::Zero());
    finals.push_back(w.bias_radps()[0]);
  }
  double var = 0.0;
  for (double x : finals) var += x * x / static_cast<double>(finals.size());
  // the sample variance of 4000 normals: relative sigma sqrt(2/4000) = 2.2 %; bound 4 of those
  EXPECT_NEAR(var / 1e-6, 1.0, 0.09);
}

TEST(Gyro, BadInputIsRefusedAtItsKey) {
  const auto with = [](auto edit) {
    GyroSpec s;
    s.sample_period_s = 1.0;
    edit(s);
    return s;
  };
  test::expect_error([&] { validate(with([](GyroSpec& s) { s.angle_random_walk_rad_rts = -1e-4; })); },
                     {"gyro.angle_random_walk", "must be >= 0"});
  test::expect_error([&] { validate(with([](GyroSpec& s) { s.rate_random_walk_rad_s_rts = std::nan(""); })); },
                     "gyro.rate_random_walk");
  test::expect_error([&] { validate(with([](GyroSpec& s) { s.sample_period_s = 0.0; })); },
                     {"gyro.sample_period_s", "must be positive"});
  test::expect_error([&] { validate(with([](GyroSpec& s) { s.range_radps = 0.0; })); }, "gyro.range");
  test::expect_error([&] { validate(with([](GyroSpec& s) { s.scale_factor.x() = -1.0; })); }, "gyro.scale_factor");
  test::expect_error([&] { validate(with([](GyroSpec& s) { s.misalignment_rad.z() = 0.6; })); }, "gyro.misalignment");
  test::expect_error([&] { validate(with([](GyroSpec& s) { s.quantum_radps = -1.0; })); }, "gyro.quantum");
  test::expect_error(
      [&] { validate(with([](GyroSpec& s) { s.bias_radps.y() = std::numeric_limits<double>::infinity(); })); },
      "gyro.bias");
  Gyro g(with([](GyroSpec&) {}), 1);
  (void)g.read(5.0, Eigen::Vector3d::Zero());
  test::expect_error([&] { (void)g.read(5.0, Eigen::Vector3d::Zero()); }, "not after its last reading");
  test::expect_error([&] { (void)g.read(6.0, Eigen::Vector3d(0.0, std::nan(""), 0.0)); }, "non-finite");
}

}  // namespace
}  // namespace magadcs::control
