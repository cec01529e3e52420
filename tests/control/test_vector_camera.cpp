// The Sun and horizon camera (control/vector_camera.hpp). References: the geometry of the
// field of view (the Sun inside the cone; the Earth's limb, a circle of angular radius
// asin(R_E / r) about nadir, crossing it), checked at random and at the edges; the noise
// against chi-square with 2 degrees of freedom per reading.
#include "magadcs/control/vector_camera.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

#include "support.hpp"

namespace magadcs::control {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(VectorCamera, SeesWhatItsFieldOfViewHolds) {
  VectorCameraSpec spec;  // HokieSat: 67 deg full angle along +z
  VectorCamera cam(spec, 1);
  const double r = 6378137.0 + 380e3;
  const double rho = std::asin(6378137.0 / r);  // 70.6 deg at 380 km
  const double a = spec.fov_half_angle_rad;
  // the Sun just inside and just outside the cone, lit and in umbra
  const auto dir = [](double off) { return Eigen::Vector3d(std::sin(off), 0.0, std::cos(off)); };
  const Eigen::Vector3d far_nadir = -Eigen::Vector3d::UnitZ();  // Earth behind: limb 180-70.6 deg away
  EXPECT_TRUE(cam.read(dir(a - 1e-9), far_nadir, r, 1.0).sun_body.has_value());
  EXPECT_FALSE(cam.read(dir(a + 1e-9), far_nadir, r, 1.0).sun_body.has_value());
  EXPECT_FALSE(cam.read(dir(0.0), far_nadir, r, 0.0).sun_body.has_value());   // umbra
  EXPECT_TRUE(cam.read(dir(0.0), far_nadir, r, 0.3).sun_body.has_value());    // penumbra
  EXPECT_FALSE(cam.read(dir(0.0), far_nadir, r, 1.0).nadir_body.has_value()); // limb at 109 deg
  // nadir: the limb at rho from it must cross the cone, |angle(c, d) - rho| <= alpha
  for (double off : {rho - a + 1e-9, rho, rho + a - 1e-9}) EXPECT_TRUE(cam.read(dir(1.0), dir(off), r, 1.0).nadir_body) << off;
  for (double off : {rho - a - 1e-9, rho + a + 1e-9}) EXPECT_FALSE(cam.read(dir(1.0), dir(off), r, 1.0).nadir_body) << off;
  // looking straight down from 380 km the cone (33.5 deg) lies inside the Earth's disc (70.6):
  // no horizon, no nadir
  EXPECT_FALSE(cam.read(dir(1.0), dir(0.0), r, 1.0).nadir_body.has_value());
  // noise-free, a vector seen is the true one
  const auto seen = cam.read(dir(0.2), dir(rho), r, 1.0);
  ASSERT_TRUE(seen.sun_body && seen.nadir_body);
  EXPECT_LT((*seen.sun_body - dir(0.2)).norm(), 1e-15);
  EXPECT_LT((*seen.nadir_body - dir(rho)).norm(), 1e-15);
}

TEST(VectorCamera, NoiseIsPerpendicularWithItsSigma) {
  // 10 000 readings: the squared angle over sigma^2 is chi-square(2); its mean's two-sided
  // 99.9 % band at this count is +-3.3 %; sigma 1 mrad keeps the first-order model to 0.1 %
  VectorCameraSpec spec;
  spec.sun_sigma_rad = 1e-3;
  spec.nadir_sigma_rad = 3e-3;
  VectorCamera cam(spec, 5);
  const double r = 6378137.0 + 500e3;
  const double rho = std::asin(6378137.0 / r);
  const Eigen::Vector3d s = Eigen::Vector3d(0.1, 0.2, 1.0).normalized();
  const Eigen::Vector3d d = Eigen::Vector3d(std::sin(rho), 0.0, std::cos(rho));
  double sum_s = 0.0, sum_d = 0.0;
  const int N = 10000;
  for (int k = 0; k < N; ++k) {
    const CameraReading c = cam.read(s, d, r, 1.0);
    ASSERT_TRUE(c.sun_body && c.nadir_body);
    EXPECT_NEAR(c.sun_body->norm(), 1.0, 1e-15);
    sum_s += std::pow(std::atan2(c.sun_body->cross(s).norm(), c.sun_body->dot(s)) / spec.sun_sigma_rad, 2);
    sum_d += std::pow(std::atan2(c.nadir_body->cross(d).norm(), c.nadir_body->dot(d)) / spec.nadir_sigma_rad, 2);
  }
  std::printf("camera noise: mean squared angle / sigma^2 Sun %.4f, nadir %.4f (2 expected)\n", sum_s / N, sum_d / N);
  EXPECT_NEAR(sum_s / (2.0 * N), 1.0, 0.034);
  EXPECT_NEAR(sum_d / (2.0 * N), 1.0, 0.034);
}

TEST(VectorCamera, BadInputIsRefusedAtItsKey) {
  VectorCameraSpec s;
  s.fov_half_angle_rad = 0.0;
  test::expect_error([&] { validate(s); }, {"camera.fov_half_angle", "no field of view"});
  s = VectorCameraSpec{};
  s.boresight_body = Eigen::Vector3d::Zero();
  test::expect_error([&] { validate(s); }, "camera.boresight");
  s = VectorCameraSpec{};
  s.nadir_sigma_rad = -1e-3;
  test::expect_error([&] { validate(s); }, {"camera.nadir_sigma", "must be >= 0"});
  VectorCamera cam(VectorCameraSpec{}, 1);
  test::expect_error([&] { (void)cam.read(Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ(), 6e6, 1.0); },
                     "not above the Earth's surface");
  test::expect_error([&] { (void)cam.read(Eigen::Vector3d::Zero(), -Eigen::Vector3d::UnitZ(), 7e6, 1.0); }, "zero");
  test::expect_error([&] { (void)cam.read(Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ(), 7e6, -0.1); },
                     "Sun fraction");
}

}  // namespace
}  // namespace magadcs::control
