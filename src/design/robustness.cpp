// The nonlinear capture angle (robustness.hpp).
#include "magadcs/design/robustness.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <string>
#include <thread>

#include "magadcs/error.hpp"

namespace magadcs::control {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

void require(bool ok, const std::string& msg) {
  if (!ok) throw Error("capture_angle: " + msg);
}

void check_options(const RobustnessOptions& o) {
  require(!o.axes.empty(), "axes: the list is empty");
  for (std::size_t i = 0; i < o.axes.size(); ++i)
    require(o.axes[i].allFinite() && o.axes[i].norm() > 0.0,
            "axes[" + std::to_string(i) + "]: must be finite and non-zero");
  require(!o.initial_rates_radps.empty(), "initial_rates_radps: the list is empty");
  for (std::size_t i = 0; i < o.initial_rates_radps.size(); ++i)
    require(o.initial_rates_radps[i].allFinite(), "initial_rates_radps[" + std::to_string(i) + "]: not finite");
  const auto in_range = [](double a) { return std::isfinite(a) && a > 0.0 && a <= std::numbers::pi; };
  require(in_range(o.min_angle_rad), "min_angle_rad " + format_number(o.min_angle_rad) + ": must be in (0, pi]");
  require(in_range(o.max_angle_rad), "max_angle_rad " + format_number(o.max_angle_rad) + ": must be in (0, pi]");
  require(o.min_angle_rad <= o.max_angle_rad, "min_angle_rad " + format_number(o.min_angle_rad) + ": above max_angle_rad " +
                                                  format_number(o.max_angle_rad));
  require(std::isfinite(o.resolution_rad) && o.resolution_rad > 0.0,
          "resolution_rad " + format_number(o.resolution_rad) + ": must be positive and finite");
  require(std::isfinite(o.threshold_rad) && o.threshold_rad >= 0.0,
          "threshold_rad " + format_number(o.threshold_rad) + ": must be >= 0 and finite");
  require(o.threads >= 1, "threads " + std::to_string(o.threads) + ": must be >= 1");
}

struct Search {
  double capture = 0.0;
  double failure = std::numeric_limits<double>::infinity();
  int simulations = 0;
};

// One axis and one initial rate: the search of robustness.hpp.
Search search_axis(const sim::Scenario& base, const Controller& controller, const Eigen::Vector3d& axis,
                   const Eigen::Vector3d& w0, const RobustnessOptions& o, double threshold,
                   const std::atomic<bool>& abort) {
  Search s;
  // about the equilibrium the controller holds (attitude/equilibrium.hpp): the axis and the rate
  // in its frame e, q_bo = q_be q_eo (the identity for a diagonal inertia)
  const Equilibrium eq = sim::equilibrium(base);
  const auto converges = [&](double phi) {
    sim::Scenario sc = base;
    sc.q_bo0 = eq.q_bo * Quaternion::from_axis_angle(axis, phi);
    sc.w0_radps = eq.R_be * w0;
    sc.w0_frame = sim::RateFrame::body_orbit;
    ++s.simulations;
    return converged(sim::simulate(sc, controller), threshold);
  };
  if (!converges(o.min_angle_rad)) {
    s.failure = o.min_angle_rad;
    return s;
  }
  s.capture = o.min_angle_rad;
  if (o.max_angle_rad == o.min_angle_rad) return s;
  if (converges(o.max_angle_rad)) {
    s.capture = o.max_angle_rad;
    return s;
  }
  s.failure = o.max_angle_rad;
  while (s.failure - s.capture > o.resolution_rad && !abort.load()) {
    const double mid = 0.5 * (s.capture + s.failure);
    (converges(mid) ? s.capture : s.failure) = mid;
  }
  return s;
}

}  // namespace

std::vector<Eigen::Vector3d> default_robustness_axes() {
  const double r2 = 1.0 / std::sqrt(2.0);
  const double r3 = 1.0 / std::sqrt(3.0);
  return {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),
          Eigen::Vector3d(r2, r2, 0.0), Eigen::Vector3d(r2, 0.0, r2), Eigen::Vector3d(0.0, r2, r2),
          Eigen::Vector3d(r3, r3, r3)};
}

bool converged(const sim::Result& r, double threshold_rad) {
  if (r.history.empty()) throw Error("converged: the history is empty (no output samples)");
  if (!std::isfinite(threshold_rad) || threshold_rad <= 0.0)
    throw Error("converged: threshold_rad " + format_number(threshold_rad) + ": must be positive and finite");
  const double t_end = r.history.back().t_s;
  const double t0 = r.history.front().t_s;
  const double from = t0 + 0.75 * (t_end - t0);
  for (const sim::Sample& s : r.history) {
    if (s.t_s < from) continue;
    if (!(s.pointing_error_rad < threshold_rad)) return false;  // also false for NaN
  }
  return true;
}

RobustnessResult capture_angle(const sim::Scenario& sc, const Controller& controller,
                               const RobustnessOptions& opt) {
  check_options(opt);
  const auto start = std::chrono::steady_clock::now();
  RobustnessResult res;
  res.threshold_rad = opt.threshold_rad > 0.0               ? opt.threshold_rad
                      : sc.settling.angle_rad > 0.0 ? sc.settling.angle_rad
                                                    : 1.0 * kDeg;
  sim::Scenario base = sc;
  base.settling.stop = false;  // the last quarter must be simulated

  const std::size_t n_axes = opt.axes.size();
  const std::size_t n_rates = opt.initial_rates_radps.size();
  const std::size_t n_tasks = n_axes * n_rates;
  std::vector<Eigen::Vector3d> axes(n_axes);
  for (std::size_t i = 0; i < n_axes; ++i) axes[i] = opt.axes[i].normalized();

  std::vector<Search> found(n_tasks);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> abort{false};
  std::exception_ptr first_error;
  std::mutex error_mutex;
  const auto worker = [&]() {
    for (;;) {
      if (abort.load()) return;
      const std::size_t k = next.fetch_add(1);
      if (k >= n_tasks) return;
      try {
        found[k] = search_axis(base, controller, axes[k / n_rates], opt.initial_rates_radps[k % n_rates], opt,
                               res.threshold_rad, abort);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!first_error) first_error = std::current_exception();
        abort.store(true);
        return;
      }
    }
  };
  const std::size_t n_threads = std::min<std::size_t>(static_cast<std::size_t>(opt.threads), n_tasks);
  if (n_threads <= 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(n_threads);
    for (std::size_t t = 0; t < n_threads; ++t) pool.emplace_back(worker);
    for (std::thread& t : pool) t.join();
  }
  if (first_error) std::rethrow_exception(first_error);

  res.capture_angle_rad = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n_axes; ++i) {
    AxisCapture a;
    a.axis = axes[i];
    a.capture_angle_rad = std::numeric_limits<double>::infinity();
    a.first_failure_rad = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < n_rates; ++j) {
      const Search& s = found[i * n_rates + j];
      a.simulations += s.simulations;
      if (s.capture < a.capture_angle_rad) {
        a.capture_angle_rad = s.capture;
        a.initial_rate_radps = opt.initial_rates_radps[j];
      }
      a.first_failure_rad = std::min(a.first_failure_rad, s.failure);
    }
    res.simulations += a.simulations;
    if (a.capture_angle_rad < res.capture_angle_rad) {
      res.capture_angle_rad = a.capture_angle_rad;
      res.weakest_axis = static_cast<int>(i);
    }
    res.axes.push_back(a);
  }
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace magadcs::control
