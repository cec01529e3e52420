// Statistics of a campaign's summary figures (design/campaign_stats.hpp, where the estimators
// are stated). The binomial CDF and Student's t come from Boost.Math (the regularized incomplete
// beta function, accurate to a few ulp also far in the tails), so the interval's order
// statistics are decided on the true probabilities, not on a sum of rounded terms.
#include "magadcs/design/campaign_stats.hpp"

#include <algorithm>
#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>
#include <numeric>

#include "magadcs/error.hpp"

namespace magadcs::control {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// a + t (b - a), formed from the nearer end as numpy's _lerp does, so that t = 1 gives b exactly
double lerp(double a, double b, double t) { return t < 0.5 ? a + (b - a) * t : b - (b - a) * (1.0 - t); }

void check_percentile(double p, const std::string& name) {
  if (!(p >= 0.0 && p <= 100.0))
    throw Error(name + ": percentile " + format_number(p) + " is outside [0, 100]");
}

}  // namespace

double percentile_linear(std::span<const double> sorted, double p_percent) {
  const std::size_t n = sorted.size();
  if (n == 0) throw Error("percentile of no values");
  // numpy: the virtual index (n - 1) q with q = p / 100 formed first
  const double h = static_cast<double>(n - 1) * (p_percent / 100.0);
  const double lo = std::floor(h);
  const auto i = static_cast<std::size_t>(lo);
  if (i + 1 >= n) return sorted[n - 1];
  return lerp(sorted[i], sorted[i + 1], h - lo);
}

PercentileInterval order_statistic_interval(std::size_t n, double p_percent, double confidence) {
  PercentileInterval r;
  r.p_percent = p_percent;
  const double q = p_percent / 100.0, half_alpha = (1.0 - confidence) / 2.0;
  // F(k) = P(B <= k) and S(k) = P(B >= k) = 1 - F(k - 1), B ~ Binomial(n, q); the complement
  // is asked of Boost directly (1 - F would lose the upper tail to rounding)
  const boost::math::binomial_distribution<double> B(static_cast<double>(n), q);
  auto F = [&](std::size_t k) {
    if (q <= 0.0) return 1.0;
    if (q >= 1.0) return k >= n ? 1.0 : 0.0;
    return boost::math::cdf(B, static_cast<double>(k));
  };
  auto S = [&](std::size_t k) {  // P(B >= k), k >= 1
    if (q <= 0.0) return 0.0;
    if (q >= 1.0) return 1.0;
    return boost::math::cdf(boost::math::complement(B, static_cast<double>(k - 1)));
  };
  // l: the largest k in [1, n] with F(k - 1) <= alpha / 2 (F increases: bisection)
  if (n >= 1 && F(0) <= half_alpha) {
    std::size_t a = 1, b = n;  // F(a - 1) qualifies; find the last that does
    while (a < b) {
      const std::size_t m = a + (b - a + 1) / 2;
      if (F(m - 1) <= half_alpha)
        a = m;
      else
        b = m - 1;
    }
    r.lower_rank = a;
  }
  // u: the smallest k in [1, n] with S(k) <= alpha / 2 (S decreases)
  if (n >= 1 && S(n) <= half_alpha) {
    std::size_t a = 1, b = n;
    while (a < b) {
      const std::size_t m = a + (b - a) / 2;
      if (S(m) <= half_alpha)
        b = m;
      else
        a = m + 1;
    }
    r.upper_rank = a;
  }
  // coverage F(u - 1) - F(l - 1), an open bound counting as l = 0 (F(-1) = 0), u = n + 1 (F(n) = 1)
  const double below = r.lower_rank ? F(*r.lower_rank - 1) : 0.0;
  const double above = r.upper_rank ? S(*r.upper_rank) : 0.0;
  r.coverage = 1.0 - below - above;
  r.lower = -kInf;
  r.upper = kInf;
  return r;
}

Histogram auto_histogram(std::span<const double> sorted, std::size_t max_bins) {
  Histogram h;
  const std::size_t n = sorted.size();
  if (n == 0) return h;
  double first = sorted.front(), last = sorted.back();
  std::size_t bins = 1;
  if (first == last) {
    first -= 0.5;
    last += 0.5;
  } else {
    const double iqr = percentile_linear(sorted, 75.0) - percentile_linear(sorted, 25.0);
    const double fd = 2.0 * iqr * std::pow(static_cast<double>(n), -1.0 / 3.0);
    const double sturges = (last - first) / (std::log2(static_cast<double>(n)) + 1.0);
    const double width = fd > 0.0 ? std::min(fd, sturges) : sturges;
    if (width > 0.0) {
      const double b = std::ceil((last - first) / width);
      bins = b >= static_cast<double>(max_bins) ? max_bins : static_cast<std::size_t>(b);
    }
  }
  // numpy.linspace(first, last, bins + 1): start + i step, the last edge exactly `last`
  const double step = (last - first) / static_cast<double>(bins);
  h.edges.resize(bins + 1);
  for (std::size_t i = 0; i <= bins; ++i) h.edges[i] = first + static_cast<double>(i) * step;
  h.edges[bins] = last;
  h.counts.assign(bins, 0);
  // the bin by arithmetic, then corrected against the edges themselves (numpy does the same):
  // [edges[i], edges[i + 1]), the last bin closed
  const double norm = static_cast<double>(bins) / (last - first);
  for (double x : sorted) {
    auto i = static_cast<std::size_t>(std::clamp((x - first) * norm, 0.0, static_cast<double>(bins - 1)));
    if (x < h.edges[i] && i > 0)
      --i;
    else if (i + 1 < bins && x >= h.edges[i + 1])
      ++i;
    ++h.counts[i];
  }
  return h;
}

FigureStatistics figure_statistics(std::span<const double> values, const StatisticsOptions& options,
                                   const std::string& name) {
  if (!(options.confidence > 0.0 && options.confidence < 1.0))
    throw Error(name + ": confidence " + format_number(options.confidence) + " is outside (0, 1)");
  if (options.max_bins == 0) throw Error(name + ": max_bins is 0");
  for (double p : options.percentiles) check_percentile(p, name);
  FigureStatistics s;
  std::vector<double> x;
  x.reserve(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double v = values[i];
    if (std::isnan(v))
      ++s.n_missing;
    else if (std::isinf(v))
      throw Error(name + ": value " + std::to_string(i) + " is " + format_number(v) + " (not finite)");
    else
      x.push_back(v);
  }
  s.n = x.size();
  s.mean = s.sd = s.min = s.max = kNaN;
  if (s.n == 0) return s;
  std::sort(x.begin(), x.end());
  s.min = x.front();
  s.max = x.back();
  // two passes: the mean, then the squares about it (no cancellation of large means)
  s.mean = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(s.n);
  if (s.n >= 2) {
    double ss = 0.0, c = 0.0;
    for (double v : x) {
      ss += (v - s.mean) * (v - s.mean);
      c += v - s.mean;
    }
    // the corrected two-pass formula (Chan, Golub and LeVeque 1983): c is the mean's rounding
    s.sd = std::sqrt((ss - c * c / static_cast<double>(s.n)) / static_cast<double>(s.n - 1));
  }
  for (double p : options.percentiles) {
    PercentileInterval pi = order_statistic_interval(s.n, p, options.confidence);
    pi.value = percentile_linear(x, p);
    if (pi.lower_rank) pi.lower = x[*pi.lower_rank - 1];
    if (pi.upper_rank) pi.upper = x[*pi.upper_rank - 1];
    s.percentiles.push_back(pi);
  }
  s.histogram = auto_histogram(x, options.max_bins);
  for (std::size_t i = 0; i < s.n; ++i)
    if (i + 1 == s.n || x[i + 1] != x[i]) {
      s.ecdf_x.push_back(x[i]);
      s.ecdf_p.push_back(static_cast<double>(i + 1) / static_cast<double>(s.n));
    }
  return s;
}

std::vector<double> ranks(std::span<const double> x) {
  std::vector<std::size_t> order(x.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  std::vector<double> r(x.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && x[order[j + 1]] == x[order[i]]) ++j;
    const double mean_rank = 0.5 * static_cast<double>(i + j) + 1.0;  // ranks i + 1 .. j + 1
    for (std::size_t k = i; k <= j; ++k) r[order[k]] = mean_rank;
    i = j + 1;
  }
  return r;
}

Correlation spearman(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size())
    throw Error("spearman: " + std::to_string(x.size()) + " and " + std::to_string(y.size()) + " values");
  std::vector<double> a, b;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isnan(x[i]) && !std::isnan(y[i])) {
      a.push_back(x[i]);
      b.push_back(y[i]);
    }
  Correlation c;
  c.n = a.size();
  c.rho = c.p_value = kNaN;
  if (c.n < 2) return c;
  const std::vector<double> ra = ranks(a), rb = ranks(b);
  const double m = 0.5 * static_cast<double>(c.n + 1);  // the mean rank, exact
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (std::size_t i = 0; i < c.n; ++i) {
    sab += (ra[i] - m) * (rb[i] - m);
    saa += (ra[i] - m) * (ra[i] - m);
    sbb += (rb[i] - m) * (rb[i] - m);
  }
  if (saa == 0.0 || sbb == 0.0) return c;  // a constant: no correlation defined
  c.rho = std::clamp(sab / std::sqrt(saa * sbb), -1.0, 1.0);
  if (c.n > 2) {
    const double dof = static_cast<double>(c.n - 2);
    if (std::abs(c.rho) >= 1.0) {
      c.p_value = 0.0;
    } else {
      const double t = c.rho * std::sqrt(dof / ((1.0 - c.rho) * (1.0 + c.rho)));
      c.p_value = 2.0 * boost::math::cdf(boost::math::complement(
                            boost::math::students_t_distribution<double>(dof), std::abs(t)));
    }
  }
  return c;
}

std::vector<std::size_t> largest(std::span<const double> values, std::size_t k) {
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isnan(values[i])) idx.push_back(i);
  std::stable_sort(idx.begin(), idx.end(),
                   [&](std::size_t a, std::size_t b) { return values[a] > values[b]; });
  if (idx.size() > k) idx.resize(k);
  return idx;
}

}  // namespace magadcs::control
