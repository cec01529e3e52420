// The orbital frame (thesis sec. 3.2.1, eq. 3.22), its angular velocity, and the Earth's
// rotation.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include "magadcs/error.hpp"
#include "magadcs/orbit/earth_rotation.hpp"
#include "magadcs/orbit/elements.hpp"
#include "magadcs/orbit/kepler.hpp"
#include "magadcs/orbit/orbital_frame.hpp"
#include "magadcs/orbit/propagator.hpp"
#include "magadcs/time/epoch.hpp"
#include "support.hpp"

namespace magadcs::orbit {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<Elements> random_elements(int n) {
  std::mt19937_64 rng(3022);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::vector<Elements> out;
  for (int k = 0; k < n; ++k) {
    const double a = kEarthEquatorialRadius_m + 300e3 + uni(rng) * 40e6;
    const double e = uni(rng) * std::min(0.9, 1.0 - (kEarthEquatorialRadius_m + 200e3) / a);
    out.push_back(
        {a, e, std::acos(1 - 2 * uni(rng)), 2 * M_PI * uni(rng), 2 * M_PI * uni(rng), 2 * M_PI * uni(rng)});
  }
  return out;
}

// Orthonormal (R R^T = 1 to 1e-14: a few ulp of sums of three products) and right-handed
// (det = +1) for random orbits; o3 is nadir (-r/|r|), o2 is -h/|h|, to 1e-15 per component.
TEST(OrbitalFrame, OrthonormalRightHandedNadirAntiNormal) {
  for (const Elements& el : random_elements(500)) {
    const State s = to_state(el);
    const Eigen::Matrix3d R = R_oi(s);
    EXPECT_LT((R * R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
    EXPECT_LT((R.row(2).transpose() + s.r_eci_m.normalized()).norm(), 1e-15);
    EXPECT_LT((R.row(1).transpose() + angular_momentum_m2ps(s).normalized()).norm(), 1e-15);
    // o3 expressed in the orbital frame is (0, 0, 1): the Earth's centre is along +o3
    EXPECT_LT((R * (-s.r_eci_m) / s.r_eci_m.norm() - Eigen::Vector3d(0, 0, 1)).norm(), 1e-15);
    // o1 is along the horizontal component of v (v.o1 > 0)
    EXPECT_GT(R.row(0).dot(s.v_eci_mps), 0.0);
  }
}

// On a circular orbit o1 is the velocity direction (thesis sec. 3.2.1), v _|_ r exactly.
TEST(OrbitalFrame, RollAxisAlongVelocityOnCircularOrbits) {
  for (double i_deg : {0.0, 51.6, 90.0, 170.0, 180.0}) {
    for (double u : {0.0, 1.0, 4.0}) {
      const State s = to_state({kEarthEquatorialRadius_m + 380e3, 0.0, i_deg * kDeg, 0.7, 0.0, u});
      EXPECT_LT((R_oi(s).row(0).transpose() - s.v_eci_mps.normalized()).norm(), 1e-15) << i_deg << " " << u;
    }
  }
}

// Eq. 3.22 with u = argp + nu equals the frame built from the state, for random orbits and for
// the equatorial / circular conventions (1e-14 per element: rounding of the two constructions).
TEST(OrbitalFrame, Eq322EqualsFrameFromState) {
  std::vector<Elements> cases = random_elements(500);
  cases.push_back({7000e3, 0.0, 0.0, 0.0, 0.0, 1.0});
  cases.push_back({7000e3, 0.1, M_PI, 0.0, 0.5, 1.0});
  cases.push_back({7000e3, 0.0, M_PI / 2, 2.0, 0.0, 3.0});
  for (const Elements& el : cases) {
    const Eigen::Matrix3d R322 = R_oi_from_elements(el.i_rad, el.raan_rad, el.argp_rad + el.nu_rad);
    EXPECT_LT((R322 - R_oi(to_state(el))).cwiseAbs().maxCoeff(), 1e-14);
    // and again through to_elements' conventions
    const Elements back = to_elements(to_state(el));
    EXPECT_LT((R_oi_from_elements(back.i_rad, back.raan_rad, back.argp_rad + back.nu_rad) - R322)
                  .cwiseAbs()
                  .maxCoeff(),
              1e-12);
  }
}

// w from dR/dt = -[w]x R: W = -(dR/dt) R^T, w = (W32, W13, W21), by central differences.
Eigen::Vector3d w_from_difference(const Eigen::Matrix3d& Rm, const Eigen::Matrix3d& R0,
                                  const Eigen::Matrix3d& Rp, double h) {
  const Eigen::Matrix3d W = -(Rp - Rm) / (2.0 * h) * R0.transpose();
  const Eigen::Matrix3d A = 0.5 * (W - W.transpose());
  return {A(2, 1), A(0, 2), A(1, 0)};
}

// Along the closed-form orbit (e = 0 and e = 0.7, 50 points an orbit), the analytic
// w_oi_o = (0, -|h|/r^2, 0) equals the central difference of R_oi. With h = 0.02 s the
// truncation error is ~ w^3 h^2 / 6 <= 2e-13 rad/s (w up to 1.4e-3 rad/s at the e = 0.7
// perigee), and the rounding of the mean anomaly n t (an ulp of ~6 rad, 9e-16, times dnu/dM up
// to 8 there) over 2h is ~2e-13 rad/s: measured 3.7e-13 at worst. Tolerance 1e-12 rad/s, 1e-9
// of the rates.
TEST(OrbitalFrame, AngularVelocityMatchesFiniteDifference) {
  for (double e : {0.0, 0.7}) {
    const double rp = kEarthEquatorialRadius_m + 500e3;
    const KeplerOrbit orbit({rp / (1.0 - e), e, 51.6 * kDeg, 0.5, 0.3, 0.0});
    const double h = 0.02;
    double worst = 0.0;
    for (int k = 0; k < 50; ++k) {
      const double t = orbit.period_s() * k / 50.0;
      const Eigen::Vector3d fd =
          w_from_difference(R_oi(orbit.state(t - h)), R_oi(orbit.state(t)), R_oi(orbit.state(t + h)), h);
      const Eigen::Vector3d w = w_oi_o_radps(orbit.state(t));
      worst = std::max(worst, (fd - w).norm());
      EXPECT_LT((fd - w).norm(), 1e-12) << "e = " << e << ", t = " << t;
      EXPECT_EQ(w.x(), 0.0);
      EXPECT_EQ(w.z(), 0.0);
      EXPECT_LT(w.y(), 0.0);  // the frame turns about -o2 = +h
    }
    std::printf("[ measured ] e = %.1f: |w_oi_o - finite difference| max %.2g rad/s\n", e, worst);
  }
}

// Circular: w_oi_o = (0, -w_c, 0), w_c = sqrt(mu/a^3) (eq. 3.44, 5.15), to 1e-17 rad/s (ulp of
// 1e-3). On an ellipse the pitch rate is dnu/dt: n (1+e)^2 / (1-e^2)^(3/2) at periapsis.
TEST(OrbitalFrame, CircularRateIsMinusOrbitalRate) {
  const double a = kEarthEquatorialRadius_m + 380e3;
  for (double u : {0.0, 2.0, 5.0}) {
    const Eigen::Vector3d w = w_oi_o_radps(to_state({a, 0.0, 51.6 * kDeg, 1.0, 0.0, u}));
    EXPECT_NEAR(w.y(), -mean_motion_radps(a), 1e-17);
    EXPECT_EQ(w.x(), 0.0);
    EXPECT_EQ(w.z(), 0.0);
  }
  const double e = 0.3;
  const Eigen::Vector3d wp = w_oi_o_radps(to_state({a / 0.7, e, 1.0, 1.0, 1.0, 0.0}));
  EXPECT_NEAR(wp.y() / (-mean_motion_radps(a / 0.7) * std::pow(1 + e, 2) / std::pow(1 - e * e, 1.5)), 1.0,
              1e-14);
}

// With J2 the orbit plane turns (nodal regression) and the frame acquires a yaw rate
// w3 = -r a_W / |h|. Along a numerically propagated J2 orbit (states at t +- 0.1 s from the
// same state, atol 1e-9 m: position noise 1e-9 m / 7e6 m / 0.2 s ~ 1e-15 rad/s; truncation
// w^3 h^2 / 6 ~ 2e-12 rad/s), the central difference of R_oi matches the full w to 1e-11 rad/s,
// while its yaw component (~1e-6 rad/s) is far outside what the two-body formula gives.
TEST(OrbitalFrame, J2YawRateMatchesFiniteDifference) {
  const Elements el{kEarthEquatorialRadius_m + 380e3, 0.001, 51.6 * kDeg, 0.5, 0.3, 0.0};
  PropagatorOptions opt;
  opt.j2 = true;
  opt.atol_m = 1e-9;
  opt.rtol = 1e-13;
  const double T = period_s(el.a_m);
  const double h = 0.1;
  double worst = 0.0, max_yaw = 0.0;
  for (int k = 0; k < 20; ++k) {
    const State s = propagate(to_state(el), T * k / 20.0, opt);
    const Eigen::Vector3d fd =
        w_from_difference(R_oi(propagate(s, -h, opt)), R_oi(s), R_oi(propagate(s, h, opt)), h);
    const Eigen::Vector3d w = w_oi_o_radps(s, j2_accel_eci(s.r_eci_m));
    EXPECT_LT((fd - w).norm(), 1e-11) << k;
    worst = std::max(worst, (fd - w).norm());
    max_yaw = std::max(max_yaw, std::abs(fd.z()));
    EXPECT_NEAR(fd.x(), 0.0, 1e-11);
  }
  EXPECT_GT(max_yaw, 1e3 * 1e-11);  // the two-body w (yaw 0) would fail
  std::printf(
      "[ measured ] J2: |w_oi_o(a_J2) - finite difference| max %.2g rad/s, yaw rate up to %.3g rad/s\n",
      worst, max_yaw);
}

TEST(OrbitBadInput, OrbitalFrameNeedsAnOrbitPlane) {
  const State radial{Eigen::Vector3d(7000e3, 0, 0), Eigen::Vector3d(100, 0, 0)};
  test::expect_error([&] { (void)R_oi(radial); }, "angular momentum");
  const State origin{Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 7000, 0)};
  test::expect_error([&] { (void)w_oi_o_radps(origin); }, "w_oi_o_radps: r_eci_m is zero");
  const State nan{Eigen::Vector3d(kNaN, 0, 0), Eigen::Vector3d(0, 7000, 0)};
  test::expect_error([&] { (void)R_oi(nan); }, "R_oi: r_eci_m or v_eci_mps is not finite");
}

// At 2000-01-01 0h UTC the angle is Epoch::gmst_rad there exactly (the same ERFA call), i.e.
// the thesis's 99.96779 deg (sec. 3.1.2) to its 1e-5 deg; over 10 minutes it advances at the
// GMST rate 7.2921158553e-5 rad/s (1.00273790935 turns a day), which WGS84's rounded
// w_E = 7.292115e-5 rad/s matches to its last digit: 1e-11 rad/s. The GMST rate is held to
// 1e-14 rad/s: the constant is printed to 11 digits (5e-16), the rate itself drifts by ~1e-15
// rad/s a century, and angle noise of ~1e-14 rad over 600 s is 2e-17 rad/s.
TEST(OrbitEarthRotation, AngleAndRate) {
  const Epoch e = Epoch::from_utc(2000, 1, 1);
  EXPECT_EQ(earth_rotation_angle_rad(e, 0.0), e.gmst_rad());
  EXPECT_NEAR(earth_rotation_angle_rad(e, 0.0) / kDeg, 99.96779, 1e-5);
  const double dt = 600.0;
  const double rate =
      std::remainder(earth_rotation_angle_rad(e, dt) - earth_rotation_angle_rad(e, 0.0), 2 * M_PI) / dt;
  EXPECT_NEAR(rate, 7.2921158553e-5, 1e-14);
  EXPECT_NEAR(rate, kEarthRotationRate_radps, 1e-11);
  // one sidereal day later the angle is back (86164.0905 s; 1e-4 s x w_E = 7e-9 rad)
  EXPECT_NEAR(
      std::remainder(earth_rotation_angle_rad(e, 86164.0905) - earth_rotation_angle_rad(e, 0.0), 2 * M_PI),
      0.0, 1e-8);
  test::expect_error([&] { (void)earth_rotation_angle_rad(e, kNaN); },
                     {"earth_rotation_angle_rad: t_s = nan", "not finite"});
}

// The ECEF velocity is the time derivative of the ECEF position along an orbit: central
// difference over +-0.03 s. Truncation |r'''| h^2 / 6 ~ r w^3 h^2 / 6 ~ 1.4e-6 m/s; the
// sidereal angle from ERFA carries rounding noise of a few 1e-14 rad between nearby instants
// in 2026 (its polynomial runs 9600 days from J2000), which over 0.06 s and 7e6 m is several
// 1e-6 m/s: measured 7.4e-6 m/s in all, tolerance 2e-5 m/s. Without the -w_E x r term (465 m/s
// at the equator) it fails by far. The rate passed is GMST's (7.2921158553e-5 rad/s), the rate
// of the angle used.
TEST(OrbitEarthRotation, EcefVelocityIsTheDerivativeOfEcefPosition) {
  const Epoch epoch = Epoch::from_utc(2026, 6, 1, 12);
  const KeplerOrbit orbit({kEarthEquatorialRadius_m + 380e3, 0.001, 51.6 * kDeg, 0.5, 0.3, 0.0});
  const double h = 0.03;
  double worst = 0.0;
  for (double t : {0.0, 1000.0, 4000.0}) {
    auto r_ecef = [&](double tt) {
      return eci_to_ecef_position(orbit.state(tt).r_eci_m, earth_rotation_angle_rad(epoch, tt));
    };
    const Eigen::Vector3d fd = (r_ecef(t + h) - r_ecef(t - h)) / (2 * h);
    const State s = orbit.state(t);
    const double th = earth_rotation_angle_rad(epoch, t);
    const Eigen::Vector3d v = eci_to_ecef_velocity(s.r_eci_m, s.v_eci_mps, th, 7.2921158553e-5);
    EXPECT_LT((fd - v).norm(), 2e-5) << t;
    worst = std::max(worst, (fd - v).norm());
    EXPECT_GT((fd - eci_to_ecef_position(s.v_eci_mps, th)).norm(), 100.0) << t;
  }
  std::printf("[ measured ] ECEF velocity vs difference of ECEF positions: %.2g m/s\n", worst);
}

}  // namespace
}  // namespace magadcs::orbit
