// The quaternion convention pinned to the thesis's own equations (3.24, 3.27, 3.36, 3.42).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "magadcs/attitude/quaternion.hpp"
#include "magadcs/error.hpp"
#include "support.hpp"

namespace magadcs {
namespace {

Eigen::Matrix3d R3(double a) {
  Eigen::Matrix3d m;
  m << std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a), 0, 0, 0, 1;
  return m;
}

std::vector<Quaternion> sample_rotations() {
  std::vector<Quaternion> qs = {Quaternion::identity(),
                                Quaternion::from_axis_angle({1, 2, 3}, 1e-8),  // near identity
                                Quaternion::from_axis_angle({1, 0, 0}, M_PI),  // 180 deg about each axis
                                Quaternion::from_axis_angle({0, 1, 0}, M_PI),
                                Quaternion::from_axis_angle({0, 0, 1}, M_PI),
                                Quaternion::from_axis_angle({1, -1, 1}, M_PI),  // 180 deg, oblique
                                Quaternion::from_axis_angle({1, 1, 0}, M_PI - 1e-9)};
  std::mt19937_64 rng(42);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 200; ++i) qs.push_back(Quaternion(n(rng), n(rng), n(rng), n(rng)).normalized());
  return qs;
}

// eq. 3.24 with q = [0 0 sin(a/2) cos(a/2)] (eq. 3.36 about z) is the elementary rotation that
// maps reference components to body components of a body turned by +a about z.
TEST(Quaternion, Eq324IsReferenceToBody) {
  const double a = 0.7;
  const Quaternion q = Quaternion::from_axis_angle({0, 0, 1}, a);
  EXPECT_NEAR(q.coeffs()[2], std::sin(a / 2), 1e-16);
  EXPECT_NEAR(q.coeffs()[3], std::cos(a / 2), 1e-16);
  EXPECT_LT((q.matrix() - R3(a)).norm(), 1e-15);
  // The reference x axis seen from the body: (cos a, -sin a, 0).
  const Eigen::Vector3d xb = q.matrix() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(xb.y(), -std::sin(a), 1e-15);
  // eq. 3.24 term by term on a random quaternion
  const Quaternion r = Quaternion(0.3, -0.5, 0.2, 0.78).normalized();
  const Eigen::Vector3d v = r.vec();
  const double q4 = r.scalar();
  const Eigen::Matrix3d want =
      (q4 * q4 - v.dot(v)) * Eigen::Matrix3d::Identity() + 2 * v * v.transpose() - 2 * q4 * skew(v);
  EXPECT_LT((r.matrix() - want).norm(), 1e-15);
}

// eq. 3.26-3.27 where q4 is not small; from_matrix (Shepperd) gives the same.
TEST(Quaternion, Eq327AndShepperdAgree) {
  const Quaternion q = Quaternion(0.1, 0.2, -0.3, 0.9).normalized();
  const Eigen::Matrix3d R = q.matrix();
  const double q4 = 0.5 * std::sqrt(1 + R.trace());
  const Eigen::Vector3d v =
      Eigen::Vector3d(R(1, 2) - R(2, 1), R(2, 0) - R(0, 2), R(0, 1) - R(1, 0)) / (4 * q4);
  EXPECT_NEAR((v - q.vec()).norm(), 0.0, 1e-15);
  EXPECT_NEAR(q4, q.scalar(), 1e-15);
  EXPECT_LT((Quaternion::from_matrix(R).coeffs() - q.coeffs()).norm(), 1e-15);
}

// Round trips matrix -> quaternion -> matrix on identity, near identity, 180-degree and random
// rotations: to 1e-14 (a few ulps of the entries, which are at most 1).
TEST(Quaternion, MatrixRoundTrips) {
  for (const auto& q : sample_rotations()) {
    const Eigen::Matrix3d R = q.matrix();
    EXPECT_LT((R * R.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-14);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
    const Quaternion p = Quaternion::from_matrix(R);
    EXPECT_LT((p.matrix() - R).norm(), 1e-14) << q.coeffs().transpose();
    EXPECT_LT((p.coeffs() - q.canonical().coeffs()).norm(), 1e-12 + (std::abs(q.scalar()) < 1e-6 ? 1.0 : 0.0))
        << q.coeffs().transpose();  // same sign unless q4 = 0, where q and -q both have q4 >= 0
    EXPECT_GE(p.scalar(), 0.0);
  }
}

// Composition follows the matrices.
TEST(Quaternion, CompositionFollowsMatrices) {
  const auto qs = sample_rotations();
  for (std::size_t i = 0; i + 1 < qs.size(); ++i) {
    const Quaternion c = qs[i] * qs[i + 1];
    EXPECT_LT((c.matrix() - qs[i].matrix() * qs[i + 1].matrix()).norm(), 1e-14);
    EXPECT_LT(((qs[i] * qs[i].conjugate()).coeffs() - Quaternion::identity().coeffs()).norm(), 1e-15);
  }
}

// eq. 3.42 against the kinematics of the matrix it defines: dR/dt = -[w]x R for w the body's
// rate relative to the reference frame in body axes. Central difference, step 1e-6: 1e-9.
TEST(Quaternion, Eq342MatchesMatrixKinematics) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 50; ++k) {
    const Quaternion q = Quaternion(n(rng), n(rng), n(rng), n(rng)).normalized();
    const Eigen::Vector3d w(n(rng), n(rng), n(rng));
    const Eigen::Vector4d qd = quaternion_rate(q.coeffs(), w);
    const double h = 1e-6;
    const Eigen::Matrix3d dR = (Quaternion(Eigen::Vector4d(q.coeffs() + h * qd)).matrix() -
                                Quaternion(Eigen::Vector4d(q.coeffs() - h * qd)).matrix()) /
                               (2 * h);
    EXPECT_LT((dR + skew(w) * q.matrix()).norm(), 1e-8);
    EXPECT_NEAR(q.coeffs().dot(qd), 0.0, 1e-15);  // eq. 3.42 keeps |q|
  }
}

// Hamilton scalar-first at the edges: Eigen's quaternion (w, x, y, z) has toRotationMatrix()
// body -> reference, the transpose of eq. 3.24 of the converted quaternion.
TEST(Quaternion, HamiltonConversionAtTheEdges) {
  for (const auto& q : sample_rotations()) {
    const Eigen::Vector4d h = q.to_hamilton();
    const Eigen::Quaterniond e(h[0], h[1], h[2], h[3]);
    EXPECT_LT((e.toRotationMatrix() - q.matrix().transpose()).norm(), 1e-14);
    EXPECT_LT((Quaternion::from_hamilton(h).coeffs() - q.coeffs()).norm(), 1e-16);
  }
}

TEST(Quaternion, BadInputIsAnError) {
  test::expect_error([&] { (void)Quaternion(0, 0, 0, 0).normalized(); }, "quaternion is zero");
  test::expect_error([&] { (void)Quaternion(0, 0, 0, 0).matrix(); }, "quaternion is zero");
  test::expect_error([&] { (void)Quaternion(NAN, 0, 0, 1).matrix(); }, "quaternion is not finite");
  test::expect_error([&] { (void)Quaternion::from_axis_angle({0, 0, 0}, 1.0); }, "rotation axis is zero");
  test::expect_error(
      [&] {
        (void)Quaternion::from_axis_angle({1, 0, 0}, INFINITY);
      },
      "axis or angle is not finite");
  test::expect_error([&] { (void)Quaternion::from_matrix(Eigen::Matrix3d::Constant(NAN)); },
                     "rotation matrix is not finite");
}

// Euler 1-2-3: R = R3(psi) R2(theta) R1(phi); round trips, and small angles ~ 2 q (the
// linearisation of sec. 5.1.3).
TEST(Euler123, RoundTripAndSmallAngles) {
  for (const auto& q : sample_rotations()) {
    const Eigen::Vector3d a = euler123_from_matrix(q.matrix());
    EXPECT_LT((matrix_from_euler123(a) - q.matrix()).norm(), 1e-12) << a.transpose();
  }
  const Eigen::Vector3d a(0.01, 0.3, -1.2);
  EXPECT_LT((euler123_from_matrix(matrix_from_euler123(a)) - a).norm(), 1e-14);
  EXPECT_LT((matrix_from_euler123({0, 0, 0.4}) - R3(0.4)).norm(), 1e-15);
  const Eigen::Vector3d s(1e-4, -2e-4, 3e-4);
  const Quaternion qs = Quaternion::from_matrix(matrix_from_euler123(s));
  EXPECT_LT((2 * qs.vec() - s).norm(), 1e-7);  // second order in the angles
  // gimbal lock: theta = 90 deg
  const Eigen::Matrix3d g = matrix_from_euler123({0.3, M_PI / 2, 0.5});
  EXPECT_LT((matrix_from_euler123(euler123_from_matrix(g)) - g).norm(), 1e-7);
}

}  // namespace
}  // namespace magadcs
