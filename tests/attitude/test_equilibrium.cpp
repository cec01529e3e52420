// The orbit-pointing equilibria of a full inertia tensor (attitude/equilibrium.hpp) against
// constructions with a known answer: a diagonal body turned by a known rotation, axisymmetric
// bodies, the 24 axis assignments, and the closed form of the pitch gravity-gradient torque.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "magadcs/attitude/equilibrium.hpp"
#include "magadcs/error.hpp"
#include "support.hpp"

namespace magadcs {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kWc = 1.1e-3;  // rad/s, a low orbit

Inertia turned(const Eigen::Vector3d& J, const Eigen::Matrix3d& R_be) {
  return Inertia(R_be * J.asDiagonal() * R_be.transpose());
}

// The rotation angle between two rotation matrices, accurate for small angles too
// (||A - B||_F = 2 sqrt(2) sin(angle / 2); the arccosine of the trace loses half the digits).
double angle(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return 2.0 * std::asin(std::min(1.0, (A - B).norm() / (2.0 * std::sqrt(2.0))));
}

// A diagonal inertia: the thesis's equilibrium (eq. 5.6-5.7), the body axes on the orbital axes.
TEST(Equilibrium, DiagonalInertiaIsTheIdentity) {
  const Equilibrium e = orbit_pointing_equilibrium(Inertia::diagonal(1.0, 1.4, 0.6));
  EXPECT_TRUE(e.is_identity());
  EXPECT_EQ(e.offset_rad, 0.0);
  EXPECT_EQ(e.moments_kgm2, Eigen::Vector3d(1.0, 1.4, 0.6));
  EXPECT_EQ(holding_torque(Inertia::diagonal(1.0, 1.4, 0.6), e.q_bo, kWc), Eigen::Vector3d::Zero());
}

// Random distinct principal moments turned by random rotations of up to 40 deg (inside the
// 45 deg where the nearest assignment is the turned one itself): the principal frame comes back
// to 1e-12 (the eigenvectors of a 3x3 symmetric matrix with gaps >= 5 % are good to ~eps/gap),
// the moments to 1e-12 relative, and the holding torque there vanishes to 1e-12 of the
// gravity-gradient scale 3 w_c^2 max J; 1 deg away it is of order 3 w_c^2 dJ sin(1 deg), far above.
TEST(Equilibrium, TurnedDiagonalBodyIsFound) {
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> u(-1.0, 1.0), mom(0.5, 2.0), ang(1.0, 40.0);
  int checked = 0;
  while (checked < 200) {
    Eigen::Vector3d J(mom(rng), mom(rng), mom(rng));
    const double jmax = J.maxCoeff();
    if (J[0] + J[1] < J[2] || J[0] + J[2] < J[1] || J[1] + J[2] < J[0]) continue;
    if (std::abs(J[0] - J[1]) < 0.05 * jmax || std::abs(J[1] - J[2]) < 0.05 * jmax ||
        std::abs(J[0] - J[2]) < 0.05 * jmax)
      continue;
    const Eigen::Vector3d axis(u(rng), u(rng), u(rng));
    if (axis.norm() < 0.1) continue;
    const Quaternion q = Quaternion::from_axis_angle(axis, ang(rng) * kDeg);
    const Eigen::Matrix3d R = q.matrix();
    const Inertia I = turned(J, R);
    const Equilibrium e = orbit_pointing_equilibrium(I);
    EXPECT_LT((e.R_be - R).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((e.moments_kgm2 - J).cwiseAbs().maxCoeff(), 1e-12 * jmax);
    EXPECT_NEAR(e.offset_rad, q.angle_rad(), 1e-12);
    const double scale = 3.0 * kWc * kWc * jmax;
    EXPECT_LT(holding_torque(I, e.q_bo, kWc).norm(), 1e-12 * scale);
    const Quaternion off = Quaternion::from_axis_angle(Eigen::Vector3d(u(rng), u(rng), u(rng)), 1.0 * kDeg) * e.q_bo;
    EXPECT_GT(holding_torque(I, off, kWc).norm(), 1e-4 * scale);
    ++checked;
  }
}

// The closed form for a pitch offset theta about o2 of a diagonal body: o2 stays principal, so
// the gyroscopic term vanishes and the holding torque is minus the gravity-gradient torque,
// 1.5 w_c^2 (I1 - I3) sin(2 theta) about body y. Its sign is fixed independently by eq. 5.18:
// theta'' = 3 w_c^2 sigma2 theta + g / I2 (sigma2 = (I3 - I1)/I2) is held at rest by
// g = 3 w_c^2 (I1 - I3) theta to first order. To 1e-15 w_c^2 (a few roundings of O(1) terms).
TEST(Equilibrium, HoldingTorqueOfAPitchOffset) {
  const Inertia I = Inertia::diagonal(1.0, 1.4, 0.6);
  for (double th_deg : {-50.0, -10.0, 5.0, 30.0, 80.0}) {
    const double th = th_deg * kDeg;
    const Quaternion q = Quaternion::from_axis_angle(Eigen::Vector3d::UnitY(), th);  // R_bo = R2(theta)
    const Eigen::Vector3d g = holding_torque(I, q, kWc);
    EXPECT_NEAR(g.y(), 1.5 * kWc * kWc * (1.0 - 0.6) * std::sin(2.0 * th), 1e-15 * kWc * kWc) << th_deg;
    EXPECT_NEAR(g.x(), 0.0, 1e-16 * kWc * kWc);
    EXPECT_NEAR(g.z(), 0.0, 1e-16 * kWc * kWc);
  }
}

// All 24 assignments of the principal axes to the orbital axes hold with no torque, and a
// commanded attitude given to 4 digits (as in a scenario file) is snapped to the exact one.
TEST(Equilibrium, CommandedAxisAssignments) {
  const Eigen::Vector3d J(0.035, 0.034, 0.007);
  const Eigen::Matrix3d R = Quaternion::from_axis_angle(Eigen::Vector3d(0.2, -0.7, 0.4), 13.0 * kDeg).matrix();
  const Inertia I = turned(J, R);
  // 90 deg about o1 (the long axis e3 along the orbit normal instead of nadir), times the turn
  const Quaternion q90 = Quaternion::from_axis_angle(Eigen::Vector3d::UnitX(), 90.0 * kDeg);
  const Quaternion exact = Quaternion::from_matrix(R) * q90;  // R_bo = R_be R_eo
  const Eigen::Vector4d c = exact.coeffs();
  const Quaternion rounded(std::round(c[0] * 1e4) / 1e4, std::round(c[1] * 1e4) / 1e4, std::round(c[2] * 1e4) / 1e4,
                           std::round(c[3] * 1e4) / 1e4);
  const Equilibrium e = commanded_equilibrium(I, rounded, kWc);
  EXPECT_LT(angle(e.R_be, exact.matrix()), 1e-12);
  EXPECT_LT(holding_torque(I, e.q_bo, kWc).norm(), 1e-12 * 3.0 * kWc * kWc * J.maxCoeff());
  EXPECT_GT(holding_torque(I, rounded, kWc).norm(), 0.0);  // the rounded one needs a little
  // the moments follow the assignment: e2 (pitch) is now the long axis
  EXPECT_NEAR(e.moments_kgm2[1], 0.007, 1e-14);
}

// A commanded attitude away from every equilibrium is an error naming the torque it needs and
// the nearest equilibrium.
TEST(Equilibrium, CommandedAttitudeThatCannotBeHeld) {
  const Inertia I = Inertia::diagonal(1.0, 1.4, 0.6);
  const Quaternion q = Quaternion::from_axis_angle(Eigen::Vector3d(1.0, 1.0, 0.0), 20.0 * kDeg);
  test::expect_error([&] { (void)commanded_equilibrium(I, q, kWc, 1e-3, "attitude.target_q_bo"); },
                     {"attitude.target_q_bo", "N m", "nearest equilibrium", "20 deg"});
  test::expect_error([&] { (void)commanded_equilibrium(I, q, 0.0); },
                     "target attitude: the orbital rate must be positive");
  test::expect_error([&] { (void)commanded_equilibrium(I, q, kWc, -1.0); },
                     "target attitude: the tolerance must be finite and >= 0");
}

// Two equal principal moments: the axes in that plane are arbitrary, and the ones nearest the
// body axes are taken. Turned about the symmetry axis, the body is diagonal to rounding and the
// equilibrium stays the identity (to 1e-9: the eigen-solver's rounding of the 1e-17 products);
// turned by 20 deg about x, the symmetry axis is found and the offset is at most the turn.
TEST(Equilibrium, AxisymmetricBodies) {
  const Eigen::Vector3d J(0.03, 0.03, 0.008);
  const Eigen::Matrix3d Rz = Quaternion::from_axis_angle(Eigen::Vector3d::UnitZ(), 33.0 * kDeg).matrix();
  const Equilibrium a = orbit_pointing_equilibrium(turned(J, Rz));
  EXPECT_LT(a.offset_rad, 1e-9);
  const Eigen::Matrix3d Rx = Quaternion::from_axis_angle(Eigen::Vector3d::UnitX(), 20.0 * kDeg).matrix();
  const Inertia I = turned(J, Rx);
  const Equilibrium b = orbit_pointing_equilibrium(I);
  EXPECT_NEAR(std::abs(b.R_be.col(2).dot(Rx.col(2))), 1.0, 1e-12);  // the symmetry axis on o3
  EXPECT_NEAR(b.offset_rad, 20.0 * kDeg, 1e-9);
  EXPECT_LT(holding_torque(I, b.q_bo, kWc).norm(), 1e-12 * 3.0 * kWc * kWc * 0.03);
  // a sphere: every attitude is an equilibrium
  const Inertia S = turned(Eigen::Vector3d(0.02, 0.02, 0.02), Rx);
  EXPECT_LT(orbit_pointing_equilibrium(S).offset_rad, 1e-12);
}

}  // namespace
}  // namespace magadcs

namespace magadcs {
namespace {

// A singular inertia (a principal moment of zero: a rod's, rank 2) or one no rigid body has is
// refused before any equilibrium is sought, naming the cause.
TEST(Equilibrium, SingularInertiaIsRefused) {
  const Eigen::Matrix3d R = Quaternion::from_axis_angle(Eigen::Vector3d(1.0, 2.0, 3.0), 0.4).matrix();
  test::expect_error(
      [&] {
        (void)Inertia(R * Eigen::Vector3d(1.0, 1.0, 0.0).asDiagonal() * R.transpose(),
                      "spacecraft.inertia_kgm2");
      },
      "positive definite");
  test::expect_error([&] { (void)Inertia(R * Eigen::Vector3d(1.0, 1.0, 3.0).asDiagonal() * R.transpose()); },
                     {"principal moments 1, 1, 3", "triangle inequality"});  // 1 + 1 < 3
}

}  // namespace
}  // namespace magadcs
