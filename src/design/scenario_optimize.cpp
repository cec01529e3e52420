#include "magadcs/design/scenario_optimize.hpp"

#include <string>

#include "magadcs/error.hpp"

namespace magadcs::control {

ScenarioOptimizeResult optimize_scenario(const sim::Scenario& sc, const DesignSpec& s, const std::string& source,
                                         const ScenarioOptimizeOptions& opt) {
  const bool constrained = !std::isnan(opt.peak_moment_limit_Am2);
  if (opt.method != "nelder-mead" && opt.method != "eigenvector")
    throw Error("method '" + opt.method + "': must be nelder-mead or eigenvector");
  if (opt.max_evaluations < 10 || opt.max_evaluations > 1000000)
    throw Error("max_evaluations " + std::to_string(opt.max_evaluations) + ": must be in 10..1000000");
  if (opt.orbits < 1 || opt.orbits > 100) throw Error("orbits " + std::to_string(opt.orbits) + ": must be in 1..100");
  if (opt.constraint_orbits < 1)
    throw Error("constraint_orbits " + std::to_string(opt.constraint_orbits) + ": must be >= 1");
  if (constrained && (!std::isfinite(opt.peak_moment_limit_Am2) || opt.peak_moment_limit_Am2 <= 0.0))
    throw Error("peak_moment_limit_Am2 " + format_number(opt.peak_moment_limit_Am2) + ": must be positive and finite");
  if (constrained && opt.method != "nelder-mead")
    throw Error("method " + opt.method + ": peak_moment_limit_Am2 uses its own method (COBYLA)");
  DesignSpec quick = s;
  quick.floquet_check = false;  // the searches compute their own monodromies
  ScenarioOptimizeResult out;
  if (s.kind == LawKind::pd) {
    if (constrained) throw Error("peak_moment_limit_Am2: the constrained search is for LQR weights (type lqr)");
    if (opt.method != "nelder-mead") throw Error("method " + opt.method + ": P-D gains are searched by Nelder-Mead");
    const Design d = design(sc, quick);
    PdGainProblem p;
    p.F = d.model.F();
    p.G = d.model.input_fn();
    p.t0_s = d.model.t0_s();
    p.period_s = d.model.period_s();
    p.periods = opt.orbits;
    p.Kp0 = s.Kp;
    p.Kd0 = s.Kd;
    p.full = opt.full_gains;
    p.gain_scale = 2.0 / quaternion_gain_factor(s.form);  // as control::design
    QOptimizeOptions o;
    o.max_evaluations = opt.max_evaluations;
    o.initial_step = 0.3;
    o.xtol_log = 1e-5;
    o.progress = opt.progress;
    out.kind = LawKind::pd;
    out.pd = optimize_pd_gains(p, o);
    return out;
  }
  if (!opt.full_gains) throw Error("gains: for a P-D controller (type pd) only");
  if (s.kind != LawKind::lqr || s.K)
    throw Error(source + ": controller: optimize needs type lqr with a weight Q (not given gains K), or type pd");
  if (!s.Q.isDiagonal(0.0)) throw Error(source + ": controller.Q: optimize works on a diagonal Q");
  const Design d = design(sc, quick);
  QProblem p;
  p.F = d.model.F();
  p.G_bar = d.model.G_bar();
  p.G = d.model.input_fn();
  p.R = s.R;
  p.q0_diag = s.Q.diagonal();
  p.t0_s = d.model.t0_s();
  p.period_s = d.model.period_s();
  p.periods = opt.orbits;
  if (constrained) {
    // c(K): the peak applied |M| of the scenario's nonlinear simulation (its initial state,
    // field, integrator and limits) over the first constraint_orbits orbits, with the LQR of K.
    // K is on the model's state; the nonlinear LQR feeds back the quaternion state.
    sim::Scenario csc = sc;
    csc.duration_s = opt.constraint_orbits * d.model.period_s();
    csc.settling.stop = false;
    const double to_q = quaternion_gain_factor(s.form);
    const Equilibrium eq = d.model.equilibrium();
    const GainConstraintFn peak = [csc, to_q, s, eq](const Mat36& K) {
      return sim::simulate(csc, *make_controller(s, to_q * K, eq)).summary.peak_moment_norm_Am2;
    };
    QOptimizeOptions o;
    o.max_evaluations = opt.max_evaluations;
    o.progress = opt.progress;
    out.lqr = optimize_q_constrained(p, peak, opt.peak_moment_limit_Am2, o);
  } else if (opt.method == "nelder-mead") {
    QOptimizeOptions o;
    o.max_evaluations = opt.max_evaluations;
    o.progress = opt.progress;
    out.lqr = optimize_q_nelder_mead(p, o);
  } else {
    EigenvectorOptions o;
    o.progress = opt.progress;
    out.lqr = optimize_q_eigenvector(p, o);
  }
  return out;
}

}  // namespace magadcs::control
