// Requirement-driven tuning. See tune.hpp.
#include "magadcs/design/tune.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <sstream>

#include "magadcs/error.hpp"

namespace magadcs::control {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kInfeasible = 10.0;  // normalised violation of a design with no stabilising solution

void require(bool ok, const std::string& what) {
  if (!ok) throw Error("requirements: " + what);
}

bool positive(double x) { return std::isfinite(x) && x > 0.0; }

// N of the settle requirement (given in orbits or in seconds), 0 when there is none.
double settle_orbits(const Requirements& r, double period_s) {
  return r.settle_orbits ? *r.settle_orbits : r.settle_s ? *r.settle_s / period_s : 0.0;
}

// The free parameters of the search as a spec.
DesignSpec spec_of(const DesignSpec& base, const double* x) {
  DesignSpec s = base;
  if (base.kind == LawKind::pd) {
    for (int i = 0; i < 3; ++i) {
      s.Kp(i, i) = base.Kp(i, i) * std::exp(x[i]);
      s.Kd(i, i) = base.Kd(i, i) * std::exp(x[i + 3]);
    }
  } else {
    for (int i = 0; i < 6; ++i) s.Q(i, i) = base.Q(i, i) * std::exp(x[i]);
  }
  return s;
}

// (value - limit) / scale for each requirement given, in a fixed order.
std::vector<double> violations(const Requirements& r, const TuneFigures& f) {
  std::vector<double> v;
  if (r.settle_angle_rad) v.push_back((f.settle_time_s - settle_orbits(r, f.period_s) * f.period_s) / f.period_s);
  if (r.peak_moment_Am2)
    for (int i = 0; i < 3; ++i) v.push_back(f.peak_moment_Am2[i] / (*r.peak_moment_Am2)[i] - 1.0);
  if (r.mean_power_W) v.push_back(f.mean_power_W / *r.mean_power_W - 1.0);
  if (r.floquet_radius_max) v.push_back(f.floquet_radius / *r.floquet_radius_max - 1.0);
  return v;
}

double total_violation(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += std::max(0.0, x);
  return s;
}

struct Search {
  const sim::Scenario* sc;
  const DesignSpec* base;
  const Requirements* req;
  const TuneOptions* opt;
  int evaluations = 0;
  double effort0 = 1.0;
  // the last point's figures, shared by the objective and the constraints at that point
  std::vector<double> last_x{};
  std::vector<double> last_v{};
  double last_effort = 0.0;
  // best: feasible with least effort, else least violation
  bool best_feasible = false;
  double best_effort = std::numeric_limits<double>::infinity();
  double best_violation = std::numeric_limits<double>::infinity();
  std::vector<double> best_x{};

  void evaluate(const double* x, unsigned n) {
    std::vector<double> xv(x, x + n);
    if (xv == last_x) return;
    last_x = xv;
    ++evaluations;
    try {
      const TuneFigures f = measure(*sc, spec_of(*base, x), *req);
      last_v = violations(*req, f);
      last_effort = f.effort / effort0;
    } catch (const Error&) {
      last_v.assign(violations(*req, TuneFigures{0, Eigen::Vector3d::Zero(), 0, 0, 0, 1}).size(), kInfeasible);
      last_effort = kInfeasible;
    }
    const double viol = total_violation(last_v);
    const bool feasible = viol <= 1e-9;
    if ((feasible && (!best_feasible || last_effort < best_effort)) || (!best_feasible && !feasible && viol < best_violation)) {
      best_feasible = feasible;
      best_effort = last_effort;
      best_violation = viol;
      best_x = xv;
    }
    if (opt->progress) opt->progress(evaluations, best_feasible ? 0.0 : best_violation, best_effort);
  }
};

double objective(unsigned n, const double* x, double* grad, void* data) {
  (void)grad;
  auto* s = static_cast<Search*>(data);
  s->evaluate(x, n);
  return s->last_effort;
}

struct ConstraintRef {
  Search* s;
  std::size_t index;
};

double constraint(unsigned n, const double* x, double* grad, void* data) {
  (void)grad;
  auto* c = static_cast<ConstraintRef*>(data);
  c->s->evaluate(x, n);
  return c->s->last_v[c->index];
}

}  // namespace

void validate(const Requirements& r) {
  require(!(r.settle_orbits && r.settle_s),
          "settle.within_orbits and settle.within_s both given: they contradict each other unless equal, give one");
  require((r.settle_orbits || r.settle_s) == r.settle_angle_rad.has_value(),
          "settle needs a time (within_orbits or within_s) and to_deg");
  if (r.settle_orbits)
    require(positive(*r.settle_orbits) && *r.settle_orbits <= 1000.0, "settle.within_orbits must be in (0, 1000]");
  if (r.settle_s) require(positive(*r.settle_s), "settle.within_s must be positive");
  if (r.settle_angle_rad)
    require(positive(*r.settle_angle_rad) && *r.settle_angle_rad < M_PI, "settle.to_deg must be in (0, 180)");
  require(r.settle_angle_rad || r.peak_moment_Am2 || r.mean_power_W || r.floquet_radius_max,
          "none given (settle, peak_moment_Am2, mean_power, floquet_radius_max)");
  if (r.peak_moment_Am2)
    for (int i = 0; i < 3; ++i) require(positive((*r.peak_moment_Am2)[i]), "peak_moment_Am2 must be positive");
  if (r.mean_power_W) {
    require(positive(*r.mean_power_W), "mean_power.max_W must be positive");
    for (int i = 0; i < 3; ++i)
      require(positive(r.power_W_per_Am2sq[i]), "mean_power.W_per_Am2_squared must be positive (per axis)");
  }
  if (r.floquet_radius_max)
    require(positive(*r.floquet_radius_max) && *r.floquet_radius_max < 1.0,
            "floquet_radius_max must be in (0, 1): a margin inside the unit circle");
}

TuneFigures measure(const sim::Scenario& sc0, const DesignSpec& spec0, const Requirements& r) {
  DesignSpec spec = spec0;
  spec.floquet_check = r.floquet_radius_max.has_value();
  const Design d = design(sc0, spec);
  TuneFigures f;
  f.period_s = d.model.period_s();
  f.floquet_radius = spec.floquet_check ? d.floquet.spectral_radius : 0.0;
  sim::Scenario sc = sc0;
  if (r.settle_angle_rad) sc.duration_s = (settle_orbits(r, f.period_s) + 1.0) * f.period_s;
  sc.settling.stop = false;
  const sim::Result res = sim::simulate(sc, *make_controller(spec, d));
  f.peak_moment_Am2 = res.summary.peak_moment_Am2;
  f.effort = res.summary.moment_squared_integral;
  // mean power: sum_i k_i mean(M_i^2), trapezoids over the output samples
  double e = 0.0;
  for (std::size_t k = 1; k < res.history.size(); ++k) {
    const double dt = res.history[k].t_s - res.history[k - 1].t_s;
    const Eigen::Vector3d a = res.history[k].M_applied_Am2.cwiseAbs2(), b = res.history[k - 1].M_applied_Am2.cwiseAbs2();
    e += 0.5 * dt * r.power_W_per_Am2sq.dot(a + b);
  }
  const double span = res.history.back().t_s - res.history.front().t_s;
  f.mean_power_W = span > 0.0 ? e / span : 0.0;
  if (r.settle_angle_rad) {
    f.settle_time_s = 0.0;
    for (const sim::Sample& s : res.history)
      if (!(s.pointing_error_rad < *r.settle_angle_rad)) f.settle_time_s = s.t_s + sc.output_step_s;
    f.settle_time_s = std::min(f.settle_time_s, sc.duration_s + sc.output_step_s);
  }
  return f;
}

TuneResult tune(const sim::Scenario& sc, const DesignSpec& spec, const Requirements& r, const TuneOptions& opt) {
  validate(r);
  if (!(spec.kind == LawKind::pd || ((spec.kind == LawKind::lqr || spec.kind == LawKind::periodic_lqr) && !spec.K)))
    throw Error("tune: the controller must be of type pd, lqr or periodic_lqr with a weight Q (not given gains K)");
  if (spec.kind != LawKind::pd && !spec.Q.isDiagonal(0.0)) throw Error("tune: controller.Q must be diagonal");
  if (spec.kind == LawKind::pd)
    for (int i = 0; i < 3; ++i)
      if (!(spec.Kp(i, i) > 0.0) || !(spec.Kd(i, i) > 0.0))
        throw Error("tune: the P-D gains' diagonals must be positive (they are searched in log scale)");
  if (opt.max_evaluations < 1) throw Error("tune: max_evaluations must be at least 1");
  if (!positive(opt.max_time_s)) throw Error("tune: max_time_s must be positive");

  const TuneFigures f0 = measure(sc, spec, r);  // throws for a start without a stabilising design
  Search s{&sc, &spec, &r, &opt};
  s.effort0 = f0.effort > 0.0 ? f0.effort : 1.0;
  nlopt::opt o(nlopt::LN_COBYLA, 6);
  o.set_min_objective(objective, &s);
  const std::size_t nc = violations(r, f0).size();
  std::vector<ConstraintRef> refs(nc);
  for (std::size_t i = 0; i < nc; ++i) {
    refs[i] = {&s, i};
    o.add_inequality_constraint(constraint, &refs[i], 1e-6);
  }
  o.set_lower_bounds(-6.0);
  o.set_upper_bounds(6.0);
  o.set_initial_step(1.0);
  o.set_xtol_abs(1e-3);
  o.set_maxeval(opt.max_evaluations);
  o.set_maxtime(opt.max_time_s);
  std::vector<double> x(6, 0.0);
  double fmin = 0.0;
  TuneResult res;
  try {
    const nlopt::result rr = o.optimize(x, fmin);
    res.stop_reason = rr == nlopt::MAXEVAL_REACHED  ? "max evaluations reached"
                      : rr == nlopt::MAXTIME_REACHED ? "max time reached"
                      : rr == nlopt::XTOL_REACHED    ? "converged (xtol)"
                                                     : "nlopt result " + std::to_string(static_cast<int>(rr));
  } catch (const nlopt::roundoff_limited&) {
    res.stop_reason = "roundoff limited";
  } catch (const std::runtime_error& e) {
    res.stop_reason = std::string("nlopt failure: ") + e.what();
  }
  res.evaluations = s.evaluations + 1;
  const std::vector<double> best = s.best_x.empty() ? std::vector<double>(6, 0.0) : s.best_x;
  res.spec = spec_of(spec, best.data());
  const TuneFigures f = measure(sc, res.spec, r);
  res.effort0 = f0.effort;
  res.effort = f.effort;
  const auto add = [&](const std::string& name, double limit, double a, double b, const std::string& unit) {
    res.checks.push_back({name, limit, a, b, unit, b <= limit * (1.0 + 1e-9)});
  };
  if (r.settle_angle_rad) {
    const double N = settle_orbits(r, f.period_s);
    std::ostringstream n;
    n << "settle within " << N << " orbits to " << *r.settle_angle_rad / kDeg << " deg";
    add(n.str(), N, f0.settle_time_s / f0.period_s, f.settle_time_s / f.period_s, "orbits");
  }
  if (r.peak_moment_Am2) {
    const char* axes[] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i)
      add(std::string("peak moment, body ") + axes[i], (*r.peak_moment_Am2)[i], f0.peak_moment_Am2[i],
          f.peak_moment_Am2[i], "A m^2");
  }
  if (r.mean_power_W) add("mean coil power", *r.mean_power_W, f0.mean_power_W, f.mean_power_W, "W");
  if (r.floquet_radius_max) add("Floquet spectral radius", *r.floquet_radius_max, f0.floquet_radius, f.floquet_radius, "");
  res.all_met = std::all_of(res.checks.begin(), res.checks.end(), [](const RequirementCheck& c) { return c.met; });
  return res;
}

}  // namespace magadcs::control
