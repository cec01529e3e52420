// The conical and cylindrical shadow models (env/shadow.hpp): full Sun, full umbra, points in
// the penumbra whose fraction is computed here independently (the two-disc lens area by the
// circle-circle intersection formula, and a brute-force count of the Sun's disc directions the
// Earth hides, in 3-D), the annular zone, and the penumbra's duration on a 400 km orbit against
// the geometric estimate.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>

#include "magadcs/env/shadow.hpp"
#include "magadcs/error.hpp"
#include "support.hpp"

namespace magadcs::env {
namespace {

constexpr double kAU = 149597870700.0;
constexpr double kRE = 6378137.0;
constexpr double kRS = 696000e3;
constexpr double kMu = 3.986004418e14;

const Eigen::Vector3d kSun(kAU, 0.0, 0.0);

// A satellite at radius r in the x-y plane, angle theta from the Sun direction (+x).
Eigen::Vector3d sat(double r, double theta) { return {r * std::cos(theta), r * std::sin(theta), 0.0}; }

// Apparent radii and separation, computed here with acos (the model uses atan2 and cosines).
struct Discs {
  double a, b, c;
};
Discs discs(const Eigen::Vector3d& r, const Eigen::Vector3d& sun) {
  const Eigen::Vector3d d = sun - r;
  return {std::asin(kRS / d.norm()), std::asin(kRE / r.norm()), std::acos(-r.dot(d) / (r.norm() * d.norm()))};
}

// The area of the intersection of two circles of radii r1, r2 with centres dist apart (the lens
// formula with the Heron-type square root; Weisstein, "Circle-Circle Intersection", MathWorld,
// eq. 14), written independently of M&G's form.
double lens_area(double r1, double r2, double dist) {
  if (dist >= r1 + r2) return 0.0;
  if (dist <= std::abs(r1 - r2)) return M_PI * std::pow(std::min(r1, r2), 2);
  const double k = std::sqrt((-dist + r1 + r2) * (dist + r1 - r2) * (dist - r1 + r2) * (dist + r1 + r2));
  return r1 * r1 * std::acos((dist * dist + r1 * r1 - r2 * r2) / (2.0 * dist * r1)) +
         r2 * r2 * std::acos((dist * dist + r2 * r2 - r1 * r1) / (2.0 * dist * r2)) - 0.5 * k;
}

// The visible fraction by brute force in 3-D: directions across the Sun's disc on an n x n grid
// of its tangent plane (uniform in solid angle to O(a^2) = 2e-5), each hidden when within the
// Earth's angular radius of the direction to the Earth's centre. Boundary error ~ 1 / n.
double brute_force_fraction(const Eigen::Vector3d& r, const Eigen::Vector3d& sun, int n) {
  const Eigen::Vector3d d = (sun - r).normalized();
  const Eigen::Vector3d e1 = d.unitOrthogonal();
  const Eigen::Vector3d e2 = d.cross(e1);
  const double ta = std::tan(std::asin(kRS / (sun - r).norm()));
  const Eigen::Vector3d to_earth = -r.normalized();
  const double cos_b = std::cos(std::asin(kRE / r.norm()));
  long inside = 0;
  long visible = 0;
  for (int i = 0; i < n; ++i) {
    const double x = ta * (2.0 * (i + 0.5) / n - 1.0);
    for (int j = 0; j < n; ++j) {
      const double y = ta * (2.0 * (j + 0.5) / n - 1.0);
      if (x * x + y * y > ta * ta) continue;
      ++inside;
      const Eigen::Vector3d dir = (d + x * e1 + y * e2).normalized();
      if (dir.dot(to_earth) <= cos_b) ++visible;
    }
  }
  return static_cast<double>(visible) / static_cast<double>(inside);
}

// The angle theta at which the apparent separation c equals `target`, by bisection in
// [pi/2, pi] (c falls monotonically from ~pi/2 to 0 as the satellite goes behind the Earth).
double theta_for_c(double r, double target) {
  double lo = M_PI / 2;
  double hi = M_PI;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (discs(sat(r, mid), kSun).c > target) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

// Dayside and the terminator plane well above the Earth: the whole disc (exactly 1).
// Directly behind the Earth at LEO: the umbra (exactly 0). Both models.
TEST(Shadow, FullSunAndFullUmbra) {
  for (double alt : {200e3, 400e3, 800e3, 20000e3}) {
    const double r = kRE + alt;
    EXPECT_EQ(shadow_fraction_conical(sat(r, 0.0), kSun), 1.0);
    EXPECT_EQ(shadow_fraction_conical(sat(r, 1.0), kSun), 1.0);
    EXPECT_EQ(shadow_fraction_conical(Eigen::Vector3d(0.0, 0.0, r), kSun), 1.0);  // over the pole
    EXPECT_EQ(shadow_fraction_conical(sat(r, M_PI), kSun), 0.0);
    EXPECT_EQ(shadow_fraction_cylindrical(sat(r, 0.0), kSun), 1.0);
    EXPECT_EQ(shadow_fraction_cylindrical(sat(r, M_PI), kSun), 0.0);
  }
  // 3000 km behind the Earth's centre and 6000 km off the axis (|r| = 6708 km): the umbra's
  // radius there is still 6364 km (it narrows by tan(0.264 deg) per km), so umbra in both
  EXPECT_EQ(shadow_fraction_conical(Eigen::Vector3d(-3000e3, 6000e3, 0.0), kSun), 0.0);
  EXPECT_EQ(shadow_fraction_cylindrical(Eigen::Vector3d(-3000e3, 6000e3, 0.0), kSun), 0.0);
}

// Points placed where the Sun's centre is on the Earth's limb (c = b), a quarter and three
// quarters of the Sun's radius inside and outside it: the model's fraction equals
// 1 - lens / (pi a^2) from the independent lens formula to 5e-9 (both exact for flat discs; the
// Earth's disc is 260 times the Sun's, so both take acos of arguments within 1e-5 of 1 and lose
// ~1e-16 / sqrt(2e-5) = 2e-14 rad there, times b^2 / (pi a^2) = 2e4: ~1e-9, as measured) and the 3-D
// brute-force count to 1.5e-3 (its grid, 1500 x 1500, resolves the boundary to ~1/1500; the flat-disc
// approximation of the model is good to O(a^2) = 2e-5). The mid point has fraction ~0.5 (slightly more: the
// limb curves).
TEST(Shadow, PenumbraAgainstLensAreaAndBruteForce) {
  const double r = kRE + 400e3;
  const Discs d0 = discs(sat(r, M_PI), kSun);
  for (double offset : {-0.75, -0.25, 0.0, 0.25, 0.75}) {
    const double target = d0.b + offset * d0.a;
    const Eigen::Vector3d rs = sat(r, theta_for_c(r, target));
    const Discs d = discs(rs, kSun);  // a differs from d0.a by 3e-5 relative (the Sun's distance)
    ASSERT_NEAR(d.c, target, 1e-12);
    const double expected = 1.0 - lens_area(d.a, d.b, d.c) / (M_PI * d.a * d.a);
    const double model = shadow_fraction_conical(rs, kSun);
    const double brute = brute_force_fraction(rs, kSun, 1500);
    std::printf("    c = b %+.2f a: model %.6f, lens %.6f, brute force %.6f\n", offset, model, expected,
                brute);
    EXPECT_NEAR(model, expected, 5e-9) << offset;
    EXPECT_NEAR(model, brute, 1.5e-3) << offset;
    if (offset == 0.0) {
      EXPECT_GT(model, 0.5);
      EXPECT_LT(model, 0.51);
    }
  }
}

// Beyond the umbra's tip (~1.38e6 km) on the axis the Earth is inside the Sun's disc: annular,
// 1 - b^2 / a^2 (and the brute force agrees to its 1.5e-3).
TEST(Shadow, AnnularZoneFarBehindTheEarth) {
  const Eigen::Vector3d rs(-3.0e9, 0.0, 0.0);
  const Discs d = discs(rs, kSun);
  ASSERT_LT(d.b, d.a);
  const double model = shadow_fraction_conical(rs, kSun);
  EXPECT_NEAR(model, 1.0 - d.b * d.b / (d.a * d.a), 1e-12);
  EXPECT_NEAR(model, brute_force_fraction(rs, kSun, 1500), 1.5e-3);
  // the cylinder knows no antumbra
  EXPECT_EQ(shadow_fraction_cylindrical(rs, kSun), 0.0);
}

// The cylinder's edge: 1 km inside and outside radius R_E from the Earth-Sun line, behind.
TEST(Shadow, CylinderEdge) {
  EXPECT_EQ(shadow_fraction_cylindrical(Eigen::Vector3d(-2000e3, kRE - 1e3, 0.0), kSun), 0.0);
  EXPECT_EQ(shadow_fraction_cylindrical(Eigen::Vector3d(-2000e3, kRE + 1e3, 0.0), kSun), 1.0);
  EXPECT_EQ(shadow_fraction_cylindrical(Eigen::Vector3d(2000e3, kRE - 1e3, 0.0), kSun), 1.0);  // in front
}

// Penumbra duration on a circular 400 km orbit with the Sun in the orbit plane: the fraction
// falls from 1 to 0 while the separation c sweeps from a + b to b - a, and c turns at the
// orbital rate n (to r / AU = 5e-5), so the duration is 2a / n = 8.24 s (the Sun's 0.2666 deg
// radius, n = 1.1288e-3 rad/s). Entry and exit found by bisection on the model's output to
// 1e-9 s; tolerance 0.1 % (a varies by 5e-5 relative across the orbit).
TEST(Shadow, PenumbraDurationAt400km) {
  const double r = kRE + 400e3;
  const double n = std::sqrt(kMu / (r * r * r));
  auto f = [&](double t) { return shadow_fraction_conical(sat(r, n * t), kSun); };
  // the first sunlit -> shadow transition after theta = pi/2
  const double t_q = (M_PI / 2) / n;
  const double t_h = M_PI / n;
  auto bisect = [&](auto pred) {
    double lo = t_q;
    double hi = t_h;
    for (int k = 0; k < 100; ++k) {
      const double mid = 0.5 * (lo + hi);
      if (pred(f(mid))) {
        hi = mid;
      } else {
        lo = mid;
      }
    }
    return 0.5 * (lo + hi);
  };
  const double t_enter = bisect([](double v) { return v < 1.0; });
  const double t_umbra = bisect([](double v) { return v <= 0.0; });
  const double a = std::asin(kRS / (kAU + std::sqrt(r * r - kRE * kRE)));
  const double expected = 2.0 * a / n;
  std::printf("    400 km, Sun in the orbit plane: penumbra %.4f s (geometric 2a/n = %.4f s)\n",
              t_umbra - t_enter, expected);
  EXPECT_NEAR(t_umbra - t_enter, expected, 1e-3 * expected);
  EXPECT_GT(t_umbra - t_enter, 7.5);
  EXPECT_LT(t_umbra - t_enter, 9.0);
  // and the fraction falls monotonically through it
  double prev = 1.0;
  for (int k = 0; k <= 100; ++k) {
    const double v = f(t_enter + (t_umbra - t_enter) * k / 100.0);
    EXPECT_LE(v, prev + 1e-15);
    prev = v;
  }
}

TEST(Shadow, BadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  test::expect_error([] { (void)shadow_fraction_conical(Eigen::Vector3d(1e6, 0.0, 0.0), kSun); },
                     "|r_sat_m| = 1000000 m is inside the Earth (radius 6378137 m)");
  test::expect_error([&] { (void)shadow_fraction_conical(Eigen::Vector3d(nan, 7e6, 0.0), kSun); },
                     "r_sat_m is not finite");
  test::expect_error(
      [&] { (void)shadow_fraction_conical(Eigen::Vector3d(7e6, 0.0, 0.0), Eigen::Vector3d(nan, 0, 0)); },
      "r_sun_m is not finite");
  test::expect_error([] { (void)shadow_fraction_cylindrical(Eigen::Vector3d(0.0, 0.0, 6e6), kSun); },
                     "inside the Earth");
  test::expect_error(
      [] { (void)shadow_fraction_cylindrical(Eigen::Vector3d(7e6, 0.0, 0.0), Eigen::Vector3d::Zero()); },
      "r_sun_m is too close");
}

}  // namespace
}  // namespace magadcs::env
