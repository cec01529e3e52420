// Campaign statistics (design/campaign_stats.hpp). Reference: numpy and scipy on the same numbers
// (tests/design/campaign_stats_reference.py, a python3-scipy subprocess as the other scipy
// tests): numpy.percentile (linear), the interval rule recomputed from scipy.stats.binom by
// trying every rank, numpy.histogram_bin_edges("auto") and numpy.histogram, scipy.stats.spearmanr.
// And the intervals' defining property by simulation: over many samples of a uniform
// distribution (its q quantile is q), the interval covers the quantile as often as its stated
// coverage says, within a binomial tolerance.
//
// Tolerances:
//  - percentiles and histogram edges: 1e-12 relative to the data's range. Both interpolate
//    between the same two order statistics (numpy's _lerp, formed from the nearer end, as
//    ours); what remains is the rounding of (n - 1) q and of the edges' i step, a few ulp.
//  - the intervals' ranks: equal (integers). Their coverage: 1e-12 absolute (both are sums of
//    binomial tail probabilities from the regularized incomplete beta function).
//  - mean 1e-14, sd 1e-12 relative (numpy's pairwise sum and ours differ by rounding, ~n eps /
//    a few for n = 10 000 of values of one sign).
//  - Spearman rho 1e-12 absolute (both are Pearson's on the same mean ranks); its p-value 1e-9
//    relative (Student's t tail: Boost's and scipy's (cephes) implementations).
#include "magadcs/design/campaign_stats.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "magadcs/random.hpp"
#include "support.hpp"

namespace magadcs::control {
namespace {

using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool have_scipy() { return std::system("/usr/bin/python3 -c 'import scipy' >/dev/null 2>&1") == 0; }

#define MAGADCS_REQUIRE_SCIPY()                                                                 \
  do {                                                                                          \
    if (!have_scipy())                                                                          \
      GTEST_SKIP() << "/usr/bin/python3 with scipy is missing: tools/bootstrap.sh installs it"; \
  } while (0)

struct Case {
  std::string name;
  std::vector<double> x, y;  // y empty: no correlation asked
  double confidence = 0.95;
};

const std::vector<double> kPercentiles = {0.0, 1.0, 25.0, 33.3, 50.0, 90.0, 99.0, 99.7, 100.0};

json values_json(const std::vector<double>& v) {
  json a = json::array();
  for (double x : v) a.push_back(std::isnan(x) ? json(nullptr) : json(x));
  return a;
}

// numpy's and scipy's answers for the cases (campaign_stats_reference.py)
json reference(const std::vector<Case>& cases) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("magadcs_stats_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  json in = {{"cases", json::array()}};
  for (const Case& c : cases) {
    json j = {{"x", values_json(c.x)}, {"percentiles", kPercentiles}, {"confidence", c.confidence}};
    if (!c.y.empty()) j["y"] = values_json(c.y);
    in["cases"].push_back(j);
  }
  {
    std::ofstream f(dir / "in.json");
    f << in.dump();
  }
  int status = 0;
  const std::string out =
      test::run_command("/usr/bin/python3 '" + test::source_path("tests/design/campaign_stats_reference.py") +
                            "' '" + (dir / "in.json").string() + "' 2>&1",
                        &status);
  std::filesystem::remove_all(dir);
  if (status != 0) {
    ADD_FAILURE() << "the reference failed: " << out;
    return {};
  }
  return json::parse(out);
}

std::vector<Case> cases() {
  std::vector<Case> c;
  RandomStream rng(2024);
  auto draw = [&](std::size_t n, auto f) {
    std::vector<double> v(n);
    for (double& x : v) x = f();
    return v;
  };
  // a normal figure of 1000 runs and a value that drives it (y = x + noise)
  {
    Case k{"normal 1000", draw(1000, [&] { return 300.0 + 40.0 * rng.normal(); }), {}};
    for (double x : k.x) k.y.push_back(0.02 * x + rng.normal());
    c.push_back(k);
  }
  // a heavy tail (log-normal settling times) of 300 runs, 17 never settled
  {
    Case k{"log-normal 300 with NaN", draw(300, [&] { return std::exp(7.0 + 0.8 * rng.normal()); }), {}};
    for (std::size_t i = 0; i < k.x.size(); i += 18) k.x[i] = kNaN;
    k.y = draw(300, [&] { return rng.uniform(); });
    k.y[5] = kNaN;
    c.push_back(k);
  }
  // ties: values rounded to a coarse grid, with a tied key
  {
    Case k{"ties 500", draw(500, [&] { return std::round(10.0 * rng.normal()) / 4.0; }), {}};
    for (double x : k.x) k.y.push_back(std::round(x + 2.0 * rng.normal()));
    c.push_back(k);
  }
  // few runs: the upper percentiles' intervals open
  c.push_back({"small 20", draw(20, [&] { return rng.uniform(); }), draw(20, [&] { return rng.uniform(); })});
  c.push_back({"two", {3.0, 1.0}, {}});
  c.push_back({"one", {2.5}, {}});
  // all equal: numpy's one bin of [x - 0.5, x + 0.5]
  c.push_back({"constant 50", std::vector<double>(50, 7.25), {}});
  // many runs, at another confidence
  c.push_back({"uniform 10000 at 0.99", draw(10000, [&] { return -5.0 + 10.0 * rng.uniform(); }), {}, 0.99});
  {
    Case k{"negative correlation 200", draw(200, [&] { return rng.normal(); }), {}};
    for (double x : k.x) k.y.push_back(-std::pow(x, 3) + 0.5 * rng.normal());
    c.push_back(k);
  }
  return c;
}

TEST(CampaignStats, AgreesWithNumpyAndScipyOnTheSameNumbers) {
  MAGADCS_REQUIRE_SCIPY();
  const std::vector<Case> cs = cases();
  const json ref = reference(cs);
  ASSERT_TRUE(ref.contains("cases"));
  double worst_pct = 0.0, worst_edge = 0.0, worst_rho = 0.0, worst_p = 0.0, worst_cov = 0.0;
  std::size_t intervals = 0, open = 0;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const Case& c = cs[i];
    const json& r = ref["cases"][i];
    SCOPED_TRACE(c.name);
    StatisticsOptions o;
    o.percentiles = kPercentiles;
    o.confidence = c.confidence;
    const FigureStatistics s = figure_statistics(c.x, o, c.name);
    ASSERT_EQ(s.n, r["n"].get<std::size_t>());
    EXPECT_EQ(s.n_missing, r["n_missing"].get<std::size_t>());
    std::vector<double> sorted;
    for (double v : c.x)
      if (!std::isnan(v)) sorted.push_back(v);
    std::sort(sorted.begin(), sorted.end());
    const double range = std::max(s.max - s.min, 1.0);
    EXPECT_NEAR(s.mean, r["mean"].get<double>(), 1e-14 * std::max(std::abs(s.mean), range));
    if (s.n >= 2)
      EXPECT_NEAR(s.sd, r["sd"].get<double>(), 1e-12 * r["sd"].get<double>() + 1e-300);
    else
      EXPECT_TRUE(std::isnan(s.sd));
    for (std::size_t k = 0; k < kPercentiles.size(); ++k) {
      const PercentileInterval& p = s.percentiles[k];
      const json& q = r["percentiles"][k];
      const double d = std::abs(p.value - q["value"].get<double>()) / range;
      worst_pct = std::max(worst_pct, d);
      EXPECT_LE(d, 1e-12) << "p" << kPercentiles[k] << ": " << p.value << " vs numpy " << q["value"];
      ++intervals;
      for (const auto& [mine, theirs] :
           {std::pair{p.lower_rank, q["lower_rank"]}, std::pair{p.upper_rank, q["upper_rank"]}}) {
        if (theirs.is_null()) {
          EXPECT_FALSE(mine.has_value()) << "p" << kPercentiles[k] << ": scipy's rule leaves the bound open";
          ++open;
        } else {
          ASSERT_TRUE(mine.has_value()) << "p" << kPercentiles[k] << ": open, scipy's rank " << theirs;
          EXPECT_EQ(*mine, theirs.get<std::size_t>()) << "p" << kPercentiles[k];
        }
      }
      worst_cov = std::max(worst_cov, std::abs(p.coverage - q["coverage"].get<double>()));
      EXPECT_NEAR(p.coverage, q["coverage"].get<double>(), 1e-12) << "p" << kPercentiles[k];
      EXPECT_GE(p.coverage, c.confidence - 1e-15) << "p" << kPercentiles[k];
      // the bounds are the order statistics the ranks name (for few runs the estimate itself
      // may lie outside: the 99th percentile of 2 runs is bounded by the larger from below)
      if (p.lower_rank) { EXPECT_EQ(p.lower, sorted[*p.lower_rank - 1]); }
      if (p.upper_rank) { EXPECT_EQ(p.upper, sorted[*p.upper_rank - 1]); }
      if (!p.lower_rank) { EXPECT_EQ(p.lower, -std::numeric_limits<double>::infinity()); }
      if (!p.upper_rank) { EXPECT_EQ(p.upper, std::numeric_limits<double>::infinity()); }
    }
    const std::vector<double> edges = r["edges"].get<std::vector<double>>();
    ASSERT_EQ(s.histogram.edges.size(), edges.size()) << "bins";
    for (std::size_t k = 0; k < edges.size(); ++k) {
      const double d = std::abs(s.histogram.edges[k] - edges[k]) / range;
      worst_edge = std::max(worst_edge, d);
      EXPECT_LE(d, 1e-12) << "edge " << k;
    }
    EXPECT_EQ(s.histogram.counts, r["counts"].get<std::vector<std::size_t>>());
    // the ECDF ends at 1 and rises at each distinct value
    ASSERT_FALSE(s.ecdf_p.empty());
    EXPECT_EQ(s.ecdf_p.back(), 1.0);
    EXPECT_TRUE(std::is_sorted(s.ecdf_x.begin(), s.ecdf_x.end()));
    if (!c.y.empty()) {
      const Correlation m = spearman(c.x, c.y);
      const json& sp = r["spearman"];
      EXPECT_EQ(m.n, sp["n"].get<std::size_t>());
      worst_rho = std::max(worst_rho, std::abs(m.rho - sp["rho"].get<double>()));
      EXPECT_NEAR(m.rho, sp["rho"].get<double>(), 1e-12);
      const double pv = sp["p_value"].get<double>();
      worst_p = std::max(worst_p, std::abs(m.p_value - pv) / pv);
      EXPECT_NEAR(m.p_value, pv, 1e-9 * pv + 1e-300);
    }
  }
  std::printf(
      "[ measured ] vs numpy %s / scipy %s: percentiles %.2g of the range, histogram edges %.2g, "
      "%zu intervals (%zu open bounds, as scipy's) ranks equal, coverage within %.2g, "
      "Spearman rho within %.2g, its p-value %.2g relative\n",
      ref["numpy"].get<std::string>().c_str(), ref["scipy"].get<std::string>().c_str(), worst_pct, worst_edge,
      intervals, open, worst_cov, worst_rho, worst_p);
}

// The fraction of `samples` samples of n uniforms whose interval [x_(l), x_(u)] holds the q
// quantile (q itself), for the ranks given.
double observed_coverage(std::size_t n, double q, std::size_t l, std::size_t u, int samples,
                         std::uint64_t seed) {
  RandomStream rng(seed);
  std::vector<double> x(n);
  int hits = 0;
  for (int s = 0; s < samples; ++s) {
    for (double& v : x) v = rng.uniform();
    std::sort(x.begin(), x.end());
    if (x[l - 1] <= q && q <= x[u - 1]) ++hits;
  }
  return static_cast<double>(hits) / samples;
}

TEST(CampaignStats, IntervalsCoverTheTrueQuantileAsOftenAsTheySay) {
  // 4000 samples each: the observed coverage is binomial about the stated one, sd
  // sqrt(c (1 - c) / 4000) ~ 0.003 at c = 0.96; within 4 sd is required (a false alarm once
  // in 16 000; the seeds are fixed, so a pass is repeatable). One rank narrower on each side
  // loses P(B = l) + P(B = u - 1), 2 to 4 points (6 sd and more): refused by the same check.
  constexpr int kSamples = 4000;
  struct Q {
    std::size_t n;
    double p;
  };
  std::uint64_t seed = 100;
  for (const Q& c : {Q{100, 50.0}, Q{100, 90.0}, Q{300, 99.0}, Q{1000, 99.7}, Q{60, 25.0}}) {
    const PercentileInterval iv = order_statistic_interval(c.n, c.p, 0.95);
    const double q = c.p / 100.0;
    const std::size_t l = iv.lower_rank.value_or(0), u = iv.upper_rank.value_or(c.n + 1);
    // an open bound holds everything on its side: test the closed one(s) only
    const std::size_t lo = std::max<std::size_t>(l, 1), hi = std::min(u, c.n);
    double observed = 0.0;
    {
      RandomStream rng(seed++);
      std::vector<double> x(c.n);
      int hits = 0;
      for (int s = 0; s < kSamples; ++s) {
        for (double& v : x) v = rng.uniform();
        std::sort(x.begin(), x.end());
        if ((l == 0 || x[lo - 1] <= q) && (u == c.n + 1 || q <= x[hi - 1])) ++hits;
      }
      observed = static_cast<double>(hits) / kSamples;
    }
    const double sd = std::sqrt(iv.coverage * (1.0 - iv.coverage) / kSamples);
    std::printf("[ measured ] n %zu, p%g: ranks [%s, %s], stated coverage %.4f, observed %.4f (sd %.4f)\n",
                c.n, c.p, l ? std::to_string(l).c_str() : "open",
                u <= c.n ? std::to_string(u).c_str() : "open", iv.coverage, observed, sd);
    EXPECT_GE(iv.coverage, 0.95);
    EXPECT_NEAR(observed, iv.coverage, 4.0 * sd) << "n " << c.n << " p" << c.p;
    // the test can fail: the same check refuses the ranks one narrower on each side
    if (l >= 1 && u <= c.n && u - l > 2) {
      const double narrower = observed_coverage(c.n, q, l + 1, u - 1, kSamples, seed++);
      EXPECT_GT(std::abs(narrower - iv.coverage), 4.0 * sd)
          << "n " << c.n << " p" << c.p << ": ranks " << l + 1 << ", " << u - 1;
    }
  }
}

TEST(CampaignStats, SmallCampaignsLeaveTheBoundOpen) {
  // 20 runs cannot bound the 99th percentile from above: P(all 20 below it) = 0.99^20 = 0.82
  // > 0.025; nor 5 runs the median from below: 0.5^5 = 0.031 > 0.025 (6 runs can: 0.016)
  EXPECT_FALSE(order_statistic_interval(20, 99.0, 0.95).upper_rank.has_value());
  EXPECT_FALSE(order_statistic_interval(5, 50.0, 0.95).lower_rank.has_value());
  EXPECT_EQ(order_statistic_interval(6, 50.0, 0.95).lower_rank, std::optional<std::size_t>(1));
  EXPECT_EQ(order_statistic_interval(6, 50.0, 0.95).upper_rank, std::optional<std::size_t>(6));
  // the runs needed to bound the upper percentiles from above at 95 %: q^n <= 0.025
  EXPECT_FALSE(order_statistic_interval(367, 99.0, 0.95).upper_rank.has_value());
  EXPECT_EQ(order_statistic_interval(368, 99.0, 0.95).upper_rank, std::optional<std::size_t>(368));
  EXPECT_FALSE(order_statistic_interval(1227, 99.7, 0.95).upper_rank.has_value());
  EXPECT_EQ(order_statistic_interval(1228, 99.7, 0.95).upper_rank, std::optional<std::size_t>(1228));
  // the p0 and p100 ends: one side only
  EXPECT_FALSE(order_statistic_interval(100, 0.0, 0.95).lower_rank.has_value());
  EXPECT_EQ(order_statistic_interval(100, 0.0, 0.95).upper_rank, std::optional<std::size_t>(1));
  EXPECT_FALSE(order_statistic_interval(100, 100.0, 0.95).upper_rank.has_value());
  // no values: nothing but counts
  const FigureStatistics s = figure_statistics(std::vector<double>{kNaN, kNaN}, {}, "settling_time_s");
  EXPECT_EQ(s.n, 0u);
  EXPECT_EQ(s.n_missing, 2u);
  EXPECT_TRUE(s.percentiles.empty());
  EXPECT_TRUE(std::isnan(s.mean));
}

TEST(CampaignStats, WorstRunsAreTheLargestValues) {
  const std::vector<double> v = {3.0, kNaN, 9.0, 1.0, 9.0, 5.0};
  EXPECT_EQ(largest(v, 3), (std::vector<std::size_t>{2, 4, 5}));  // ties: lower index first
  EXPECT_EQ(largest(v, 10).size(), 5u);                           // NaN never listed
  EXPECT_EQ(ranks(std::vector<double>{2.0, 1.0, 2.0, 3.0}), (std::vector<double>{2.5, 1.0, 2.5, 4.0}));
  // a constant key: no correlation defined
  EXPECT_TRUE(std::isnan(spearman(std::vector<double>{1, 2, 3}, std::vector<double>{4, 4, 4}).rho));
}

TEST(CampaignStats, BadOptionsAndValuesAreRefusedNamingTheFigure) {
  const std::vector<double> x = {1.0, 2.0, 3.0};
  for (double c : {0.0, 1.0, 1.5, -0.2, kNaN}) {
    StatisticsOptions o;
    o.confidence = c;
    test::expect_error([&] { (void)figure_statistics(x, o, "peak_moment_Am2"); },
                       {"peak_moment_Am2", "confidence", "is outside (0, 1)"});
  }
  StatisticsOptions o;
  o.percentiles = {50.0, 101.0};
  test::expect_error([&] { (void)figure_statistics(x, o, "energy_J"); },
                     {"energy_J", "percentile 101 is outside [0, 100]"});
  test::expect_error(
      [&] {
        (void)figure_statistics(std::vector<double>{1.0, INFINITY}, {}, "energy_J");
      },
      {"energy_J", "value 1 is inf (not finite)"});
  o = {};
  o.max_bins = 0;
  test::expect_error([&] { (void)figure_statistics(x, o, "energy_J"); }, {"energy_J", "max_bins"});
}

}  // namespace
}  // namespace magadcs::control
