#include "magadcs/io/design_json.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <vector>

#include "magadcs/io/json_matrix.hpp"

namespace magadcs::io {
namespace {

using nlohmann::json;

constexpr double kDeg = std::numbers::pi / 180.0;

template <class V>
json complex_json(const V& v) {
  json out = json::array();
  for (int i = 0; i < v.size(); ++i) out.push_back({{"re", v[i].real()}, {"im", v[i].imag()}, {"abs", std::abs(v[i])}});
  return out;
}

json floquet_doc(const control::FloquetResult& f) {
  return {{"span_s", f.span_s},
          {"steps", f.steps},
          {"multipliers", complex_json(f.multipliers)},
          {"spectral_radius", f.spectral_radius},
          {"stable", f.stable},
          {"trace_integral", f.trace_integral},
          {"liouville_rel_error", f.liouville_rel_error}};
}

// what both searches report: their cost and Floquet analysis at the start and the result
template <class R>
void search_json(json& j, const R& r) {
  j["cost"] = r.cost;
  j["cost0"] = r.cost0;
  j["floquet"] = floquet_doc(r.floquet);
  j["floquet0"] = floquet_doc(r.floquet0);
  j["evaluations"] = r.evaluations;
  j["stop_reason"] = r.stop_reason;
}

}  // namespace

std::string floquet_json(const control::FloquetResult& f) { return floquet_doc(f).dump(2); }

std::string design_json(const ScenarioConfig& ls, const control::Design& d,
                        const std::optional<control::FloquetResult>& over_orbits) {
  const control::DesignSpec& s = ls.design;
  json j;
  j["scenario"] = ls.scenario.name;
  j["conventions"] = s.conventions == control::Conventions::thesis ? "thesis" : "physical";
  j["controller"] = s.kind == control::LawKind::none   ? "none"
                    : s.kind == control::LawKind::pd   ? "pd"
                    : s.kind == control::LawKind::lqr  ? "lqr"
                                                       : "periodic_lqr";
  j["form"] = s.form == control::StateForm::quaternion ? "quaternion" : "euler";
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
  j["floquet"] = floquet_doc(d.floquet);
  j["verdict"] = d.floquet.stable ? "stable" : "unstable";
  if (over_orbits) {
    j["floquet_5_orbits"] = floquet_doc(*over_orbits);
    j["verdict_5_orbits"] = over_orbits->stable ? "stable" : "unstable";
  }
  return j.dump(2);
}

std::string optimize_json(const ScenarioConfig& ls, const control::ScenarioOptimizeOptions& opt,
                          const control::ScenarioOptimizeResult& res) {
  json j;
  j["scenario"] = ls.scenario.name;
  if (res.pd) {
    const control::PdOptimizeResult& r = *res.pd;
    j["kind"] = "pd";
    j["gains"] = opt.full_gains ? "full" : "diagonal";
    j["Kp"] = matrix_json(r.Kp);
    j["Kd"] = matrix_json(r.Kd);
    j["Kp0"] = matrix_json(r.Kp0);
    j["Kd0"] = matrix_json(r.Kd0);
    search_json(j, r);
    return j.dump(2);
  }
  const control::QOptimizeResult& r = *res.lqr;
  const bool constrained = !std::isnan(opt.peak_moment_limit_Am2);
  j["kind"] = "lqr";
  j["method"] = constrained ? "cobyla" : opt.method;
  j["q_diag"] = std::vector<double>(r.q_diag.data(), r.q_diag.data() + 6);
  j["q0_diag"] = std::vector<double>(r.q0_diag.data(), r.q0_diag.data() + 6);
  j["K"] = matrix_json(r.K);
  j["K0"] = matrix_json(r.K0);
  search_json(j, r);
  j["iterations"] = r.iterations;
  if (constrained) {
    j["peak_moment_limit_Am2"] = opt.peak_moment_limit_Am2;
    j["constraint"] = r.constraint;
    j["constraint0"] = r.constraint0;
  }
  return j.dump(2);
}

std::string robustness_json(const ScenarioConfig& ls, const std::string& controller,
                            const control::RobustnessOptions& o,
                            const RobustnessRequest& given, const control::RobustnessResult& r) {
  const auto deg_or_null = [](double x) { return std::isfinite(x) ? json(x / kDeg) : json(nullptr); };
  json j;
  j["scenario"] = ls.scenario.name;
  j["controller"] = controller;
  j["duration_s"] = ls.scenario.duration_s;
  j["threshold_deg"] = r.threshold_rad / kDeg;
  j["resolution_deg"] = given.resolution_deg;
  j["min_angle_deg"] = given.min_angle_deg;
  j["max_angle_deg"] = given.max_angle_deg;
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

}  // namespace magadcs::io
