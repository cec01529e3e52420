// Dispersions (design/dispersion.hpp). Reference: scipy.stats, whose distributions and
// Kolmogorov-Smirnov test judge 10 000 draws of each of ours (a python3-scipy subprocess, as
// the other scipy tests); the physics of inertia (positive definite, the triangle inequality)
// for every perturbed body.
#include "magadcs/design/dispersion.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "support.hpp"

namespace magadcs::control {
namespace {

constexpr int kDraws = 10000;

// Writes the draws, asks scipy.stats.kstest for the p-value against `dist` (a scipy frozen
// distribution in Python syntax), returns it (or -1 where scipy is missing).
double ks_p_value(const std::vector<double>& x, const std::string& dist) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("magadcs_ks_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string data = (dir / "x.txt").string(), script = (dir / "ks.py").string();
  {
    std::ofstream f(data);
    f.precision(17);
    for (double v : x) f << v << "\n";
    std::ofstream s(script);
    s << "import sys\nimport numpy as np\nfrom scipy import stats\n"
      << "x = np.loadtxt(sys.argv[1])\n"
      << "print(stats.kstest(x, stats." << dist << ".cdf).pvalue)\n";
  }
  int status = 0;
  const std::string out = test::run_command("/usr/bin/python3 " + script + " " + data + " 2>&1", &status);
  std::filesystem::remove_all(dir);
  if (status != 0) {
    ADD_FAILURE() << "scipy: " << out;
    return -1.0;
  }
  return std::stod(out);
}

std::vector<double> draws(const Distribution& d, std::uint64_t seed) {
  validate(d, "test");
  RandomStream rng(seed);
  std::vector<double> x(kDraws);
  for (double& v : x) v = sample(d, rng);
  return x;
}

TEST(Dispersion, EachDistributionPassesKolmogorovSmirnovAgainstScipy) {
  // p > 1e-3: a correct sampler fails one case in a thousand by chance; the seeds are fixed,
  // so a pass is repeatable. A wrong parameterisation (sd for variance, mu of the value instead
  // of its log, an off-by-one truncation) gives p ~ 0 at 10 000 draws.
  using K = Distribution::Kind;
  struct Case {
    Distribution d;
    std::string scipy;
  };
  const Case cases[] = {
      {{K::normal, 2.5, 0.3}, "norm(loc=2.5, scale=0.3)"},
      {{K::uniform, -1.0, 4.0}, "uniform(loc=-1.0, scale=5.0)"},
      {{K::log_normal, -0.5, 0.4}, "lognorm(s=0.4, scale=np.exp(-0.5))"},
      {{K::truncated_normal, 1.0, 2.0, 0.0, 3.0}, "truncnorm(a=-0.5, b=1.0, loc=1.0, scale=2.0)"},
      // far in the upper tail (beyond 6 sd: rejection sampling would need 1e9 tries a draw)
      {{K::truncated_normal, 0.0, 1.0, 6.0, 1e300}, "truncnorm(a=6.0, b=np.inf)"},
      // in the lower half, one-sided
      {{K::truncated_normal, 10.0, 1.0, -1e300, 8.5}, "truncnorm(a=-np.inf, b=-1.5, loc=10.0, scale=1.0)"},
  };
  std::uint64_t seed = 11;
  for (const Case& c : cases) {
    const std::vector<double> x = draws(c.d, seed++);
    const double p = ks_p_value(x, c.scipy);
    std::printf("KS against scipy.stats.%s: p = %.3g\n", c.scipy.c_str(), p);
    EXPECT_GT(p, 1e-3) << c.scipy;
    if (c.d.kind == K::truncated_normal) {
      for (double v : x) ASSERT_TRUE(v >= c.d.lo && v <= c.d.hi) << v;
    }
  }
  // and the test can fail: a normal of the wrong spread is refused
  EXPECT_LT(ks_p_value(draws({K::normal, 2.5, 0.3}, 99), "norm(loc=2.5, scale=0.33)"), 1e-3);
}

TEST(Dispersion, RandomRotationsHaveTheirSizeAndUniformAxes) {
  // the angle is the size given; the axis is uniform on the sphere: its z component uniform
  // on [-1, 1] (Archimedes), judged by scipy's KS test
  RandomStream rng(5);
  std::vector<double> z;
  for (int k = 0; k < kDraws; ++k) {
    const Quaternion q = random_rotation(0.3, rng);
    EXPECT_NEAR(q.angle_rad(), 0.3, 1e-15);
    z.push_back(q.vec().normalized().z());
  }
  EXPECT_GT(ks_p_value(z, "uniform(loc=-1.0, scale=2.0)"), 1e-3);
}

TEST(Dispersion, PerturbedInertiasArePhysical) {
  // a body near the triangle inequality's edge (J3 = 0.98 (J1 + J2)) perturbed by 10 % per
  // moment and 5 deg of axes: every draw positive definite and J1 + J2 >= J3, and the
  // dispersion applied (the smallest moment's relative spread near 10 %: 6 to 14 % allowed,
  // since the draws rejected at the edge thin the distribution)
  const Inertia nominal(Eigen::Vector3d(1.0, 1.2, 0.98 * 2.2).asDiagonal().toDenseMatrix());
  RandomStream rng(17);
  double s1 = 0.0, s2 = 0.0;
  for (int k = 0; k < kDraws; ++k) {
    const Inertia I = perturb_inertia(nominal, 0.10, 5.0 * std::numbers::pi / 180.0, rng);
    const Eigen::Vector3d J = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I.matrix()).eigenvalues();
    ASSERT_GT(J[0], 0.0);
    ASSERT_GE(J[0] + J[1], J[2] * (1.0 - 1e-12));
    s1 += J[0] / kDraws;
    s2 += J[0] * J[0] / kDraws;
  }
  const double spread = std::sqrt(s2 - s1 * s1) / s1;
  std::printf("smallest principal moment: mean %.4f, relative spread %.4f\n", s1, spread);
  EXPECT_GT(spread, 0.06);
  EXPECT_LT(spread, 0.14);
}

TEST(Dispersion, BadParametersAreRefusedNamingTheKey) {
  using K = Distribution::Kind;
  test::expect_error([] { validate({K::normal, 1.0, -0.1}, "spacecraft.inertia_kgm2[0]"); },
                     {"spacecraft.inertia_kgm2[0]", "standard deviation -0.1 is below zero"});
  test::expect_error([] { validate({K::log_normal, 0.0, -1.0}, "k"); }, "sigma -1 is below zero");
  test::expect_error([] { validate({K::uniform, 2.0, 1.0}, "k"); }, "uniform lo 2 is above hi 1");
  test::expect_error([] { validate({K::truncated_normal, 0.0, 1.0, 1.0, 1.0}, "k"); }, "is empty");
  test::expect_error([] { validate({K::truncated_normal, 0.0, 1.0, 40.0, 50.0}, "k"); }, "beyond 37 standard deviations");
  test::expect_error([] { validate({K::normal, std::nan(""), 1.0}, "k"); }, "mean nan is not finite");
  RandomStream rng(1);
  test::expect_error([&] { (void)random_rotation(std::nan(""), rng); }, "not finite");
  test::expect_error([&] { (void)perturb_inertia(Inertia::diagonal(1, 1, 1), -0.1, 0.0, rng); }, "moment_sd_rel");
}

}  // namespace
}  // namespace magadcs::control
