// magadcs._core: scenarios (io/scenario.hpp), the simulation (sim/simulator.hpp, io/results.hpp)
// and the control design (design/*.hpp) as the command line runs them.
//
// The results that the command line writes as JSON are built here by the same library calls and
// the same JSON writer (nlohmann-json; io::summary_json for the simulation's summary), and handed
// to Python as that text, which the Python layer parses: the numbers are the same doubles.
// design_json, floquet_json and the robustness JSON follow apps/magadcs/design_command.cpp key by
// key (tests/python compares them with the command's files).
#include <chrono>
#include <cmath>
#include <complex>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "bind.hpp"
#include "magadcs/control/lqr.hpp"
#include "magadcs/design/design.hpp"
#include "magadcs/design/optimize.hpp"
#include "magadcs/design/robustness.hpp"
#include "magadcs/io/json_matrix.hpp"
#include "magadcs/io/results.hpp"
#include "magadcs/io/scenario.hpp"

namespace magadcs::python {
namespace {

using nlohmann::json;
using io::matrix_json;
using Scenario = std::shared_ptr<io::LoadedScenario>;

constexpr double kRad2Deg = 180.0 / M_PI;

template <class V>
json complex_json(const V& v) {
  json out = json::array();
  for (int i = 0; i < v.size(); ++i) out.push_back({{"re", v[i].real()}, {"im", v[i].imag()}, {"abs", std::abs(v[i])}});
  return out;
}

std::string form_name(control::StateForm f) { return f == control::StateForm::quaternion ? "quaternion" : "euler"; }

json floquet_json(const control::FloquetResult& f) {
  return {{"span_s", f.span_s},
          {"steps", f.steps},
          {"multipliers", complex_json(f.multipliers)},
          {"spectral_radius", f.spectral_radius},
          {"stable", f.stable},
          {"trace_integral", f.trace_integral},
          {"liouville_rel_error", f.liouville_rel_error}};
}

json design_json(const io::LoadedScenario& ls, const control::DesignSpec& s, const control::Design& d) {
  json j;
  j["scenario"] = ls.scenario.name;
  j["conventions"] = s.conventions == control::Conventions::thesis ? "thesis" : "physical";
  j["controller"] = s.kind == control::LawKind::none   ? "none"
                    : s.kind == control::LawKind::pd   ? "pd"
                    : s.kind == control::LawKind::lqr  ? "lqr"
                                                       : "periodic_lqr";
  j["form"] = form_name(s.form);
  j["law"] = s.law == control::MomentLaw::mapping ? "mapping" : "projection";
  j["orbits"] = s.orbits;
  j["orbital_rate_radps"] = d.model.orbital_rate_radps();
  j["period_s"] = d.model.period_s();
  j["sigma"] = {d.model.sigma()[0], d.model.sigma()[1], d.model.sigma()[2]};
  {
    const Equilibrium& eq = d.model.equilibrium();
    const Eigen::Vector4d q = eq.q_bo.coeffs();
    j["equilibrium"] = {{"q_bo", {q[0], q[1], q[2], q[3]}},
                        {"offset_deg", eq.offset_rad * 180.0 / M_PI},
                        {"principal_moments_kgm2", {eq.moments_kgm2[0], eq.moments_kgm2[1], eq.moments_kgm2[2]}}};
    j["K_body"] = matrix_json(control::gain_in_body_axes(d.K, eq.R_be));
  }
  j["F"] = matrix_json(d.model.F());
  j["G_bar"] = matrix_json(d.model.G_bar());
  j["G_bar_error"] = d.model.G_bar_error();
  j["G_bar_evaluations"] = d.model.G_bar_evaluations();
  j["K"] = matrix_json(d.K);
  j["K_quaternion"] = matrix_json(d.K_quaternion);
  if (s.kind == control::LawKind::lqr || s.kind == control::LawKind::periodic_lqr) {
    j["Q"] = matrix_json(s.Q);
    j["R"] = matrix_json(s.R);
  }
  if (d.periodic) {
    j["periodic_riccati"] = {{"method", d.periodic->method},
                             {"intervals", d.periodic->intervals},
                             {"doublings", d.periodic->doublings},
                             {"residual", d.periodic->residual},
                             {"interpolation_error", d.periodic->interpolation_error},
                             {"spectral_radius", d.periodic->spectral_radius}};
    j["gain_table"] = {{"t0_s", d.K_table->t0_s()}, {"step_s", d.K_table->step_s()},
                       {"nodes", d.K_table->nodes().size()}};
  }
  if (d.care) j["riccati"] = {{"S", matrix_json(d.care->S)}, {"residual_rel", d.care->residual_rel}};
  j["lti_eigenvalues"] = complex_json(d.lti_eigenvalues);
  j["floquet"] = floquet_json(d.floquet);
  j["verdict"] = d.floquet.stable ? "stable" : "unstable";
  return j;
}

template <class M>
Array complex_parts(const M& v) {  // (n, 2): re, im
  Array a({static_cast<py::ssize_t>(v.size()), py::ssize_t{2}});
  for (int i = 0; i < v.size(); ++i) a.mutable_data()[2 * i] = v[i].real(), a.mutable_data()[2 * i + 1] = v[i].imag();
  return a;
}

py::dict floquet_extras(const control::FloquetResult& f) {
  py::dict x;
  x["monodromy"] = to_array(f.monodromy);
  x["step_s"] = f.step_s;
  x["error_estimate"] = f.error_estimate;
  return x;
}

Scenario from_yaml(const std::string& text, const std::string& source, const std::string& base_dir) {
  return std::make_shared<io::LoadedScenario>(io::parse_scenario(text, source, base_dir));
}
Scenario from_file(const std::string& path) { return std::make_shared<io::LoadedScenario>(io::load_scenario(path)); }

// The run of `magadcs simulate --model MODEL`: the summary's JSON text, the history's column
// names (history.csv's header) and its values as a (56, N) array, a row per column.
py::tuple simulate(const Scenario& ls, const std::string& model) {
  if (model != "nonlinear" && model != "ltv" && model != "linear")
    throw Error("model '" + model + "': must be nonlinear, ltv or linear");
  io::check_scenario_name(ls->scenario.name);  // as the results writer does before the run
  sim::Result r;
  {
    py::gil_scoped_release nogil;
    if (model == "nonlinear") {
      r = sim::simulate(ls->scenario, *ls->controller);
    } else {
      control::DesignSpec spec = ls->design;
      spec.floquet_check = false;
      const control::Design d = control::design(ls->scenario, spec);
      r = control::simulate_linear(ls->scenario, d, model == "ltv" ? control::LinearKind::ltv : control::LinearKind::lti);
    }
  }
  std::string head = io::history_csv_header();
  if (!head.empty() && head.back() == '\n') head.pop_back();
  py::list names;
  std::stringstream hs(head);
  for (std::string c; std::getline(hs, c, ',');) names.append(c);
  const auto ncol = static_cast<std::size_t>(py::len(names));
  const std::size_t n = r.history.size();
  Array h({static_cast<py::ssize_t>(ncol), static_cast<py::ssize_t>(n)});
  double* o = h.mutable_data();
  for (std::size_t i = 0; i < n; ++i) {
    const sim::Sample& s = r.history[i];
    std::size_t c = 0;
    const auto put = [&](double v) { o[(c++) * n + i] = v; };
    const auto put3 = [&](const Eigen::Vector3d& v, double scale = 1.0) {
      for (int k = 0; k < 3; ++k) put(v[k] * scale);
    };
    // the columns of io::append_history_row, in its order and with its scale factors
    put(s.t_s);
    for (int k = 0; k < 4; ++k) put(s.q_bo.coeffs()[k]);
    put3(s.euler123_rad, kRad2Deg);
    put3(s.w_bo_radps);
    put3(s.w_bi_radps);
    put3(s.B_body_T, 1e9);
    put3(s.B_orbit_T, 1e9);
    put3(s.M_cmd_Am2);
    put3(s.M_applied_Am2);
    put3(s.torque_gg_Nm);
    put3(s.torque_mag_Nm);
    put(s.pointing_error_rad * kRad2Deg);
    put(s.body_error_rad * kRad2Deg);
    put3(s.torque_residual_Nm);
    put3(s.torque_drag_Nm);
    put3(s.torque_srp_Nm);
    put(s.density_kgpm3);
    put(s.sun_fraction);
    put(static_cast<double>(s.mode));
    put3(s.B_measured_body_T, 1e9);
    put3(s.duty);
    put(s.coil_power_W);
    put3(s.B_measurement_error_T, 1e9);
    if (c != ncol) throw Error("internal: the history has " + std::to_string(c) + " columns, its header " + std::to_string(ncol));
  }
  return py::make_tuple(io::summary_json(ls->scenario, r, ls->controller->name()), names, h);
}

// `magadcs design --floquet-orbits N`: the design's JSON (with the five-orbit check where N = 1)
// and the matrices the JSON leaves out.
py::tuple design(const Scenario& ls, int floquet_orbits) {
  if (floquet_orbits < 1 || floquet_orbits > 1000)
    throw Error("floquet_orbits " + std::to_string(floquet_orbits) + ": must be in 1..1000");
  control::DesignSpec spec = ls->design;
  spec.floquet.periods = floquet_orbits;
  json j;
  py::dict x;
  {
    std::optional<control::Design> od;
    control::FloquetResult f5;
    bool five = false;
    {
      py::gil_scoped_release nogil;
      od.emplace(control::design(ls->scenario, spec));
      j = design_json(*ls, spec, *od);
      if (floquet_orbits == 1 && spec.kind != control::LawKind::none) {
        constexpr int kOrbits = 5;  // as the command: the field repeats with the orbit only nearly
        control::FloquetOptions opt5 = spec.floquet;
        opt5.periods = kOrbits;
        f5 = control::design_floquet(*od, opt5);
        j["floquet_5_orbits"] = floquet_json(f5);
        j["verdict_5_orbits"] = f5.stable ? "stable" : "unstable";
        five = true;
      }
    }
    const control::Design& d = *od;
    x["floquet"] = floquet_extras(d.floquet);
    if (five) x["floquet_5_orbits"] = floquet_extras(f5);
    x["A_lti"] = to_array(d.A_lti);
    x["R_be"] = to_array(d.model.equilibrium().R_be);
  }
  return py::make_tuple(j.dump(2), x);
}

// `magadcs floquet --orbits N --method M --json`.
py::tuple floquet(const Scenario& ls, int orbits, const std::string& method) {
  if (orbits < 1 || orbits > 1000) throw Error("orbits " + std::to_string(orbits) + ": must be in 1..1000");
  if (method != "rk4" && method != "rkf78") throw Error("method '" + method + "': must be rk4 or rkf78");
  control::DesignSpec spec = ls->design;
  spec.floquet.periods = orbits;
  spec.floquet.method = method == "rk4" ? control::FloquetOptions::Method::rk4 : control::FloquetOptions::Method::rkf78;
  std::optional<control::Design> d;
  {
    py::gil_scoped_release nogil;
    d.emplace(control::design(ls->scenario, spec));
  }
  return py::make_tuple(floquet_json(d->floquet).dump(2), floquet_extras(d->floquet));
}

// `magadcs optimize` on an LQR scenario with a diagonal Q (unconstrained: Nelder-Mead or the
// eigenvector method; constrained by the peak moment: COBYLA) or on a P-D scenario (its gains):
// the result as JSON (the command writes it as a scenario file instead).
std::string optimize(const Scenario& ls, const std::string& method, int max_evaluations, int orbits,
                     double peak_moment_limit_Am2, int constraint_orbits, const std::string& gains) {
  const control::DesignSpec& s = ls->design;
  const bool constrained = !std::isnan(peak_moment_limit_Am2);
  if (method != "nelder-mead" && method != "eigenvector")
    throw Error("method '" + method + "': must be nelder-mead or eigenvector");
  if (gains != "full" && gains != "diagonal") throw Error("gains '" + gains + "': must be full or diagonal");
  if (max_evaluations < 10 || max_evaluations > 1000000)
    throw Error("max_evaluations " + std::to_string(max_evaluations) + ": must be in 10..1000000");
  if (orbits < 1 || orbits > 100) throw Error("orbits " + std::to_string(orbits) + ": must be in 1..100");
  if (constraint_orbits < 1) throw Error("constraint_orbits " + std::to_string(constraint_orbits) + ": must be >= 1");
  if (constrained && (!std::isfinite(peak_moment_limit_Am2) || peak_moment_limit_Am2 <= 0.0))
    throw Error("peak_moment_limit_Am2 " + format_number(peak_moment_limit_Am2) + ": must be positive and finite");
  if (constrained && method != "nelder-mead")
    throw Error("method " + method + ": peak_moment_limit_Am2 uses its own method (COBYLA)");
  control::DesignSpec quick = s;
  quick.floquet_check = false;
  json j;
  j["scenario"] = ls->scenario.name;
  py::gil_scoped_release nogil;
  if (s.kind == control::LawKind::pd) {
    if (constrained) throw Error("peak_moment_limit_Am2: the constrained search is for LQR weights (type lqr)");
    if (method != "nelder-mead") throw Error("method " + method + ": P-D gains are searched by Nelder-Mead");
    const control::Design d = control::design(ls->scenario, quick);
    control::PdGainProblem p;
    p.F = d.model.F();
    p.G = d.model.input_fn();
    p.t0_s = d.model.t0_s();
    p.period_s = d.model.period_s();
    p.periods = orbits;
    p.Kp0 = s.Kp;
    p.Kd0 = s.Kd;
    p.full = gains == "full";
    p.gain_scale = 2.0 / control::quaternion_gain_factor(s.form);  // as control::design
    control::QOptimizeOptions o;
    o.max_evaluations = max_evaluations;
    o.initial_step = 0.3;  // as the command
    o.xtol_log = 1e-5;
    const control::PdOptimizeResult r = control::optimize_pd_gains(p, o);
    j["kind"] = "pd";
    j["gains"] = gains;
    j["Kp"] = matrix_json(r.Kp);
    j["Kd"] = matrix_json(r.Kd);
    j["Kp0"] = matrix_json(r.Kp0);
    j["Kd0"] = matrix_json(r.Kd0);
    j["cost"] = r.cost;
    j["cost0"] = r.cost0;
    j["floquet"] = floquet_json(r.floquet);
    j["floquet0"] = floquet_json(r.floquet0);
    j["evaluations"] = r.evaluations;
    j["stop_reason"] = r.stop_reason;
    return j.dump(2);
  }
  if (gains != "full") throw Error("gains: for a P-D controller (type pd) only");
  if (s.kind != control::LawKind::lqr || s.K)
    throw Error(ls->source + ": controller: optimize needs type lqr with a weight Q (not given gains K), or type pd");
  if (!s.Q.isDiagonal(0.0)) throw Error(ls->source + ": controller.Q: optimize works on a diagonal Q");
  const control::Design d = control::design(ls->scenario, quick);
  control::QProblem p;
  p.F = d.model.F();
  p.G_bar = d.model.G_bar();
  p.G = d.model.input_fn();
  p.R = s.R;
  p.q0_diag = s.Q.diagonal();
  p.t0_s = d.model.t0_s();
  p.period_s = d.model.period_s();
  p.periods = orbits;
  control::QOptimizeResult r;
  if (constrained) {
    // c(K): the peak applied |M| of the scenario's nonlinear run over constraint_orbits orbits
    sim::Scenario csc = ls->scenario;
    csc.duration_s = constraint_orbits * d.model.period_s();
    csc.settling.stop = false;
    const double to_q = control::quaternion_gain_factor(s.form);
    const control::DesignSpec spec = s;
    const Equilibrium eq = d.model.equilibrium();
    const control::GainConstraintFn peak = [csc, to_q, spec, eq](const control::Mat36& K) {
      return sim::simulate(csc, *control::make_controller(spec, to_q * K, eq)).summary.peak_moment_norm_Am2;
    };
    control::QOptimizeOptions o;
    o.max_evaluations = max_evaluations;
    r = control::optimize_q_constrained(p, peak, peak_moment_limit_Am2, o);
  } else if (method == "nelder-mead") {
    control::QOptimizeOptions o;
    o.max_evaluations = max_evaluations;
    r = control::optimize_q_nelder_mead(p, o);
  } else {
    r = control::optimize_q_eigenvector(p, control::EigenvectorOptions{});
  }
  j["kind"] = "lqr";
  j["method"] = constrained ? "cobyla" : method;
  j["q_diag"] = std::vector<double>(r.q_diag.data(), r.q_diag.data() + 6);
  j["q0_diag"] = std::vector<double>(r.q0_diag.data(), r.q0_diag.data() + 6);
  j["K"] = matrix_json(r.K);
  j["K0"] = matrix_json(r.K0);
  j["cost"] = r.cost;
  j["cost0"] = r.cost0;
  j["floquet"] = floquet_json(r.floquet);
  j["floquet0"] = floquet_json(r.floquet0);
  j["evaluations"] = r.evaluations;
  j["iterations"] = r.iterations;
  j["stop_reason"] = r.stop_reason;
  if (constrained) {
    j["peak_moment_limit_Am2"] = peak_moment_limit_Am2;
    j["constraint"] = r.constraint;
    j["constraint0"] = r.constraint0;
  }
  return j.dump(2);
}

// `magadcs robustness --json` with its options.
std::string robustness(const Scenario& ls, double resolution_deg, double min_angle_deg, double max_angle_deg,
                       double threshold_deg, int threads, bool scenario_rate) {
  const auto deg = [](double x, const char* name) {
    if (!std::isfinite(x) || x <= 0.0 || x > 180.0) throw Error(std::string(name) + " " + format_number(x) + ": must be in (0, 180]");
  };
  if (!std::isfinite(resolution_deg) || resolution_deg <= 0.0)
    throw Error("resolution_deg " + format_number(resolution_deg) + ": must be positive and finite");
  deg(min_angle_deg, "min_angle_deg");
  deg(max_angle_deg, "max_angle_deg");
  if (min_angle_deg > max_angle_deg)
    throw Error("min_angle_deg " + format_number(min_angle_deg) + ": above max_angle_deg " + format_number(max_angle_deg));
  if (!std::isfinite(threshold_deg) || threshold_deg < 0.0)
    throw Error("threshold_deg " + format_number(threshold_deg) + ": must be >= 0");
  if (threads < 1 || threads > 256) throw Error("threads " + std::to_string(threads) + ": must be in 1..256");
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  control::RobustnessOptions o;
  o.resolution_rad = resolution_deg * kDeg;
  o.min_angle_rad = min_angle_deg * kDeg;
  o.max_angle_rad = std::min(max_angle_deg * kDeg, 3.14159265358979323846);
  o.threshold_rad = threshold_deg * kDeg;
  o.threads = threads;
  if (scenario_rate) {
    if (ls->scenario.w0_frame != sim::RateFrame::body_orbit)
      throw Error(ls->source + ": attitude.w_frame: scenario_rate needs the initial rate as w_bo (body_orbit)");
    o.initial_rates_radps.push_back(ls->scenario.w0_radps);
  }
  control::RobustnessResult r;
  {
    py::gil_scoped_release nogil;
    r = control::capture_angle(ls->scenario, *ls->controller, o);
  }
  const auto deg_or_null = [&](double x) { return std::isfinite(x) ? json(x / kDeg) : json(nullptr); };
  json j;
  j["scenario"] = ls->scenario.name;
  j["controller"] = ls->controller->name();
  j["duration_s"] = ls->scenario.duration_s;
  j["threshold_deg"] = r.threshold_rad / kDeg;
  j["resolution_deg"] = resolution_deg;
  j["min_angle_deg"] = min_angle_deg;
  j["max_angle_deg"] = max_angle_deg;
  j["initial_rates_radps"] = json::array();
  for (const auto& w : o.initial_rates_radps) j["initial_rates_radps"].push_back({w.x(), w.y(), w.z()});
  j["axes"] = json::array();
  for (const auto& x : r.axes)
    j["axes"].push_back({{"axis", {x.axis.x(), x.axis.y(), x.axis.z()}},
                         {"capture_angle_deg", x.capture_angle_rad / kDeg},
                         {"first_failure_deg", deg_or_null(x.first_failure_rad)},
                         {"simulations", x.simulations}});
  j["capture_angle_deg"] = r.capture_angle_rad / kDeg;
  j["weakest_axis"] = r.weakest_axis;
  j["simulations"] = r.simulations;
  j["wall_time_s"] = r.wall_time_s;
  return j.dump(2);
}

}  // namespace

void bind_scenario(py::module_& m) {
  py::class_<io::LoadedScenario, Scenario>(m, "LoadedScenario")
      .def_static("from_yaml", &from_yaml, py::arg("text"), py::arg("source") = "<string>", py::arg("base_dir") = ".")
      .def_static("from_file", &from_file, py::arg("path"))
      .def_property_readonly("name", [](const Scenario& s) { return s->scenario.name; })
      .def_property_readonly("source", [](const Scenario& s) { return s->source; })
      .def_property_readonly("epoch", [](const Scenario& s) { return s->scenario.epoch; })
      .def_property_readonly("controller", [](const Scenario& s) { return s->controller->name(); })
      .def_property(
          "duration_s", [](const Scenario& s) { return s->scenario.duration_s; },
          [](const Scenario& s, double v) {
            if (!std::isfinite(v) || v <= 0.0) throw Error("duration_s " + format_number(v) + ": must be positive and finite");
            s->scenario.duration_s = v;
          })
      .def_property(
          "output_step_s", [](const Scenario& s) { return s->scenario.output_step_s; },
          [](const Scenario& s, double v) {
            if (!std::isfinite(v) || v <= 0.0)
              throw Error("output_step_s " + format_number(v) + ": must be positive and finite");
            s->scenario.output_step_s = v;
          })
      .def_property_readonly("r0_eci_m", [](const Scenario& s) { return to_array(s->scenario.orbit0.r_eci_m); })
      .def_property_readonly("v0_eci_mps", [](const Scenario& s) { return to_array(s->scenario.orbit0.v_eci_mps); })
      .def_property_readonly("q_bo0", [](const Scenario& s) { return to_array(s->scenario.q_bo0.coeffs()); })
      .def_property_readonly("inertia_kgm2", [](const Scenario& s) { return to_array(s->scenario.spacecraft.inertia.matrix()); })
      .def("copy", [](const Scenario& s) {
        // a scenario of its own (the controller cloned), to change without touching s
        auto c = std::make_shared<io::LoadedScenario>();
        c->scenario = s->scenario;
        c->controller = s->controller->clone();
        c->design = s->design;
        c->source = s->source;
        return c;
      });
  m.def("simulate", &simulate, py::arg("scenario"), py::arg("model") = "nonlinear");
  m.def("design", &design, py::arg("scenario"), py::arg("floquet_orbits") = 1);
  m.def("floquet", &floquet, py::arg("scenario"), py::arg("orbits") = 1, py::arg("method") = "rk4");
  m.def("optimize", &optimize, py::arg("scenario"), py::arg("method") = "nelder-mead", py::arg("max_evaluations") = 2000,
        py::arg("orbits") = 1, py::arg("peak_moment_limit_Am2") = std::nan(""), py::arg("constraint_orbits") = 5,
        py::arg("gains") = "full");
  m.def("robustness", &robustness, py::arg("scenario"), py::arg("resolution_deg") = 2.0, py::arg("min_angle_deg") = 5.0,
        py::arg("max_angle_deg") = 180.0, py::arg("threshold_deg") = 0.0, py::arg("threads") = 2,
        py::arg("scenario_rate") = false);
}

}  // namespace magadcs::python
