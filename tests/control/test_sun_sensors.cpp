// Coarse Sun sensors (control/sun_sensors.hpp). References: the true Sun direction of
// noise-free cases; the first-order covariance against the scatter of 10 000 noisy trials
// (chi-square with 2 degrees of freedom per trial); the geometry of what a face can see.
#include "magadcs/control/sun_sensors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "support.hpp"

namespace magadcs::control {
namespace {

SunSensorSpec six_faces(double fov_deg = 90.0) {
  SunSensorSpec s;
  for (int i = 0; i < 3; ++i)
    for (double sign : {1.0, -1.0}) {
      SunDetector d;
      d.normal_body = Eigen::Vector3d::Unit(i) * sign;
      d.fov_half_angle_rad = fov_deg * std::numbers::pi / 180.0;
      s.detectors.push_back(d);
    }
  return s;
}

TEST(SunSensors, NoiseFreeDirectionIsTheSun) {
  // six cosine detectors on a cube's faces, and a 60-deg field of view that leaves some
  // directions undetermined: a direction, where there is one, is the Sun's to rounding (1e-14
  // rad: a 3x3 solve of a well-conditioned system); where there is none, the geometry says so
  std::mt19937_64 g(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (double fov : {90.0, 60.0}) {
    SunSensors css(six_faces(fov), 1);
    int found = 0;
    for (int c = 0; c < 2000; ++c) {
      const Eigen::Vector3d s = Eigen::Vector3d(n(g), n(g), n(g)).normalized();
      std::string why;
      const auto d = css.direction(css.read(s, 1.0), &why);
      // lit faces: those within the field of view; three are needed (one per axis)
      int lit = 0;
      for (int i = 0; i < 3; ++i) lit += std::abs(s[i]) >= std::cos(fov * std::numbers::pi / 180.0) && s[i] != 0.0;
      if (lit == 3) {
        ASSERT_TRUE(d.has_value()) << why;
        EXPECT_LT(std::acos(std::min(1.0, d->s_body.dot(s))), 1e-7);  // acos near 1: 1e-14 rad in angle is 1e-7 here
        EXPECT_LT((d->s_body - s).norm(), 1e-14);
        EXPECT_EQ(d->lit, 3);
        EXPECT_EQ(d->sigma_rad, 0.0);
        ++found;
      } else {
        EXPECT_FALSE(d.has_value());
        EXPECT_NE(why.find("not determined"), std::string::npos) << why;
      }
    }
    std::printf("fov %.0f deg: direction in %d of 2000 random Sun directions\n", fov, found);
    if (fov == 90.0) {
      EXPECT_EQ(found, 2000);
    }
    // at 60 deg, a face sees the Sun where |s_i| >= 0.5: all three only in the corners of the
    // sphere, here a minority
    if (fov == 60.0) {
      EXPECT_LT(found, 2000 / 2);
    }
  }
}

TEST(SunSensors, CovarianceMatchesNoisyTrials) {
  // the Sun along (1, 1, 1): three faces at cos = 0.577, N^T N = 1, so the predicted covariance
  // is isotropic about s with sigma_dir = sigma / |s| = sigma (|v| = 1): each trial's squared
  // angle error over sigma_dir^2 is chi-square(2); their sum over 10 000 trials is
  // chi-square(20 000), whose two-sided 99.9 % band is +-3.29 sqrt(40 000) = +-3.3 %
  SunSensorSpec spec = six_faces();
  spec.noise_sigma = 0.005;
  spec.threshold = 0.05;
  SunSensors css(spec, 9);
  const Eigen::Vector3d s = Eigen::Vector3d::Ones().normalized();
  double sum = 0.0, sigma = 0.0;
  const int N = 10000;
  for (int t = 0; t < N; ++t) {
    const auto d = css.direction(css.read(s, 1.0));
    ASSERT_TRUE(d.has_value());
    const double a = std::acos(std::min(1.0, d->s_body.dot(s)));
    sigma = d->sigma_rad;
    sum += a * a / (sigma * sigma);
  }
  std::printf("noisy: mean squared angle / sigma^2 = %.4f (2 expected), sigma %.3e rad\n", sum / N, sigma);
  EXPECT_NEAR(sum / (2.0 * N), 1.0, 0.033 + 0.01);  // + 1 %: the first-order model at sigma = 0.005
  EXPECT_NEAR(sigma, spec.noise_sigma, 0.05 * spec.noise_sigma);  // sigma/|v| with |v| ~ 1
}

TEST(SunSensors, EclipseAndPenumbra) {
  SunSensorSpec spec = six_faces();
  spec.noise_sigma = 0.002;
  spec.threshold = 0.02;  // 10 sigma: noise alone never counts as light
  SunSensors css(spec, 4);
  const Eigen::Vector3d s = Eigen::Vector3d(0.3, -0.8, 0.5).normalized();
  std::string why;
  EXPECT_FALSE(css.direction(css.read(s, 0.0), &why).has_value());
  EXPECT_NE(why.find("eclipse"), std::string::npos) << why;
  for (double y : css.read(s, 0.0)) EXPECT_LT(y, spec.threshold);
  // half the disc: half the signal, the same direction, twice the angular noise
  const auto full = css.direction(css.read(s, 1.0));
  const auto half = css.direction(css.read(s, 0.5));
  ASSERT_TRUE(full && half);
  EXPECT_LT(std::acos(std::min(1.0, half->s_body.dot(s))), 10.0 * half->sigma_rad);
  // sigma scales as 1/|v|, and |v| carries noise of sigma/f relative (0.4 % at half the
  // disc): 2 to within 3 of those on both runs
  EXPECT_NEAR(half->sigma_rad / full->sigma_rad, 2.0, 2.0 * 3.0 * (0.002 / 0.5 + 0.002));
}

TEST(SunSensors, BadInputIsRefusedAtItsKey) {
  SunSensorSpec s = six_faces();
  s.detectors[2].normal_body = Eigen::Vector3d::Zero();
  test::expect_error([&] { validate(s); }, {"sun_sensors.detectors[2].normal", "non-zero"});
  s = six_faces();
  s.detectors[4].fov_half_angle_rad = 0.0;
  test::expect_error([&] { validate(s); }, {"sun_sensors.detectors[4].fov_half_angle", "no field of view"});
  s.detectors[4].fov_half_angle_rad = 1.6;
  test::expect_error([&] { validate(s); }, "(0, 90] deg");
  s = six_faces();
  s.detectors[0].scale_error = -1.0;
  test::expect_error([&] { validate(s); }, "detectors[0].scale_error");
  s = six_faces();
  s.noise_sigma = -0.01;
  test::expect_error([&] { validate(s); }, {"sun_sensors.noise_sigma", "must be >= 0"});
  s.noise_sigma = 0.0;
  s.threshold = std::nan("");
  test::expect_error([&] { validate(s); }, "sun_sensors.threshold");
  test::expect_error([&] { validate(SunSensorSpec{}); }, "at least one detector");
  SunSensors css(six_faces(), 1);
  test::expect_error([&] { (void)css.read(Eigen::Vector3d::Zero(), 1.0); }, "zero or not finite");
  test::expect_error([&] { (void)css.read(Eigen::Vector3d::UnitX(), 1.5); }, "Sun fraction");
  test::expect_error([&] { (void)css.direction({0.1, 0.2}); }, "2 readings for 6 detectors");
}

}  // namespace
}  // namespace magadcs::control
