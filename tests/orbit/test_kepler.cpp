// Kepler's equation, anomaly conversions and the analytic two-body orbit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "magadcs/error.hpp"
#include "magadcs/orbit/elements.hpp"
#include "magadcs/orbit/kepler.hpp"
#include "support.hpp"

namespace magadcs::orbit {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const std::vector<double> kEccentricities = {0.0, 1e-8, 0.001, 0.5, 0.9, 0.99, 0.999};

// A grid of M over [-2pi, 4pi]: 6001 even points, and the hard places for a solver: near the
// periapsis (M -> 0 with e -> 1 the root moves like (6M)^(1/3)), at apoapsis (+-pi) and at
// whole turns.
std::vector<double> mean_anomaly_grid() {
  std::vector<double> m;
  for (int k = 0; k <= 6000; ++k) m.push_back(-2.0 * M_PI + 6.0 * M_PI * k / 6000.0);
  for (double turn : {-2.0 * M_PI, 0.0, 2.0 * M_PI, 4.0 * M_PI}) {
    for (double d : {0.0, 1e-300, 1e-15, 1e-12, 1e-9, 1e-6, 1e-3, 0.1}) {
      if (turn + d <= 4.0 * M_PI) m.push_back(turn + d);
      if (turn - d >= -2.0 * M_PI) m.push_back(turn - d);
    }
  }
  for (double x : {-M_PI, M_PI, 3.0 * M_PI}) {
    for (double d : {0.0, 1e-12, 1e-6}) m.insert(m.end(), {x - d, x + d});
  }
  return m;
}

// The residual of Kepler's equation. Its floating-point evaluation alone carries an error of
// about one unit in the last place of max(|E|, |M|) <= 4pi + 1, 1.8e-15 (plus e sin E's): a
// bound of 1e-14 is five such units, and a solver 1e-15 short of the root still meets it.
TEST(KeplerSolver, ResidualBelow1e14OverTheGrid) {
  const std::vector<double> grid = mean_anomaly_grid();
  double worst = 0.0;
  for (double e : kEccentricities) {
    for (double M : grid) {
      const double E = solve_kepler(M, e);
      const double res = std::abs(E - e * std::sin(E) - M);
      worst = std::max(worst, res);
      ASSERT_LT(res, 1e-14) << "M = " << M << ", e = " << e;
    }
  }
  std::printf("[ measured ] max |E - e sin E - M| = %.3g over %zu points x %zu e\n", worst, grid.size(),
              kEccentricities.size());
}

// The root is where the residual says: E - M stays within [-e, e] and E is monotonic in M
// (f(E) = E - e sin E is increasing), so the solver did not land on a wrong branch.
TEST(KeplerSolver, MonotonicAndBounded) {
  std::vector<double> grid = mean_anomaly_grid();
  std::sort(grid.begin(), grid.end());
  for (double e : kEccentricities) {
    double last = -1e300;
    for (double M : grid) {
      const double E = solve_kepler(M, e);
      EXPECT_LE(std::abs(E - M), e + 1e-15) << M << " " << e;
      EXPECT_GE(E, last) << M << " " << e;
      last = E;
    }
  }
}

// Vallado, Fundamentals of Astrodynamics and Applications, 4th ed. (2013), Example 2-1:
// M = 235.4 deg, e = 0.4 gives E = 3.848 661 745 rad (220.512 074 767 522 deg). Tolerance
// half a unit of the last printed digit.
TEST(KeplerSolver, ValladoExample2_1) {
  const double E = solve_kepler(235.4 * kDeg, 0.4);
  EXPECT_NEAR(E, 3.848661745, 5e-10);
  EXPECT_NEAR(E / kDeg, 220.512074767522, 5e-13);
}

// Whole turns of M carry over to E exactly up to the rounding of M + 2pi k (one ulp of 8pi,
// 1.8e-15, so 4e-15).
TEST(KeplerSolver, TurnsCarryOver) {
  for (double e : {0.0, 0.3, 0.999}) {
    for (double M : {0.1, 1.0, 3.0, -2.5}) {
      for (int k : {-3, -1, 1, 2, 5}) {
        EXPECT_NEAR(solve_kepler(M + 2.0 * M_PI * k, e), solve_kepler(M, e) + 2.0 * M_PI * k,
                    4e-15 * (1 + std::abs(k)))
            << M << " " << e << " " << k;
      }
    }
  }
}

// true -> mean -> true and mean -> true -> mean. Each conversion is accurate to a few ulp of
// its result; the round trip multiplies the first step's error by the slope of the second:
// dnu/dM = (1 + e cos nu)^2 / (1 - e^2)^(3/2), which reaches 4.5e4 at the periapsis for
// e = 0.999. The tolerance is 1e-14 rad times that slope (at least 1).
TEST(KeplerSolver, TrueMeanRoundTrips) {
  for (double e : kEccentricities) {
    for (int k = -200; k <= 400; ++k) {
      const double x = M_PI * k / 100.0 + 0.0123;  // -2pi .. 4pi, off the grid points
      const double slope_nu_M = std::pow(1.0 + e * std::cos(x), 2) / std::pow(1.0 - e * e, 1.5);
      EXPECT_NEAR(true_from_mean(mean_from_true(x, e), e), x, 1e-14 * std::max(1.0, slope_nu_M))
          << x << " " << e;
      const double nu = true_from_mean(x, e);
      const double slope_M_nu = std::pow(1.0 - e * e, 1.5) / std::pow(1.0 + e * std::cos(nu), 2);
      EXPECT_NEAR(mean_from_true(nu, e), x, 1e-14 * std::max(1.0, slope_M_nu)) << x << " " << e;
    }
  }
}

// The anomalies of a circle coincide; on an ellipse the true anomaly leads the mean one on the
// way out from periapsis and they agree at periapsis and apoapsis.
TEST(KeplerSolver, AnomalyLandmarks) {
  for (double M : {-1.0, 0.5, 2.0, 7.0}) EXPECT_NEAR(true_from_mean(M, 0.0), M, 1e-15 * std::abs(M) + 1e-16);
  for (double e : {0.1, 0.7, 0.999}) {
    EXPECT_EQ(true_from_mean(0.0, e), 0.0);
    EXPECT_NEAR(true_from_mean(M_PI, e), M_PI, 1e-15);
    EXPECT_GT(true_from_mean(1.0, e), 1.0);
    // dE/dnu = sqrt(1 - e^2) / (1 + e cos nu) reaches 45 here for e = 0.999: 1e-13
    EXPECT_NEAR(eccentric_from_true(true_from_eccentric(2.0, e), e), 2.0, 1e-13);
  }
}

TEST(KeplerSolver, BadEccentricityOrAngle) {
  for (double e : {1.0, 1.5, -0.1, kNaN}) {
    test::expect_error([&] { (void)solve_kepler(1.0, e); }, "e = ");
  }
  test::expect_error([&] { (void)solve_kepler(kInf, 0.1); }, "mean anomaly");
  test::expect_error([&] { (void)mean_from_true(kNaN, 0.1); }, {"true anomaly = nan", "not finite"});
}

// Kepler's third law (eq. 3.16) on Curtis, Orbital Mechanics for Engineering Students, 3rd ed.
// (2014), Example 2.5: with mu = 398600 km^3/s^2 and w_E = 72.9217e-6 rad/s the geostationary
// radius is 42164 km and the speed 3.0747 km/s. The radius is printed to 0.5 km in 42164
// (1.2e-5 relative), so the period agrees with 2pi / w_E to 1.8e-5 x 86164 s = 1.5 s and the
// speed to 6e-6 x 3.07 km/s = 0.02 m/s, plus the 0.05 m/s of its last printed digit.
TEST(KeplerOrbit, PeriodIsKeplersThirdLaw) {
  const double mu = 398600e9;
  EXPECT_NEAR(period_s(42164e3, mu), 2.0 * M_PI / 72.9217e-6, 1.5);
  EXPECT_NEAR(mean_motion_radps(42164e3, mu) * 42164e3, 3074.7, 0.07);
  const double a = kEarthEquatorialRadius_m + 380e3;
  EXPECT_NEAR(period_s(a) * mean_motion_radps(a), 2.0 * M_PI, 1e-14);
  test::expect_error([&] { (void)period_s(-1.0); }, {"period: a_m = -1 m", "not positive"});
  test::expect_error([&] { (void)mean_motion_radps(0.0); }, {"mean motion: a_m = 0 m", "not positive"});
}

Elements hokiesat(double e) {
  // Thesis sec. 6.1.1: 380 km, 51.6 deg; the other angles arbitrary.
  return {kEarthEquatorialRadius_m + 380e3, e, 51.6 * kDeg, 0.5, 0.3, 0.1};
}

// Energy -mu / (2a) (vis-viva) and h = sqrt(mu a (1 - e^2)) (eq. 3.13-3.15) along the analytic
// orbit: each state is accurate to a few ulp, so both invariants hold to ~1e-15 relative; the
// bound 1e-12 is the brief's and leaves a wide margin.
TEST(KeplerOrbit, EnergyAndAngularMomentumAreInvariant) {
  for (double e : {0.0, 0.001, 0.3, 0.7, 0.95}) {
    Elements el = hokiesat(0.0);
    el.e = e;
    el.a_m = (kEarthEquatorialRadius_m + 400e3) / (1.0 - e);
    const KeplerOrbit orbit(el);
    const double energy = -kMuEarth_m3ps2 / (2.0 * el.a_m);
    const double h = std::sqrt(kMuEarth_m3ps2 * el.a_m * (1.0 - e * e));
    const Eigen::Vector3d h0 = angular_momentum_m2ps(orbit.state(0.0));
    double worst = 0.0;
    for (int k = 0; k <= 1000; ++k) {
      const double t = orbit.period_s() * 10.0 * k / 1000.0 - 3.0 * orbit.period_s();
      const State s = orbit.state(t);
      const double de = std::abs(two_body_energy_m2ps2(s) / energy - 1.0);
      const double dh = (angular_momentum_m2ps(s) - h0).norm() / h;
      worst = std::max({worst, de, dh, std::abs(angular_momentum_m2ps(s).norm() / h - 1.0)});
    }
    EXPECT_LT(worst, 1e-12) << "e = " << e;
    std::printf("[ measured ] e = %.3g: max relative drift of energy and h over 10 orbits %.2g\n", e, worst);
  }
}

// At epoch the orbit is the elements; after whole periods it returns (to the rounding of
// n t ~ 63 rad: 1e-14 rad x 7e6 m = 1e-7 m; 1e-6 m); and the true anomaly runs on continuously.
TEST(KeplerOrbit, EpochPeriodicityAndContinuity) {
  const KeplerOrbit orbit(hokiesat(0.001));
  const State s0 = to_state(orbit.elements());
  EXPECT_LT((orbit.state(0.0).r_eci_m - s0.r_eci_m).norm(), 1e-8);
  EXPECT_NEAR(orbit.true_anomaly(0.0), orbit.elements().nu_rad, 1e-15);
  for (int k : {1, 3, 10, -2}) {
    const State s = orbit.state(k * orbit.period_s());
    EXPECT_LT((s.r_eci_m - s0.r_eci_m).norm(), 1e-6) << k;
    EXPECT_LT((s.v_eci_mps - s0.v_eci_mps).norm(), 1e-9) << k;
    EXPECT_NEAR(orbit.true_anomaly(k * orbit.period_s()), orbit.elements().nu_rad + 2.0 * M_PI * k, 1e-12);
  }
  double last = orbit.true_anomaly(0.0);
  for (int k = 1; k <= 500; ++k) {
    const double nu = orbit.true_anomaly(orbit.period_s() * k / 50.0);
    EXPECT_GT(nu, last);
    last = nu;
  }
}

TEST(KeplerOrbit, ConstructorValidates) {
  Elements el = hokiesat(0.001);
  el.a_m = 6000e3;
  test::expect_error([&] { KeplerOrbit{el}; }, {"perigee radius", "below the Earth's equatorial radius"});
  test::expect_error([&] { KeplerOrbit(hokiesat(0.001), -1.0); }, {"KeplerOrbit: mu = -1", "not positive"});
  test::expect_error([&] { (void)KeplerOrbit(hokiesat(0.001)).state(kNaN); },
                     {"KeplerOrbit: t_s = nan", "not finite"});
}

}  // namespace
}  // namespace magadcs::orbit
