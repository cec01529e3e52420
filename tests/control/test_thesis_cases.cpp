// The thesis's design cases (sec. 6.3-6.6) under its own conventions (thesis-errata item 6):
// the printed gains are the independent reference. Every printed entry above 0.05 in
// magnitude must match to 2 % (issue acceptance; the printed values have 4-6 significant
// digits, so rounding is far below that, and 2 % is what separates the conventions: with the
// quadrant-correct dipole or IGRF the entries differ by 25-40 %).
#include <gtest/gtest.h>

#include <cmath>

#include "magadcs/control/design.hpp"
#include "magadcs/field/loaders.hpp"
#include "magadcs/orbit/elements.hpp"

namespace magadcs::control {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The HokieSat orbit and epoch of sec. 6.1.1 on the thesis's own field table (Appendix B).
sim::Scenario hokiesat(const Eigen::Vector3d& inertia) {
  sim::Scenario sc;
  sc.epoch = Epoch::parse("1999-07-27T02:51:34.6");
  sc.orbit0 = orbit::to_state({6764.44e3, 9.877e-4, 51.6 * kDeg, 356.9 * kDeg, 143.5 * kDeg, 216.6 * kDeg});
  sc.field.model = std::make_shared<field::FieldModel>(field::builtin_model("thesis-b1"));
  sc.spacecraft.inertia = Inertia::diagonal(inertia.x(), inertia.y(), inertia.z());
  return sc;
}

Mat6 diag6(std::initializer_list<double> d) {
  Vec6 v;
  int i = 0;
  for (double x : d) v[i++] = x;
  return v.asDiagonal();
}

Mat36 rows(std::initializer_list<double> k) {
  Mat36 K;
  int i = 0;
  for (double x : k) K(i / 6, i % 6) = x, ++i;
  return K;
}

struct Case {
  const char* eq;
  Eigen::Vector3d inertia;
  Mat6 Q;
  Mat36 K_printed;
};

Design design_lqr(const sim::Scenario& sc, const Mat6& Q, Conventions conv) {
  DesignSpec spec;
  spec.kind = LawKind::lqr;
  spec.Q = Q;
  spec.conventions = conv;
  return design(conv == Conventions::thesis ? apply_thesis_conventions(sc) : sc, spec);
}

const std::vector<Case>& cases() {
  static const std::vector<Case> c = {
      {"6.7", {1.0, 1.4, 0.6}, diag6({1e-3, 1e-3, 1e-3, 1, 1, 1}),
       rows({0.0014, 0, -0.0038, 16.1206, -0.1190, -1.1532,  //
             -0.0001, 0.0051, 0, -0.0688, 29.7242, -0.0501,  //
             0.0121, 0, 0.0056, -0.7335, 0.0334, 32.8568})},
      {"6.9", {1.1, 1.0, 1.2}, diag6({1e-2, 1e-2, 1e-2, 1, 1, 1}),
       rows({0.1272, 0.0001, -0.0916, 154.2954, 0.1902, -22.4310,  //
             0.0006, 0.1268, 0.0001, 0.2020, 125.3893, 0.7256,     //
             0.1110, 0, 0.0668, -8.7619, 0.1873, 146.5544})},
      {"6.14", {1.0, 1.4, 0.6}, diag6({0.0131, 0.0065, 0.0062, 0.2206, 9.047, 2.9558}),
       rows({0.0209, 0, -0.0085, 55.7854, -0.1676, -3.4864,       //
             -0.0004, 0.0294, -0.0001, -0.1466, 71.5140, -0.0617,  //
             0.0223, 0, 0.0305, -2.3105, 0.1207, 77.1279})},
      {"6.17", {1.1, 1.0, 1.2}, diag6({0.0062, 0.0042, 0.0108, 0.9929, 3.9543, 0.7642}),
       rows({0.1149, 0.0001, -0.0973, 151.3005, 0.1872, -27.7954,  //
             0.0006, 0.0930, 0.0001, 0.1293, 107.4339, 0.7625,     //
             0.0985, 0.0001, 0.0636, -10.8590, 0.2085, 137.1822})},
      {"6.21", {1.0, 0.6, 1.4}, diag6({0.0327, 1.7620, 1.1213, 1.5065, 0.8573, 1.1942}),
       rows({0.5392, -0.0030, -0.7248, 346.2718, -0.1119, -243.0317,  //
             0.0026, 1.4267, 0.0001, 1.0490, 325.7985, 0.7905,        //
             0.2346, -0.0026, 0.8619, -73.5638, -0.2331, 520.8340})},
  };
  return c;
}

TEST(ThesisCases, CompatibilityGainsMatchPrinted) {
  for (const Case& c : cases()) {
    const Design d = design_lqr(hokiesat(c.inertia), c.Q, Conventions::thesis);
    double worst = 0.0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 6; ++j) {
        const double p = c.K_printed(i, j);
        if (std::abs(p) <= 0.05) continue;
        const double rel = std::abs(d.K(i, j) - p) / std::abs(p);
        worst = std::max(worst, rel);
        EXPECT_LT(rel, 0.02) << "eq. " << c.eq << " K(" << i + 1 << "," << j + 1 << "): magadcs " << d.K(i, j)
                             << ", printed " << p;
      }
    std::cout << "eq. " << c.eq << ": worst relative difference " << worst << "\n";
  }
}

// The same designs with correct physics (the thesis's IGRF table itself, not the slipped
// dipole) differ from the printed gains by tens of percent: the conventions matter, and the
// test above could fail.
TEST(ThesisCases, PhysicalDesignDiffersFromPrinted) {
  const Case& c = cases().front();
  const Design d = design_lqr(hokiesat(c.inertia), c.Q, Conventions::physical);
  double worst = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 6; ++j)
      if (std::abs(c.K_printed(i, j)) > 1.0)
        worst = std::max(worst, std::abs(d.K(i, j) - c.K_printed(i, j)) / std::abs(c.K_printed(i, j)));
  std::cout << "eq. 6.7 with IGRF: worst relative difference " << worst << "\n";
  EXPECT_GT(worst, 0.1);
}

}  // namespace
}  // namespace magadcs::control
