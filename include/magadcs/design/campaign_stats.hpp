// Statistics of a Monte Carlo campaign: for one summary figure (settling time, pointing error,
// peak moment, ...) over the campaign's runs, its moments, percentiles with distribution-free
// confidence intervals, histogram and empirical CDF; the worst runs; and the Spearman rank
// correlation of the figure with each dispersed value (which dispersion drives it).
//
// Undefined values (NaN: a run that never settled, a failed run) are counted apart (n_missing)
// and take part in nothing else.
//
// Estimators (x_(1) <= ... <= x_(n) the defined values sorted):
//   mean, sd        the sample mean and the sample standard deviation with n - 1 (numpy's
//                   std(x, ddof=1)); sd is NaN for n < 2
//   percentile p    numpy.percentile(x, p, method="linear") (the default; Hyndman and Fan's
//                   type 7): h = (n - 1) p / 100, x_(floor h + 1) + (h - floor h)
//                   (x_(floor h + 2) - x_(floor h + 1)) in 1-based order statistics
//   its interval    distribution-free, from order statistics (Hahn and Meeker, "Statistical
//                   Intervals", 2nd ed. 2017, sec. 5.2; Conover, "Practical Nonparametric
//                   Statistics", 3rd ed. 1999, sec. 3.2): B ~ Binomial(n, q), q = p / 100, is
//                   the number of values below the true quantile xi_q, so for 1 <= l < u <= n
//                     P(x_(l) <= xi_q <= x_(u)) = P(l <= B <= u - 1) = F(u - 1) - F(l - 1)
//                   for a continuous distribution (F the binomial CDF; at least that for any).
//                   The rule, equal-tailed with each tail at most alpha / 2, alpha = 1 -
//                   confidence:
//                     l = the largest k >= 1 with F(k - 1) <= alpha / 2
//                     u = the smallest k <= n with 1 - F(k - 1) <= alpha / 2
//                   so the coverage F(u - 1) - F(l - 1) >= confidence (reported as it is).
//                   Where no k qualifies (n too small: (1 - q)^n > alpha / 2 below, q^n >
//                   alpha / 2 above) that bound is open: -inf or +inf, no order statistic.
//   histogram       numpy.histogram_bin_edges(x, bins="auto"): the smaller of the
//                   Freedman-Diaconis width 2 IQR n^(-1/3) (IQR from the linear percentiles)
//                   and Sturges' (max - min) / (log2 n + 1), Sturges' where the IQR is 0;
//                   ceil((max - min) / width) equal bins from min to max (one bin of
//                   [x - 0.5, x + 0.5] where all values are equal), capped at max_bins. Counts
//                   as numpy.histogram: bins half open [a, b), the last closed.
//   ECDF            F(x) = #{x_i <= x} / n at each distinct value
//   Spearman rho    the Pearson correlation of the ranks (ties: mean ranks), over the runs
//                   where both are defined, as scipy.stats.spearmanr; its two-sided p-value
//                   from Student's t = rho sqrt((n - 2) / (1 - rho^2)) with n - 2 degrees of
//                   freedom (scipy's, an approximation that is good from n ~ 10 on)
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace magadcs::control {

struct PercentileInterval {
  double p_percent = 0.0;  // the percentile asked for, in [0, 100]
  double value = 0.0;      // numpy.percentile(x, p) (linear)
  // The order statistics of the interval (1-based ranks); nullopt where the bound is open.
  std::optional<std::size_t> lower_rank, upper_rank;
  double lower = 0.0, upper = 0.0;  // x_(l) and x_(u); -inf or +inf where open
  double coverage = 0.0;            // P(x_(l) <= xi <= x_(u)) by the binomial (open: counted as 0 and n + 1)
};

struct Histogram {
  std::vector<double> edges;        // bins + 1 increasing edges
  std::vector<std::size_t> counts;  // bins
};

struct FigureStatistics {
  std::size_t n = 0;                                  // defined values
  std::size_t n_missing = 0;                          // NaN values
  double mean = 0.0, sd = 0.0, min = 0.0, max = 0.0;  // NaN where n = 0 (sd: n < 2)
  std::vector<PercentileInterval> percentiles;        // in the order asked for (empty where n = 0)
  Histogram histogram;                                // empty where n = 0
  std::vector<double> ecdf_x, ecdf_p;                 // distinct values, F at each
};

struct StatisticsOptions {
  std::vector<double> percentiles = {50.0, 90.0, 99.0, 99.7};
  double confidence = 0.95;  // of the percentiles' intervals, in (0, 1)
  std::size_t max_bins = 500;
};

// Throws Error naming `name` (the figure) for an infinite value, a percentile outside [0, 100],
// a confidence outside (0, 1) or max_bins 0.
FigureStatistics figure_statistics(std::span<const double> values, const StatisticsOptions& options,
                                   const std::string& name = "figure");

// numpy.percentile(sorted, p) of sorted, finite values (n >= 1), method "linear".
double percentile_linear(std::span<const double> sorted, double p_percent);

// The interval's order statistics for the q = p / 100 quantile of n values, by the rule above.
PercentileInterval order_statistic_interval(std::size_t n, double p_percent, double confidence);

// numpy.histogram_bin_edges(x, "auto") and numpy.histogram's counts, of sorted finite values.
Histogram auto_histogram(std::span<const double> sorted, std::size_t max_bins);

// Mean ranks (1-based, ties averaged), as scipy.stats.rankdata.
std::vector<double> ranks(std::span<const double> x);

struct Correlation {
  std::size_t n = 0;     // pairs where both are defined
  double rho = 0.0;      // NaN where n < 2 or either is constant
  double p_value = 0.0;  // NaN where rho is
};
// Spearman's rho of x and y (equal lengths), skipping pairs where either is NaN.
Correlation spearman(std::span<const double> x, std::span<const double> y);

// The indices into values of the k largest defined values, largest first (ties: lower index
// first).
std::vector<std::size_t> largest(std::span<const double> values, std::size_t k);

}  // namespace magadcs::control
