// An independent implementation: GMT's mgd77magref (Debian package gmt, IGRF-13 built in),
// called through shared/peers/gmt_igrf.sh, on 1000 random points.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "magadcs/field/loaders.hpp"
#include "magadcs/field/model.hpp"
#include "support.hpp"

namespace magadcs::field {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Tolerance 0.1 nT per component, the bound. GMT's embedded IGRF-13 reproduces the
// table to 1e-7 nT (SOURCES.md); GMT and the Fortran code use the ellipsoid
// a^2 = 40680631.6, b^2 = 40408296.0 km^2, and so does this comparison, leaving the
// differences of GMT's own arithmetic (measured: printed below).
TEST(GmtPeer, Igrf13On1000RandomPoints) {
  const std::string script = test::shared_path("peers/gmt_igrf.sh");
  const std::string coeffs = test::shared_path("data/igrf/igrf13coeffs.txt");
  MAGADCS_REQUIRE_FILE(script);
  MAGADCS_REQUIRE_FILE(coeffs);
  ASSERT_EQ(std::system("command -v gmt >/dev/null 2>&1"), 0)
      << "gmt is not installed: tools/bootstrap.sh installs Debian package gmt";

  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  struct P {
    double lat, lon, h_km, year;
  };
  std::vector<P> pts;
  for (int i = 0; i < 1000; ++i) {
    pts.push_back({std::asin(2.0 * u01(rng) - 1.0) / kDeg, -180.0 + 360.0 * u01(rng), 1000.0 * u01(rng),
                   1900.0 + 125.0 * u01(rng)});
  }
  const std::string dir = testing::TempDir();
  const std::string in = dir + "/magadcs_gmt_in.txt";
  const std::string out = dir + "/magadcs_gmt_out.txt";
  {
    std::ofstream f(in);
    f.precision(12);
    for (const auto& p : pts) f << p.lon << " " << p.lat << " " << p.h_km << " " << p.year << "\n";
  }
  const std::string cmd = "sh '" + script + "' < '" + in + "' > '" + out + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream f(out);
  const FieldModel m(read_model_file(coeffs));
  double worst = 0.0;
  std::size_t n = 0;
  for (const auto& p : pts) {
    double X = 0, Y = 0, Z = 0;
    ASSERT_TRUE(f >> X >> Y >> Z) << "GMT output ends after " << n << " lines";
    ++n;
    const MagneticElements e =
        m.geodetic(p.year, {p.lat * kDeg, p.lon * kDeg, p.h_km * 1e3}, {}, Ellipsoid::igrf_fortran());
    const std::string at = "lat " + std::to_string(p.lat) + " lon " + std::to_string(p.lon) + " h " +
                           std::to_string(p.h_km) + " km year " + std::to_string(p.year);
    EXPECT_NEAR(e.X_T * 1e9, X, 0.1) << at;
    EXPECT_NEAR(e.Y_T * 1e9, Y, 0.1) << at;
    EXPECT_NEAR(e.Z_T * 1e9, Z, 0.1) << at;
    worst =
        std::max({worst, std::abs(e.X_T * 1e9 - X), std::abs(e.Y_T * 1e9 - Y), std::abs(e.Z_T * 1e9 - Z)});
  }
  EXPECT_EQ(n, 1000u);
  std::cout << "[ measured ] GMT mgd77magref vs magadcs, 1000 points: max |d| = " << worst << " nT\n";
}

}  // namespace
}  // namespace magadcs::field
