// The synthesis against an independent evaluation, and the model's behaviour in time, space
// and degree.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>
#include <vector>

#include "magadcs/error.hpp"
#include "magadcs/field/dipole.hpp"
#include "magadcs/field/loaders.hpp"
#include "magadcs/field/model.hpp"
#include "support.hpp"

namespace magadcs::field {
namespace {

constexpr double kDeg = M_PI / 180.0;
using LD = long double;

// Independent reference: the potential of eq. 2.29 with the associated Legendre functions from
// their defining polynomials, P_n^m(x) = (1-x^2)^(m/2) d^m/dx^m P_n(x),
// P_n(x) = 2^-n sum_k (-1)^k C(n,k) C(2n-2k,n) x^(n-2k), Schmidt factor
// sqrt((2 - delta_m0)(n-m)!/(n+m)!), all in long double; B = -grad V by a fourth-order central
// difference in ECEF Cartesian coordinates. Nothing is shared with the library's recursion,
// its pole handling or its spherical-to-Cartesian rotation.
class PotentialReference {
 public:
  PotentialReference(const CoefficientSet& c, double a) : c_(c), a_(a) {
    const int N = c.degree;
    poly_.resize(static_cast<std::size_t>(coefficient_count(N)));
    for (int n = 1; n <= N; ++n) {
      std::vector<LD> p(static_cast<std::size_t>(n + 1), 0.0L);  // power -> coefficient
      for (int k = 0; 2 * k <= n; ++k) {
        p[static_cast<std::size_t>(n - 2 * k)] =
            ((k % 2) ? -1.0L : 1.0L) * binom(n, k) * binom(2 * n - 2 * k, n) / std::pow(2.0L, n);
      }
      for (int m = 0; m <= n; ++m) {
        LD s = std::sqrt((m == 0 ? 1.0L : 2.0L) * fact(n - m) / fact(n + m));
        std::vector<LD> q(p.size());
        for (std::size_t i = 0; i < p.size(); ++i) q[i] = p[i] * s;
        poly_[static_cast<std::size_t>(coefficient_index(n, m))] = q;
        for (std::size_t i = 1; i < p.size(); ++i) p[i - 1] = p[i] * static_cast<LD>(i);  // d/dx
        p.back() = 0.0L;
      }
    }
  }
  LD potential(LD x, LD y, LD z) const {
    const LD r = std::sqrt(x * x + y * y + z * z);
    const LD t = z / r;
    const LD u = std::sqrt(x * x + y * y) / r;
    const LD phi = std::atan2(y, x);
    LD v = 0.0L;
    for (int n = 1; n <= c_.degree; ++n) {
      const LD rn = std::pow(static_cast<LD>(a_) / r, n + 1);
      for (int m = 0; m <= n; ++m) {
        const auto& q = poly_[static_cast<std::size_t>(coefficient_index(n, m))];
        LD qv = 0.0L;
        for (std::size_t i = q.size(); i-- > 0;) qv = qv * t + q[i];
        const LD P = std::pow(u, m) * qv;
        v += rn * (c_.g_nm(n, m) * std::cos(m * phi) + c_.h_nm(n, m) * std::sin(m * phi)) * P;
      }
    }
    return static_cast<LD>(a_) * v;  // nT m
  }
  // B [nT] in ECEF
  Eigen::Vector3d field(const Eigen::Vector3d& r) const {
    const LD h = 10.0L;  // m: truncation (h/r)^4 n^5 < 1e-16, rounding eps V / h < 1e-8 nT
    Eigen::Vector3d b;
    for (int i = 0; i < 3; ++i) {
      auto at = [&](LD d) {
        LD p[3] = {r.x(), r.y(), r.z()};
        p[i] += d;
        return potential(p[0], p[1], p[2]);
      };
      const LD dv = (-at(2 * h) + 8 * at(h) - 8 * at(-h) + at(-2 * h)) / (12 * h);
      b[i] = -static_cast<double>(dv);
    }
    return b;
  }

 private:
  static LD fact(int n) {
    LD f = 1.0L;
    for (int i = 2; i <= n; ++i) f *= i;
    return f;
  }
  static LD binom(int n, int k) { return fact(n) / (fact(k) * fact(n - k)); }
  CoefficientSet c_;
  double a_;
  std::vector<std::vector<LD>> poly_;
};

std::vector<Eigen::Vector3d> test_points(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d d(u(rng), u(rng), u(rng));
    if (d.norm() < 1e-3) continue;
    pts.push_back(d.normalized() * (6371.2e3 + 1500e3 * (1 + u(rng))));
  }
  // on and next to the spin axis, where B_phi of eq. 2.30 divides by sin(theta)
  pts.push_back({0.0, 0.0, 6900e3});
  pts.push_back({0.0, 0.0, -7100e3});
  pts.push_back({1e-3, 2e-3, 6800e3});
  pts.push_back({7000e3, 0.0, 0.0});
  return pts;
}

// Library against the reference: absolute 2e-6 nT, i.e. 4e-11 of a 5e4 nT field; the
// reference's own error is below 1e-8 nT and the library's double-precision sums carry ~1e-11
// relative. A sign, normalisation or indexing error shows as >= 1 nT.
void expect_matches_reference(const FieldModel& m, double year, int seed) {
  const CoefficientSet c = m.coefficients_at(year);
  const PotentialReference ref(c, m.reference_radius_m());
  for (const auto& r : test_points(40, static_cast<std::uint64_t>(seed))) {
    const Eigen::Vector3d want = ref.field(r);
    const Eigen::Vector3d got = m.ecef(year, r, {0, true}) * 1e9;  // points reach 9400 km
    EXPECT_LT((got - want).norm(), 2e-6)
        << m.name() << " at " << r.transpose() << ": got " << got.transpose() << " want " << want.transpose();
  }
}

TEST(IndependentPolynomialReference, Wmm2025) {
  expect_matches_reference(builtin_model("wmm-2025"), 2026.5, 1);
}

TEST(IndependentPolynomialReference, ThesisTable) {
  expect_matches_reference(builtin_model("thesis-b1"), 1999.57, 2);
}

TEST(IndependentPolynomialReference, Igrf14Degree13) {
  const std::string path = test::shared_path("data/igrf/igrf14coeffs.txt");
  MAGADCS_REQUIRE_FILE(path);
  expect_matches_reference(FieldModel(read_model_file(path)), 2025.5, 3);
}

// No fixed upper degree: a random degree-30 model (coefficients falling as the real field's).
TEST(IndependentPolynomialReference, Degree30) {
  std::mt19937_64 rng(30);
  std::normal_distribution<double> nd(0.0, 1.0);
  ModelSpec spec;
  spec.name = "random-30";
  CoefficientSet c = CoefficientSet::zeros(30, 2000.0);
  for (int n = 1; n <= 30; ++n) {
    for (int m = 0; m <= n; ++m) {
      c.g[coefficient_index(n, m)] = 3e4 * std::pow(0.6, n) * nd(rng);
      if (m > 0) c.h[coefficient_index(n, m)] = 3e4 * std::pow(0.6, n) * nd(rng);
    }
  }
  spec.epochs = {c};
  spec.valid_from_year = spec.valid_to_year = 2000.0;
  spec.max_radius_m = 1e8;
  const FieldModel m(std::move(spec));
  EXPECT_EQ(m.degree(), 30);
  expect_matches_reference(m, 2000.0, 4);
}

// The batch path computes what the single-point path computes, for every lane position and a
// length that is not a multiple of the block width: to 1e-12 relative.
TEST(FieldModel, BatchEqualsSinglePoints) {
  const FieldModel m = builtin_model("wmm-2025");
  const auto pts = test_points(37, 7);
  std::vector<Eigen::Vector3d> B(pts.size());
  const EvalOptions opt{0, true};  // points reach 9400 km, beyond WMM's 850 km
  m.ecef_batch(2027.25, pts, B, opt);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3d one = m.ecef(2027.25, pts[i], opt);
    EXPECT_LT((B[i] - one).norm(), 1e-12 * one.norm()) << i;
  }
  std::vector<Eigen::Vector3d> small(3);
  test::expect_error([&] { m.ecef_batch(2027.25, pts, small, opt); },
                     "ecef_batch: 41 positions but room for 3 results");
  std::vector<Eigen::Vector3d> bad = {pts[0], {1e6, 0.0, 0.0}};
  std::vector<Eigen::Vector3d> out(2, Eigen::Vector3d::Constant(42.0));
  test::expect_error([&] { m.ecef_batch(2027.25, bad, out, opt); }, "point 1");
  EXPECT_EQ(out[0], Eigen::Vector3d::Constant(42.0)) << "nothing is written when a point is invalid";
}

// Linear interpolation between epochs (IGRF rule): at an epoch the coefficients are the
// table's; half-way they are the mean; after the last epoch the SV applies.
TEST(FieldModel, TimeInterpolationAndSecularVariation) {
  const FieldModel m = builtin_model("thesis-b1");
  EXPECT_DOUBLE_EQ(m.coefficients_at(1985.0).g_nm(1, 0), -29873.0);
  EXPECT_DOUBLE_EQ(m.coefficients_at(1982.5).g_nm(1, 0), (-29992.0 - 29873.0) / 2);
  EXPECT_NEAR(m.coefficients_at(1930.0).h_nm(2, 2), (823.0 + 528.0) / 2, 1e-9);
  EXPECT_NEAR(m.coefficients_at(2003.0).g_nm(1, 0), -29615.0 + 3 * 14.6, 1e-9);
  EXPECT_DOUBLE_EQ(m.valid_from_year(), 1900.0);
  EXPECT_DOUBLE_EQ(m.valid_to_year(), 2005.0);
  // The field is continuous across an epoch boundary (1e-9 relative).
  const Eigen::Vector3d r(5e6, 2e6, 4e6);
  const Eigen::Vector3d b1 = m.ecef(1985.0 - 1e-9, r);
  const Eigen::Vector3d b2 = m.ecef(1985.0 + 1e-9, r);
  EXPECT_LT((b1 - b2).norm(), 1e-9 * b1.norm());
}

TEST(FieldModel, OutsideTheSpanIsAnErrorUnlessExtrapolating) {
  const FieldModel m = builtin_model("thesis-b1");
  const Eigen::Vector3d r(5e6, 2e6, 4e6);
  test::expect_error([&] { (void)m.ecef(2010.0, r); }, "1900.0000 to 2005.0000");
  test::expect_error([&] { (void)m.ecef(1899.9, r); },
                     "year 1899.9000 is outside its valid span 1900.0000 to 2005.0000");
  EXPECT_NO_THROW((void)m.ecef(2010.0, r, {0, true}));
  EXPECT_NEAR(m.coefficients_at(2010.0, {0, true}).g_nm(1, 0), -29615.0 + 10 * 14.6, 1e-9);
  test::expect_error([&] { (void)m.ecef(NAN, r); }, "thesis-b1: time is not finite");
}

TEST(FieldModel, BadPositionsAreErrors) {
  const FieldModel m = builtin_model("wmm-2025");
  test::expect_error([&] { (void)m.ecef(2026.0, Eigen::Vector3d(NAN, 0, 7e6)); },
                     "wmm-2025: position is not finite");
  test::expect_error([&] { (void)m.ecef(2026.0, Eigen::Vector3d(INFINITY, 0, 7e6)); },
                     "wmm-2025: position is not finite");
  test::expect_error([&] { (void)m.geodetic(2026.0, {NAN, 0.0, 0.0}); }, "geodetic position is not finite");
  test::expect_error(
      [&] {
        (void)m.geodetic(2026.0, {0.1, INFINITY, 0.0});
      },
      "geodetic position is not finite");
  test::expect_error(
      [&] {
        (void)m.geodetic(2026.0, {2.0, 0.0, 0.0});
      },
      {"geodetic latitude 114.59", "outside -90..90 deg"});  // latitude > 90 deg
  test::expect_error(
      [&] {
        (void)m.spherical(2026.0, {7e6, -0.1, 0.0});
      },
      {"co-latitude -5.72", "outside 0..180 deg"});
  test::expect_error([&] { (void)m.ecef(2026.0, Eigen::Vector3d(3000e3, 0, 0)); }, "core");
  // Inside the core even extrapolation is refused.
  test::expect_error(
      [&] {
        (void)m.ecef(2026.0, Eigen::Vector3d(3000e3, 0, 0), {0, true});
      },
      {"radius 3000.000 km", "inside the Earth's core"});
  // WMM's stated height range ends at 850 km.
  test::expect_error([&] { (void)m.geodetic(2026.0, {0.0, 0.0, 900e3}); }, "beyond the model's range");
  EXPECT_NO_THROW((void)m.geodetic(2026.0, {0.0, 0.0, 900e3}, {0, true}));
  test::expect_error(
      [&] {
        (void)m.ecef(2026.0, Eigen::Vector3d(7e6, 0, 0), {13, false});
      },
      "degree 13 exceeds the degree 12 of model wmm-2025");  // degree > 12
  test::expect_error(
      [&] {
        (void)m.ecef(2026.0, Eigen::Vector3d(7e6, 0, 0), {-1, false});
      },
      "degree -1 is negative");
}

// Truncation: degree-1 synthesis equals the closed-form tilted dipole (eq. 2.46), to 1e-12.
TEST(FieldModel, DegreeOneIsTheTiltedDipole) {
  const FieldModel m = builtin_model("thesis-b1");
  const DipoleField d = DipoleField::tilted(m, 2000.0);
  for (const auto& r : test_points(20, 11)) {
    const Eigen::Vector3d a = m.ecef(2000.0, r, {1, false});
    const Eigen::Vector3d b = d.ecef(r);
    EXPECT_LT((a - b).norm(), 1e-12 * b.norm()) << r.transpose();
  }
}

// ECI: the field turns with the Earth (eq. 2.25-2.27): evaluating at the ECI position with
// rotation angle theta equals rotating the ECEF result.
TEST(FieldModel, EciIsEcefRotatedBySiderealAngle) {
  const FieldModel m = builtin_model("wmm-2025");
  const double th = 1.234;
  const Eigen::Vector3d r_ecef(4e6, -3e6, 4.5e6);
  const Eigen::Vector3d r_eci = ecef_to_eci(r_ecef, th);
  EXPECT_NEAR((eci_to_ecef(r_eci, th) - r_ecef).norm(), 0.0, 1e-8);
  EXPECT_NEAR(r_eci.x(), std::cos(th) * 4e6 + std::sin(th) * 3e6, 1e-6);  // alpha = phi + theta
  const Eigen::Vector3d b_eci = m.eci(2026.0, r_eci, th);
  const Eigen::Vector3d b_ecef = m.ecef(2026.0, r_ecef);
  EXPECT_LT((eci_to_ecef(b_eci, th) - b_ecef).norm(), 1e-12 * b_ecef.norm());
}

// dB/dt against a central difference of the field over +-0.1 yr (the model is linear in time
// within a segment, so the difference is exact up to rounding): 1e-9 relative.
TEST(FieldModel, SecularRateMatchesTimeDifference) {
  const FieldModel m = builtin_model("wmm-2025");
  const Eigen::Vector3d r(5e6, 2e6, 4e6);
  const FieldAndRate fr = m.ecef_with_rate(2026.0, r);
  const Eigen::Vector3d fd = (m.ecef(2026.1, r) - m.ecef(2025.9, r)) / (0.2 * 365.25 * 86400.0);
  EXPECT_LT((fr.dBdt_Tps - fd).norm(), 1e-9 * fd.norm() + 1e-25);
  EXPECT_LT((fr.B_T - m.ecef(2026.0, r)).norm(), 1e-15 * fr.B_T.norm());
}

// Geodetic input: the ellipsoid matters. At the equator and the poles geodetic and geocentric
// latitude coincide (epsilon = 0, eq. 2.23), so geodetic X Y Z equal local geocentric ones.
TEST(FieldModel, GeodeticRotationVanishesAtEquatorAndPole) {
  const FieldModel m = builtin_model("wmm-2025");
  for (double lat : {0.0, 90.0, -90.0}) {
    const Geodetic g{lat * kDeg, 30.0 * kDeg, 400e3};
    const MagneticElements e = m.geodetic(2026.0, g);
    const Geocentric gc = ecef_to_geocentric(geodetic_to_ecef(g));
    const SphericalField s = m.spherical(2026.0, gc);
    if (std::abs(lat) < 1) {
      EXPECT_NEAR(e.X_T, -s.theta_T, 1e-15);
      EXPECT_NEAR(e.Z_T, -s.r_T, 1e-15);
    }
    EXPECT_NEAR(e.F_T, std::sqrt(s.r_T * s.r_T + s.theta_T * s.theta_T + s.phi_T * s.phi_T), 1e-15);
  }
  // and at 45 deg it does not: epsilon is about 0.19 deg at the surface
  const Geodetic g{45.0 * kDeg, 30.0 * kDeg, 0.0};
  const Geocentric gc = ecef_to_geocentric(geodetic_to_ecef(g));
  EXPECT_NEAR((90.0 - gc.colat_rad / kDeg), 45.0 - 0.1924, 1e-3);
}

// The thesis's Table B.1, transcribed by hand into data/thesis_table_b1.txt, against the
// official IGRF-14 table for the epochs where the two are the same model (IGRF 1900-1940 and
// DGRF 1960-1990 have not changed since). 1995 and 2000 in the thesis are the provisional IGRF
// values, later replaced by DGRF ones; checked against the thesis's own eq. 2.39 instead.
TEST(ThesisTable, TranscriptionMatchesOfficialTable) {
  const std::string path = test::shared_path("data/igrf/igrf14coeffs.txt");
  MAGADCS_REQUIRE_FILE(path);
  const ModelSpec off = read_model_file(path);
  std::istringstream in(test::read_text(test::source_path("data/thesis_table_b1.txt")));
  const ModelSpec th = read_igrf_table(in, "thesis_table_b1.txt");
  ASSERT_EQ(th.epochs.size(), 9u);
  int compared = 0;
  for (const auto& e : th.epochs) {
    if (e.year > 1990.0) continue;
    const CoefficientSet* o = nullptr;
    for (const auto& oe : off.epochs)
      if (oe.year == e.year) o = &oe;
    ASSERT_NE(o, nullptr) << e.year;
    for (int n = 1; n <= 10; ++n) {
      for (int m = 0; m <= n; ++m) {
        EXPECT_EQ(e.g_nm(n, m), o->g_nm(n, m)) << "g " << n << " " << m << " " << e.year;
        EXPECT_EQ(e.h_nm(n, m), o->h_nm(n, m)) << "h " << n << " " << m << " " << e.year;
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 7 * 65);
  const CoefficientSet& y2000 = th.epochs.back();
  EXPECT_EQ(y2000.g_nm(1, 0), -29615.0);  // eq. 2.39
  EXPECT_EQ(y2000.g_nm(1, 1), -1728.0);
  EXPECT_EQ(y2000.h_nm(1, 1), 5186.0);
}

// WMM-2025 in its span, IGRF-14 in the rest of 1900.0-2030.0 (both ends of both spans included),
// an error naming what to give outside; thesis-b1 only by name (the thesis's scenarios name it).
TEST(Builtins, DefaultModelByDate) {
  const FieldModel w = builtin_model("wmm-2025");
  EXPECT_EQ(w.degree(), 12);
  EXPECT_NEAR(w.valid_from_year(), 2024.0 + 317.0 / 366.0, 1e-9);  // 2024-11-13
  EXPECT_NEAR(w.valid_to_year(), 2029.0 + 316.0 / 365.0, 1e-9);    // 2029-11-13
  const FieldModel g = builtin_model("igrf-14");
  EXPECT_EQ(g.degree(), 13);
  EXPECT_EQ(g.valid_from_year(), 1900.0);
  EXPECT_EQ(g.valid_to_year(), 2030.0);
  EXPECT_EQ(default_model_name(1900.0), "igrf-14");
  EXPECT_EQ(default_model_name(1999.57), "igrf-14");  // the thesis's epoch: no longer thesis-b1
  EXPECT_EQ(default_model_name(2005.5), "igrf-14");   // past thesis-b1's span
  EXPECT_EQ(default_model_name(2015.0), "igrf-14");
  const double eps = 1e-9;  // a decimal year of 30 ms: either side of a span's end
  EXPECT_EQ(default_model_name(w.valid_from_year() - eps), "igrf-14");
  EXPECT_EQ(default_model_name(w.valid_from_year()), "wmm-2025");
  EXPECT_EQ(default_model_name(2026.0), "wmm-2025");
  EXPECT_EQ(default_model_name(w.valid_to_year()), "wmm-2025");
  EXPECT_EQ(default_model_name(w.valid_to_year() + eps), "igrf-14");
  EXPECT_EQ(default_model_name(2030.0), "igrf-14");
  for (const double year : {2030.0 + eps, 2031.0, 1900.0 - eps, 1850.0}) {
    test::expect_error([&] { default_model_name(year); },
                       {"no built-in field model covers ",
                        "igrf-14 1900.00-2030.00, wmm-2025 2024.87-2029.87", "name a coefficient file"});
  }
  test::expect_error([&] { default_model_name(2031.0); }, "covers 2031.000");
  test::expect_error([&] { builtin_model("igrf-99"); },
                     {"unknown field model 'igrf-99'", "built-in models are thesis-b1, wmm-2025, igrf-14"});
  test::expect_error([&] { load_model("no-such-model"); }, "unknown field model 'no-such-model'");
}

}  // namespace
}  // namespace magadcs::field
