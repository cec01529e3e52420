// magadcs._core: scenarios (io/scenario.hpp), the simulation (sim/simulator.hpp, io/results.hpp)
// and the control design (design/*.hpp) as the command line runs them.
//
// The results that the command line writes as JSON come from the same library calls and the same
// writers (io::summary_json for the simulation's summary; io/design_json.hpp for the design,
// Floquet, optimize and robustness documents; design/scenario_optimize.hpp runs optimize's
// search), handed to Python as that text, which the Python layer parses: the numbers are the
// same doubles (python/tests compares them with the command's files).
#include <chrono>
#include <cmath>
#include <complex>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "bind.hpp"
#include "magadcs/design/design.hpp"
#include "magadcs/design/robustness.hpp"
#include "magadcs/design/scenario_optimize.hpp"
#include "magadcs/io/design_json.hpp"
#include "magadcs/io/results.hpp"
#include "magadcs/assemble/assemble.hpp"
#include "magadcs/io/scenario.hpp"

namespace magadcs::python {
namespace {

using Scenario = std::shared_ptr<assemble::LoadedScenario>;

constexpr double kRad2Deg = 180.0 / M_PI;

py::dict floquet_extras(const control::FloquetResult& f) {
  py::dict x;
  x["monodromy"] = to_array(f.monodromy);
  x["step_s"] = f.step_s;
  x["error_estimate"] = f.error_estimate;
  return x;
}

Scenario from_yaml(const std::string& text, const std::string& source, const std::string& base_dir) {
  return std::make_shared<assemble::LoadedScenario>(assemble::parse_scenario(text, source, base_dir));
}
Scenario from_file(const std::string& path) { return std::make_shared<assemble::LoadedScenario>(assemble::load_scenario(path)); }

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
  const bool estimate = !r.history.empty() && r.history.front().estimate.has_value();
  std::string head = io::history_csv_header(estimate);
  if (!head.empty() && head.back() == '\n') head.pop_back();
  py::list names;
  std::stringstream hs(head);
  for (std::string c; std::getline(hs, c, ',');) names.append(c);
  const std::size_t ncol = io::history_columns(estimate);
  if (static_cast<std::size_t>(py::len(names)) != ncol)
    throw Error("internal: the history's header names " + std::to_string(py::len(names)) + " columns, not " +
                std::to_string(ncol));
  const std::size_t n = r.history.size();
  Array h({static_cast<py::ssize_t>(ncol), static_cast<py::ssize_t>(n)});
  double* o = h.mutable_data();
  std::vector<double> row(ncol);
  for (std::size_t i = 0; i < n; ++i) {
    io::history_values(r.history[i], row.data());  // the columns of history.csv, in its order and units
    for (std::size_t c = 0; c < ncol; ++c) o[c * n + i] = row[c];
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
  std::string text;
  py::dict x;
  {
    std::optional<control::Design> od;
    std::optional<control::FloquetResult> f5;
    {
      py::gil_scoped_release nogil;
      od.emplace(control::design(ls->scenario, spec));
      f5 = control::multi_orbit_check(*od, spec);  // as the command
      text = io::design_json(*ls, *od, f5);
    }
    const control::Design& d = *od;
    x["floquet"] = floquet_extras(d.floquet);
    if (f5) x["floquet_5_orbits"] = floquet_extras(*f5);
    x["A_lti"] = to_array(d.A_lti);
    x["R_be"] = to_array(d.model.equilibrium().R_be);
  }
  return py::make_tuple(text, x);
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
  return py::make_tuple(io::floquet_json(d->floquet), floquet_extras(d->floquet));
}

// `magadcs optimize` on an LQR scenario with a diagonal Q (unconstrained: Nelder-Mead or the
// eigenvector method; constrained by the peak moment: COBYLA) or on a P-D scenario (its gains):
// the result as JSON (the command writes it as a scenario file instead).
std::string optimize(const Scenario& ls, const std::string& method, int max_evaluations, int orbits,
                     double peak_moment_limit_Am2, int constraint_orbits, const std::string& gains) {
  if (gains != "full" && gains != "diagonal") throw Error("gains '" + gains + "': must be full or diagonal");
  control::ScenarioOptimizeOptions o;
  o.method = method;
  o.max_evaluations = max_evaluations;
  o.orbits = orbits;
  o.peak_moment_limit_Am2 = peak_moment_limit_Am2;
  o.constraint_orbits = constraint_orbits;
  o.full_gains = gains == "full";
  py::gil_scoped_release nogil;
  const control::ScenarioOptimizeResult r = control::optimize_scenario(ls->scenario, ls->design, ls->source, o);
  return io::optimize_json(*ls, o, r);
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
  return io::robustness_json(*ls, ls->controller->name(), o, {resolution_deg, min_angle_deg, max_angle_deg}, r);
}

}  // namespace

void bind_scenario(py::module_& m) {
  py::class_<assemble::LoadedScenario, Scenario>(m, "LoadedScenario")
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
        auto c = std::make_shared<assemble::LoadedScenario>();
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
