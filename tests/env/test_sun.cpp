// The Sun's position (env/sun.hpp) against Vallado's Example 5-1, the Astronomical Almanac's
// low-precision formula (written out here), the equinox and solstice of 2024, and SunTrack
// against direct evaluation.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>

#include "magadcs/env/sun.hpp"
#include "magadcs/error.hpp"
#include "magadcs/time/epoch.hpp"
#include "support.hpp"

namespace magadcs::env {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kArcsec = kDeg / 3600.0;

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) / kDeg;
}

// The Astronomical Almanac's low-precision formula for the Sun ("Low precision formulas for the
// Sun", sec. C of every edition; e.g. AA 2000 p. C24): apparent coordinates of date, precision
// 0.01 deg over 1950-2050. n = days from J2000.0. Returns the unit vector (mean equator of date)
// and the distance [AU]; `extra_lambda_rad` is added to the ecliptic longitude.
struct AlmanacSun {
  Eigen::Vector3d dir;
  double r_au;
};
AlmanacSun almanac_sun(double jd, double extra_lambda_rad = 0.0) {
  const double n = jd - 2451545.0;
  const double L = 280.460 + 0.9856474 * n;           // mean longitude, aberration included [deg]
  const double g = (357.528 + 0.9856003 * n) * kDeg;  // mean anomaly
  const double lambda = (L + 1.915 * std::sin(g) + 0.020 * std::sin(2.0 * g)) * kDeg + extra_lambda_rad;
  const double eps = (23.439 - 0.0000004 * n) * kDeg;  // obliquity of the ecliptic
  const double R = 1.00014 - 0.01671 * std::cos(g) - 0.00014 * std::cos(2.0 * g);
  // RA and declination of date, as the almanac gives them, then the unit vector
  const double ra = std::atan2(std::cos(eps) * std::sin(lambda), std::cos(lambda));
  const double dec = std::asin(std::sin(eps) * std::sin(lambda));
  return {Eigen::Vector3d(std::cos(dec) * std::cos(ra), std::cos(dec) * std::sin(ra), std::sin(dec)), R};
}

// Vallado, Fundamentals of Astrodynamics and Applications, Example 5-1 (4th ed. 2013, p. 280;
// the same in 3rd ed. 2007): 2006 April 2, 00:00 UTC, the Sun's position vector from
// Algorithm 29 (the almanac's low-precision series), mean equator and equinox of date:
//     r_sun = 0.9771945 I + 0.1924424 J + 0.0834308 K  AU
// Algorithm 29 is good to 0.01 deg and gives the APPARENT direction (its mean longitude
// 280.460 deg has the 20.5 arcsec of aberration in it); ERFA's geometric direction differs by
// that (0.0057 deg) plus the series' error: tolerance 0.01 deg, the algorithm's stated
// precision. Distance to 1e-4 AU: the book's 7 digits; the series' distance terms; and the
// Earth's 4670 km (3.1e-5 AU) wobble about the Earth-Moon barycentre, which the series omits.
TEST(Sun, ValladoExample5_1) {
  const Epoch e = Epoch::from_utc(2006, 4, 2);
  const Eigen::Vector3d r = sun_position_eci_m(e);
  const Eigen::Vector3d vallado(0.9771945, 0.1924424, 0.0834308);
  const double ang = angle_deg(r, vallado);
  const double dr_au = r.norm() / kAstronomicalUnit_m - vallado.norm();
  std::printf("    Vallado Ex. 5-1: angle %.5f deg, distance %+.2e AU\n", ang, dr_au);
  EXPECT_LT(ang, 0.01);
  EXPECT_LT(std::abs(dr_au), 1e-4);
  // the unit vector
  EXPECT_NEAR(sun_direction_eci(e).norm(), 1.0, 1e-15);
  EXPECT_LT(angle_deg(sun_direction_eci(e), r), 1e-12);
  // and the GCRS (J2000) position is 0.087 deg away: 6.25 years of general precession (50.29
  // arcsec/yr, a turn about the ecliptic pole, and the Sun is on the ecliptic), to 0.002 deg
  // (the ecliptic's own motion, 47 arcsec/century, and the frame bias, 0.02 arcsec)
  const double gcrs_ang = angle_deg(sun_position_gcrs_m(e), r);
  EXPECT_NEAR(gcrs_ang, 6.25 * 50.29 / 3600.0, 0.002) << gcrs_ang;
}

// 100 dates 1950-2050 (seeded) and the two ends, against the almanac's formula: angle below
// 0.01 deg, the formula's stated precision. The residual is the formula's: ERFA's series is good
// to 4.6 km (2e-6 deg). Part of it is the formula's aberration (20.5 arcsec, the apparent Sun
// lags the geometric one): with it put back (geometric longitude = apparent + 20.4955" / R) the
// mean residual must fall (measured: 0.0042 -> 0.0028 deg mean, 0.0093 -> 0.0088 deg worst; the
// rest is the series' truncation and its lack of nutation). Distance below 2e-4 AU (its
// 5-digit coefficients; the lunar wobble it omits is 3.1e-5 AU). A wrong frame (J2000 axes) is
// 0.7 deg off by 2050, a wrong time scale by a minute 0.0007 deg.
TEST(Sun, AlmanacLowPrecision1950To2050) {
  std::mt19937_64 rng(19502050);
  const double jd0 = 2433282.5;  // 1950-01-01 0h
  const double jd1 = 2469807.5;  // 2050-01-01 0h
  std::uniform_real_distribution<double> u(jd0, jd1);
  double worst = 0.0;
  double worst_geometric = 0.0;
  double sum = 0.0;
  double sum_geometric = 0.0;
  double worst_r = 0.0;
  for (int k = 0; k < 102; ++k) {
    const double jd = (k == 100) ? jd0 : (k == 101 ? jd1 : u(rng));
    const Epoch e = Epoch::from_julian_date_utc(jd);
    const double jd_tt = e.julian_date_tt();
    const Eigen::Vector3d r = sun_position_eci_m(e);
    const AlmanacSun aa = almanac_sun(jd_tt);
    const AlmanacSun aa_geo = almanac_sun(jd_tt, 20.4955 * kArcsec / aa.r_au);
    const double ang = angle_deg(r, aa.dir);
    const double ang_geo = angle_deg(r, aa_geo.dir);
    const double dr = std::abs(r.norm() / kAstronomicalUnit_m - aa.r_au);
    EXPECT_LT(ang, 0.01) << e.iso();
    EXPECT_LT(ang_geo, 0.01) << e.iso();
    EXPECT_LT(dr, 2e-4) << e.iso();
    worst = std::max(worst, ang);
    worst_geometric = std::max(worst_geometric, ang_geo);
    sum += ang;
    sum_geometric += ang_geo;
    worst_r = std::max(worst_r, dr);
  }
  EXPECT_LT(sum_geometric, 0.8 * sum);
  std::printf(
      "    almanac formula, 102 dates 1950-2050: worst %.5f deg, mean %.5f deg (apparent); with the "
      "aberration restored worst %.5f, mean %.5f deg; distance within %.2e AU\n",
      worst, sum / 102, worst_geometric, sum_geometric / 102, worst_r);
}

// The 2024 March equinox (2024-03-20 03:06 UTC) and June solstice (2024-06-20 20:51 UTC), as
// published by the US Naval Observatory (Earth's Seasons table): at the equinox the Sun's
// APPARENT longitude is 0, so the geometric mean-of-date declination is sin(eps) (20.5" -
// dpsi), below 0.0045 deg for any nutation dpsi (|dpsi| < 17.3"), plus the rounding of the time
// to the minute (0.0004 deg); tolerance 0.006 deg. In J2000 axes (GCRS) it is 0.13 deg
// (24 years of precession moved the equinox by 0.34 deg along the ecliptic): the check tells
// the frames apart. At the solstice the declination is stationary at the mean obliquity of
// date, 23.43613 deg (IAU 2006: 84381.406" - 46.836769" T, T = 0.2447): to 0.002 deg.
TEST(Sun, EquinoxAndSolstice2024AreOfDate) {
  const Epoch eq = Epoch::from_utc(2024, 3, 20, 3, 6);
  const Eigen::Vector3d s = sun_direction_eci(eq);
  const double dec_deg = std::asin(s.z()) / kDeg;
  const double dec_gcrs_deg = std::asin(sun_position_gcrs_m(eq).normalized().z()) / kDeg;
  std::printf("    2024 equinox: declination %.5f deg (ECI, of date), %.4f deg (GCRS)\n", dec_deg,
              dec_gcrs_deg);
  EXPECT_LT(std::abs(dec_deg), 0.006);
  EXPECT_GT(std::abs(dec_gcrs_deg), 0.1);
  EXPECT_GT(s.x(), 0.99);  // towards the vernal equinox
  const Epoch so = Epoch::from_utc(2024, 6, 20, 20, 51);
  const double T = (so.julian_date_tt() - 2451545.0) / 36525.0;
  const double eps_deg = (84381.406 - 46.836769 * T) / 3600.0;
  const double dec_so_deg = std::asin(sun_direction_eci(so).z()) / kDeg;
  std::printf("    2024 solstice: declination %.5f deg, mean obliquity %.5f deg\n", dec_so_deg, eps_deg);
  EXPECT_NEAR(dec_so_deg, eps_deg, 0.002);
}

// The velocity of sun_state_eci against a central difference of positions (+-60 s: truncation
// (60 s)^2 |d3r/dt3| / 6 ~ 1e-9 m/s): to 1e-3 m/s, far inside the series' own ~1e-2 m/s; and the
// position is sun_position_eci_m's exactly.
TEST(Sun, StateVelocityIsTheDerivative) {
  for (const Epoch& e : {Epoch::from_utc(1999, 7, 27, 2, 51, 34.6), Epoch::from_utc(2026, 6, 1, 12)}) {
    const SunState st = sun_state_eci(e);
    EXPECT_EQ(st.r_m, sun_position_eci_m(e));
    const Eigen::Vector3d fd =
        (sun_position_eci_m(e.plus_seconds(60.0)) - sun_position_eci_m(e.plus_seconds(-60.0))) / 120.0;
    EXPECT_LT((st.v_mps - fd).norm(), 1e-3) << (st.v_mps - fd).transpose();
    EXPECT_NEAR(st.v_mps.norm(), 29.8e3, 0.6e3);  // the Earth's orbital speed, 29.3-30.3 km/s
  }
}

// SunTrack against direct evaluation over 30 days at 3000 random times (seeded) and both ends.
// The cubic Hermite remainder is h^4/384 |d4r/dt4|, with |d4r/dt4| = n^4 R (the orbit, 2.4e-16
// m/s^4) + n_m^4 a_m (the Earth's wobble about the Earth-Moon barycentre, 4670 km at 2.66e-6
// rad/s: 2.3e-16): 1.6e-7 m at 600 s, 2e-4 m at 1 h, 0.27 m at 6 h. Measured (printed): 8 mm at
// 600 s and 1 h, where eraEpv00's velocity (consistent with its position to ~1e-4 m/s) sets the
// floor through the node tangents, and 0.32 m at 6 h. Bounds: 5 cm, 5 cm, 1 m.
TEST(Sun, TrackInterpolationAgainstDirect) {
  const Epoch e0 = Epoch::from_utc(2026, 3, 1, 0, 0, 0.0);
  const double span = 30.0 * 86400.0;
  for (const auto& [step, tol_m] :
       {std::pair{600.0, 0.05}, std::pair{3600.0, 0.05}, std::pair{21600.0, 1.0}}) {
    const SunTrack track(e0, span, step);
    std::mt19937_64 rng(600);
    std::uniform_real_distribution<double> u(0.0, span);
    double worst = 0.0;
    double worst_ang = 0.0;
    for (int k = 0; k < 3000; ++k) {
      const double t = (k == 0) ? 0.0 : (k == 1 ? span : u(rng));
      const Eigen::Vector3d direct = sun_position_eci_m(e0.plus_seconds(t));
      const Eigen::Vector3d interp = track.r_eci_m(t);
      worst = std::max(worst, (interp - direct).norm());
      worst_ang = std::max(worst_ang, angle_deg(interp, direct) * kDeg);
    }
    std::printf("    SunTrack step %6.0f s (%zu nodes): worst %.3g m, %.3g rad\n", step, track.node_count(),
                worst, worst_ang);
    EXPECT_LT(worst, tol_m) << step;
    EXPECT_NEAR(track.direction_eci(1234.5).norm(), 1.0, 1e-15);
  }
}

TEST(Sun, TrackRejectsBadArguments) {
  const Epoch e0 = Epoch::from_utc(2026, 3, 1);
  const SunTrack track(e0, 3600.0, 600.0);
  test::expect_error([&] { (void)track.r_eci_m(3601.0); },
                     "t_s = 3601 s is outside the track's span 0..3600 s");
  test::expect_error([&] { (void)track.r_eci_m(-1.0); }, "outside the track's span");
  test::expect_error([&] { (void)track.r_eci_m(std::nan("")); }, "outside the track's span");
  test::expect_error([&] { SunTrack(e0, 3600.0, 0.0); }, "step_s = 0 must be in (0, 86400] s");
  test::expect_error([&] { SunTrack(e0, 3600.0, 1e5); }, "step_s = 100000");
  test::expect_error([&] { SunTrack(e0, -1.0); }, "duration_s = -1 must be finite and >= 0");
  // a zero-length track has two nodes and answers at t = 0
  const SunTrack zero(e0, 0.0);
  EXPECT_LT((zero.r_eci_m(0.0) - sun_position_eci_m(e0)).norm(), 1e-3);
}

}  // namespace
}  // namespace magadcs::env
