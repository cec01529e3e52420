// The dipole family against the thesis's printed numbers (sec. 2.3.2, eq. 2.39-2.42).
#include <gtest/gtest.h>

#include <cmath>

#include "magadcs/error.hpp"
#include "magadcs/field/accuracy.hpp"
#include "magadcs/field/dipole.hpp"
#include "magadcs/field/loaders.hpp"
#include "support.hpp"

namespace magadcs::field {
namespace {

constexpr double kDeg = M_PI / 180.0;

// For 2000 (g10 = -29615, g11 = -1728, h11 = 5186 nT, eq. 2.39, the thesis table's 2000 epoch):
// H0 = 30115 nT, co-elevation 169.54 deg (printed 196.54, a digit swap: thesis-errata item 1),
// east longitude 108.43 deg, north pole 79.54 N 288.43 E. Tolerances: half a unit of the last
// printed digit (0.5 nT, 0.005 deg).
TEST(Dipole, ThesisYear2000Numbers) {
  const FieldModel m = builtin_model("thesis-b1");
  const DipoleParameters p = DipoleField::tilted(m, 2000.0).parameters();
  EXPECT_NEAR(p.H0_T * 1e9, 30115.0, 0.5);
  EXPECT_NEAR(p.H0_T * 1e9, 30115.26, 0.005);  // errata item 1's figure
  EXPECT_NEAR(p.coelevation_rad / kDeg, 169.54, 0.005);
  EXPECT_NEAR(p.east_longitude_rad / kDeg, 108.43, 0.005);
  EXPECT_NEAR(p.north_pole_lat_rad / kDeg, 79.54, 0.005);
  EXPECT_NEAR(p.north_pole_lon_rad / kDeg, 288.43, 0.005);
  EXPECT_NEAR(p.m_hat_ecef.norm(), 1.0, 1e-15);
}

// Eq. 2.43-2.45 (dipole in local spherical components) against eq. 2.46 (vector form) at a
// point: both are the same field, to 1e-12 relative.
TEST(Dipole, SphericalComponentsMatchVectorForm) {
  const FieldModel m = builtin_model("thesis-b1");
  const CoefficientSet c = m.coefficients_at(2000.0);
  const DipoleField d = DipoleField::tilted(c);
  const double r = 7000e3, th = 1.1, ph = -2.0, a = 6371.2e3;
  const double k = std::pow(a / r, 3) * 1e-9;
  const double g10 = c.g_nm(1, 0), g11 = c.g_nm(1, 1), h11 = c.h_nm(1, 1);
  const double Br = 2 * k * (g10 * std::cos(th) + (g11 * std::cos(ph) + h11 * std::sin(ph)) * std::sin(th));
  const double Bt = k * (g10 * std::sin(th) - (g11 * std::cos(ph) + h11 * std::sin(ph)) * std::cos(th));
  const double Bp = k * (g11 * std::sin(ph) - h11 * std::cos(ph));
  const Eigen::Vector3d rr = geocentric_to_ecef({r, th, ph});
  const Eigen::Vector3d rhat = rr / r;
  const Eigen::Vector3d that(std::cos(th) * std::cos(ph), std::cos(th) * std::sin(ph), -std::sin(th));
  const Eigen::Vector3d phat(-std::sin(ph), std::cos(ph), 0.0);
  const Eigen::Vector3d want = Br * rhat + Bt * that + Bp * phat;
  EXPECT_LT((d.ecef(rr) - want).norm(), 1e-12 * want.norm());
}

// Eq. 2.47-2.49: in ECI the dipole direction turns with alpha_m = theta_g + phi_m.
TEST(Dipole, EciDirectionTurnsWithTheEarth) {
  const DipoleField d = DipoleField::tilted(builtin_model("thesis-b1"), 1999.57);
  const double thg = 0.7;
  const Eigen::Vector3d r_eci(1e6, 6e6, 2e6);
  // the same field evaluated in ECI or in ECEF and rotated: rounding only (1e-14 relative)
  const Eigen::Vector3d b_eci = d.eci(r_eci, thg);
  EXPECT_LT((b_eci - ecef_to_eci(d.ecef(eci_to_ecef(r_eci, thg)), thg)).norm(), 1e-14 * b_eci.norm());
  const auto& p = d.parameters();
  const double am = thg + p.east_longitude_rad;
  const Eigen::Vector3d m_eci(std::sin(p.coelevation_rad) * std::cos(am),
                              std::sin(p.coelevation_rad) * std::sin(am), std::cos(p.coelevation_rad));
  const Eigen::Vector3d rh = r_eci.normalized();
  const Eigen::Vector3d want =
      std::pow(6371.2e3 / r_eci.norm(), 3) * p.H0_T * (3 * m_eci.dot(rh) * rh - m_eci);
  EXPECT_LT((d.eci(r_eci, thg) - want).norm(), 1e-12 * want.norm());
}

// The centred axial dipole: on the equator B points along +z (north) with |g10| (a/r)^3.
TEST(Dipole, AxialDipole) {
  const FieldModel m = builtin_model("thesis-b1");
  const DipoleField d = DipoleField::axial(m, 2000.0);
  const Eigen::Vector3d b = d.ecef({6371.2e3, 0.0, 0.0});
  EXPECT_NEAR(b.z(), 29615e-9, 1e-15);
  EXPECT_NEAR(b.x(), 0.0, 1e-20);
  EXPECT_NEAR(d.parameters().coelevation_rad, M_PI, 1e-15);
  test::expect_error(
      [&] {
        (void)d.ecef({1e6, 0.0, 0.0});
      },
      {"dipole field: radius", "inside the Earth's core"});
  test::expect_error([&] { (void)d.ecef({NAN, 0.0, 0.0}); }, "dipole field: position is not finite");
  test::expect_error([&] { DipoleField::tilted(CoefficientSet::zeros(1)); },
                     "dipole coefficients g10, g11, h11 are all zero");
}

}  // namespace
}  // namespace magadcs::field

namespace magadcs::field {
namespace {

// Thesis sec. 2.3.3: quadrupole within 20 % in magnitude and 10 deg in direction beyond
// 1.2 R_E; tilted dipole about 9 % and 7 deg beyond 3 R_E. Measured here (docs/field.md, thesis
// table at 2000, 20000 points a shell): the quadrupole claim holds from 1.5 R_E out (at 1.2 R_E
// it is 28 % and 15.5 deg); the dipole's direction claim holds at 3 R_E (6.8 deg) but its
// magnitude error reaches 11.3 % there (RMS 5.5 %). The test pins those findings with 2000
// points a shell: the maxima over fewer points are a little lower, so bounds are one-sided.
TEST(Truncation, ThesisAccuracyClaims) {
  const FieldModel m = builtin_model("thesis-b1");
  const EvalOptions full{0, true};
  auto trunc = [&](int n) {
    return [&m, n](const Eigen::Vector3d& r) { return m.ecef(2000.0, r, {n, true}); };
  };
  auto ref = [&](const Eigen::Vector3d& r) { return m.ecef(2000.0, r, full); };
  const double re = m.reference_radius_m();
  const double deg = M_PI / 180.0;
  for (double k : {1.5, 2.0, 3.0, 4.0}) {
    const ShellError q = shell_error(trunc(2), ref, k * re, 2000);
    EXPECT_LT(q.max_magnitude, 0.20) << k;
    EXPECT_LT(q.max_angle_rad, 10.0 * deg) << k;
  }
  const ShellError q12 = shell_error(trunc(2), ref, 1.2 * re, 2000);
  EXPECT_GT(q12.max_magnitude, 0.20) << "the thesis's 1.2 R_E claim fails: measured";
  const ShellError d3 = shell_error(trunc(1), ref, 3.0 * re, 2000);
  EXPECT_LT(d3.max_angle_rad, 7.0 * deg);
  EXPECT_GT(d3.max_magnitude, 0.09);
  EXPECT_LT(d3.max_magnitude, 0.12);
  EXPECT_LT(d3.rms_magnitude, 0.09);
  // Errors shrink outward.
  double last = 1.0;
  for (double k : {1.0, 1.2, 2.0, 4.0, 6.6}) {
    const double e = shell_error(trunc(1), ref, k * re, 500).max_angle_rad;
    EXPECT_LT(e, last) << k;
    last = e;
  }
  test::expect_error([&] { shell_error(trunc(1), ref, 7e6, 0); }, "shell_error: points must be >= 1");
}

}  // namespace
}  // namespace magadcs::field
