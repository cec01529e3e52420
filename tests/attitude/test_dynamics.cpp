#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "magadcs/attitude/dynamics.hpp"
#include "magadcs/error.hpp"
#include "support.hpp"

namespace magadcs {
namespace {

TEST(Inertia, BadMatricesAreErrors) {
  Eigen::Matrix3d asym = Eigen::Matrix3d::Identity();
  asym(0, 1) = 0.1;
  test::expect_error([&] { Inertia{asym}; }, "inertia matrix is not symmetric");
  test::expect_error([&] { Inertia::diagonal(1, 1, -1); }, "inertia matrix is not positive definite");
  test::expect_error([&] { Inertia::diagonal(1, 1, 0); }, "inertia matrix is not positive definite");
  test::expect_error([&] { Inertia::diagonal(1, 1, 2.5); }, "triangle");  // 1 + 1 < 2.5: triangle inequality
  test::expect_error([&] { Inertia{Eigen::Matrix3d::Zero()}; }, "inertia matrix is zero");
  test::expect_error([&] { Inertia{Eigen::Matrix3d::Constant(NAN)}; }, "inertia matrix is not finite");
  EXPECT_NO_THROW(Inertia::diagonal(1, 1, 2));  // a flat plate: J1 + J2 = J3
}

// Euler's equations: the full-matrix form (eq. 3.34) equals the principal-axis form (eq. 3.35)
// after rotating into principal axes; torque-free, d/dt (I w) = -w x (I w).
TEST(Dynamics, FullMatrixEqualsPrincipalAxes) {
  const Eigen::Matrix3d Rp = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d J(1.0, 1.4, 0.6);
  const Inertia full(Rp * J.asDiagonal() * Rp.transpose());
  const Inertia principal = Inertia::diagonal(J.x(), J.y(), J.z());
  const Eigen::Vector3d w(0.1, -0.2, 0.3), g(1e-5, 2e-5, -3e-5);
  const Eigen::Vector3d a_full = angular_acceleration(full, w, g);
  const Eigen::Vector3d a_pr = angular_acceleration(principal, Rp.transpose() * w, Rp.transpose() * g);
  EXPECT_LT((Rp.transpose() * a_full - a_pr).norm(), 1e-15);
  EXPECT_FALSE(full.is_diagonal());
  EXPECT_TRUE(principal.is_diagonal());
}

// Gravity gradient (eq. 3.43): zero when a principal axis points to nadir; for a small pitch
// rotation t about o2 the torque is -3 w^2 (I1 - I3) t about the pitch axis (restoring when
// I1 > I3, sec. 5.1.3).
TEST(Dynamics, GravityGradientTorque) {
  const Inertia I = Inertia::diagonal(1.0, 1.4, 0.6);
  const double w2 = 1.2e-6;
  EXPECT_LT(gravity_gradient_torque(I, {0, 0, 1}, w2).norm(), 1e-30);
  const double t = 1e-4;
  const Eigen::Vector3d o3(-std::sin(t), 0.0, std::cos(t));  // nadir seen from a body pitched by +t
  const Eigen::Vector3d g = gravity_gradient_torque(I, o3, w2);
  EXPECT_NEAR(g.y(), -3 * w2 * (1.0 - 0.6) * t, 1e-15);
  EXPECT_NEAR(g.x(), 0.0, 1e-20);
  const Eigen::Vector3d m(0.1, 0.2, 0.3), b(2e-5, -1e-5, 3e-5);
  EXPECT_LT((magnetic_torque(m, b) - m.cross(b)).norm(), 1e-14 * m.cross(b).norm());  // rounding only
}

}  // namespace
}  // namespace magadcs
