// Elements <-> state: textbook worked examples, round trips, the degenerate-orbit conventions,
// and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include "magadcs/error.hpp"
#include "magadcs/orbit/elements.hpp"
#include "support.hpp"

namespace magadcs::orbit {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Angle difference reduced to (-pi, pi].
double dang(double a, double b) { return std::remainder(a - b, 2.0 * M_PI); }

// Vallado, Fundamentals of Astrodynamics and Applications, 4th ed. (2013), Example 2-5
// (RV2COE, mu = 398600.4418 km^3/s^2): r = 6524.834 I + 6862.875 J + 6448.296 K km,
// v = 4.901327 I + 5.533756 J - 1.976341 K km/s; printed p = 11067.790 km, a = 36127.343 km,
// e = 0.832853, i = 87.870 deg, Omega = 227.898 deg, omega = 53.38 deg, nu = 92.335 deg.
// e, Omega, omega and nu agree to half a unit of their printed last digit. p, a and i as
// printed do not follow from the printed r and v at that precision: p = |r x v|^2 / mu depends
// on nothing else and gives 11067.798 km, i = acos(h_z / h) gives 87.8691 deg, and the rounding
// of r (1 m) and v (1 mm/s) moves them by at most 4.8 m and 1e-5 deg. The book's figures were
// evidently computed from unrounded vectors; they are held here to 1e-6 relative (p, a) and
// 1e-3 deg (i), the size of that inconsistency (8 m, 5 m, 0.0009 deg), and docs/orbit.md
// records it.
TEST(OrbitElements, ValladoExample2_5) {
  const State s{Eigen::Vector3d(6524.834, 6862.875, 6448.296) * 1e3,
                Eigen::Vector3d(4.901327, 5.533756, -1.976341) * 1e3};
  const Elements el = to_elements(s);
  EXPECT_NEAR(el.a_m * (1.0 - el.e * el.e) / 11067.790e3, 1.0, 1e-6);
  EXPECT_NEAR(el.a_m / 36127.343e3, 1.0, 1e-6);
  EXPECT_NEAR(el.e, 0.832853, 5e-7);
  EXPECT_NEAR(el.i_rad / kDeg, 87.870, 1e-3);
  EXPECT_NEAR(el.raan_rad / kDeg, 227.898, 5e-4);
  EXPECT_NEAR(el.argp_rad / kDeg, 53.38, 5e-3);
  EXPECT_NEAR(el.nu_rad / kDeg, 92.335, 5e-4);
  // p = h^2 / mu (eq. 3.13-3.15) and the inclination straight from h: 1e-15 relative
  const Eigen::Vector3d h = angular_momentum_m2ps(s);
  EXPECT_NEAR(el.a_m * (1.0 - el.e * el.e) / (h.squaredNorm() / kMuEarth_m3ps2), 1.0, 1e-14);
  EXPECT_NEAR(el.i_rad, std::acos(h.z() / h.norm()), 1e-14);
}

// Vallado 4th ed., Example 2-6 (COE2RV): p = 11067.790 km, e = 0.83285, i = 87.87 deg,
// Omega = 227.89 deg, omega = 53.38 deg, nu = 92.335 deg; printed r = 6525.368 I + 6861.532 J
// + 6449.119 K km, v = 4.902279 I + 5.533140 J - 1.975710 K km/s (1 km from Example 2-5's
// r because its elements are rounded). Tolerance half a unit of the printed last digits
// (0.5 m, 0.5 mm/s).
TEST(OrbitElements, ValladoExample2_6) {
  const double p = 11067.790e3;
  const double e = 0.83285;
  const Elements el{p / (1.0 - e * e), e, 87.87 * kDeg, 227.89 * kDeg, 53.38 * kDeg, 92.335 * kDeg};
  const State s = to_state(el);
  EXPECT_NEAR(s.r_eci_m.x(), 6525.368e3, 0.5);
  EXPECT_NEAR(s.r_eci_m.y(), 6861.532e3, 0.5);
  EXPECT_NEAR(s.r_eci_m.z(), 6449.119e3, 0.5);
  EXPECT_NEAR(s.v_eci_mps.x(), 4902.279, 5e-4);
  EXPECT_NEAR(s.v_eci_mps.y(), 5533.140, 5e-4);
  EXPECT_NEAR(s.v_eci_mps.z(), -1975.710, 5e-4);
}

// Curtis, Orbital Mechanics for Engineering Students, 3rd ed. (2014), Example 4.3 (mu = 398600
// km^3/s^2): r = -6045 I - 3490 J + 2500 K km, v = -3.457 I + 6.618 J + 2.533 K km/s; printed
// h = 58310 km^2/s, i = 153.2 deg, Omega = 255.3 deg, e = 0.1712, omega = 20.07 deg,
// theta = 28.45 deg. Tolerances: half a unit of each printed last digit.
TEST(OrbitElements, CurtisExample4_3) {
  const double mu = 398600e9;
  const State s{Eigen::Vector3d(-6045, -3490, 2500) * 1e3, Eigen::Vector3d(-3.457, 6.618, 2.533) * 1e3};
  const Elements el = to_elements(s, mu);
  EXPECT_NEAR(std::sqrt(mu * el.a_m * (1 - el.e * el.e)), 58310e6, 5e6);
  EXPECT_NEAR(el.i_rad / kDeg, 153.2, 0.05);
  EXPECT_NEAR(el.raan_rad / kDeg, 255.3, 0.05);
  EXPECT_NEAR(el.e, 0.1712, 5e-5);
  EXPECT_NEAR(el.argp_rad / kDeg, 20.07, 5e-3);
  EXPECT_NEAR(el.nu_rad / kDeg, 28.45, 5e-3);
}

// Both directions on 2000 seeded random elliptic orbits above the Earth (a up to 60000 km,
// e up to 0.95, all inclinations and angles). State -> elements -> state is a product of
// well-conditioned maps: 1e-13 relative (a few hundred ulp: to_elements uses differences
// such as v^2 - mu/r). Elements -> state -> elements: a and e to 1e-12 relative / absolute;
// the angles to 1e-12 rad / e for argp and nu (the periapsis direction is only as well defined
// as e) and 1e-12 rad / sin i for raan; u = argp + nu to 1e-12 rad.
TEST(OrbitElements, RandomRoundTrips) {
  std::mt19937_64 rng(20010731);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  double worst_state = 0.0;
  double worst_angle = 0.0;
  for (int k = 0; k < 2000; ++k) {
    Elements el{};
    el.a_m = kEarthEquatorialRadius_m + 200e3 + uni(rng) * 54e6;
    const double e_max = std::min(0.95, 1.0 - (kEarthEquatorialRadius_m + 100e3) / el.a_m);
    el.e = uni(rng) * e_max;
    el.i_rad = std::acos(1.0 - 2.0 * uni(rng));
    el.raan_rad = 2.0 * M_PI * uni(rng);
    el.argp_rad = 2.0 * M_PI * uni(rng);
    el.nu_rad = 2.0 * M_PI * uni(rng);
    validate(el);
    const State s = to_state(el);
    const Elements back = to_elements(s);
    EXPECT_NEAR(back.a_m / el.a_m, 1.0, 1e-12) << k;
    EXPECT_NEAR(back.e, el.e, 1e-12) << k;
    EXPECT_NEAR(back.i_rad, el.i_rad, 1e-12) << k;
    const double si = std::sin(el.i_rad);
    EXPECT_NEAR(dang(back.raan_rad, el.raan_rad), 0.0, 1e-12 / si) << k;
    EXPECT_NEAR(dang(back.argp_rad, el.argp_rad), 0.0, 1e-12 / el.e + 1e-12 / si) << k;
    EXPECT_NEAR(dang(back.nu_rad, el.nu_rad), 0.0, 1e-12 / el.e) << k;
    EXPECT_NEAR(dang(back.argp_rad + back.nu_rad, el.argp_rad + el.nu_rad), 0.0, 1e-12 + 1e-12 / si) << k;
    worst_angle = std::max(worst_angle, std::abs(dang(back.argp_rad + back.nu_rad, el.argp_rad + el.nu_rad)));
    const State s2 = to_state(back);
    const double dr = (s2.r_eci_m - s.r_eci_m).norm() / s.r_eci_m.norm();
    const double dv = (s2.v_eci_mps - s.v_eci_mps).norm() / s.v_eci_mps.norm();
    EXPECT_LT(dr, 1e-13) << k;
    EXPECT_LT(dv, 1e-13) << k;
    worst_state = std::max({worst_state, dr, dv});
  }
  std::printf("[ measured ] random round trips: state %.2g relative, argument of latitude %.2g rad\n",
              worst_state, worst_angle);
}

void expect_state_round_trip(const Elements& el, double tol_rel = 1e-13) {
  const State s = to_state(el);
  const State s2 = to_state(to_elements(s));
  EXPECT_LT((s2.r_eci_m - s.r_eci_m).norm() / s.r_eci_m.norm(), tol_rel);
  EXPECT_LT((s2.v_eci_mps - s.v_eci_mps).norm() / s.v_eci_mps.norm(), tol_rel);
}

const double kLeo = kEarthEquatorialRadius_m + 500e3;

// e = 1e-9: above kCircularTolerance, so argp is kept, but it is defined only to about the
// rounding of the eccentricity vector over e: 1e-16 / 1e-9 = 1e-7 rad (1e-6 allowed). nu takes
// up the difference: u = argp + nu, and e itself, stay to 1e-12 rad / 1e-15 absolute.
TEST(OrbitElements, NearCircular) {
  const Elements el{kLeo, 1e-9, 0.7, 1.0, 2.0, 0.5};
  const Elements back = to_elements(to_state(el));
  EXPECT_NEAR(back.e, 1e-9, 1e-15);
  EXPECT_NEAR(dang(back.argp_rad, el.argp_rad), 0.0, 1e-6);
  EXPECT_NEAR(dang(back.argp_rad + back.nu_rad, 2.5), 0.0, 1e-12);
  EXPECT_NEAR(dang(back.raan_rad, 1.0), 0.0, 1e-13);
  expect_state_round_trip(el);
}

// e = 0 exactly: circular convention, argp = 0 and nu = u (from the ascending node).
TEST(OrbitElements, CircularConvention) {
  const Elements el{kLeo, 0.0, 0.7, 1.0, 2.0, 0.5};
  const Elements back = to_elements(to_state(el));
  EXPECT_LT(back.e, 1e-15);
  EXPECT_EQ(back.argp_rad, 0.0);
  EXPECT_NEAR(dang(back.nu_rad, 2.5), 0.0, 1e-13);
  EXPECT_NEAR(dang(back.raan_rad, 1.0), 0.0, 1e-13);
  expect_state_round_trip(el);
}

// i = 0: no node; raan = 0 and argp is the longitude of periapsis (Omega + omega of the input),
// nu unchanged.
TEST(OrbitElements, EquatorialConvention) {
  const Elements el{kLeo / 0.9, 0.1, 0.0, 1.0, 2.0, 0.5};
  const Elements back = to_elements(to_state(el));
  EXPECT_EQ(back.i_rad, 0.0);
  EXPECT_EQ(back.raan_rad, 0.0);
  EXPECT_NEAR(dang(back.argp_rad, 3.0), 0.0, 1e-13);
  EXPECT_NEAR(dang(back.nu_rad, 0.5), 0.0, 1e-13);
  expect_state_round_trip(el);
}

// Circular and equatorial: raan = argp = 0 and nu is the true longitude Omega + omega + nu.
TEST(OrbitElements, CircularEquatorialConvention) {
  const Elements el{kLeo, 0.0, 0.0, 1.0, 2.0, 0.5};
  const Elements back = to_elements(to_state(el));
  EXPECT_EQ(back.raan_rad, 0.0);
  EXPECT_EQ(back.argp_rad, 0.0);
  EXPECT_NEAR(dang(back.nu_rad, 3.5), 0.0, 1e-13);
  // the position is at true longitude 3.5 rad from +x
  const State s = to_state(el);
  EXPECT_NEAR(dang(std::atan2(s.r_eci_m.y(), s.r_eci_m.x()), 3.5), 0.0, 1e-13);
  expect_state_round_trip(el);
}

// i = pi (retrograde equatorial): raan = 0, angles from +x in the direction of motion
// (clockwise seen from +z).
TEST(OrbitElements, RetrogradeEquatorialConvention) {
  const Elements el{kLeo / 0.9, 0.1, M_PI, 0.0, 0.4, 0.5};
  const State s = to_state(el);
  const Elements back = to_elements(s);
  EXPECT_NEAR(back.i_rad, M_PI, 1e-15);
  EXPECT_EQ(back.raan_rad, 0.0);
  EXPECT_NEAR(dang(back.argp_rad, 0.4), 0.0, 1e-13);
  EXPECT_NEAR(dang(back.nu_rad, 0.5), 0.0, 1e-13);
  EXPECT_NEAR(dang(-std::atan2(s.r_eci_m.y(), s.r_eci_m.x()), 0.9), 0.0, 1e-13);
  expect_state_round_trip(el);
}

// Polar (i = 90 deg) and retrograde (i = 170 deg): ordinary orbits, full round trip.
TEST(OrbitElements, PolarAndRetrograde) {
  for (double i_deg : {90.0, 170.0}) {
    const Elements el{kLeo / 0.8, 0.2, i_deg * kDeg, 4.0, 5.0, 6.0};
    const Elements back = to_elements(to_state(el));
    EXPECT_NEAR(back.i_rad, el.i_rad, 1e-14) << i_deg;
    EXPECT_NEAR(dang(back.raan_rad, 4.0), 0.0, 1e-13) << i_deg;
    EXPECT_NEAR(dang(back.argp_rad, 5.0), 0.0, 1e-13) << i_deg;
    EXPECT_NEAR(dang(back.nu_rad, 6.0), 0.0, 1e-13) << i_deg;
    expect_state_round_trip(el);
  }
  // polar: the orbit normal is in the equatorial plane, so h_z = 0
  const State s = to_state({kLeo, 0.0, M_PI / 2, 1.0, 0.0, 0.3});
  EXPECT_NEAR(angular_momentum_m2ps(s).z() / angular_momentum_m2ps(s).norm(), 0.0, 1e-15);
}

// Slightly inclined orbits near the equatorial tolerance still round trip in state.
TEST(OrbitElements, NearlyEquatorial) {
  for (double i : {1e-13, 1e-10, 1e-7, M_PI - 1e-13, M_PI - 1e-9}) {
    expect_state_round_trip({kLeo / 0.9, 0.1, i, 1.0, 2.0, 0.5});
    expect_state_round_trip({kLeo, 0.0, i, 1.0, 2.0, 0.5});
  }
}

// The invariants of a state equal their element forms: energy -mu/(2a) (vis-viva) and
// |h| = sqrt(mu p) (eq. 3.13-3.15), 1e-14 relative (a few ulp).
TEST(OrbitElements, InvariantsOfTheState) {
  const Elements el{kLeo / 0.7, 0.3, 1.0, 2.0, 3.0, 4.0};
  const State s = to_state(el);
  EXPECT_NEAR(two_body_energy_m2ps2(s) / (-kMuEarth_m3ps2 / (2 * el.a_m)), 1.0, 1e-14);
  EXPECT_NEAR(angular_momentum_m2ps(s).norm() / std::sqrt(kMuEarth_m3ps2 * el.a_m * (1 - el.e * el.e)), 1.0,
              1e-14);
  // eq. 3.15 at periapsis and apoapsis
  EXPECT_NEAR(to_state({el.a_m, el.e, 1.0, 2.0, 3.0, 0.0}).r_eci_m.norm(), el.a_m * (1 - el.e), 1e-8);
  EXPECT_NEAR(to_state({el.a_m, el.e, 1.0, 2.0, 3.0, M_PI}).r_eci_m.norm(), el.a_m * (1 + el.e), 1e-8);
}

// ---- bad input: each throws Error whose message names the field ----

const Elements kGood{kLeo, 0.01, 1.0, 2.0, 3.0, 4.0};

TEST(OrbitBadInput, EccentricityOneOrMore) {
  for (double e : {1.0, 1.5}) {
    Elements el = kGood;
    el.e = e;
    test::expect_error([&] { validate(el); }, "e = ");
    test::expect_error([&] { (void)to_state(el); }, "0 <= e < 1");
  }
}

TEST(OrbitBadInput, NegativeEccentricity) {
  Elements el = kGood;
  el.e = -0.01;
  test::expect_error([&] { validate(el); }, "e = -0.01");
  test::expect_error([&] { (void)to_state(el); }, "e = -0.01");
}

TEST(OrbitBadInput, PerigeeInsideTheEarth) {
  Elements el = kGood;
  el.a_m = 6000e3;  // a below the Earth's radius
  test::expect_error([&] { validate(el); }, "perigee radius a_m (1 - e)");
  el.a_m = 7000e3;
  el.e = 0.2;  // a above, perigee 5600 km below
  test::expect_error([&] { validate(el); }, "below the Earth's equatorial radius");
  el.a_m = -7000e3;
  el.e = 0.1;
  test::expect_error([&] { validate(el); }, "a_m = -7000000");
}

TEST(OrbitBadInput, NanElement) {
  Elements el = kGood;
  el.i_rad = kNaN;
  test::expect_error([&] { validate(el); }, "i_rad");
  el = kGood;
  el.a_m = kNaN;
  test::expect_error([&] { (void)to_state(el); }, "a_m");
}

TEST(OrbitBadInput, InfiniteElement) {
  Elements el = kGood;
  el.nu_rad = kInf;
  test::expect_error([&] { validate(el); }, "nu_rad = inf");
  el = kGood;
  el.raan_rad = -kInf;
  test::expect_error([&] { (void)to_state(el); }, "raan_rad");
}

TEST(OrbitBadInput, NanState) {
  State s = to_state(kGood);
  s.r_eci_m.y() = kNaN;
  test::expect_error([&] { (void)to_elements(s); }, "r_eci_m");
  s = to_state(kGood);
  s.v_eci_mps.z() = kNaN;
  test::expect_error([&] { validate(s); }, "v_eci_mps");
}

TEST(OrbitBadInput, InfiniteState) {
  State s = to_state(kGood);
  s.v_eci_mps.x() = kInf;
  test::expect_error([&] { (void)to_elements(s); }, "v_eci_mps");
  s = to_state(kGood);
  s.r_eci_m.x() = -kInf;
  test::expect_error([&] { validate(s); }, "r_eci_m");
}

TEST(OrbitBadInput, ZeroPosition) {
  State s = to_state(kGood);
  s.r_eci_m.setZero();
  test::expect_error([&] { (void)to_elements(s); }, "r_eci_m is zero");
}

TEST(OrbitBadInput, NotAnEllipse) {
  State s = to_state(kGood);
  s.v_eci_mps *= 1.5;  // above escape speed (sqrt(2) x circular)
  test::expect_error([&] { (void)to_elements(s); }, "not on an elliptic orbit");
  s = to_state(kGood);
  s.v_eci_mps = s.r_eci_m.normalized() * 100.0;  // radial: r x v = 0
  test::expect_error([&] { (void)to_elements(s); }, "angular momentum");
  test::expect_error([&] { (void)to_elements(to_state(kGood), -1.0); }, "mu");
}

}  // namespace
}  // namespace magadcs::orbit
