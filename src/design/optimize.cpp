// Optimisation of the LQR weight Q (thesis sec. 5.2.4, 6.5, 7.3); see optimize.hpp.
//
// One cost evaluation: q = exp(p); S, K from the CARE of (F, G-bar, diag(q), R) (eq. 5.43-5.44,
// K = +R^-1 G-bar^T S, thesis-errata item 3); the monodromy of x' = (F - G(t) K) x (eq. 5.46-
// 5.48) from the sampled G; J = sum |mu_i|^2 (sec. 5.2.4).
#include "magadcs/design/optimize.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <utility>
#include <vector>

#include "magadcs/design/riccati.hpp"
#include "magadcs/error.hpp"

namespace magadcs::control {
namespace {

std::string num(double v) { return format_number(v, 17); }  // reads back exactly

void check_problem(const QProblem& p, const char* who) {
  const std::string w = who;
  if (!p.F.allFinite()) throw Error(w + ": F has a non-finite entry");
  if (!p.G_bar.allFinite()) throw Error(w + ": G_bar has a non-finite entry");
  if (!p.R.allFinite()) throw Error(w + ": R has a non-finite entry");
  for (int i = 0; i < 6; ++i)
    if (!std::isfinite(p.q0_diag(i)) || p.q0_diag(i) <= 0.0)
      throw Error(w + ": q0_diag(" + std::to_string(i) + ") must be positive and finite (got " +
                  num(p.q0_diag(i)) + ")");
  if (!p.G_sampled) {
    if (!p.G) throw Error(w + ": G is empty and no G_sampled is given");
    if (!std::isfinite(p.period_s) || p.period_s <= 0.0)
      throw Error(w + ": period_s must be positive and finite (got " + num(p.period_s) + ")");
    if (p.periods < 1) throw Error(w + ": periods must be at least 1 (got " + std::to_string(p.periods) + ")");
    if (!std::isfinite(p.t0_s)) throw Error(w + ": t0_s is not finite (got " + num(p.t0_s) + ")");
  }
}

void check_tolerance(double tol, double margin, const char* who, const char* name = "rk4_tolerance") {
  const std::string w = who;
  if (!std::isfinite(tol) || tol <= 0.0)
    throw Error(w + ": " + name + " must be positive and finite (got " + num(tol) + ")");
  if (!std::isfinite(margin) || margin < 1.0)
    throw Error(w + ": step_margin must be at least 1 and finite (got " + num(margin) + ")");
}

void check_options(const QOptimizeOptions& o, const char* who) {
  const std::string w = who;
  if (o.max_evaluations < 1)
    throw Error(w + ": max_evaluations must be at least 1 (got " + std::to_string(o.max_evaluations) + ")");
  if (!std::isfinite(o.xtol_log) || o.xtol_log < 0.0)
    throw Error(w + ": xtol_log must be non-negative and finite (got " + num(o.xtol_log) + ")");
  if (!std::isfinite(o.ftol_abs) || o.ftol_abs < 0.0)
    throw Error(w + ": ftol_abs must be non-negative and finite (got " + num(o.ftol_abs) + ")");
  if (!std::isfinite(o.initial_step) || o.initial_step <= 0.0)
    throw Error(w + ": initial_step must be positive and finite (got " + num(o.initial_step) + ")");
  if (!std::isfinite(o.infeasible_cost) || o.infeasible_cost <= 0.0)
    throw Error(w + ": infeasible_cost must be positive and finite (got " + num(o.infeasible_cost) + ")");
  check_tolerance(o.rk4_tolerance, o.step_margin, who);
  check_tolerance(o.final_rk4_tolerance, o.step_margin, who, "final_rk4_tolerance");
}

// Cost evaluations on one sampled G(t), re-sampled when a K needs a finer step.
class Evaluator {
 public:
  Evaluator(const QProblem& p, double tol, double margin, QProgressFn progress)
      : p_(p), tol_(tol), margin_(margin), progress_(std::move(progress)) {}

  struct Eval {
    bool feasible = false;
    Mat36 K = Mat36::Zero();
    double cost = 0.0;
    double rho = std::numeric_limits<double>::infinity();
    double constraint = 0.0;
    FloquetResult floquet;
  };

  // The start: its K sets the sample step. Throws when the start is infeasible.
  Eval start(const Vec6& q0, const char* who) {
    Mat36 K;
    try {
      K = lqr_gain(p_.F, p_.G_bar, q0, p_.R);
    } catch (const Error& e) {
      throw Error(std::string(who) + ": the starting Q has no stabilising Riccati solution: " + e.what());
    }
    return start_gain(K);
  }

  // The same from a gain: its K sets the sample step.
  Eval start_gain(const Mat36& K) {
    if (p_.G_sampled) {
      G_ = p_.G_sampled;
    } else {
      const double span = p_.period_s * p_.periods;
      const double h = rk4_step_for(p_.F, max_abs_of(K), K, span, tol_) / margin_;
      G_ = std::make_shared<SampledInput>(p_.G, p_.t0_s, p_.period_s, h, p_.periods);
    }
    return evaluate_gain(K);
  }

  Eval evaluate_q(const Vec6& q, double infeasible_cost) {
    ++evaluations_;
    Eval e;
    try {
      e = evaluate_gain(lqr_gain(p_.F, p_.G_bar, q, p_.R));
    } catch (const Error&) {
      e.feasible = false;
      e.cost = infeasible_cost;
    }
    if (e.cost < best_) best_ = e.cost;
    return e;
  }

  // A gain given directly (the P-D search): always feasible.
  Eval evaluate_k(const Mat36& K) {
    ++evaluations_;
    Eval e = evaluate_gain(K);
    if (e.cost < best_) best_ = e.cost;
    return e;
  }

  void report(const Eval& e) const {
    if (!progress_) return;
    QProgress pr;
    pr.evaluations = evaluations_;
    pr.cost = e.cost;
    pr.spectral_radius = e.rho;
    pr.best_cost = best_;
    pr.constraint = e.constraint;
    progress_(pr);
  }

  [[nodiscard]] int evaluations() const { return evaluations_; }

 private:
  // Entrywise max |G| for the step rule before anything is sampled: a coarse pass (the sample
  // itself then holds the true maximum over its nodes).
  Mat63 max_abs_of(const Mat36&) const {
    Mat63 m = Mat63::Zero();
    const int n = 512 * p_.periods;
    for (int k = 0; k <= n; ++k)
      m = m.cwiseMax(p_.G(p_.t0_s + p_.period_s * p_.periods * k / n).cwiseAbs());
    return 1.1 * m;
  }

  Eval evaluate_gain(const Mat36& K) {
    FloquetResult r = floquet(p_.F, *G_, K);
    if (r.error_estimate > 100.0 * tol_ && p_.G) {
      // This K is faster than the sample's step resolves: sample G again, finer.
      const double h = rk4_step_for(p_.F, G_->max_abs(), K, G_->span_s(), tol_) / margin_;
      G_ = std::make_shared<SampledInput>(p_.G, G_->t0_s(), G_->period_s(), h, G_->periods());
      r = floquet(p_.F, *G_, K);
    }
    Eval e;
    e.feasible = true;
    e.K = K;
    e.cost = multiplier_cost(r);
    e.rho = r.spectral_radius;
    if (!std::isfinite(e.cost)) e.cost = std::numeric_limits<double>::max();
    e.floquet = std::move(r);
    return e;
  }

  const QProblem& p_;
  double tol_, margin_;
  QProgressFn progress_;
  std::shared_ptr<const SampledInput> G_;
  int evaluations_ = 0;
  double best_ = std::numeric_limits<double>::infinity();
};

// The reported monodromy: from G(t) with the automatic step where G is given, else the sample.
FloquetResult final_floquet(const QProblem& p, const Mat36& K, double tol) {
  if (!p.G) return floquet(p.F, *p.G_sampled, K);
  FloquetOptions o;
  o.rk4_tolerance = tol;
  o.periods = p.periods;
  return floquet(p.F, p.G, K, p.t0_s, p.period_s, o);
}

std::vector<double> log_of(const Vec6& q) {
  std::vector<double> x(6);
  for (int i = 0; i < 6; ++i) x[static_cast<std::size_t>(i)] = std::log(q(i));
  return x;
}

Vec6 exp_of(const double* x) {
  Vec6 q;
  for (int i = 0; i < 6; ++i) q(i) = std::exp(x[i]);
  return q;
}

std::string result_name(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval reached";
    case nlopt::FTOL_REACHED: return "ftol_abs reached";
    case nlopt::XTOL_REACHED: return "xtol_log reached";
    case nlopt::MAXEVAL_REACHED: return "max_evaluations reached";
    case nlopt::MAXTIME_REACHED: return "max time reached";
    default: return "nlopt result " + std::to_string(static_cast<int>(r));
  }
}

struct NloptState {
  Evaluator* ev;
  double infeasible_cost;
  const GainConstraintFn* constraint;
  double limit;
  // the best (feasible, for the constrained variant) point seen
  double best_cost = std::numeric_limits<double>::infinity();
  Vec6 best_q = Vec6::Zero();
  // the last objective evaluation, for the constraint at the same point
  Vec6 last_q = Vec6::Constant(-1.0);
  bool last_feasible = false;
  Mat36 last_K = Mat36::Zero();
  const QProblem* p = nullptr;
};

double nlopt_cost(unsigned n, const double* x, double* grad, void* data) {
  (void)n;
  (void)grad;  // derivative-free
  auto* s = static_cast<NloptState*>(data);
  const Vec6 q = exp_of(x);
  Evaluator::Eval e = s->ev->evaluate_q(q, s->infeasible_cost);
  s->last_q = q;
  s->last_feasible = e.feasible;
  s->last_K = e.K;
  if (s->constraint) {
    e.constraint = e.feasible ? (*s->constraint)(e.K) : s->limit + s->infeasible_cost;
    if (e.feasible && e.constraint <= s->limit && e.cost < s->best_cost) {
      s->best_cost = e.cost;
      s->best_q = q;
    }
  } else if (e.cost < s->best_cost) {
    s->best_cost = e.cost;
    s->best_q = q;
  }
  s->ev->report(e);
  return e.cost;
}

// c(K) - limit <= 0 (NLopt's form); K from the cache of the objective at the same point.
double nlopt_constraint(unsigned n, const double* x, double* grad, void* data) {
  (void)n;
  (void)grad;
  auto* s = static_cast<NloptState*>(data);
  const Vec6 q = exp_of(x);
  if (q == s->last_q) return s->last_feasible ? (*s->constraint)(s->last_K) - s->limit : s->infeasible_cost;
  try {
    return (*s->constraint)(lqr_gain(s->p->F, s->p->G_bar, q, s->p->R)) - s->limit;
  } catch (const Error&) {
    return s->infeasible_cost;
  }
}

// Runs an NLopt algorithm over p = log(q) and fills the result.
QOptimizeResult run_nlopt(const QProblem& p, const QOptimizeOptions& opt, nlopt::algorithm alg,
                          const GainConstraintFn* constraint, double limit, const char* who) {
  check_problem(p, who);
  check_options(opt, who);
  Evaluator ev(p, opt.rk4_tolerance, opt.step_margin, opt.progress);
  QOptimizeResult res;
  res.q0_diag = p.q0_diag;
  const Evaluator::Eval e0 = ev.start(p.q0_diag, who);
  res.K0 = e0.K;

  NloptState st{&ev, opt.infeasible_cost, constraint, limit};
  st.p = &p;
  nlopt::opt o(alg, 6);
  o.set_min_objective(nlopt_cost, &st);
  if (constraint) o.add_inequality_constraint(nlopt_constraint, &st, 1e-9 * std::max(1.0, std::abs(limit)));
  o.set_maxeval(opt.max_evaluations);
  o.set_xtol_abs(opt.xtol_log);
  o.set_ftol_abs(opt.ftol_abs);
  o.set_initial_step(opt.initial_step);
  std::vector<double> x = log_of(p.q0_diag);
  double fmin = 0.0;
  try {
    res.stop_reason = result_name(o.optimize(x, fmin));
  } catch (const nlopt::roundoff_limited&) {
    res.stop_reason = "roundoff limited";
  } catch (const std::runtime_error& e) {
    res.stop_reason = std::string("nlopt failure: ") + e.what();
  }
  res.evaluations = ev.evaluations();
  res.q_diag = std::isfinite(st.best_cost) ? st.best_q : p.q0_diag;
  if (constraint && !std::isfinite(st.best_cost)) res.stop_reason += " (no feasible point found: the start is returned)";
  res.K = lqr_gain(p.F, p.G_bar, res.q_diag, p.R);
  res.floquet0 = final_floquet(p, res.K0, opt.final_rk4_tolerance);
  res.cost0 = multiplier_cost(res.floquet0);
  res.floquet = final_floquet(p, res.K, opt.final_rk4_tolerance);
  res.cost = multiplier_cost(res.floquet);
  if (constraint) {
    res.constraint0 = (*constraint)(res.K0);
    res.constraint = (*constraint)(res.K);
  }
  return res;
}

}  // namespace

Mat36 lqr_gain(const Mat6& F, const Mat63& G_bar, const Vec6& q_diag, const Eigen::Matrix3d& R) {
  for (int i = 0; i < 6; ++i)
    if (!std::isfinite(q_diag(i)) || q_diag(i) <= 0.0)
      throw Error("lqr_gain: q_diag(" + std::to_string(i) + ") must be positive and finite (got " +
                  num(q_diag(i)) + ")");
  const Eigen::MatrixXd Q = q_diag.asDiagonal().toDenseMatrix();
  const CareResult c = solve_care(F, G_bar, Q, R);  // eq. 5.43
  return c.K;                                        // eq. 5.44: +R^-1 G-bar^T S (errata item 3)
}

double multiplier_cost(const FloquetResult& r) {  // sec. 5.2.4: sum |mu_i|^2
  double s = 0.0;
  for (int i = 0; i < 6; ++i) s += std::norm(r.multipliers(i));
  return s;
}

double per_orbit_cost(const FloquetResult& r, int periods) {
  if (periods <= 1) return multiplier_cost(r);
  double s = 0.0;  // the multipliers of the N-orbit monodromy taken to the power 1/N
  for (int i = 0; i < 6; ++i) s += std::pow(std::abs(r.multipliers(i)), 2.0 / periods);
  return s;
}

QOptimizeResult optimize_q_nelder_mead(const QProblem& p, const QOptimizeOptions& opt) {
  return run_nlopt(p, opt, nlopt::LN_NELDERMEAD, nullptr, 0.0, "optimize_q_nelder_mead");
}

QOptimizeResult optimize_q_constrained(const QProblem& p, const GainConstraintFn& constraint, double limit,
                                       const QOptimizeOptions& opt) {
  if (!constraint) throw Error("optimize_q_constrained: constraint is empty");
  if (!std::isfinite(limit)) throw Error("optimize_q_constrained: limit is not finite (got " + num(limit) + ")");
  return run_nlopt(p, opt, nlopt::LN_COBYLA, &constraint, limit, "optimize_q_constrained");
}

QOptimizeResult optimize_q_eigenvector(const QProblem& p, const EigenvectorOptions& opt) {
  const char* who = "optimize_q_eigenvector";
  check_problem(p, who);
  check_tolerance(opt.rk4_tolerance, opt.step_margin, who);
  check_tolerance(opt.final_rk4_tolerance, opt.step_margin, who, "final_rk4_tolerance");
  if (!std::isfinite(opt.factor) || opt.factor <= 1.0)
    throw Error(std::string(who) + ": factor must be above 1 and finite (got " + num(opt.factor) + ")");
  if (!std::isfinite(opt.min_factor) || opt.min_factor <= 1.0)
    throw Error(std::string(who) + ": min_factor must be above 1 and finite (got " + num(opt.min_factor) + ")");
  if (opt.max_iterations < 1)
    throw Error(std::string(who) + ": max_iterations must be at least 1 (got " +
                std::to_string(opt.max_iterations) + ")");

  Evaluator ev(p, opt.rk4_tolerance, opt.step_margin, opt.progress);
  QOptimizeResult res;
  res.q0_diag = p.q0_diag;
  Evaluator::Eval cur = ev.start(p.q0_diag, who);
  res.K0 = cur.K;
  Vec6 q = p.q0_diag;
  double f = opt.factor;
  const double infeasible = std::numeric_limits<double>::max();
  res.stop_reason = "max_iterations reached";
  int it = 0;
  for (; it < opt.max_iterations; ++it) {
    // The eigenvector of the largest multiplier; its components by magnitude (sec. 5.2.4, 6.5).
    const Eigen::Matrix<std::complex<double>, 6, 1> v = cur.floquet.eigenvectors.col(0);
    std::array<int, 6> order{0, 1, 2, 3, 4, 5};
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return std::abs(v(a)) > std::abs(v(b)); });
    bool improved = false;
    for (int j : order) {
      Evaluator::Eval best;
      Vec6 best_q = q;
      for (double g : {f, 1.0 / f}) {  // up and down
        Vec6 trial = q;
        trial(j) *= g;
        Evaluator::Eval e = ev.evaluate_q(trial, infeasible);
        ev.report(e);
        if (e.feasible && e.rho < best.rho) {
          best = std::move(e);
          best_q = trial;
        }
      }
      if (best.feasible && best.rho < cur.rho) {
        cur = std::move(best);
        q = best_q;
        improved = true;
        ++res.iterations;
        break;
      }
    }
    if (!improved) {
      f = std::sqrt(f);
      if (f < opt.min_factor) {
        res.stop_reason = "factor below min_factor";
        break;
      }
    }
  }
  res.evaluations = ev.evaluations();
  res.q_diag = q;
  res.K = cur.K;
  res.floquet0 = final_floquet(p, res.K0, opt.final_rk4_tolerance);
  res.cost0 = multiplier_cost(res.floquet0);
  res.floquet = final_floquet(p, res.K, opt.final_rk4_tolerance);
  res.cost = multiplier_cost(res.floquet);
  return res;
}

namespace {

// The P-D gains of a point of the search: Kp = sp X, Kd = sd Y over the free entries (all 18, or
// the 6 diagonal ones).
void pd_of(const PdGainProblem& p, const double* x, double sp, double sd, Eigen::Matrix3d& Kp, Eigen::Matrix3d& Kd) {
  Kp = p.full ? Eigen::Matrix3d::Zero() : Eigen::Matrix3d(p.Kp0);
  Kd = p.full ? Eigen::Matrix3d::Zero() : Eigen::Matrix3d(p.Kd0);
  int k = 0;
  if (p.full) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) Kp(i, j) = sp * x[k++];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) Kd(i, j) = sd * x[k++];
  } else {
    Kp.setZero();
    Kd.setZero();
    for (int i = 0; i < 3; ++i) Kp(i, i) = sp * x[k++];
    for (int i = 0; i < 3; ++i) Kd(i, i) = sd * x[k++];
  }
}

Mat36 model_gain(const PdGainProblem& p, const Eigen::Matrix3d& Kp, const Eigen::Matrix3d& Kd) {
  Mat36 K;
  K << Kp, Kd;  // u = -(Kp theta + Kd theta-dot) (eq. 5.40) on [theta; theta-dot]
  return p.gain_scale * K;
}

struct PdState {
  Evaluator* ev;
  const PdGainProblem* p;
  double sp, sd;
  double best_cost = std::numeric_limits<double>::infinity();
  Eigen::Matrix3d best_Kp{}, best_Kd{};
};

double nlopt_pd_cost(unsigned n, const double* x, double* grad, void* data) {
  (void)n;
  (void)grad;
  auto* s = static_cast<PdState*>(data);
  Eigen::Matrix3d Kp, Kd;
  pd_of(*s->p, x, s->sp, s->sd, Kp, Kd);
  Evaluator::Eval e = s->ev->evaluate_k(model_gain(*s->p, Kp, Kd));
  if (s->p->periods > 1) e.cost = per_orbit_cost(e.floquet, s->p->periods);
  if (e.cost < s->best_cost) {
    s->best_cost = e.cost;
    s->best_Kp = Kp;
    s->best_Kd = Kd;
  }
  s->ev->report(e);
  return e.cost;
}

}  // namespace

PdOptimizeResult optimize_pd_gains(const PdGainProblem& pd, const QOptimizeOptions& opt) {
  const char* who = "optimize_pd_gains";
  const std::string w = who;
  if (!pd.Kp0.allFinite() || !pd.Kd0.allFinite()) throw Error(w + ": the starting gains Kp0, Kd0 are not finite");
  if (!std::isfinite(pd.gain_scale) || pd.gain_scale <= 0.0)
    throw Error(w + ": gain_scale must be positive and finite (got " + num(pd.gain_scale) + ")");
  // the entries are searched in units of the starting diagonals' size, so that the simplex's
  // initial step means the same for Kp and Kd whatever their units
  const double sp = pd.Kp0.diagonal().cwiseAbs().maxCoeff(), sd = pd.Kd0.diagonal().cwiseAbs().maxCoeff();
  if (!(sp > 0.0) || !(sd > 0.0))
    throw Error(w + ": the starting gains need a non-zero diagonal in Kp0 and in Kd0 (they set the search's scale)");
  QProblem p;
  p.F = pd.F;
  p.G = pd.G;
  p.G_sampled = pd.G_sampled;
  p.t0_s = pd.t0_s;
  p.period_s = pd.period_s;
  p.periods = pd.periods;
  check_problem(p, who);
  check_options(opt, who);
  Evaluator ev(p, opt.rk4_tolerance, opt.step_margin, opt.progress);
  PdOptimizeResult res;
  res.Kp0 = pd.Kp0;
  res.Kd0 = pd.Kd0;
  const Mat36 K0 = model_gain(pd, pd.Kp0, pd.Kd0);
  (void)ev.start_gain(K0);

  // One Nelder-Mead run over the free entries from (Kp, Kd); the best point lands in st.
  PdState st{&ev, &pd, sp, sd};
  st.best_Kp = pd.Kp0;
  st.best_Kd = pd.Kd0;
  const auto run = [&](bool full, int max_evaluations) {
    PdGainProblem stage = pd;
    stage.full = full;
    stage.Kp0 = st.best_Kp;
    stage.Kd0 = st.best_Kd;
    st.p = &stage;
    const unsigned n = full ? 18u : 6u;
    std::vector<double> x(n);
    std::size_t k = 0;
    if (full) {
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) x[k++] = stage.Kp0(i, j) / sp;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) x[k++] = stage.Kd0(i, j) / sd;
    } else {
      for (int i = 0; i < 3; ++i) x[k++] = stage.Kp0(i, i) / sp;
      for (int i = 0; i < 3; ++i) x[k++] = stage.Kd0(i, i) / sd;
    }
    nlopt::opt o(nlopt::LN_NELDERMEAD, n);
    o.set_min_objective(nlopt_pd_cost, &st);
    o.set_maxeval(std::max(1, max_evaluations));
    o.set_xtol_abs(opt.xtol_log);
    o.set_ftol_abs(opt.ftol_abs);
    o.set_initial_step(opt.initial_step);
    double fmin = 0.0;
    std::string why;
    try {
      why = result_name(o.optimize(x, fmin));
    } catch (const nlopt::roundoff_limited&) {
      why = "roundoff limited";
    } catch (const std::runtime_error& e) {
      why = std::string("nlopt failure: ") + e.what();
    }
    st.p = &pd;
    return why;
  };
  // The diagonal entries first, then (full) all 18 from that optimum, restarted while a run
  // still lowers the cost by more than 1e-6 relative: Nelder-Mead in 18 dimensions stalls on
  // its own simplex (from the thesis's start in sec. 6.4 it ends at a radius of 2.2 where the
  // diagonal search reaches 0.97), and restarting from the best point rebuilds it.
  // Each stage has max_evaluations: the full search's diagonal stage is the diagonal search
  // itself, so the full result is never worse than the diagonal one.
  res.stop_reason = run(false, opt.max_evaluations);
  if (pd.full) {
    const int budget = ev.evaluations() + opt.max_evaluations;
    res.stop_reason = "diagonal: " + res.stop_reason;
    for (int restart = 0; ev.evaluations() < budget; ++restart) {
      const double before = st.best_cost;
      const std::string why = run(true, budget - ev.evaluations());
      res.stop_reason += "; full run " + std::to_string(restart + 1) + ": " + why;
      if (!(st.best_cost < before * (1.0 - 1e-6))) break;
    }
  }
  res.evaluations = ev.evaluations();
  res.Kp = st.best_Kp;
  res.Kd = st.best_Kd;
  res.floquet0 = final_floquet(p, K0, opt.final_rk4_tolerance);
  res.cost0 = per_orbit_cost(res.floquet0, pd.periods);
  res.floquet = final_floquet(p, model_gain(pd, res.Kp, res.Kd), opt.final_rk4_tolerance);
  res.cost = per_orbit_cost(res.floquet, pd.periods);
  return res;
}

}  // namespace magadcs::control
