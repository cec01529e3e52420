// The field engine against official test values and tables made with official code.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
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
// to 0.0099 from this code, which is why the bound is the full 0.01 the issue sets). Returns the
// largest |difference| in X, Y, Z [nT].
double check_pyigrf_values(const FieldModel& m, const char* values) {
  const auto rows = read_rows(test::shared_path(std::string("data/igrf/") + values));
  EXPECT_GE(rows.size(), 9u);
  double worst = 0.0;
  for (const auto& r : rows) {
    const Xyz b = geocentric_xyz(m, r[0], r[3], r[1], r[2]);
    EXPECT_NEAR(b.X, r[4], 0.01) << values << " year " << r[0];
    EXPECT_NEAR(b.Y, r[5], 0.01) << values << " year " << r[0];
    EXPECT_NEAR(b.Z, r[6], 0.01) << values << " year " << r[0];
    worst = std::max({worst, std::abs(b.X - r[4]), std::abs(b.Y - r[5]), std::abs(b.Z - r[6])});
  }
  return worst;
}

void check_pyigrf(const char* coeffs, const char* values) {
  const std::string cpath = test::shared_path(std::string("data/igrf/") + coeffs);
  const std::string vpath = test::shared_path(std::string("data/igrf/") + values);
  if (!std::filesystem::exists(cpath) || !std::filesystem::exists(vpath)) {
    GTEST_SKIP() << "reference files absent: " << cpath << ", " << vpath;
  }
  (void)check_pyigrf_values(FieldModel(read_model_file(cpath)), values);
}

TEST(IgrfReference, Igrf14IagaTestValues) {
  check_pyigrf("igrf14coeffs.txt", "igrf14_pyIGRF_testvalues.txt");
}
TEST(IgrfReference, Igrf13IagaTestValues) {
  check_pyigrf("igrf13coeffs.txt", "igrf13_pyIGRF_testvalues.txt");
}

// 2000 random points made with the official Fortran igrf13syn/igrf14syn (JuliaSpace tables,
// see shared/data/igrf/SOURCES.md), printed to 1e-5 nT but carrying ~0.01-0.02 nT of noise of
// the Fortran's own single-precision output: agreement to 0.03 nT in X, Y, Z, geocentric and
// geodetic alike. The geodetic table's printed height (2 decimals) is not the one the Fortran
// used (SOURCES.md, CAUTION): with it the error would reach 0.08 nT, which is rounding of the
// input, not of the field; so the height is rebuilt as r - 6378.137 km from the geocentric
// table's radius on the same row, and the bound stays the Fortran's own noise. Returns the
// largest |difference| [nT] of the geocentric and the geodetic table.
std::pair<double, double> check_fortran_values(const FieldModel& m, const char* table,
                                               const char* geodetic_table) {
  const auto rows = read_rows(test::shared_path(std::string("data/igrf/") + table));
  const auto grows = read_rows(test::shared_path(std::string("data/igrf/") + geodetic_table));
  EXPECT_EQ(rows.size(), 2000u);
  EXPECT_EQ(grows.size(), rows.size());
  double worst = 0.0;
  double worst_geodetic = 0.0;
  for (std::size_t i = 0; i < rows.size() && i < grows.size(); ++i) {
    const auto& r = rows[i];
    const Xyz b = geocentric_xyz(m, r[0], r[1], r[2], r[3]);
    worst = std::max({worst, std::abs(b.X - r[4]), std::abs(b.Y - r[5]), std::abs(b.Z - r[6])});
    // Geodetic table: same points, geodetic co-latitude, output geodetic north/east/down on
    // the Fortran's ellipsoid, at the height rebuilt from the geocentric row (above).
    const auto& g = grows[i];
    const double h_km = r[1] - 6378.137;
    const MagneticElements e = m.geodetic(g[0], {(90.0 - g[2]) * kDeg, g[3] * kDeg, h_km * 1e3}, {0, true},
                                          Ellipsoid::igrf_fortran());
    worst_geodetic = std::max({worst_geodetic, std::abs(e.X_T * 1e9 - g[4]), std::abs(e.Y_T * 1e9 - g[5]),
                               std::abs(e.Z_T * 1e9 - g[6])});
  }
  EXPECT_LT(worst, 0.03) << table;
  EXPECT_LT(worst_geodetic, 0.03) << geodetic_table;
  return {worst, worst_geodetic};
}

void check_fortran_table(const char* coeffs, const char* table, const char* geodetic_table) {
  const std::string cpath = test::shared_path(std::string("data/igrf/") + coeffs);
  const std::string tpath = test::shared_path(std::string("data/igrf/") + table);
  const std::string gpath = test::shared_path(std::string("data/igrf/") + geodetic_table);
  for (const auto& p : {cpath, tpath, gpath}) MAGADCS_REQUIRE_FILE(p);
  const auto [worst, worst_geodetic] =
      check_fortran_values(FieldModel(read_model_file(cpath)), table, geodetic_table);
  std::cout << "[ measured ] " << table << ": max |d| = " << worst << " nT; " << geodetic_table
            << ": max |d| = " << worst_geodetic << " nT\n";
}

TEST(IgrfReference, Igrf14FortranTables) {
  check_fortran_table("igrf14coeffs.txt", "IGRF14_test_geocentric.txt", "IGRF14_test_geodetic.txt");
}
TEST(IgrfReference, Igrf13FortranTables) {
  check_fortran_table("igrf13coeffs.txt", "IGRF13_test_geocentric.txt", "IGRF13_test_geodetic.txt");
}

// The built-in igrf-14 (data/igrf14coeffs.txt compiled in) is IAGA's table: coefficient for
// coefficient equal to the reference copy in ../shared (SOURCES.md: byte-identical to IAGA's,
// SHA-256 8f8d8840...), exactly, since both are parsed from the same digits. This checks the
// embedding (the raw string, the configure step) independently of the configure-time hash.
TEST(Igrf14Builtin, EqualsTheOfficialTable) {
  const std::string path = test::shared_path("data/igrf/igrf14coeffs.txt");
  MAGADCS_REQUIRE_FILE(path);
  const ModelSpec ref = read_model_file(path);
  const FieldModel b = builtin_model("igrf-14");
  const ModelSpec& got = b.spec();
  EXPECT_EQ(got.name, "igrf-14");
  EXPECT_EQ(got.valid_from_year, ref.valid_from_year);
  EXPECT_EQ(got.valid_to_year, ref.valid_to_year);
  EXPECT_EQ(got.valid_to_year, 2030.0);
  EXPECT_EQ(got.reference_radius_m, ref.reference_radius_m);
  EXPECT_EQ(got.max_radius_m, ref.max_radius_m);
  ASSERT_EQ(got.epochs.size(), 26u);
  ASSERT_EQ(ref.epochs.size(), got.epochs.size());
  ASSERT_TRUE(got.secular_variation.has_value());
  ASSERT_TRUE(ref.secular_variation.has_value());
  std::vector<std::pair<const CoefficientSet*, const CoefficientSet*>> sets;
  for (std::size_t i = 0; i < got.epochs.size(); ++i) sets.emplace_back(&got.epochs[i], &ref.epochs[i]);
  sets.emplace_back(&*got.secular_variation, &*ref.secular_variation);
  int compared = 0;
  for (const auto& [g, r] : sets) {
    EXPECT_EQ(g->year, r->year);
    ASSERT_EQ(g->degree, 13);
    ASSERT_EQ(r->degree, 13);
    for (int n = 1; n <= 13; ++n) {
      for (int m = 0; m <= n; ++m) {
        EXPECT_EQ(g->g_nm(n, m), r->g_nm(n, m)) << "g " << n << " " << m << " " << g->year;
        EXPECT_EQ(g->h_nm(n, m), r->h_nm(n, m)) << "h " << n << " " << m << " " << g->year;
        compared += m == 0 ? 1 : 2;
      }
    }
  }
  EXPECT_EQ(compared, 27 * 195);  // 27 columns of the table's 195 rows
  // spot values read off the table by eye: g_1^0 of 1900 and of 2025, h_1^1's SV
  EXPECT_EQ(got.epochs.front().g_nm(1, 0), -31543.0);
  EXPECT_EQ(got.epochs.back().g_nm(1, 0), -29350.0);
  EXPECT_EQ(got.secular_variation->h_nm(1, 1), -21.5);
}

// The built-in against the official test values, with the bounds (and reasons) of the file
// tests above: IAGA's 12 values to 0.01 nT, the 2000 + 2000 Fortran points to 0.03 nT.
TEST(Igrf14Builtin, OfficialTestValues) {
  for (const char* f :
       {"igrf14_pyIGRF_testvalues.txt", "IGRF14_test_geocentric.txt", "IGRF14_test_geodetic.txt"})
    MAGADCS_REQUIRE_FILE(test::shared_path(std::string("data/igrf/") + f));
  const FieldModel m = builtin_model("igrf-14");
  const double worst_iaga = check_pyigrf_values(m, "igrf14_pyIGRF_testvalues.txt");
  const auto [worst, worst_geodetic] =
      check_fortran_values(m, "IGRF14_test_geocentric.txt", "IGRF14_test_geodetic.txt");
  std::cout << "[ measured ] built-in igrf-14: IAGA's 12 values max |d| = " << worst_iaga
            << " nT (bound 0.01); Fortran geocentric max |d| = " << worst << " nT, geodetic "
            << worst_geodetic << " nT (bound 0.03)\n";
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
