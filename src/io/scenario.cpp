#include "magadcs/io/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include "magadcs/design/design.hpp"
#include "magadcs/error.hpp"
#include "magadcs/field/loaders.hpp"
#include "magadcs/io/dispersions.hpp"
#include "magadcs/orbit/elements.hpp"
#include "magadcs/orbit/tle.hpp"
#include "magadcs/sim/rules.hpp"
#include "magadcs/sim/simulator.hpp"
#include "scenario_sections.hpp"
#include "yaml_reader.hpp"

namespace magadcs::io {
namespace {

using detail::kDeg;
using detail::Reader;

// Every mapping of the document: its keys are plain names (a list or mapping as a key is an
// error), each given once. yaml-cpp keeps both entries of a repeated key and answers lookups with
// the first, so the second (perhaps invalid) value would never be read. A node reached again
// through an alias is not walked again (an alias bomb stays linear).
void check_keys(const YAML::Node& n, const std::string& source, const std::string& path,
                std::set<int>& seen) {
  if (!n.IsMap() && !n.IsSequence()) return;
  if (!seen.insert(n.Mark().pos).second) return;
  if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i)
      check_keys(n[i], source, path + "[" + std::to_string(i) + "]", seen);
    return;
  }
  std::map<std::string, int> first_line;
  for (const auto& kv : n) {
    const int line = kv.first.Mark().line + 1;
    const std::string at = source + ":" + std::to_string(line) + ": ";
    if (!kv.first.IsScalar()) {
      throw Error(at + (path.empty() ? "(top level)" : path) + ": a key must be a plain name, not a " +
                  (kv.first.IsSequence() ? "list" : "mapping"));
    }
    const std::string key = path.empty() ? kv.first.Scalar() : path + "." + kv.first.Scalar();
    const auto [it, fresh] = first_line.emplace(kv.first.Scalar(), line);
    if (!fresh) {
      throw Error(at + key + ": given twice, on line " + std::to_string(it->second) + " and on line " +
                  std::to_string(line) + " (the second would be ignored): give it once");
    }
    check_keys(kv.second, source, key, seen);
  }
}

}  // namespace

YAML::Node detail::parse_yaml(const std::string& text, const std::string& source, const std::string& what) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw Error(source + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull()) throw Error(source + ": the " + what + " file is empty");
  std::set<int> seen;
  check_keys(root, source, "", seen);
  return root;
}

namespace {
using detail::check_gain_table;
using detail::child;
using detail::has_type;
using detail::law_node;
using detail::parse_yaml;
using detail::read_controller;
using detail::read_environment;
using detail::read_hardware;
using detail::read_laws;
using detail::read_surface;
using detail::read_tle;

// The node of a dotted key path ("hardware.torquers.blanking_s"), empty where the file does not
// give it. (Never assigns one YAML::Node to another: yaml-cpp's assignment rewrites the node
// assigned to, in the document.)
std::optional<YAML::Node> node_at(const YAML::Node& n, const std::string& path) {
  if (!n.IsMap()) return std::nullopt;
  const std::size_t dot = path.find('.');
  const YAML::Node c = n[path.substr(0, dot)];
  if (!c.IsDefined()) return std::nullopt;
  if (dot == std::string::npos) return c;
  return node_at(c, path.substr(dot + 1));
}

// A broken rule (sim/rules.hpp) at the first of its keys that the file gives, else at the
// section nearest to its first key that the file has.
[[noreturn]] void fail_rule(const Reader& rd, const YAML::Node& root, const sim::RuleViolation& v) {
  for (const std::string& k : v.keys)
    if (const auto n = node_at(root, k)) rd.fail(*n, k, v.message);
  std::string k = v.keys.front();
  for (std::size_t dot = k.rfind('.'); dot != std::string::npos; dot = k.rfind('.')) {
    k.resize(dot);
    if (const auto n = node_at(root, k)) rd.fail(*n, v.keys.front(), v.message);
  }
  rd.fail(root, v.keys.front(), v.message);
}

// A quaternion [q1, q2, q3, q4] of components up to 1e6, not zero, normalised.
Quaternion unit_quaternion(const Reader& rd, const YAML::Node& n, const std::string& path) {
  const Eigen::Vector4d q = rd.vector(n, path, 4);
  if (q.cwiseAbs().maxCoeff() > 1e6)
    rd.fail(n, path,
            "a component of " + format_number(q.cwiseAbs().maxCoeff(), 6) +
                ": give a unit quaternion [q1, q2, q3, q4] (it is normalised; components up to 1e6)");
  if (!(q.norm() > 1e-12)) rd.fail(n, path, "the quaternion is zero");
  return Quaternion(q).normalized();
}

// What every section's reader is given.
struct Context {
  const Reader& rd;
  const YAML::Node& root;
  const std::string& source;
  const std::string& base_dir;
  const ParseOptions& options;
};

// spacecraft: inertia, residual dipole, moment limits, surface
void read_spacecraft(const Context& cx, ScenarioConfig& out) {
  const Reader& rd = cx.rd;
  const YAML::Node& root = cx.root;
  const std::string& source = cx.source;
  sim::Scenario& sc = out.scenario;
  const YAML::Node s = rd.required(root, "", "spacecraft");
  rd.keys(s, "spacecraft",
          {"inertia_kgm2", "residual_dipole_Am2", "max_moment_Am2", "keep_moment_direction", "surface"});
  const YAML::Node in = rd.required(s, "spacecraft", "inertia_kgm2");
  try {
    sc.spacecraft.inertia = Inertia(rd.mat3(in, "spacecraft.inertia_kgm2"), "spacecraft.inertia_kgm2");
  } catch (const Error& err) {
    if (std::string(err.what()).rfind(source, 0) == 0) throw;
    rd.fail(in, "spacecraft.inertia_kgm2", err.what());
  }
  // a number no spacecraft has passes the checks above and fails the run as "diverged"
  const double I_max = sc.spacecraft.inertia.matrix().cwiseAbs().maxCoeff();
  if (!(I_max >= 1e-9 && I_max <= 1e12))
    rd.fail(in, "spacecraft.inertia_kgm2",
            "a moment of " + format_number(I_max, 6) +
                " kg m^2 is outside 1e-9..1e12 kg m^2, the range of any spacecraft (check the unit: kg m^2)");
  if (s["residual_dipole_Am2"].IsDefined()) {
    sc.spacecraft.residual_dipole_Am2 = rd.vec3(s["residual_dipole_Am2"], "spacecraft.residual_dipole_Am2");
  }
  if (s["max_moment_Am2"].IsDefined()) {
    const YAML::Node m = s["max_moment_Am2"];
    sc.spacecraft.limits.max_Am2 =
        m.IsScalar() ? Eigen::Vector3d::Constant(rd.positive(m, "spacecraft.max_moment_Am2"))
                     : rd.vec3(m, "spacecraft.max_moment_Am2");
    for (int i = 0; i < 3; ++i) {
      if (!(sc.spacecraft.limits.max_Am2[i] > 0.0))
        rd.fail(m, "spacecraft.max_moment_Am2", "limits must be positive");
    }
  }
  if (s["keep_moment_direction"].IsDefined()) {
    sc.spacecraft.limits.keep_direction =
        rd.boolean(s["keep_moment_direction"], "spacecraft.keep_moment_direction");
  }
  if (s["surface"].IsDefined()) sc.spacecraft.plates = read_surface(rd, s["surface"]);
}

// orbit: elements, state or a TLE, J2, the propagation
void read_orbit(const Context& cx, ScenarioConfig& out) {
  const Reader& rd = cx.rd;
  const YAML::Node& root = cx.root;
  const std::string& source = cx.source;
  const std::string& base_dir = cx.base_dir;
  sim::Scenario& sc = out.scenario;
  const YAML::Node o = rd.required(root, "", "orbit");
  rd.keys(o, "orbit", {"elements", "state", "tle", "tle_node_step_s", "j2", "propagation"});
  if (o["j2"].IsDefined()) sc.j2 = rd.boolean(o["j2"], "orbit.j2");
  if (o["propagation"].IsDefined()) {
    sc.orbit_propagation =
        rd.choice(o["propagation"], "orbit.propagation", {"numerical", "kepler"}) == "kepler"
            ? sim::OrbitPropagation::kepler
            : sim::OrbitPropagation::numerical;
  }
  const int given = int(o["elements"].IsDefined()) + int(o["state"].IsDefined()) + int(o["tle"].IsDefined());
  if (given != 1) rd.fail(o, "orbit", "give one of elements, state or tle");
  if (o["tle_node_step_s"].IsDefined()) {
    if (!o["tle"].IsDefined()) rd.fail(o["tle_node_step_s"], "orbit.tle_node_step_s", "only with orbit.tle");
    sc.tle_node_step_s = rd.positive(o["tle_node_step_s"], "orbit.tle_node_step_s");
    if (sc.tle_node_step_s > 600.0)
      rd.fail(o["tle_node_step_s"], "orbit.tle_node_step_s", "must be at most 600 s");
  }
  if (o["tle"].IsDefined()) {
    if (sc.j2) rd.fail(o["j2"], "orbit.j2", "SGP4 (orbit.tle) includes J2 itself: leave orbit.j2 out");
    if (o["propagation"].IsDefined() && sc.orbit_propagation != sim::OrbitPropagation::numerical)
      rd.fail(o["propagation"], "orbit.propagation",
              "an orbit.tle is propagated by SGP4: leave orbit.propagation out");
    const orbit::Tle tle = read_tle(rd, o["tle"], base_dir);
    try {
      sim::set_tle_orbit(sc, tle);
    } catch (const Error& e) {
      rd.fail(o["tle"], "orbit.tle",
              std::string(e.what()) + " (at the scenario's epoch " + sc.epoch.iso() + ")");
    }
  }
  try {
    if (o["tle"].IsDefined()) {
      // sc.orbit0 is the set's state at the epoch (set_tle_orbit above)
    } else if (o["elements"].IsDefined()) {
      const YAML::Node e = o["elements"];
      rd.keys(e, "orbit.elements", {"a_km", "e", "i_deg", "raan_deg", "argp_deg", "nu_deg"});
      const orbit::Elements el{
          rd.positive(rd.required(e, "orbit.elements", "a_km"), "orbit.elements.a_km") * 1e3,
          rd.number(rd.required(e, "orbit.elements", "e"), "orbit.elements.e"),
          rd.number(rd.required(e, "orbit.elements", "i_deg"), "orbit.elements.i_deg") * kDeg,
          rd.number_or(e, "orbit.elements", "raan_deg", 0.0) * kDeg,
          rd.number_or(e, "orbit.elements", "argp_deg", 0.0) * kDeg,
          rd.number_or(e, "orbit.elements", "nu_deg", 0.0) * kDeg};
      try {
        orbit::validate(el);
      } catch (const Error& err) {
        rd.fail(e, "orbit.elements", err.what());
      }
      sc.orbit0 = orbit::to_state(el);
      // the orbit's elements give the period and apogee of the checks below: a state whose
      // norms overflow failed there as "orbit state: ..." without the file and the line
      try {
        (void)orbit::to_elements(sc.orbit0, sc.mu);
      } catch (const Error& err) {
        rd.fail(e, "orbit.elements",
                "a_km " + format_number(el.a_m / 1e3, 6) + " km is too large to compute with: " + err.what());
      }
    } else {
      const YAML::Node s = o["state"];
      rd.keys(s, "orbit.state", {"r_km", "v_kmps"});
      sc.orbit0 = {rd.vec3(rd.required(s, "orbit.state", "r_km"), "orbit.state.r_km") * 1e3,
                   rd.vec3(rd.required(s, "orbit.state", "v_kmps"), "orbit.state.v_kmps") * 1e3};
      try {
        orbit::validate(sc.orbit0);
        (void)orbit::to_elements(sc.orbit0, sc.mu);  // an ellipse: the period and apogee of the checks below
      } catch (const Error& err) {
        rd.fail(s, "orbit.state", err.what());
      }
    }
  } catch (const YAML::Exception& e) {
    throw Error(source + ": orbit: " + e.what());
  }
}

// field: the model (built-in or file), its degree and kind, the Earth's rotation
void read_field(const Context& cx, ScenarioConfig& out) {
  const Reader& rd = cx.rd;
  const YAML::Node& root = cx.root;
  const std::string& source = cx.source;
  const std::string& base_dir = cx.base_dir;
  const ParseOptions& options = cx.options;
  sim::Scenario& sc = out.scenario;
  const YAML::Node f = root["field"];
  std::string model;  // the built-in default only where none is named (it may not exist)
  std::string kind = "spherical_harmonic";
  if (f.IsDefined()) {
    rd.keys(f, "field", {"model", "degree", "kind", "extrapolate", "earth_rotation"});
    if (f["model"].IsDefined()) {
      model = rd.text(f["model"], "field.model");
      if (model.empty()) rd.fail(f["model"], "field.model", "is empty (a built-in name or a file)");
    }
    if (f["kind"].IsDefined()) {
      kind = rd.choice(f["kind"], "field.kind", {"spherical_harmonic", "tilted_dipole", "axial_dipole"});
    }
    if (f["degree"].IsDefined()) {
      const double d = rd.number(f["degree"], "field.degree");
      if (d < 1 || d != std::floor(d)) rd.fail(f["degree"], "field.degree", "must be a whole number >= 1");
      sc.field.options.degree = static_cast<int>(d);
    }
    if (f["extrapolate"].IsDefined())
      sc.field.options.extrapolate = rd.boolean(f["extrapolate"], "field.extrapolate");
    if (f["earth_rotation"].IsDefined()) {
      const YAML::Node er = f["earth_rotation"];
      rd.keys(er, "field.earth_rotation", {"angle_at_epoch_deg", "rate_radps"});
      if (er["angle_at_epoch_deg"].IsDefined()) {
        sc.field.theta_g0_rad =
            rd.number(er["angle_at_epoch_deg"], "field.earth_rotation.angle_at_epoch_deg") * kDeg;
      }
      sc.field.earth_rate_radps =
          rd.number_or(er, "field.earth_rotation", "rate_radps", sc.field.earth_rate_radps);
    }
  }
  if (model.empty()) {
    try {
      model = field::default_model_name(sc.epoch.decimal_year());
    } catch (const Error& err) {
      rd.fail(root["epoch"], "field.model", std::string("not given, and ") + err.what());
    }
  }
  std::string path = model;
  if (model.find('/') != std::string::npos || model.find('.') != std::string::npos) {
    const std::filesystem::path p(model);
    if (p.is_relative()) path = (std::filesystem::path(base_dir) / p).string();
  }
  try {
    std::shared_ptr<const field::FieldModel> m =
        options.field_model ? options.field_model
                            : std::make_shared<const field::FieldModel>(field::load_model(path));
    if (sc.field.options.degree > m->degree()) {
      rd.fail(f["degree"], "field.degree",
              "exceeds the degree " + std::to_string(m->degree()) + " of " + m->name());
    }
    m->check(sc.epoch.decimal_year(), m->reference_radius_m() * 1.1, sc.field.options);
    if (kind == "tilted_dipole") {
      sc.field.dipole = field::DipoleField::tilted(*m, sc.epoch.decimal_year(), sc.field.options);
    } else if (kind == "axial_dipole") {
      sc.field.dipole = field::DipoleField::axial(*m, sc.epoch.decimal_year(), sc.field.options);
    }
    sc.field.model = std::move(m);
  } catch (const Error& err) {
    if (std::string(err.what()).rfind(source, 0) == 0) throw;
    rd.fail(f.IsDefined() ? f : root, "field", err.what());
  }
}

// attitude: the initial attitude and rate, the target
void read_attitude(const Context& cx, ScenarioConfig& out) {
  const Reader& rd = cx.rd;
  const YAML::Node& root = cx.root;
  sim::Scenario& sc = out.scenario;
  const YAML::Node a = root["attitude"];
  if (a.IsDefined()) {
    rd.keys(a, "attitude", {"q_bo", "w_radps", "w_degps", "w_frame", "target_q_bo"});
    if (a["target_q_bo"].IsDefined()) {
      sc.q_bo_target = unit_quaternion(rd, a["target_q_bo"], "attitude.target_q_bo");
      try {
        (void)sim::equilibrium(sc);
      } catch (const Error& e) {
        rd.fail(a["target_q_bo"], "attitude.target_q_bo", e.what());
      }
    }
    if (a["q_bo"].IsDefined()) sc.q_bo0 = unit_quaternion(rd, a["q_bo"], "attitude.q_bo");
    if (a["w_radps"].IsDefined() && a["w_degps"].IsDefined()) {
      rd.fail(a["w_degps"], "attitude.w_degps", "give the initial rate once, as w_radps or w_degps");
    }
    if (a["w_radps"].IsDefined()) sc.w0_radps = rd.vec3(a["w_radps"], "attitude.w_radps");
    if (a["w_degps"].IsDefined()) sc.w0_radps = rd.vec3(a["w_degps"], "attitude.w_degps") * kDeg;
    if (a["w_frame"].IsDefined()) {
      sc.w0_frame =
          rd.choice(a["w_frame"], "attitude.w_frame", {"body_orbit", "body_inertial"}) == "body_orbit"
              ? sim::RateFrame::body_orbit
              : sim::RateFrame::body_inertial;
    }
  }
}

// the linear law's section: controller, or modes.pointing
void read_linear_law(const Context& cx, ScenarioConfig& out) {
  const Reader& rd = cx.rd;
  const YAML::Node& root = cx.root;
  const YAML::Node modes = root["modes"];
  if (modes.IsDefined()) {
    if (root["controller"].IsDefined())
      rd.fail(root["controller"], "controller",
              "modes are given: the laws are modes.detumble and modes.pointing");
    rd.keys(modes, "modes",
            {"detumble", "capture", "pointing", "to_capture", "to_pointing", "back_to_capture", "to_detumble",
             "max_mode_changes", "rate", "start", "sample_period_s"});
    const YAML::Node pt = rd.required(modes, "modes", "pointing");
    if (pt.IsMap() && pt["sample_period_s"].IsDefined())
      rd.fail(pt["sample_period_s"], "modes.pointing.sample_period_s",
              "the laws run at modes.sample_period_s");
    if (has_type(pt, {"bdot", "none"}))
      rd.fail(pt["type"], "modes.pointing.type", "the pointing law is pd, lqr or periodic_lqr");
    out.design = read_controller(rd, pt, "modes.pointing");
    out.design.sample_period_s =
        rd.positive(rd.required(modes, "modes", "sample_period_s"), "modes.sample_period_s");
  } else {
    out.design = read_controller(rd, root["controller"]);
  }
}

// integrator, gravity_gradient, the duration, the output step and settling
void read_run(const Context& cx, ScenarioConfig& out) {
  const Reader& rd = cx.rd;
  const YAML::Node& root = cx.root;
  sim::Scenario& sc = out.scenario;
  // integrator
  if (root["integrator"].IsDefined()) {
    const YAML::Node in = root["integrator"];
    rd.keys(in, "integrator", {"method", "step_s", "rtol", "atol", "max_step_s"});
    if (in["method"].IsDefined()) {
      const std::string m = rd.choice(in["method"], "integrator.method", {"rk4", "dopri5", "rkf78"});
      sc.integrator.method = m == "rk4"      ? sim::Integrator::rk4
                             : m == "dopri5" ? sim::Integrator::dopri5
                                             : sim::Integrator::rkf78;
    }
    if (in["step_s"].IsDefined()) sc.integrator.step_s = rd.positive(in["step_s"], "integrator.step_s");
    if (in["rtol"].IsDefined()) sc.integrator.rtol = rd.positive(in["rtol"], "integrator.rtol");
    if (in["atol"].IsDefined()) sc.integrator.atol = rd.positive(in["atol"], "integrator.atol");
    if (in["max_step_s"].IsDefined())
      sc.integrator.max_step_s = rd.positive(in["max_step_s"], "integrator.max_step_s");
  }
  if (root["gravity_gradient"].IsDefined())
    sc.gravity_gradient = rd.boolean(root["gravity_gradient"], "gravity_gradient");
  // run
  if (root["duration_s"].IsDefined() == root["duration_orbits"].IsDefined()) {
    rd.fail(root, "duration_s", "give either duration_s or duration_orbits");
  }
  sc.duration_s = root["duration_s"].IsDefined() ? rd.positive(root["duration_s"], "duration_s")
                                                 : rd.positive(root["duration_orbits"], "duration_orbits") *
                                                       orbit::period_s(sc.orbit0, sc.mu);
  if (root["output_step_s"].IsDefined())
    sc.output_step_s = rd.positive(root["output_step_s"], "output_step_s");
  if (root["settling"].IsDefined()) {
    const YAML::Node s = root["settling"];
    rd.keys(s, "settling", {"angle_deg", "rate_degps", "hold_s", "stop"});
    sc.settling.angle_rad = rd.positive(rd.required(s, "settling", "angle_deg"), "settling.angle_deg") * kDeg;
    if (s["rate_degps"].IsDefined())
      sc.settling.rate_radps = rd.positive(s["rate_degps"], "settling.rate_degps") * kDeg;
    sc.settling.hold_s = rd.number_or(s, "settling", "hold_s", 0.0);
    if (sc.settling.hold_s < 0.0) rd.fail(s["hold_s"], "settling.hold_s", "must be >= 0");
    if (s["stop"].IsDefined()) sc.settling.stop = rd.boolean(s["stop"], "settling.stop");
  }
}

// the thesis's design conventions (thesis-errata item 6): applied to the field here so that
// design and simulation see the same field
void read_conventions(const Context& cx, ScenarioConfig& out) {
  const Reader& rd = cx.rd;
  const YAML::Node& root = cx.root;
  sim::Scenario& sc = out.scenario;
  if (root["conventions"].IsDefined()) {
    const YAML::Node c = root["conventions"];
    if (rd.choice(c, "conventions", {"physical", "thesis"}) == "thesis") {
      out.design.conventions = control::Conventions::thesis;
      const auto [ctl, ck] = law_node(root);
      if (child(ctl, "R").IsDefined() && !out.design.R.isIdentity(0.0))
        rd.fail(ctl["R"], ck + ".R", "conventions: thesis uses R = identity (thesis-errata item 6)");
      if (child(ctl, "orbits").IsDefined() && out.design.orbits != 1)
        rd.fail(ctl["orbits"], ck + ".orbits",
                "conventions: thesis averages over one orbit (thesis-errata item 6)");
      if (out.design.form != control::StateForm::quaternion)
        rd.fail(child(ctl, "form"), ck + ".form",
                "conventions: thesis designs on the quaternion form (eq. 5.21)");
      try {
        sc = control::apply_thesis_conventions(sc);
      } catch (const Error& e) {
        rd.fail(c, "conventions", e.what());
      }
    }
  }
}

// The byte at i of s as "0xFF at byte 3" (1-based), for the name's messages.
std::string byte_at(const std::string& s, std::size_t i) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%02X at byte %zu", static_cast<unsigned char>(s[i]), i + 1);
  return buf;
}

// What is wrong with a scenario name ("" when nothing): quoted only once it is known to be
// short, printable UTF-8.
std::string name_problem(const std::string& name) {
  if (name.empty()) return "is empty";
  if (name.size() > kMaxNameBytes)
    return "is " + std::to_string(name.size()) + " bytes long, more than the limit of " +
           std::to_string(kMaxNameBytes) + ": give a shorter name";
  for (std::size_t i = 0; i < name.size();) {
    const auto c = static_cast<unsigned char>(name[i]);
    // the length of the UTF-8 sequence c starts and the range of its second byte (no overlong
    // forms, no surrogates, nothing above U+10FFFF)
    std::size_t len = 1;
    unsigned char lo = 0x80, hi = 0xBF;
    if (c < 0x80) {
      if (c < 0x20 || c == 0x7F) return "has a control character, " + byte_at(name, i);
    } else if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return "is not valid UTF-8, " + byte_at(name, i);
    }
    for (std::size_t k = 1; k < len; ++k) {
      const std::size_t j = i + k;
      if (j >= name.size()) return "is not valid UTF-8, a sequence cut short at the end";
      const auto b = static_cast<unsigned char>(name[j]);
      if (b < (k == 1 ? lo : 0x80) || b > (k == 1 ? hi : 0xBF))
        return "is not valid UTF-8, " + byte_at(name, j);
    }
    i += len;
  }
  if (name.find_first_of("/\\") != std::string::npos)
    return "'" + name + "' has a path separator (/ or \\): give a name, not a path";
  if (name.front() == '.')
    return "'" + name + "' starts with '.' (\"..\" is a folder of its own): give a name";
  return "";
}

}  // namespace

void check_scenario_name(const std::string& name) {
  const std::string why = name_problem(name);
  if (!why.empty()) throw Error("name: " + why);
}
ScenarioConfig read_scenario(const std::string& text, const std::string& source, const std::string& base_dir,
                             const ParseOptions& options) {
  const YAML::Node root = parse_yaml(text, source, "scenario");
  // the campaign's section: checked here so that a scenario file with a bad one fails in every
  // command, not only in magadcs campaign (the nominal run ignores it)
  if (root.IsMap() && root["dispersions"].IsDefined()) (void)detail::parse_dispersions(root, source);
  return detail::parse_scenario_root(root, source, base_dir, options);
}

ScenarioConfig detail::parse_scenario_root(const YAML::Node& root, const std::string& source,
                                           const std::string& base_dir, const ParseOptions& options) {
  const Reader rd(source);
  rd.keys(root, "",
          {"name", "epoch", "spacecraft", "orbit", "field", "attitude", "controller", "integrator",
           "duration_s", "duration_orbits", "output_step_s", "settling", "gravity_gradient", "conventions",
           "environment", "hardware", "modes", "seed", "dispersions"});
  ScenarioConfig out;
  out.source = source;
  sim::Scenario& sc = out.scenario;
  if (root["name"].IsDefined()) {
    sc.name = rd.text(root["name"], "name");
    const std::string why = name_problem(sc.name);
    if (!why.empty()) rd.fail(root["name"], "name", why);
  }
  {
    const YAML::Node e = rd.required(root, "", "epoch");
    try {
      sc.epoch = Epoch::parse(rd.text(e, "epoch"));
      if (options.epoch_offset_s != 0.0) sc.epoch = sc.epoch.plus_seconds(options.epoch_offset_s);
    } catch (const Error& err) {
      rd.fail(e, "epoch", err.what());
    }
  }
  const Context cx{rd, root, source, base_dir, options};
  read_spacecraft(cx, out);
  if (root["environment"].IsDefined()) sc.environment = read_environment(rd, root["environment"]);
  read_orbit(cx, out);
  read_field(cx, out);
  read_attitude(cx, out);
  read_linear_law(cx, out);
  if (root["seed"].IsDefined()) {
    const YAML::Node sd = root["seed"];
    const double v = rd.number(sd, "seed");
    if (!(v >= 0.0 && v == std::floor(v) && v < 9007199254740992.0))
      rd.fail(sd, "seed", "must be a whole number 0 .. 2^53 - 1 (the run's random numbers come from it)");
    sc.seed = static_cast<std::uint64_t>(v);
  }
  if (root["hardware"].IsDefined()) sc.hardware = read_hardware(rd, root["hardware"], sc, base_dir);
  read_run(cx, out);
  read_conventions(cx, out);
  read_laws(rd, root, out);
  // every rule between keys (sim/rules.hpp), with the line of the key to change, before the design
  const std::string period_key =
      root["modes"].IsDefined() ? "modes.sample_period_s" : "controller.sample_period_s";
  if (const auto v = sim::first_violation(sc, out.laws.sample_period_s, period_key)) fail_rule(rd, root, *v);
  check_gain_table(rd, root, sc, out.design);
  return out;
}

control::Requirements parse_requirements(const std::string& text, const std::string& source) {
  const YAML::Node root = parse_yaml(text, source, "requirements");
  const Reader rd(source);
  rd.keys(root, "", {"settle", "peak_moment_Am2", "mean_power", "floquet_radius_max"});
  control::Requirements r;
  const auto per_axis = [&](const YAML::Node& n, const std::string& path) -> Eigen::Vector3d {
    if (n.IsSequence()) {
      const Eigen::Vector3d v = rd.vec3(n, path);
      for (int i = 0; i < 3; ++i)
        if (!(v[i] > 0.0)) rd.fail(n, path, "must be positive on every axis");
      return v;
    }
    return Eigen::Vector3d::Constant(rd.positive(n, path));
  };
  if (root["settle"].IsDefined()) {
    const YAML::Node s = root["settle"];
    rd.keys(s, "settle", {"within_orbits", "within_s", "to_deg"});
    if (s["within_orbits"].IsDefined() && s["within_s"].IsDefined())
      rd.fail(s["within_s"], "settle.within_s",
              "settle.within_orbits is given too: the two contradict each other unless equal, give one");
    if (s["within_orbits"].IsDefined()) {
      r.settle_orbits = rd.positive(s["within_orbits"], "settle.within_orbits");
      if (*r.settle_orbits > 1000.0)
        rd.fail(s["within_orbits"], "settle.within_orbits", "must be at most 1000");
    } else if (s["within_s"].IsDefined()) {
      r.settle_s = rd.positive(s["within_s"], "settle.within_s");
    } else {
      rd.fail(s, "settle", "needs within_orbits or within_s");
    }
    const double deg = rd.positive(rd.required(s, "settle", "to_deg"), "settle.to_deg");
    if (!(deg < 180.0)) rd.fail(s["to_deg"], "settle.to_deg", "must be below 180");
    r.settle_angle_rad = deg * kDeg;
  }
  if (root["peak_moment_Am2"].IsDefined())
    r.peak_moment_Am2 = per_axis(root["peak_moment_Am2"], "peak_moment_Am2");
  if (root["mean_power"].IsDefined()) {
    const YAML::Node p = root["mean_power"];
    rd.keys(p, "mean_power", {"max_W", "W_per_Am2_squared"});
    r.mean_power_W = rd.positive(rd.required(p, "mean_power", "max_W"), "mean_power.max_W");
    r.power_W_per_Am2sq =
        per_axis(rd.required(p, "mean_power", "W_per_Am2_squared"), "mean_power.W_per_Am2_squared");
  }
  if (root["floquet_radius_max"].IsDefined()) {
    const double rho = rd.positive(root["floquet_radius_max"], "floquet_radius_max");
    if (!(rho < 1.0))
      rd.fail(root["floquet_radius_max"], "floquet_radius_max",
              "must be below 1 (a margin inside the unit circle)");
    r.floquet_radius_max = rho;
  }
  try {
    control::validate(r);
  } catch (const Error& e) {
    rd.fail(root, "(top level)", e.what());
  }
  return r;
}

control::Requirements load_requirements(const std::string& path) {
  if (std::filesystem::is_directory(path)) throw Error(path + ": is a folder, not a requirements file");
  std::ifstream f(path);
  if (!f) throw Error(path + ": cannot open the requirements file");
  std::stringstream ss;
  ss << f.rdbuf();
  return parse_requirements(ss.str(), path);
}

ScenarioConfig read_scenario_file(const std::string& path) {
  if (std::filesystem::is_directory(path)) throw Error(path + ": is a folder, not a scenario file");
  std::ifstream f(path);
  if (!f) throw Error(path + ": cannot open the scenario file");
  std::stringstream ss;
  ss << f.rdbuf();
  return read_scenario(ss.str(), path, std::filesystem::path(path).parent_path().string());
}

}  // namespace magadcs::io
