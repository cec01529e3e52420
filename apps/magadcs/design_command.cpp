// magadcs design / floquet / optimize / robustness: the control design of a scenario (thesis ch. 5,
// sec. 7.3).
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "cli_util.hpp"
#include "commands.hpp"
#include "magadcs/design/design.hpp"
#include "magadcs/control/lqr.hpp"
#include "magadcs/design/optimize.hpp"
#include "magadcs/design/robustness.hpp"
#include "magadcs/design/scenario_optimize.hpp"
#include "magadcs/error.hpp"
#include "magadcs/io/design_json.hpp"
#include "magadcs/io/results.hpp"
#include "magadcs/assemble/assemble.hpp"
#include "magadcs/io/scenario.hpp"

namespace magadcs::cli {
namespace {


template <class M>
void print_matrix(std::ostream& os, const std::string& title, const M& m) {
  os << title << "\n";
  for (int i = 0; i < m.rows(); ++i) {
    os << "  ";
    for (int j = 0; j < m.cols(); ++j) os << std::setw(13) << std::setprecision(6) << m(i, j);
    os << "\n";
  }
}

std::string form_name(control::StateForm f) { return f == control::StateForm::quaternion ? "quaternion" : "euler"; }

void print_design(std::ostream& os, const assemble::LoadedScenario& ls, const control::Design& d) {
  const control::DesignSpec& s = ls.design;
  os << "scenario " << ls.scenario.name << ": "
     << (s.kind == control::LawKind::none   ? "no control"
         : s.kind == control::LawKind::pd   ? "P-D"
         : s.kind == control::LawKind::lqr  ? "LQR"
                                            : "periodic LQR (sec. 5.1.5)")
     << ", " << form_name(s.form) << " form, "
     << (s.conventions == control::Conventions::thesis ? "thesis conventions (thesis-errata item 6)"
                                                       : "physical conventions")
     << "\n";
  os << "orbital rate w_c = " << d.model.orbital_rate_radps() << " rad/s, period " << d.model.period_s()
     << " s; sigma = " << d.model.sigma().transpose() << " (eq. 5.19)\n";
  const Equilibrium& eq = d.model.equilibrium();
  if (!eq.is_identity()) {
    const Eigen::Vector4d q = eq.q_bo.coeffs();
    os << "equilibrium (principal axes on the orbital axes): q_bo = [" << q[0] << ", " << q[1] << ", " << q[2] << ", "
       << q[3] << "], " << eq.offset_rad * 180.0 / M_PI << " deg from the body axes; principal moments "
       << eq.moments_kgm2.transpose() << " kg m^2; the model's state and gains are in these axes\n";
  }
  print_matrix(os, "F (eq. 5.18) [1/s^2, 1/s]:", d.model.F());
  print_matrix(os, "G-bar lower block (eq. 5.39) [1/(A m^2 s^2)]:", d.model.G_bar().bottomRows<3>());
  os << "  quadrature: " << d.model.G_bar_evaluations() << " field evaluations, error estimate "
     << d.model.G_bar_error() << "\n";
  if (d.periodic)
    os << "periodic Riccati equation over " << d.model.span_s() << " s: " << d.periodic->intervals
       << " intervals, " << d.periodic->doublings << " doublings, residual " << d.periodic->residual
       << ", interpolation error " << d.periodic->interpolation_error << "; gain table of "
       << d.K_table->nodes().size() << " nodes every " << d.K_table->step_s() << " s\n";
  print_matrix(os, d.periodic ? "mean of K(t) on the model state (M~ = -K(t) x):" : "K on the model state (M~ = -K x, eq. 5.42):", d.K);
  if (!eq.is_identity())
    print_matrix(os, "K in body axes (state and moment in body axes, R_be K diag(R_eb, R_eb)):",
                 control::gain_in_body_axes(d.K, eq.R_be));
  if (d.care) os << "  Riccati residual (relative): " << d.care->residual_rel << "\n";
  os << "eigenvalues of F - G-bar K [1/s]:\n";
  for (int i = 0; i < 6; ++i) os << "  " << d.lti_eigenvalues[i].real() << " + " << d.lti_eigenvalues[i].imag() << "i\n";
  os << "Floquet multipliers over " << d.floquet.span_s << " s (" << s.floquet.periods << " orbit"
     << (s.floquet.periods > 1 ? "s" : "") << "), |mu|:\n";
  for (int i = 0; i < 6; ++i)
    os << "  " << std::setw(12) << d.floquet.multipliers[i].real() << " + " << std::setw(12)
       << d.floquet.multipliers[i].imag() << "i   |mu| = " << std::abs(d.floquet.multipliers[i]) << "\n";
  os << "spectral radius " << d.floquet.spectral_radius << " -> "
     << (d.floquet.stable ? "STABLE" : "UNSTABLE") << " (periodic linear closed loop, eq. 5.48); Liouville check "
     << d.floquet.liouville_rel_error << "\n";
}


// An output file's name before any work: its folder exists and it is not a folder itself.
void check_output_file(const std::string& path) {
  const std::filesystem::path p(path);
  if (p.has_parent_path() && !std::filesystem::is_directory(p.parent_path()))
    throw Error(path + ": the folder " + p.parent_path().string() + " does not exist");
  if (std::filesystem::is_directory(p)) throw Error(path + ": is a folder; give a file name");
}

// Writes text to path through a temporary file and a rename (no half-written file).
void write_atomically(const std::string& path, const std::string& text) {
  check_output_file(path);
  const std::string tmp = path + ".tmp";
  std::error_code ec;
  {
    std::ofstream f(tmp);
    if (!f) throw Error(path + ": cannot write");
    f << text;
    f.close();
    if (!f) {
      std::filesystem::remove(tmp, ec);
      throw Error(path + ": write failed");
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    const std::string why = ec.message();
    std::filesystem::remove(tmp, ec);  // no .tmp left behind
    throw Error(path + ": cannot move the written file into place: " + why);
  }
}

// A flow-style YAML sequence of numbers.
template <class V>
YAML::Node flow_list(const V& v, int n) {
  YAML::Node q(YAML::NodeType::Sequence);
  for (int i = 0; i < n; ++i) q.push_back(v[i]);
  q.SetStyle(YAML::EmitterStyle::Flow);
  return q;
}

// The YAML of the scenario file `from` as the file `to` (10 significant digits): its name
// suffixed (where the name stays within io::kMaxNameBytes), and a relative field.model, which is
// relative to from's folder, made relative to to's (absolute where no relative path leads there),
// so that `to` finds the same model file wherever it is written.
std::string scenario_text(YAML::Node root, const std::string& suffix, const std::string& from,
                          const std::string& to) {
  namespace fs = std::filesystem;
  if (root["name"].IsDefined() && root["name"].Scalar().size() + suffix.size() <= io::kMaxNameBytes)
    root["name"] = root["name"].Scalar() + suffix;
  YAML::Node field = root["field"];
  if (field.IsMap() && field["model"].IsScalar()) {
    // a path, not a built-in name, as io::parse_scenario tells them apart
    const std::string m = field["model"].Scalar();
    if ((m.find('/') != std::string::npos || m.find('.') != std::string::npos) && fs::path(m).is_relative()) {
      const fs::path model = fs::absolute(fs::path(from).parent_path() / m).lexically_normal();
      const fs::path rel = model.lexically_relative(fs::absolute(fs::path(to)).parent_path());
      field["model"] = rel.empty() ? model.string() : rel.string();
    }
  }
  YAML::Emitter em;
  em.SetDoublePrecision(10);
  em << root;
  return em.c_str();
}

// The section of a scenario file that holds the linear law's gains: modes.pointing with a mode
// manager, else controller.
YAML::Node law_section(YAML::Node& root) {
  if (root["modes"].IsDefined() && root["modes"].IsMap()) return root["modes"]["pointing"];
  return root["controller"];
}

// magadcs optimize on a P-D scenario, after the search: the 18 (or 6 diagonal) gains on the
// Floquet cost, printed and written into the scenario.
template <class Args>
int write_optimized_pd(const Args& a, const control::PdOptimizeResult& r) {
  const bool full = a.gains == "full";
  std::cout << "P-D gains, " << (full ? "all 18 entries" : "the 6 diagonal entries") << " (sec. 7.3)\n";
  std::cout << "Floquet cost over " << a.orbits << " orbit" << (a.orbits > 1 ? "s" : "") << "\n";
  std::cout << "start  cost " << r.cost0 << ", spectral radius " << r.floquet0.spectral_radius << "\n";
  std::cout << "result cost " << r.cost << ", spectral radius " << r.floquet.spectral_radius << " ("
            << (r.floquet.stable ? "stable" : "unstable") << "), " << r.evaluations << " evaluations, " << r.stop_reason
            << "\n";
  print_matrix(std::cout, "Kp:", r.Kp);
  print_matrix(std::cout, "Kd:", r.Kd);
  YAML::Node root = YAML::LoadFile(a.scenario);
  const auto rows = [](const Eigen::Matrix3d& M) {
    YAML::Node m(YAML::NodeType::Sequence);
    for (int i = 0; i < 3; ++i) {
      YAML::Node row(YAML::NodeType::Sequence);
      for (int j = 0; j < 3; ++j) row.push_back(M(i, j));
      row.SetStyle(YAML::EmitterStyle::Flow);
      m.push_back(row);
    }
    return m;
  };
  law_section(root)["Kp"] = rows(r.Kp);
  law_section(root)["Kd"] = rows(r.Kd);
  const std::string body = scenario_text(root, "-optimized", a.scenario, a.out);
  std::ostringstream text;
  text << "# " << a.scenario << " with P-D gains optimised by magadcs optimize --gains " << a.gains
       << " (thesis sec. 7.3):\n# cost " << r.cost0 << " -> " << r.cost << ", spectral radius "
       << r.floquet0.spectral_radius << " -> " << r.floquet.spectral_radius << "\n"
       << body << "\n";
  write_atomically(a.out, text.str());
  std::cerr << "wrote " << a.out << "\n";
  return 0;
}

}  // namespace

std::function<int()> add_design_command(CLI::App& app) {
  struct Args {
    std::string scenario;
    std::string json_out;
    int periods = 1;
  };
  auto a = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("design", "Design the scenario's controller and check it (F, G-bar, K, Floquet)");
  sub->add_option("scenario", a->scenario, "Scenario file (YAML)")->required();
  sub->add_option("--json", a->json_out, "Also write the design as JSON to this file");
  sub->add_option("--floquet-orbits", a->periods, "Orbits in the monodromy (sec. 5.1.5)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  return [a]() -> int {
    assemble::LoadedScenario ls = assemble::load_scenario(a->scenario);
    if (!a->json_out.empty()) check_output_file(a->json_out);  // before the work, not after
    ls.design.floquet.periods = a->periods;
    const control::Design d = control::design(ls.scenario, ls.design);
    print_design(std::cout, ls, d);
    const std::optional<control::FloquetResult> f5 = control::multi_orbit_check(d, ls.design);
    if (f5) {
      const double rho5 = f5->spectral_radius;
      std::cout << "over " << control::kCheckOrbits << " orbits: spectral radius " << rho5 << " ("
                << std::pow(rho5, 1.0 / control::kCheckOrbits) << " per orbit) -> " << (f5->stable ? "STABLE" : "UNSTABLE")
                << "\n";
      if (d.floquet.stable && !f5->stable)
        std::cout << "warning: stable over one orbit but not over " << control::kCheckOrbits
                  << ": the field does not repeat with the orbit; check `magadcs floquet --orbits N` and consider "
                     "`orbits: N` for G-bar (docs/control.md)\n";
    }
    if (!a->json_out.empty()) write_atomically(a->json_out, io::design_json(ls, d, f5) + "\n");
    return 0;
  };
}

std::function<int()> add_floquet_command(CLI::App& app) {
  struct Args {
    std::string scenario;
    int periods = 1;
    std::string method = "rk4";
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("floquet", "Floquet multipliers of the scenario's periodic closed loop");
  sub->add_option("scenario", a->scenario, "Scenario file (YAML)")->required();
  sub->add_option("--orbits", a->periods, "Orbits in the monodromy")->check(CLI::Range(1, 1000))->capture_default_str();
  sub->add_option("--method", a->method, "rk4 (automatic step) or rkf78 (adaptive)")
      ->check(CLI::IsMember({"rk4", "rkf78"}))
      ->capture_default_str();
  sub->add_flag("--json", a->json, "Print JSON instead of text");
  return [a]() -> int {
    assemble::LoadedScenario ls = assemble::load_scenario(a->scenario);
    ls.design.floquet.periods = a->periods;
    ls.design.floquet.method =
        a->method == "rk4" ? control::FloquetOptions::Method::rk4 : control::FloquetOptions::Method::rkf78;
    const control::Design d = control::design(ls.scenario, ls.design);
    if (a->json) {
      std::cout << io::floquet_json(d.floquet) << "\n";
      return 0;
    }
    std::cout << "monodromy over " << d.floquet.span_s << " s, " << d.floquet.steps << " steps:\n";
    for (int i = 0; i < 6; ++i)
      std::cout << "  mu" << i + 1 << " = " << d.floquet.multipliers[i].real() << " + "
                << d.floquet.multipliers[i].imag() << "i   |mu| = " << std::abs(d.floquet.multipliers[i]) << "\n";
    std::cout << "spectral radius " << d.floquet.spectral_radius << ": "
              << (d.floquet.stable ? "stable" : "unstable") << "\n";
    return 0;
  };
}

std::function<int()> add_optimize_command(CLI::App& app) {
  struct Args {
    std::string scenario;
    std::string out;
    std::string method = "nelder-mead";
    int max_evaluations = 2000;
    double peak_moment_limit = std::nan("");  // A m^2; NaN: unconstrained
    int constraint_orbits = 5;
    std::string gains = "full";
    int orbits = 1;
  };
  auto a = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "optimize", "Optimise the LQR weight Q (sec. 5.2.4) or the P-D gains (sec. 7.3) for the periodic loop");
  sub->add_option("scenario", a->scenario, "Scenario file (YAML) with an LQR controller and a diagonal Q")->required();
  sub->add_option("-o,--output", a->out, "Write the scenario with the optimised Q here (ready to simulate)")->required();
  sub->add_option("--method", a->method, "nelder-mead (sum of squared multipliers) or eigenvector (sec. 6.5)")
      ->check(CLI::IsMember({"nelder-mead", "eigenvector"}))
      ->capture_default_str();
  sub->add_option("--max-evaluations", a->max_evaluations, "Cost evaluations at most")
      ->check(CLI::Range(10, 1000000))
      ->capture_default_str();
  CLI::Option* limit_opt = sub->add_option(
      "--peak-moment-limit-Am2", a->peak_moment_limit,
      "Constrained optimisation (sec. 7.3): keep the peak |M| of the nonlinear simulation at or below this "
      "[A m^2] (NLopt COBYLA)");
  sub->add_option("--constraint-orbits", a->constraint_orbits,
                  "Orbits of the nonlinear simulation that measures the peak moment")
      ->capture_default_str();
  sub->add_option("--orbits", a->orbits,
                  "Orbits in the monodromy of the cost (the field repeats with the orbit only nearly, sec. 5.1.5)")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  CLI::Option* gains_opt =
      sub->add_option("--gains", a->gains, "P-D controllers: full (all 18 entries of Kp, Kd) or diagonal (6)")
          ->check(CLI::IsMember({"full", "diagonal"}))
          ->capture_default_str();
  CLI::Option* method_opt = sub->get_option("--method");
  return [a, limit_opt, method_opt, gains_opt]() -> int {
    const bool constrained = limit_opt->count() > 0;
    if (constrained) {
      if (!std::isfinite(a->peak_moment_limit) || a->peak_moment_limit <= 0.0)
        throw Error("--peak-moment-limit-Am2 " + fmt(a->peak_moment_limit) + ": must be positive and finite");
      if (a->constraint_orbits < 1)
        throw Error("--constraint-orbits " + std::to_string(a->constraint_orbits) + ": must be >= 1");
      if (method_opt->count() > 0 && a->method != "nelder-mead")
        throw Error("--method " + a->method + ": --peak-moment-limit-Am2 uses its own method (COBYLA)");
    } else if (a->constraint_orbits < 1) {
      throw Error("--constraint-orbits " + std::to_string(a->constraint_orbits) + ": must be >= 1");
    }
    assemble::LoadedScenario ls = assemble::load_scenario(a->scenario);
    check_output_file(a->out);  // before the work, not after
    const control::DesignSpec& s = ls.design;
    if (s.kind == control::LawKind::pd) {
      if (constrained) throw Error("--peak-moment-limit-Am2: the constrained search is for LQR weights (type lqr)");
      if (method_opt->count() > 0 && a->method != "nelder-mead")
        throw Error("--method " + a->method + ": P-D gains are searched by Nelder-Mead");
    } else if (gains_opt->count() > 0) {
      throw Error("--gains: for a P-D controller (type pd) only");
    }
    control::ScenarioOptimizeOptions opt;
    opt.method = s.kind == control::LawKind::pd ? "nelder-mead" : a->method;
    opt.max_evaluations = a->max_evaluations;
    opt.orbits = a->orbits;
    opt.peak_moment_limit_Am2 = constrained ? a->peak_moment_limit : std::nan("");
    opt.constraint_orbits = a->constraint_orbits;
    opt.full_gains = s.kind != control::LawKind::pd || a->gains == "full";
    // a progress line on stderr: every 50th evaluation of a P-D search, every 20th of an LQR's,
    // every one of the constrained search (its evaluations are nonlinear simulations)
    const int every = s.kind == control::LawKind::pd ? 50 : constrained ? 1 : 20;
    opt.progress = [every, constrained](const control::QProgress& g) {
      if (g.evaluations % every != 0) return;
      std::cerr << "\roptimize: evaluation " << g.evaluations << ", best cost " << g.best_cost << ", spectral radius "
                << g.spectral_radius;
      if (constrained) std::cerr << ", peak |M| " << g.constraint << " A m^2";
      std::cerr << "      " << std::flush;
    };
    const control::ScenarioOptimizeResult res = control::optimize_scenario(ls.scenario, s, a->scenario, opt);
    std::cerr << "\n";
    if (res.pd) return write_optimized_pd(*a, *res.pd);
    const control::QOptimizeResult& r = *res.lqr;
    std::cout << "start  Q diag " << r.q0_diag.transpose() << "\n       cost " << r.cost0 << ", spectral radius "
              << r.floquet0.spectral_radius << "\n";
    std::cout << "result Q diag " << r.q_diag.transpose() << "\n       cost " << r.cost << ", spectral radius "
              << r.floquet.spectral_radius << " (" << (r.floquet.stable ? "stable" : "unstable") << "), "
              << r.evaluations << " evaluations, " << r.stop_reason << "\n";
    if (constrained) {
      std::cout << "peak |M| over " << a->constraint_orbits << " orbit" << (a->constraint_orbits > 1 ? "s" : "")
                << " (nonlinear): start " << r.constraint0 << " A m^2, result " << r.constraint
                << " A m^2, limit " << a->peak_moment_limit << " A m^2"
                << (r.constraint <= a->peak_moment_limit * (1.0 + 1e-9) ? " (met)" : " (NOT met)") << "\n";
      if (ls.scenario.spacecraft.limits.max_Am2.allFinite())
        std::cout << "note: the scenario limits the moment per axis to "
                  << ls.scenario.spacecraft.limits.max_Am2.transpose()
                  << " A m^2; the peak is of the applied (limited) moment\n";
    }
    print_matrix(std::cout, "K:", r.K);
    // the input scenario with the optimised Q
    YAML::Node root = YAML::LoadFile(a->scenario);
    law_section(root)["Q"] = flow_list(r.q_diag, 6);
    const std::string body = scenario_text(root, "-optimized", a->scenario, a->out);
    std::ostringstream text;
    const std::string how = constrained ? "--peak-moment-limit-Am2 " + fmt(a->peak_moment_limit) +
                                              " --constraint-orbits " + std::to_string(a->constraint_orbits) +
                                              " (COBYLA, sec. 7.3)"
                                        : "--method " + a->method;
    text << "# " << a->scenario << " with Q optimised by magadcs optimize " << how
         << " (thesis sec. 5.2.4):\n# cost " << r.cost0 << " -> " << r.cost << ", spectral radius "
         << r.floquet0.spectral_radius << " -> " << r.floquet.spectral_radius << "\n"
         << body << "\n";
    write_atomically(a->out, text.str());
    std::cerr << "wrote " << a->out << "\n";
    return 0;
  };
}

std::function<int()> add_tune_command(CLI::App& app) {
  struct Args {
    std::string scenario;
    std::string requirements;
    std::string out;
    int max_evaluations = 300;
    double max_time_s = 60.0;
  };
  auto a = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "tune", "Search Q (lqr, periodic_lqr) or the P-D gains (pd) under requirements and say which hold");
  sub->add_option("scenario", a->scenario, "Scenario file (YAML)")->required();
  sub->add_option("-r,--requirements", a->requirements,
                  "Requirements file (YAML): settle, peak_moment_Am2, mean_power, floquet_radius_max (docs/control.md)")
      ->required();
  sub->add_option("-o,--output", a->out, "Write the scenario with the tuned controller here (ready to simulate)")
      ->required();
  sub->add_option("--max-evaluations", a->max_evaluations, "Designs tried at most (each one nonlinear run)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  sub->add_option("--max-time-s", a->max_time_s, "Stop the search after this long")->capture_default_str();
  return [a]() -> int {
    if (!std::isfinite(a->max_time_s) || a->max_time_s <= 0.0)
      throw Error("--max-time-s " + fmt(a->max_time_s) + ": must be positive and finite");
    const assemble::LoadedScenario ls = assemble::load_scenario(a->scenario);
    const control::Requirements req = io::load_requirements(a->requirements);
    check_output_file(a->out);  // before the work, not after
    control::TuneOptions o;
    o.max_evaluations = a->max_evaluations;
    o.max_time_s = a->max_time_s;
    o.progress = [](int n, double viol, double effort) {
      if (n % 10 != 0) return;
      std::cerr << "\rtune: design " << n << ", best: " << (viol > 0.0 ? "violation " + fmt(viol) : std::string("feasible"))
                << ", effort " << fmt(effort) << " of the start's      " << std::flush;
    };
    const auto t0 = std::chrono::steady_clock::now();
    const control::TuneResult r = control::tune(ls.scenario, ls.design, req, o);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cerr << "\n";
    std::cout << "tune " << ls.scenario.name << ": " << r.evaluations << " designs in " << secs << " s ("
              << r.stop_reason << ")\n";
    std::cout << "  requirement                              limit        start       result\n";
    for (const control::RequirementCheck& c : r.checks) {
      std::cout << "  " << std::left << std::setw(36) << c.name << std::right << std::setw(12) << c.limit << " "
                << std::setw(12) << c.start << " " << std::setw(12) << c.result << " " << c.unit << "  "
                << (c.met ? "met" : "NOT MET");
      if (!c.met) std::cout << " (by " << c.result - c.limit << " " << c.unit << ", " << 100.0 * (c.result / c.limit - 1.0) << " %)";
      std::cout << "\n";
    }
    std::cout << "  moment effort int |M|^2 dt: " << r.effort0 << " -> " << r.effort << " A^2 m^4 s\n";
    std::cout << (r.all_met ? "all requirements met" : "NOT all requirements met: the best design found is written") << "\n";
    YAML::Node root = YAML::LoadFile(a->scenario);
    if (r.spec.kind == control::LawKind::pd) {
      law_section(root)["Kp"] = flow_list(Eigen::Vector3d(r.spec.Kp.diagonal()), 3);
      law_section(root)["Kd"] = flow_list(Eigen::Vector3d(r.spec.Kd.diagonal()), 3);
    } else {
      law_section(root)["Q"] = flow_list(control::Vec6(r.spec.Q.diagonal()), 6);
    }
    const std::string body = scenario_text(root, "-tuned", a->scenario, a->out);
    std::ostringstream text;
    text << "# " << a->scenario << " tuned by magadcs tune -r " << a->requirements << ": "
         << (r.all_met ? "all requirements met" : "NOT all requirements met") << "\n";
    for (const control::RequirementCheck& c : r.checks)
      text << "#   " << c.name << ": " << c.result << " " << c.unit << " (limit " << c.limit << ")"
           << (c.met ? "" : " NOT MET") << "\n";
    text << body << "\n";
    write_atomically(a->out, text.str());
    std::cerr << "wrote " << a->out << "\n";
    return r.all_met ? 0 : 1;
  };
}

std::function<int()> add_robustness_command(CLI::App& app) {
  struct Args {
    std::string scenario;
    double resolution_deg = 2.0;
    double min_angle_deg = 5.0;
    double max_angle_deg = 180.0;
    double threshold_deg = 0.0;
    int threads = 2;
    bool scenario_rate = false;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "robustness", "Nonlinear capture angle of the scenario's controller: the largest initial attitude error, per axis, "
                    "from which the nonlinear loop still converges (sec. 7.3)");
  sub->add_option("scenario", a->scenario, "Scenario file (YAML)")->required();
  sub->add_option("--resolution-deg", a->resolution_deg, "Bisection stops when the bracket is this narrow")
      ->capture_default_str();
  sub->add_option("--min-angle-deg", a->min_angle_deg, "Smallest initial error tried (0 deg capture below it)")
      ->capture_default_str();
  sub->add_option("--max-angle-deg", a->max_angle_deg, "Largest initial error tried, at most 180")->capture_default_str();
  sub->add_option("--threshold-deg", a->threshold_deg,
                  "Converged: pointing error below this over the last quarter of the run (0: the scenario's "
                  "settling angle, else 1 deg)")
      ->capture_default_str();
  sub->add_option("--threads", a->threads, "Simulations in parallel")->capture_default_str();
  sub->add_flag("--scenario-rate", a->scenario_rate,
                "Also start from the scenario's initial rate (w_frame body_orbit), besides rest; the smaller angle counts");
  sub->add_flag("--json", a->json, "Print JSON instead of text");
  return [a]() -> int {
    const auto positive = [](double x, const char* name) {
      if (!std::isfinite(x) || x <= 0.0) throw Error(std::string(name) + " " + fmt(x) + ": must be positive and finite");
    };
    positive(a->resolution_deg, "--resolution-deg");
    for (auto [x, name] : {std::pair{a->min_angle_deg, "--min-angle-deg"}, std::pair{a->max_angle_deg, "--max-angle-deg"}})
      if (!std::isfinite(x) || x <= 0.0 || x > 180.0) throw Error(std::string(name) + " " + fmt(x) + ": must be in (0, 180]");
    if (a->min_angle_deg > a->max_angle_deg)
      throw Error("--min-angle-deg " + fmt(a->min_angle_deg) + ": above --max-angle-deg " + fmt(a->max_angle_deg));
    if (!std::isfinite(a->threshold_deg) || a->threshold_deg < 0.0)
      throw Error("--threshold-deg " + fmt(a->threshold_deg) + ": must be >= 0");
    if (a->threads < 1 || a->threads > 256) throw Error("--threads " + std::to_string(a->threads) + ": must be in 1..256");
    const assemble::LoadedScenario ls = assemble::load_scenario(a->scenario);
    constexpr double kDeg = 3.14159265358979323846 / 180.0;
    control::RobustnessOptions o;
    o.resolution_rad = a->resolution_deg * kDeg;
    o.min_angle_rad = a->min_angle_deg * kDeg;
    o.max_angle_rad = std::min(a->max_angle_deg * kDeg, 3.14159265358979323846);
    o.threshold_rad = a->threshold_deg * kDeg;
    o.threads = a->threads;
    if (a->scenario_rate) {
      if (ls.scenario.w0_frame != sim::RateFrame::body_orbit)
        throw Error(a->scenario + ": attitude.w_frame: --scenario-rate needs the initial rate as w_bo (body_orbit)");
      o.initial_rates_radps.push_back(ls.scenario.w0_radps);
    }
    const control::RobustnessResult r = control::capture_angle(ls.scenario, *ls.controller, o);
    if (a->json) {
      std::cout << io::robustness_json(ls, ls.controller->name(), o, {a->resolution_deg, a->min_angle_deg, a->max_angle_deg}, r) << "\n";
      return 0;
    }
    std::cout << "scenario " << ls.scenario.name << ", controller " << ls.controller->name() << ": converged = pointing error < "
              << r.threshold_rad / kDeg << " deg over the last quarter of " << ls.scenario.duration_s << " s; angles "
              << a->min_angle_deg << ".." << a->max_angle_deg << " deg, resolution " << a->resolution_deg << " deg\n";
    std::cout << "  axis (body)                  capture_deg  first_failure_deg  runs\n";
    for (const auto& x : r.axes) {
      std::ostringstream ax;
      ax << std::fixed << std::setprecision(3) << "(" << x.axis.x() << ", " << x.axis.y() << ", " << x.axis.z() << ")";
      std::ostringstream ff;
      if (std::isfinite(x.first_failure_rad)) ff << std::fixed << std::setprecision(2) << x.first_failure_rad / kDeg;
      else ff << "-";
      std::cout << "  " << std::left << std::setw(28) << ax.str() << std::right << std::setw(11) << std::fixed
                << std::setprecision(2) << x.capture_angle_rad / kDeg << std::setw(19) << ff.str() << std::setw(6)
                << x.simulations << "\n";
    }
    std::cout.unsetf(std::ios::floatfield);
    std::cout << std::setprecision(6);
    std::cout << "nonlinear capture angle " << r.capture_angle_rad / kDeg << " deg (axis " << r.weakest_axis + 1 << "), "
              << r.simulations << " simulations, " << r.wall_time_s << " s\n";
    return 0;
  };
}

}  // namespace magadcs::cli
