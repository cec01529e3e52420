// The atmosphere models (env/atmosphere.hpp): Vallado's exponential table, Harris-Priester with
// Montenbruck & Gill's Table 3.8 and its diurnal bulge, the solar-flux tables, the geodetic
// height, and the errors outside the models' ranges.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <random>
#include <string>

#include "magadcs/env/atmosphere.hpp"
#include "magadcs/error.hpp"
#include "magadcs/field/geodesy.hpp"
#include "support.hpp"

namespace magadcs::env {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kA = 6378137.0;  // WGS84 a

// ---- geodetic height

// Against field::geodetic_to_ecef (the forward conversion, closed form): 2000 random points,
// latitudes -90..90 (the poles included), heights 0..2000 km. Bowring's one-step formula is
// exact there to the rounding of 8e6 m coordinates (measured 4e-9 m: printed); tolerance 1e-7 m
// (a millimetre error would already be 2e-7 of a 5 km scale height in density).
TEST(Atmosphere, GeodeticHeightRoundTrip) {
  std::mt19937_64 rng(84);
  std::uniform_real_distribution<double> lat(-M_PI / 2, M_PI / 2), lon(-M_PI, M_PI), h(0.0, 2000e3);
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    field::Geodetic g{lat(rng), lon(rng), h(rng)};
    if (k == 0) g.lat_rad = M_PI / 2;
    if (k == 1) g.lat_rad = -M_PI / 2;
    if (k == 2) g.lat_rad = 0.0;
    const Eigen::Vector3d r = field::geodetic_to_ecef(g);
    const double err = std::abs(geodetic_height_m(r) - g.height_m);
    worst = std::max(worst, err);
    EXPECT_LT(err, 1e-7) << g.lat_rad << " " << g.height_m;
  }
  std::printf("    geodetic height, 2000 points 0..2000 km: worst %.3g m\n", worst);
}

// ---- (a) exponential, Vallado Table 8-4 (3rd ed. p. 564), transcribed again here.

struct Band {
  double h0_km, rho0, H_km;
};
constexpr Band kTable84[] = {
    {0, 1.225, 7.249},        {25, 3.899e-2, 6.349},    {30, 1.774e-2, 6.682},    {40, 3.972e-3, 7.554},
    {50, 1.057e-3, 8.382},    {60, 3.206e-4, 7.714},    {70, 8.770e-5, 6.549},    {80, 1.905e-5, 5.799},
    {90, 3.396e-6, 5.382},    {100, 5.297e-7, 5.877},   {110, 9.661e-8, 7.263},   {120, 2.438e-8, 9.473},
    {130, 8.484e-9, 12.636},  {140, 3.845e-9, 16.149},  {150, 2.070e-9, 22.523},  {180, 5.464e-10, 29.740},
    {200, 2.789e-10, 37.105}, {250, 7.248e-11, 45.546}, {300, 2.418e-11, 53.628}, {350, 9.518e-12, 53.298},
    {400, 3.725e-12, 58.515}, {450, 1.585e-12, 60.828}, {500, 6.967e-13, 63.822}, {600, 1.454e-13, 71.835},
    {700, 3.614e-14, 88.667}, {800, 1.170e-14, 124.64}, {900, 5.245e-15, 181.05}, {1000, 3.019e-15, 268.00},
};

// At each base height the density is the nominal one exactly (exp(0) = 1).
TEST(Atmosphere, ExponentialAtBaseHeightsIsNominal) {
  for (const Band& b : kTable84) EXPECT_EQ(exponential_density_kgpm3(b.h0_km * 1000.0), b.rho0) << b.h0_km;
}

// Mid-band, by hand: 3.725e-12 exp(-25 / 58.515) = 2.429841365232729e-12 at 425 km,
// 1.225 exp(-10 / 7.249) = 0.3083376664828776 at 10 km, 2.070e-9 exp(-15 / 22.523) =
// 1.0634972035514863e-09 at 165 km (the values printed by a calculator to 16 digits): to 1e-14
// relative (a few ulp of exp). And the band's own formula at 100 random heights.
TEST(Atmosphere, ExponentialMidBand) {
  EXPECT_NEAR(exponential_density_kgpm3(425e3), 2.429841365232729e-12, 1e-14 * 2.43e-12);
  EXPECT_NEAR(exponential_density_kgpm3(10e3), 0.3083376664828776, 1e-14 * 0.31);
  EXPECT_NEAR(exponential_density_kgpm3(165e3), 1.0634972035514863e-09, 1e-14 * 1.06e-9);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(0.0, 1000e3);
  for (int k = 0; k < 100; ++k) {
    const double h = u(rng);
    const Band* b = &kTable84[0];
    for (const Band& x : kTable84) {
      if (x.h0_km * 1000.0 <= h) b = &x;
    }
    const double expected = b->rho0 * std::exp(-(h / 1000.0 - b->h0_km) / b->H_km);
    EXPECT_NEAR(exponential_density_kgpm3(h), expected, 1e-14 * expected) << h;
  }
  // from a position: on the equator at a + 425 km, and over the pole at b + 425 km
  EXPECT_NEAR(exponential_density_kgpm3(Eigen::Vector3d(kA + 425e3, 0.0, 0.0)), 2.429841365232729e-12,
              1e-13 * 2.43e-12);
  const double b_m = kA * (1.0 - 1.0 / 298.257223563);
  EXPECT_NEAR(exponential_density_kgpm3(Eigen::Vector3d(0.0, 0.0, -(b_m + 425e3))), 2.429841365232729e-12,
              1e-13 * 2.43e-12);
}

TEST(Atmosphere, ExponentialOutOfRange) {
  test::expect_error(
      [] { (void)exponential_density_kgpm3(-1.0); },
      "exponential atmosphere: height -0.001 km is below the model's floor 0 km (range 0 km to 1000 km)");
  test::expect_error(
      [] { (void)exponential_density_kgpm3(1000.5e3); },
      "exponential atmosphere: height 1000.5 km is above the model's top 1000 km (range 0 km to 1000 km");
  test::expect_error([] { (void)exponential_density_kgpm3(std::numeric_limits<double>::infinity()); },
                     "exponential atmosphere: height is not finite");
  test::expect_error([] { (void)exponential_density_kgpm3(Eigen::Vector3d(std::nan(""), 0.0, 0.0)); },
                     "position r_m is not finite");
  EXPECT_EQ(exponential_density_kgpm3(1500e3, {AboveTop::clamp}), 3.019e-15);
  EXPECT_EQ(exponential_density_kgpm3(1500e3, {AboveTop::zero}), 0.0);
  EXPECT_EQ(exponential_density_kgpm3(1000e3), 3.019e-15);  // the top itself is in range
}

// ---- (b) Harris-Priester, M&G Table 3.8, transcribed again here [g/km^3].

struct HpRow {
  double h_km, rho_min, rho_max;
};
constexpr HpRow kTable38[] = {
    {100, 497400.0, 497400.0}, {120, 24900.0, 24900.0},   {130, 8377.0, 8710.0},    {140, 3899.0, 4059.0},
    {150, 2122.0, 2215.0},     {160, 1263.0, 1344.0},     {170, 800.8, 875.8},      {180, 528.3, 601.0},
    {190, 361.7, 429.7},       {200, 255.7, 316.2},       {210, 183.9, 239.6},      {220, 134.1, 185.3},
    {230, 99.49, 145.5},       {240, 74.88, 115.7},       {250, 57.09, 93.08},      {260, 44.03, 75.55},
    {270, 34.30, 61.82},       {280, 26.97, 50.95},       {290, 21.39, 42.26},      {300, 17.08, 35.26},
    {320, 10.99, 25.11},       {340, 7.214, 18.19},       {360, 4.824, 13.37},      {380, 3.274, 9.955},
    {400, 2.249, 7.492},       {420, 1.558, 5.684},       {440, 1.091, 4.355},      {460, 0.7701, 3.362},
    {480, 0.5474, 2.612},      {500, 0.3916, 2.042},      {520, 0.2819, 1.605},     {540, 0.2042, 1.267},
    {560, 0.1488, 1.005},      {580, 0.1092, 0.7997},     {600, 0.08070, 0.6390},   {620, 0.06012, 0.5123},
    {640, 0.04519, 0.4121},    {660, 0.03430, 0.3325},    {680, 0.02632, 0.2691},   {700, 0.02043, 0.2185},
    {720, 0.01607, 0.1779},    {740, 0.01281, 0.1452},    {760, 0.01036, 0.1190},   {780, 0.008496, 0.09776},
    {800, 0.007069, 0.08059},  {840, 0.004680, 0.05741},  {880, 0.003200, 0.04210}, {920, 0.002210, 0.03130},
    {960, 0.001560, 0.02360},  {1000, 0.001150, 0.01810},
};

// The Sun in the equatorial plane at right ascension 40 deg: the apex at 70 deg, the antapex at
// 250 deg, both on the equator, where a position (a + h) along them has geodetic height h.
const Eigen::Vector3d kSunDir(std::cos(40 * kDeg), std::sin(40 * kDeg), 0.0);
Eigen::Vector3d on_equator(double ra_deg, double h_m) {
  return (kA + h_m) * Eigen::Vector3d(std::cos(ra_deg * kDeg), std::sin(ra_deg * kDeg), 0.0);
}

// At the 50 table heights: the antapex density is rho_m and the apex density rho_M of Table 3.8
// to rounding (1e-15 relative: the g/km^3 -> kg/m^3 scaling and exp(0)), by both entry points
// (from a position 1e-12 relative: the equatorial height is a + h to ~1e-9 m, i.e. 1e-13 of a
// 5 km scale height).
TEST(Atmosphere, HarrisPriesterAtTableHeightsIsTable38) {
  for (double n : {2.0, 6.0}) {
    const HarrisPriester hp({n});
    for (const HpRow& row : kTable38) {
      const double h = row.h_km * 1000.0;
      const double rm = row.rho_min * 1e-12;
      const double rM = row.rho_max * 1e-12;
      EXPECT_NEAR(hp.density_kgpm3(h, -1.0), rm, 1e-15 * rm) << row.h_km;
      EXPECT_NEAR(hp.density_kgpm3(h, 1.0), rM, 1e-15 * rM) << row.h_km;
      EXPECT_NEAR(hp.density_kgpm3(on_equator(250.0, h), kSunDir), rm, 1e-12 * rm) << row.h_km;
      EXPECT_NEAR(hp.density_kgpm3(on_equator(70.0, h), kSunDir), rM, 1e-12 * rM) << row.h_km;
    }
  }
}

// Between the heights, the exponential interpolation equals the hand formula written as a
// geometric interpolation, rho_i (rho_i+1 / rho_i)^((h - h_i) / (h_i+1 - h_i)) (the same
// function computed another way): to 1e-13 relative at 300 random heights. And one point by
// hand: 425 km, rho_m = 1.558 (1.091/1.558)^(1/4) = 1.4252195717640845, rho_M = 5.684
// (4.355/5.684)^(1/4) = 5.317868473826837 g/km^3; at psi = 90 deg with n = 2 the weight is
// cos^2(45 deg) = 1/2: 3.3715440227954607 g/km^3.
TEST(Atmosphere, HarrisPriesterBetweenHeights) {
  const HarrisPriester hp;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(100e3, 1000e3);
  for (int k = 0; k < 300; ++k) {
    const double h = u(rng);
    std::size_t i = 0;
    while (i + 2 < std::size(kTable38) && kTable38[i + 1].h_km * 1000.0 <= h) ++i;
    const HpRow& lo = kTable38[i];
    const HpRow& hi = kTable38[i + 1];
    const double s = (h / 1000.0 - lo.h_km) / (hi.h_km - lo.h_km);
    const double rm = lo.rho_min * std::pow(hi.rho_min / lo.rho_min, s) * 1e-12;
    const double rM = lo.rho_max * std::pow(hi.rho_max / lo.rho_max, s) * 1e-12;
    EXPECT_NEAR(hp.density_kgpm3(h, -1.0), rm, 1e-13 * rm) << h;
    EXPECT_NEAR(hp.density_kgpm3(h, 1.0), rM, 1e-13 * rM) << h;
  }
  EXPECT_NEAR(hp.density_kgpm3(425e3, -1.0), 1.4252195717640845e-12, 1e-14 * 1.43e-12);
  EXPECT_NEAR(hp.density_kgpm3(425e3, 1.0), 5.317868473826837e-12, 1e-14 * 5.32e-12);
  EXPECT_NEAR(hp.density_kgpm3(425e3, 0.0), 3.3715440227954607e-12, 1e-14 * 3.37e-12);
}

// The diurnal bulge: apex -> rho_M, antapex -> rho_m, and between them the weight
// cos^n(psi/2): at the sub-solar point (psi = 30 deg, the lag) and at psi = 90 and 120 deg,
// for n = 2, 6 and 3 (a non-even exponent, through std::pow), against cos(psi/2)^n computed
// directly (to 1e-14 relative). The apex follows the Sun in right ascension and declination.
TEST(Atmosphere, HarrisPriesterDiurnalBulge) {
  const double h = 450e3;
  for (double n : {2.0, 6.0, 3.0}) {
    const HarrisPriester hp({n});
    const double rm = hp.density_kgpm3(h, -1.0);
    const double rM = hp.density_kgpm3(h, 1.0);
    EXPECT_GT(rM, 2.0 * rm);  // Table 3.8 at 450 km: 4.35 / 1.091 ~ 3.6 (at 440 km)
    for (double psi_deg : {0.0, 30.0, 90.0, 120.0, 180.0}) {
      const double w = std::pow(std::cos(psi_deg * kDeg / 2.0), n);
      const double expected = rm + (rM - rm) * w;
      // the sub-solar point is psi = 30 deg from the apex at RA 70
      const double got = hp.density_kgpm3(on_equator(70.0 + psi_deg, h), kSunDir);
      EXPECT_NEAR(got, expected, 1e-12 * expected) << n << " " << psi_deg;
      EXPECT_NEAR(hp.density_kgpm3(h, std::cos(psi_deg * kDeg)), expected, 1e-14 * expected)
          << n << " " << psi_deg;
    }
  }
  // a Sun at declination 20 deg, RA 100 deg: the apex is at RA 130, dec 20
  const HarrisPriester hp;
  const double dec = 20 * kDeg;
  const Eigen::Vector3d s(std::cos(dec) * std::cos(100 * kDeg), std::cos(dec) * std::sin(100 * kDeg),
                          std::sin(dec));
  const Eigen::Vector3d eb = hp.bulge_apex_eci(s);
  EXPECT_NEAR(std::atan2(eb.y(), eb.x()) / kDeg, 130.0, 1e-12);
  EXPECT_NEAR(std::asin(eb.z()) / kDeg, 20.0, 1e-12);
  // a position along the apex at geodetic height 450 km gets rho_M (Newton on the height)
  Eigen::Vector3d r = (kA + h) * eb;
  for (int k = 0; k < 3; ++k) r += (h - geodetic_height_m(r)) * eb;
  EXPECT_NEAR(hp.density_kgpm3(r, s), hp.density_kgpm3(h, 1.0), 1e-10 * hp.density_kgpm3(h, 1.0));
  // and the magnitude of the Sun vector does not matter
  EXPECT_EQ(hp.density_kgpm3(r, 1.5e11 * s), hp.density_kgpm3(r, s));
}

TEST(Atmosphere, HarrisPriesterOutOfRange) {
  const HarrisPriester hp;
  test::expect_error(
      [&] { (void)hp.density_kgpm3(99.5e3, 0.0); },
      "Harris-Priester: height 99.5 km is below the model's floor 100 km (range 100 km to 1000 km)");
  test::expect_error([&] { (void)hp.density_kgpm3(on_equator(0.0, 95e3), kSunDir); }, "height 95");
  test::expect_error(
      [&] { (void)hp.density_kgpm3(1200e3, 0.0); },
      "Harris-Priester: height 1200 km is above the model's top 1000 km (range 100 km to 1000 km; "
      "above_top = clamp or zero accepts it)");
  const HarrisPriester clamp({2.0, 30 * kDeg, AboveTop::clamp});
  const HarrisPriester zero({2.0, 30 * kDeg, AboveTop::zero});
  EXPECT_EQ(clamp.density_kgpm3(1200e3, 0.3), clamp.density_kgpm3(1000e3, 0.3));
  EXPECT_EQ(clamp.density_kgpm3(1200e3, -1.0), 0.001150e-12);
  EXPECT_EQ(zero.density_kgpm3(1200e3, 0.3), 0.0);
  EXPECT_GT(zero.density_kgpm3(999e3, 0.3), 0.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  test::expect_error([&] { (void)hp.density_kgpm3(Eigen::Vector3d(nan, 7e6, 0.0), kSunDir); },
                     "Harris-Priester: position r_eci_m is not finite");
  test::expect_error([&] { (void)hp.density_kgpm3(on_equator(0.0, 400e3), Eigen::Vector3d(0, nan, 0)); },
                     "sun_dir_eci is not finite");
  test::expect_error([&] { (void)hp.density_kgpm3(on_equator(0.0, 400e3), Eigen::Vector3d::Zero()); },
                     "sun_dir_eci is zero");
  test::expect_error([&] { (void)hp.density_kgpm3(nan, 0.0); }, "Harris-Priester: height is not finite");
  test::expect_error([] { HarrisPriester({0.5}); }, "cos_exponent = 0.5 must be in 1..12");
}

// ---- solar-flux tables (Hatten & Russell's cubic fits)

// Properties a transcription error in the 400 coefficients would break: at each flux of 65..275
// sfu (step 5) every density is positive, the apex's is at least the antapex's, and both
// decrease with height; above 200 km, where solar
// heating governs, both densities grow with the flux; the tables are continuous in flux (the
// change from F to F + 1 sfu is below 5 % at every height: the steepest, 3.3 %/sfu at 65 sfu and
// 400-600 km, is a density going as F^2 there). And the ratio to M&G's Table 3.8 at
// F10.7 = 150 is printed for docs/environment.md (two different published sets).
// The fits against the model's own Fortran (harris_priester_mod_dist.f90 of the paper's
// supplement): SatelliteToolboxAtmosphericModels.jl's tests quote its densities at F10.7 = 150
// sfu, 2003-03-21 01:00 UTC, on the equator at 165.87 deg E, n = 2.001, at 200, 500 and 800 km:
// 3.216921952487804e-10, 1.367889737809932e-12, 3.454417802095930e-14 kg/m^3. These are table
// heights (the Fortran's smoothing of scale heights has no effect there) at one place and time,
// so each must be rho_m + (rho_M - rho_m) w with ONE weight w = cos^n(psi/2). Measured: the
// weights at 500 and 800 km agree to 5e-6, the one at 200 km differs by 9e-5 (some small
// difference of the Fortran there, unexplained; 1e-5 of the density): bound 2e-4. This checks
// rows 10, 30 and 45 of the 400 transcribed coefficients to ~1e-5 in density.
TEST(Atmosphere, HarrisPriesterFitsAgreeWithTheirFortran) {
  const HarrisPriester hp = HarrisPriester::for_solar_flux(150.0);
  const double h[3] = {200e3, 500e3, 800e3};
  const double fortran[3] = {3.216921952487804e-10, 1.367889737809932e-12, 3.454417802095930e-14};
  double w[3];
  for (int k = 0; k < 3; ++k) {
    const double rm = hp.density_kgpm3(h[k], -1.0);
    const double rM = hp.density_kgpm3(h[k], 1.0);
    w[k] = (fortran[k] - rm) / (rM - rm);
  }
  std::printf("    Hatten & Russell Fortran at 200/500/800 km: implied weights %.12f %.12f %.12f\n", w[0],
              w[1], w[2]);
  EXPECT_GT(w[0], 0.0);
  EXPECT_LT(w[0], 1.0);
  EXPECT_NEAR(w[1], w[0], 2e-4);
  EXPECT_NEAR(w[2], w[0], 2e-4);
  EXPECT_NEAR(w[2], w[1], 2e-5);
}

TEST(Atmosphere, HarrisPriesterSolarFluxTables) {
  for (double F = 65.0; F <= 275.0; F += 5.0) {
    const HarrisPriester hp = HarrisPriester::for_solar_flux(F);
    EXPECT_EQ(hp.solar_flux_sfu(), F);
    const HarrisPriester hp1 = HarrisPriester::for_solar_flux(std::min(F + 1.0, 275.0));
    const HarrisPriester lower = HarrisPriester::for_solar_flux(std::max(F - 5.0, 65.0));
    for (std::size_t i = 0; i < HarrisPriester::kRows; ++i) {
      EXPECT_GT(hp.rho_min_kgpm3()[i], 0.0) << F << " " << i;
      EXPECT_GT(hp.rho_max_kgpm3()[i], 0.0) << F << " " << i;
      EXPECT_GE(hp.rho_max_kgpm3()[i], hp.rho_min_kgpm3()[i]) << F << " " << i;  // apex >= antapex
      if (i > 0) {
        EXPECT_LT(hp.rho_min_kgpm3()[i], hp.rho_min_kgpm3()[i - 1]) << F << " " << i;
        EXPECT_LT(hp.rho_max_kgpm3()[i], hp.rho_max_kgpm3()[i - 1]) << F << " " << i;
      }
      if (hp.heights_m()[i] >= 200e3 && F > 65.0) {
        EXPECT_GT(hp.rho_min_kgpm3()[i], lower.rho_min_kgpm3()[i]) << F << " " << i;
        EXPECT_GT(hp.rho_max_kgpm3()[i], lower.rho_max_kgpm3()[i]) << F << " " << i;
      }
      EXPECT_LT(std::abs(hp1.rho_min_kgpm3()[i] / hp.rho_min_kgpm3()[i] - 1.0), 0.05) << F << " " << i;
      EXPECT_LT(std::abs(hp1.rho_max_kgpm3()[i] / hp.rho_max_kgpm3()[i] - 1.0), 0.05) << F << " " << i;
    }
  }
  // the bulge and the band interpolation are the same as with Table 3.8
  const HarrisPriester hp150 = HarrisPriester::for_solar_flux(150.0);
  const HarrisPriester mg;
  EXPECT_NEAR(hp150.density_kgpm3(400e3, -1.0), hp150.rho_min_kgpm3()[24], 1e-15 * hp150.rho_min_kgpm3()[24]);
  std::printf("    F10.7 = 150 fits / M&G Table 3.8:  h_km  rho_min  rho_max\n");
  for (std::size_t i : {0u, 1u, 5u, 10u, 19u, 24u, 29u, 34u, 39u, 44u, 49u}) {
    std::printf("      %6.0f  %6.3f  %6.3f\n", mg.heights_m()[i] / 1000.0,
                hp150.rho_min_kgpm3()[i] / mg.rho_min_kgpm3()[i],
                hp150.rho_max_kgpm3()[i] / mg.rho_max_kgpm3()[i]);
  }
  // solar maximum vs minimum at 400 km, apex: an order of magnitude
  const double ratio = HarrisPriester::for_solar_flux(275.0).density_kgpm3(400e3, 1.0) /
                       HarrisPriester::for_solar_flux(65.0).density_kgpm3(400e3, 1.0);
  std::printf("    400 km apex density, F10.7 275 / 65: %.2f\n", ratio);
  EXPECT_GT(ratio, 5.0);
  test::expect_error([] { (void)HarrisPriester::for_solar_flux(60.0); },
                     "Harris-Priester: F10.7 = 60 sfu is outside the fits' range 65 to 275 sfu");
  test::expect_error([] { (void)HarrisPriester::for_solar_flux(std::nan("")); }, "outside the fits' range");
  EXPECT_TRUE(std::isnan(mg.solar_flux_sfu()));
}

}  // namespace
}  // namespace magadcs::env
