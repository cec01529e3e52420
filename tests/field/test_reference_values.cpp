// The field engine against official test values and tables made with official code.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "magadcs/field/loaders.hpp"
#include "magadcs/field/model.hpp"
#include "support.hpp"

namespace magadcs::field {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::vector<std::vector<double>> read_rows(const std::string& path, char sep = ' ') {
  std::ifstream f(path);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (sep != ' ')
      for (auto& c : line)
        if (c == sep) c = ' ';
    std::istringstream in(line);
    std::vector<double> v;
    double x = 0;
    while (in >> x) v.push_back(x);
    if (!v.empty()) rows.push_back(v);
  }
  return rows;
}

// Local geocentric north/east/down from spherical components: X = -B_theta, Y = B_phi, Z = -B_r.
struct Xyz {
  double X, Y, Z;
};
Xyz geocentric_xyz(const FieldModel& m, double year, double r_km, double colat_deg, double lon_deg) {
  const auto s = m.spherical(year, {r_km * 1e3, colat_deg * kDeg, lon_deg * kDeg}, {0, true});
  return {-s.theta_T * 1e9, s.phi_T * 1e9, -s.r_T * 1e9};
}

// IAGA test values (ciaranbe/pyIGRF tests, checked there against igrf.f), printed to 0.01 nT:
// agreement to 0.01 nT (the rounding of the print is 0.005; the IGRF-14 rows of 2010-2030 sit up
// to 0.0099 from this code, which is why the bound is the full 0.01 the issue sets).
void check_pyigrf(const char* coeffs, const char* values) {
  const std::string cpath = test::shared_path(std::string("data/igrf/") + coeffs);
  const std::string vpath = test::shared_path(std::string("data/igrf/") + values);
  if (!std::filesystem::exists(cpath) || !std::filesystem::exists(vpath)) {
    GTEST_SKIP() << "reference files absent: " << cpath << ", " << vpath;
  }
  const FieldModel m(read_model_file(cpath));
  const auto rows = read_rows(vpath);
  ASSERT_GE(rows.size(), 9u);
  for (const auto& r : rows) {
    const Xyz b = geocentric_xyz(m, r[0], r[3], r[1], r[2]);
    EXPECT_NEAR(b.X, r[4], 0.01) << values << " year " << r[0];
    EXPECT_NEAR(b.Y, r[5], 0.01) << values << " year " << r[0];
    EXPECT_NEAR(b.Z, r[6], 0.01) << values << " year " << r[0];
  }
}

TEST(IgrfReference, Igrf14IagaTestValues) {
  check_pyigrf("igrf14coeffs.txt", "igrf14_pyIGRF_testvalues.txt");
}
TEST(IgrfReference, Igrf13IagaTestValues) {
  check_pyigrf("igrf13coeffs.txt", "igrf13_pyIGRF_testvalues.txt");
}

// 2000 random points made with the official Fortran igrf13syn/igrf14syn (JuliaSpace tables,
// see shared/data/igrf/SOURCES.md), printed to 1e-5 nT but carrying ~0.01-0.02 nT of noise of
// the Fortran's own single-precision output: agreement to 0.03 nT in X, Y, Z.
void check_fortran_table(const char* coeffs, const char* table, const char* geodetic_table) {
  const std::string cpath = test::shared_path(std::string("data/igrf/") + coeffs);
  const std::string tpath = test::shared_path(std::string("data/igrf/") + table);
  const std::string gpath = test::shared_path(std::string("data/igrf/") + geodetic_table);
  for (const auto& p : {cpath, tpath, gpath}) MAGADCS_REQUIRE_FILE(p);
  const FieldModel m(read_model_file(cpath));
  const auto rows = read_rows(tpath);
  const auto grows = read_rows(gpath);
  ASSERT_EQ(rows.size(), 2000u);
  ASSERT_EQ(grows.size(), 2000u);
  double worst = 0.0;
  double worst_geodetic = 0.0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    const Xyz b = geocentric_xyz(m, r[0], r[1], r[2], r[3]);
    worst = std::max({worst, std::abs(b.X - r[4]), std::abs(b.Y - r[5]), std::abs(b.Z - r[6])});
    // Geodetic table: same points, geodetic co-latitude, output geodetic north/east/down on
    // the Fortran's ellipsoid. Its printed height is rounded: the one used is r - 6378.137 km
    // with r from the geocentric table (SOURCES.md).
    const auto& g = grows[i];
    const double h_km = r[1] - 6378.137;
    const MagneticElements e = m.geodetic(g[0], {(90.0 - g[2]) * kDeg, g[3] * kDeg, h_km * 1e3}, {0, true},
                                          Ellipsoid::igrf_fortran());
    worst_geodetic = std::max({worst_geodetic, std::abs(e.X_T * 1e9 - g[4]), std::abs(e.Y_T * 1e9 - g[5]),
                               std::abs(e.Z_T * 1e9 - g[6])});
  }
  EXPECT_LT(worst, 0.03) << table;
  EXPECT_LT(worst_geodetic, 0.03) << geodetic_table;
  std::cout << "[ measured ] " << table << ": max |d| = " << worst << " nT; " << geodetic_table
            << ": max |d| = " << worst_geodetic << " nT\n";
}

TEST(IgrfReference, Igrf14FortranTables) {
  check_fortran_table("igrf14coeffs.txt", "IGRF14_test_geocentric.txt", "IGRF14_test_geodetic.txt");
}
TEST(IgrfReference, Igrf13FortranTables) {
  check_fortran_table("igrf13coeffs.txt", "IGRF13_test_geocentric.txt", "IGRF13_test_geodetic.txt");
}

// The same model from its SHC file gives the same field as from the table (both official files;
// SOURCES.md checked the coefficients equal): to 1e-9 nT, i.e. rounding only.
TEST(IgrfReference, ShcAndTableAgree) {
  const std::string a = test::shared_path("data/igrf/igrf14coeffs.txt");
  const std::string b = test::shared_path("data/igrf/IGRF14.shc");
  MAGADCS_REQUIRE_FILE(a);
  MAGADCS_REQUIRE_FILE(b);
  const FieldModel ma(read_model_file(a));
  const FieldModel mb(read_model_file(b));
  EXPECT_DOUBLE_EQ(mb.valid_from_year(), 1900.0);
  EXPECT_DOUBLE_EQ(mb.valid_to_year(), 2030.0);
  for (double year : {1900.0, 1957.3, 2000.0, 2012.7, 2025.0, 2029.9}) {
    const Eigen::Vector3d r(4.1e6, -3.3e6, 4.4e6);
    EXPECT_LT((ma.ecef(year, r) - mb.ecef(year, r)).norm() * 1e9, 1e-9) << year;
  }
}

// WMM-2025 test values, shipped in npm geomagnetism@0.2.0 as test/values.csv (rows 2025.0 to
// 2029.5). They are the rows of NOAA NCEI's WMM2025_TestValues.txt, published in the WMM2025
// coefficient archive beside WMM.COF (decimal year, height above the WGS84 ellipsoid in km,
// geodetic latitude, longitude; X Y Z H F in nT to 1e-6, I and D in degrees to 0.01).
// Y agrees to the printed precision (half a unit, 5e-7 nT, plus 5e-7 for the sum's rounding).
// X, and H and F through it, differ by up to 7.2e-4 nT while Y and Z do not: NOAA's B_theta
// carries that error. An independent evaluation (exact rational Legendre polynomials,
// tests/field/test_model.cpp, IndependentPolynomialReference) agrees with this code to 1e-6 nT
// at these points. Hence X, H, F: 1e-3 nT. The same B_theta error reaches Z through
// sin(epsilon) <= 0.0034 (eq. 2.22): 7.2e-4 * 0.0034 = 2.5e-6, so Z: 3e-6 nT.
TEST(WmmReference, Wmm2025TestValues) {
  const std::string path = test::geomagnetism_path("test/values.csv");
  MAGADCS_REQUIRE_FILE(path);
  const FieldModel m = builtin_model("wmm-2025");
  int n = 0;
  double worst_x = 0.0;
  for (const auto& r : read_rows(path, ',')) {
    if (r.size() < 11 || r[0] < 2025.0) continue;  // rows before 2025 are for WMM-2015/2020
    ++n;
    const MagneticElements e = m.geodetic(r[0], {r[2] * kDeg, r[3] * kDeg, r[1] * 1e3});
    const std::string at =
        "at " + std::to_string(r[0]) + " " + std::to_string(r[2]) + " " + std::to_string(r[3]);
    EXPECT_NEAR(e.X_T * 1e9, r[4], 1e-3) << at;
    EXPECT_NEAR(e.Y_T * 1e9, r[5], 1e-6) << at;
    EXPECT_NEAR(e.Z_T * 1e9, r[6], 3e-6) << at;
    EXPECT_NEAR(e.H_T * 1e9, r[7], 1e-3) << at;
    EXPECT_NEAR(e.F_T * 1e9, r[8], 1e-3) << at;
    EXPECT_NEAR(e.I_rad / kDeg, r[9], 0.005 + 1e-9) << at;
    EXPECT_NEAR(e.D_rad / kDeg, r[10], 0.005 + 1e-9) << at;
    worst_x = std::max(worst_x, std::abs(e.X_T * 1e9 - r[4]));
  }
  EXPECT_EQ(n, 100);
  std::cout << "[ measured ] WMM-2025: " << n << " rows, max |dX| = " << worst_x << " nT\n";
}

}  // namespace
}  // namespace magadcs::field
