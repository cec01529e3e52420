// Quick analyses: slew time (thesis eq. 4.30), gravity-gradient stability regions (eq. 3.47 and
// the linear roll-yaw/pitch conditions), pitch component of B (sec. 4.3.3).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "magadcs/attitude/dynamics.hpp"
#include "magadcs/error.hpp"
#include "magadcs/field/dipole.hpp"
#include "magadcs/hardware/analysis.hpp"
#include "magadcs/orbit/earth_rotation.hpp"
#include "magadcs/orbit/kepler.hpp"
#include "magadcs/time/epoch.hpp"
#include "support.hpp"

namespace {

using magadcs::Error;
using magadcs::hardware::GgRegion;
using magadcs::hardware::gravity_gradient_stability;
using magadcs::hardware::minimum_slew_time;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// ---------------------------------------------------------------------------------------------
// Slew time

TEST(SlewTime, HandValue) {
  // 90 deg about an axis of 1 kg m^2 with 0.9 A m^2 in 30 uT: g = 2.7e-5 N m,
  // t = 2 sqrt(1 * (pi/2) / 2.7e-5) = 482.40 s (by hand: pi/2 / 2.7e-5 = 58177.64, sqrt = 241.20).
  const auto s = minimum_slew_time(kPi / 2, 1.0, 0.9, 30e-6);
  EXPECT_NEAR(s.torque_Nm, 2.7e-5, 1e-18);
  EXPECT_NEAR(s.time_s, 482.40, 0.01);  // the hand value's 5 digits
  EXPECT_NEAR(s.peak_rate_radps, std::sqrt(2.7e-5 * kPi / 2), 1e-15);
}

TEST(SlewTime, BangBangRestToRestReachesTheAngle) {
  // Integrate I theta'' = +g for t/2 then -g for t/2 (RK4, 2000 steps per half: the motion is a
  // piecewise quadratic, which RK4 integrates exactly, so only rounding remains, relative 1e-12):
  // it must end at theta with zero rate.
  const double theta = 1.3;
  const double I = 0.6;
  const auto s = minimum_slew_time(theta, I, 0.5, 42e-6);
  const double alpha = s.torque_Nm / I;
  double x = 0;
  double v = 0;
  const int n = 2000;
  for (int half = 0; half < 2; ++half) {
    const double a = half == 0 ? alpha : -alpha;
    const double h = 0.5 * s.time_s / n;
    for (int k = 0; k < n; ++k) {
      // y' = (v, a): k1..k4
      const double k1x = v, k1v = a;
      const double k2x = v + 0.5 * h * k1v, k2v = a;
      const double k3x = v + 0.5 * h * k2v, k3v = a;
      const double k4x = v + h * k3v, k4v = a;
      x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
      v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    }
  }
  EXPECT_NEAR(x, theta, 1e-12 * theta);
  EXPECT_NEAR(v, 0.0, 1e-12 * s.peak_rate_radps);
}

TEST(SlewTime, ScalingAndEq429) {
  // t ~ sqrt(theta I / (M B)); eq. 4.29's accelerate-only time sqrt(2 I theta / g) is 1/sqrt(2) of
  // eq. 4.30's. Relative 1e-14: rounding of a few operations.
  const auto a = minimum_slew_time(0.5, 2.0, 0.3, 25e-6);
  const auto b = minimum_slew_time(2.0, 2.0, 0.3, 25e-6);
  const auto c = minimum_slew_time(0.5, 2.0, 1.2, 25e-6);
  EXPECT_NEAR(b.time_s / a.time_s, 2.0, 1e-14);
  EXPECT_NEAR(a.time_s / c.time_s, 2.0, 1e-14);
  EXPECT_NEAR(a.time_s / std::sqrt(2.0 * 2.0 * 0.5 / (0.3 * 25e-6)), std::sqrt(2.0), 1e-14);
  EXPECT_EQ(minimum_slew_time(0.0, 1.0, 1.0, 1e-5).time_s, 0.0);
}

TEST(SlewTime, Errors) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  magadcs::test::expect_error([] { (void)minimum_slew_time(-0.1, 1, 1, 1e-5); }, "angle_rad");
  magadcs::test::expect_error([&] { (void)minimum_slew_time(nan, 1, 1, 1e-5); }, "angle_rad");
  magadcs::test::expect_error([] { (void)minimum_slew_time(1, 0, 1, 1e-5); }, "inertia_kgm2");
  magadcs::test::expect_error([] { (void)minimum_slew_time(1, 1, -1, 1e-5); }, "max_moment_Am2");
  magadcs::test::expect_error([] { (void)minimum_slew_time(1, 1, 1, 0); }, "field_T");
  magadcs::test::expect_error(
      [] { (void)minimum_slew_time(1, 1, 1, std::numeric_limits<double>::infinity()); }, "field_T");
  // finite inputs whose results overflow or underflow: an error, not inf or nan as a result
  magadcs::test::expect_error([] { (void)minimum_slew_time(1e308, 1e308, 1e-308, 1e-309); },
                              "time inf s, peak rate");
  magadcs::test::expect_error([] { (void)minimum_slew_time(0, 1e308, 1e-308, 1e-309); }, "give torque 0 N m");
  magadcs::test::expect_error([] { (void)minimum_slew_time(1e-300, 1e-300, 1e308, 1e299); },
                              "beyond the range of doubles");
}

// ---------------------------------------------------------------------------------------------
// Gravity-gradient stability

TEST(GgStability, ThesisEq62IsLagrangeStable) {
  // diag(1, 1.4, 0.6) (eq. 6.2): by hand k1 = (1.4 - 0.6)/1 = 0.8, k3 = (1.4 - 1)/0.6 = 2/3, and
  // I2 > I1 > I3 (eq. 3.47). Rounding-level tolerances (1e-15 absolute on numbers of order 1).
  const auto g = gravity_gradient_stability({1.0, 1.4, 0.6});
  EXPECT_NEAR(g.k1, 0.8, 1e-15);
  EXPECT_NEAR(g.k3, 2.0 / 3.0, 1e-15);
  EXPECT_TRUE(g.thesis_condition);
  EXPECT_EQ(g.region, GgRegion::lagrange);
  EXPECT_TRUE(g.failed.empty()) << g.failed;
  // Pitch libration at sqrt(3 (I1 - I3) / I2) n = sqrt(3 * 0.4 / 1.4) n = 0.92582 n.
  EXPECT_NEAR(g.pitch_freq_over_n, std::sqrt(3 * 0.4 / 1.4), 1e-15);
}

TEST(GgStability, ThesisEq63FailsPitchAndRollYawR3) {
  // diag(1.1, 1, 1.2) (eq. 6.3): I1 < I3, so pitch is unstable; by hand k1 = -0.2/1.1 = -0.181818,
  // k3 = -0.1/1.2 = -0.083333, b = 1 + 3 k1 + k1 k3 = 0.469697, b^2 = 0.220615 < 16 k1 k3 = 0.242424.
  const auto g = gravity_gradient_stability({1.1, 1.0, 1.2});
  EXPECT_FALSE(g.thesis_condition);
  EXPECT_EQ(g.region, GgRegion::unstable);
  EXPECT_FALSE(g.pitch_stable);
  EXPECT_TRUE(g.roll_yaw_r1);
  EXPECT_TRUE(g.roll_yaw_r2);
  EXPECT_FALSE(g.roll_yaw_r3);
  EXPECT_NE(g.failed.find("pitch"), std::string::npos);
  EXPECT_NE(g.failed.find("R3"), std::string::npos);
}

TEST(GgStability, ThesisEq618FailsPitchAndRollYawR2R3) {
  // diag(1, 0.6, 1.4) (eq. 6.18, the inverted spacecraft): k1 = -0.8, k3 = -0.4/1.4 = -0.285714,
  // b = 1 - 2.4 + 0.228571 = -1.171429 < 0.
  const auto g = gravity_gradient_stability({1.0, 0.6, 1.4});
  EXPECT_FALSE(g.thesis_condition);
  EXPECT_EQ(g.region, GgRegion::unstable);
  EXPECT_FALSE(g.pitch_stable);
  EXPECT_TRUE(g.roll_yaw_r1);
  EXPECT_FALSE(g.roll_yaw_r2);
  EXPECT_FALSE(g.roll_yaw_r3);
}

TEST(GgStability, DeBraDelpRegion) {
  // diag(1, 0.5, 0.55): pitch the minor axis; k1 = -0.05, k3 = -0.5/0.55 = -0.909091, b = 0.895455,
  // b^2 = 0.801839 > 16 k1 k3 = 0.727273: linearly stable, not Lagrange.
  const auto g = gravity_gradient_stability({1.0, 0.5, 0.55});
  EXPECT_FALSE(g.thesis_condition);
  EXPECT_EQ(g.region, GgRegion::debra_delp);
  EXPECT_TRUE(g.failed.empty()) << g.failed;
}

TEST(GgStability, Errors) {
  magadcs::test::expect_error([] { (void)gravity_gradient_stability({0.0, 1, 1}); }, "I1 (roll)");
  magadcs::test::expect_error([] { (void)gravity_gradient_stability({1, -1, 1}); }, "I2 (pitch)");
  magadcs::test::expect_error([] { (void)gravity_gradient_stability({1, 1, std::nan("")}); }, "I3 (yaw)");
  magadcs::test::expect_error([] { (void)gravity_gradient_stability({1, 1, 3}); }, "triangle inequality");
}

// The Jacobian of the full nonlinear attitude motion in the orbital frame (the library's Euler
// equations and gravity-gradient torque, eq. 3.34 and 3.43) at the nadir-pointing equilibrium of a
// circular orbit of rate n = 1, by central differences. State: small rotation dtheta (R_bo =
// exp(-[dtheta]x), so dtheta' = w_bo to first order) and w_bo.
Eigen::Matrix<double, 6, 6> numerical_jacobian(const Eigen::Vector3d& Ip) {
  const magadcs::Inertia I = magadcs::Inertia::diagonal(Ip.x(), Ip.y(), Ip.z());
  const Eigen::Vector3d w_oi_o(0, -1, 0);  // o2 = -orbit normal, n = 1
  auto f = [&](const Eigen::Matrix<double, 6, 1>& x) {
    const Eigen::Vector3d th = x.head<3>();
    const Eigen::Vector3d w_bo = x.tail<3>();
    Eigen::Matrix3d R_bo = Eigen::Matrix3d::Identity();
    if (th.norm() > 0) R_bo = Eigen::AngleAxisd(th.norm(), th.normalized()).toRotationMatrix().transpose();
    const Eigen::Vector3d w_bi = w_bo + R_bo * w_oi_o;
    const Eigen::Vector3d g = magadcs::gravity_gradient_torque(I, R_bo.col(2), 1.0);
    const Eigen::Vector3d wdot_bi = magadcs::angular_acceleration(I, w_bi, g);
    // w_bo = w_bi - R_bo w_oi, dR_bo/dt = -[w_bo]x R_bo
    const Eigen::Vector3d wdot_bo = wdot_bi + w_bo.cross(R_bo * w_oi_o);
    Eigen::Matrix<double, 6, 1> xd;
    xd << w_bo, wdot_bo;
    return xd;
  };
  Eigen::Matrix<double, 6, 6> J;
  const double h = 1e-6;
  for (int j = 0; j < 6; ++j) {
    Eigen::Matrix<double, 6, 1> e = Eigen::Matrix<double, 6, 1>::Zero();
    e[j] = h;
    J.col(j) = (f(e) - f(-e)) / (2 * h);
  }
  // The rotation part is exactly w_bo to first order (the finite-difference step would only add
  // O(h) rounding): set it so.
  J.topRows<3>().setZero();
  J.topRightCorner<3, 3>().setIdentity();
  return J;
}

double max_real_part(const Eigen::Vector3d& Ip) {
  const Eigen::EigenSolver<Eigen::Matrix<double, 6, 6>> es(numerical_jacobian(Ip));
  return es.eigenvalues().real().maxCoeff();
}

TEST(GgStability, RegionsAgreeWithTheEigenvaluesOfTheNonlinearDynamics) {
  // Thesis cases first, then random bodies (fixed seed), skipping those within 0.02 of a
  // boundary of any condition (where either verdict is within the numerical noise). Stable means
  // every eigenvalue of the linearised motion has |Re| below 1e-4 n (central differences with
  // h = 1e-6 leave about 1e-9; repeated frequencies can split that to about 1e-5), unstable an
  // eigenvalue with Re above 1e-3 n (0.02 from a boundary gives growth rates of order 0.05 n).
  std::vector<Eigen::Vector3d> cases{{1.0, 1.4, 0.6}, {1.1, 1.0, 1.2}, {1.0, 0.6, 1.4}, {1.0, 0.5, 0.55}};
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(0.2, 2.0);
  int lagrange = 0, debra = 0, unstable = 0;
  while (cases.size() < 400) {
    const Eigen::Vector3d I(u(rng), u(rng), u(rng));
    if (I[0] + I[1] < I[2] || I[1] + I[2] < I[0] || I[0] + I[2] < I[1]) continue;
    const auto g = gravity_gradient_stability(I);
    const double b = 1 + 3 * g.k1 + g.k1 * g.k3;
    if (std::abs(g.k1 - g.k3) < 0.02 || std::abs(g.k1 * g.k3) < 0.02 || std::abs(b) < 0.02 ||
        std::abs(b * b - 16 * g.k1 * g.k3) < 0.02)
      continue;
    cases.push_back(I);
  }
  for (const auto& I : cases) {
    const auto g = gravity_gradient_stability(I);
    const double re = max_real_part(I);
    if (g.region == GgRegion::unstable) {
      ++unstable;
      EXPECT_GT(re, 1e-3) << "I = " << I.transpose() << " classified unstable (" << g.failed << ")";
    } else {
      (g.region == GgRegion::lagrange ? lagrange : debra)++;
      EXPECT_LT(re, 1e-4) << "I = " << I.transpose() << " classified " << to_string(g.region);
    }
  }
  EXPECT_GT(lagrange, 10);
  EXPECT_GE(debra, 1);  // at least the hand-picked case
  EXPECT_GT(unstable, 10);
}

// ---------------------------------------------------------------------------------------------
// Pitch component of the field

// The thesis's epoch (sec. 6.1.1) and a circular orbit at its 6764.44 km radius.
const magadcs::Epoch kEpoch = magadcs::Epoch::parse("1999-07-27T02:51:34.6");
constexpr double kA = 6764.44e3;
constexpr double kRef = 6371.2e3;    // the dipole's reference radius
constexpr double kH0 = 30115.26e-9;  // thesis-errata item 1

magadcs::orbit::KeplerOrbit circular(double i_rad, double raan_rad) {
  return magadcs::orbit::KeplerOrbit({kA, 0.0, i_rad, raan_rad, 0.0, 0.0});
}

TEST(PitchField, AxialDipoleEquatorialIsAllPitch) {
  // Sec. 4.3.1: with the dipole on the spin axis the field on the equator is all pitch: m points
  // south, o2 = -h^ points south too, so B_o2 / |B| = -1 and B_o2 = -(a/r)^3 H0 for the whole
  // orbit. Relative 1e-12: rounding.
  const auto dip = magadcs::field::DipoleField::from_parameters(kH0, kPi, 0.0, kRef);
  const auto st = magadcs::hardware::pitch_field_over_orbit(dip, kEpoch, circular(0.0, 0.0), 90);
  const double k = std::pow(kRef / kA, 3) * kH0;
  EXPECT_NEAR(st.ratio_mean, -1.0, 1e-12);
  EXPECT_NEAR(st.ratio_std, 0.0, 1e-12);
  EXPECT_NEAR(st.B_o2_mean_T, -k, 1e-12 * k);
}

TEST(PitchField, AxialDipolePolarHasNoPitch) {
  // Sec. 4.3.2: a polar orbit in the axial dipole has B_o2 = 0 (m . h = 0). Absolute 1e-12 |B|.
  const auto dip = magadcs::field::DipoleField::from_parameters(kH0, kPi, 0.0, kRef);
  const auto st = magadcs::hardware::pitch_field_over_orbit(dip, kEpoch, circular(kPi / 2, 0.3), 90);
  EXPECT_NEAR(st.ratio_max, 0.0, 1e-12);
  EXPECT_NEAR(st.ratio_min, 0.0, 1e-12);
  EXPECT_GT(st.B_max_T / st.B_min_T, 1.99);  // |B| doubles from equator to pole: sqrt(1 + 3) = 2
}

TEST(PitchField, TiltedDipoleMatchesTheClosedForm) {
  // Eq. 4.19: B_o2 = (a^3 H0 / r^3) m . h^ with m turning with the Earth, and |B| from eq. 4.14,
  // written here from the thesis's dipole (H0 30115.26 nT, co-elevation 169.54 deg, east
  // longitude 108.43 deg; thesis-errata item 1) and the elements of a circular orbit (i 51.6 deg,
  // raan 356.9 deg of sec. 6.1.1). Agreement to rounding: relative 1e-10 of |B|.
  const double coel = 169.54 * kDeg;
  const double lon = 108.43 * kDeg;
  const double inc = 51.6 * kDeg;
  const double raan = 356.9 * kDeg;
  const auto dip = magadcs::field::DipoleField::from_parameters(kH0, coel, lon, kRef);
  const auto orb = circular(inc, raan);
  const int n = 180;
  const auto st = magadcs::hardware::pitch_field_over_orbit(dip, kEpoch, orb, n);

  const Eigen::Vector3d m_ecef(std::sin(coel) * std::cos(lon), std::sin(coel) * std::sin(lon),
                               std::cos(coel));
  const Eigen::Vector3d h_hat(std::sin(inc) * std::sin(raan), -std::sin(inc) * std::cos(raan), std::cos(inc));
  const Eigen::Vector3d N(std::cos(raan), std::sin(raan), 0);
  const Eigen::Vector3d Q = h_hat.cross(N);
  const double k = std::pow(kRef / kA, 3) * kH0;
  const double T = 2 * kPi * std::sqrt(kA * kA * kA / magadcs::orbit::kMuEarth_m3ps2);
  double mean = 0, mn = 1e9, mx = -1e9, rmean = 0;
  for (int j = 0; j < n; ++j) {
    const double t = T * j / n;
    const double th = magadcs::orbit::earth_rotation_angle_rad(kEpoch, t);
    const Eigen::Vector3d m(std::cos(th) * m_ecef.x() - std::sin(th) * m_ecef.y(),
                            std::sin(th) * m_ecef.x() + std::cos(th) * m_ecef.y(), m_ecef.z());
    const double u = 2 * kPi * t / T;
    const Eigen::Vector3d r_hat = std::cos(u) * N + std::sin(u) * Q;
    const double b2 = k * m.dot(h_hat);
    const double B = k * std::sqrt(1 + 3 * std::pow(m.dot(r_hat), 2));
    mean += b2 / n;
    rmean += b2 / B / n;
    mn = std::min(mn, b2);
    mx = std::max(mx, b2);
  }
  EXPECT_NEAR(st.B_o2_mean_T, mean, 1e-10 * k);
  EXPECT_NEAR(st.B_o2_min_T, mn, 1e-10 * k);
  EXPECT_NEAR(st.B_o2_max_T, mx, 1e-10 * k);
  EXPECT_NEAR(st.ratio_mean, rmean, 1e-10);
  // "Nearly constant": over one orbit the tilt turns by ~23 deg of Earth rotation, so B_o2 spans
  // less than a sixth of its mean here.
  EXPECT_LT(st.B_o2_max_T - st.B_o2_min_T, std::abs(mean) / 6);
}

TEST(PitchField, Errors) {
  const auto dip = magadcs::field::DipoleField::from_parameters(kH0, kPi, 0.0, kRef);
  magadcs::test::expect_error(
      [&] { (void)magadcs::hardware::pitch_field_over_orbit(dip, kEpoch, circular(0.5, 0.0), 1); },
      "samples");
  // 2e9 samples ended in std::bad_alloc: the work is bounded
  magadcs::test::expect_error(
      [&] { (void)magadcs::hardware::pitch_field_over_orbit(dip, kEpoch, circular(0.5, 0.0), 2000000000); },
      "samples = 2000000000 is more than the limit of 1000000");
}

}  // namespace
