#include "magadcs/io/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <set>
#include <span>
#include <sstream>
#include <utility>

#include <Eigen/Eigenvalues>

#include "magadcs/control/bdot.hpp"
#include "magadcs/control/modes.hpp"
#include "magadcs/control/pd.hpp"
#include "magadcs/design/detumble.hpp"
#include "magadcs/design/design.hpp"
#include "magadcs/error.hpp"
#include "magadcs/field/loaders.hpp"
#include "magadcs/orbit/elements.hpp"
#include "magadcs/orbit/tle.hpp"
#include "magadcs/sim/simulator.hpp"
#include "magadcs/io/dispersions.hpp"
#include "yaml_reader.hpp"

namespace magadcs::io {
namespace {

using detail::kDeg;
using detail::Reader;

// A 6x6 matrix as rows, or its diagonal as six numbers.
Eigen::Matrix<double, 6, 6> mat6(const Reader& rd, const YAML::Node& n, const std::string& path) {
  if (n.IsSequence() && n.size() == 6 && n[0].IsScalar()) return rd.vector(n, path, 6).asDiagonal();
  if (!n.IsSequence() || n.size() != 6)
    rd.fail(n, path, "expected a 6x6 matrix (six rows of six numbers) or its diagonal (six numbers)");
  Eigen::Matrix<double, 6, 6> m;
  for (int i = 0; i < 6; ++i)
    m.row(i) = rd.vector(n[static_cast<std::size_t>(i)], path + "[" + std::to_string(i) + "]", 6).transpose();
  return m;
}

// Symmetric (to 1e-12 relative) with eigenvalues >= -1e-12 max|eig| (semi-definite) or > 0.
template <class M>
void check_weight(const Reader& rd, const YAML::Node& n, const std::string& path, const M& W, bool definite) {
  const double scale = std::max(W.cwiseAbs().maxCoeff(), 1e-300);
  if ((W - W.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) rd.fail(n, path, "must be symmetric");
  Eigen::SelfAdjointEigenSolver<M> es(W);
  const double lo = es.eigenvalues().minCoeff();
  if (definite && !(lo > 0.0))
    rd.fail(n, path, "must be positive definite (smallest eigenvalue " + format_number(lo) + ")");
  if (!definite && lo < -1e-12 * scale)
    rd.fail(n, path, "must be positive semi-definite (smallest eigenvalue " + format_number(lo) + ")");
}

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
using detail::parse_yaml;

// spacecraft.surface: a list of plates, or a box {size_m, com_offset_m, cd, specular, diffuse}.
std::vector<env::Plate> read_surface(const Reader& rd, const YAML::Node& n) {
  const std::string path = "spacecraft.surface";
  std::vector<env::Plate> plates;
  const auto optics = [&](const YAML::Node& m, const std::string& p, double& cd, double& spec, double& diff) {
    cd = rd.number_or(m, p, "cd", 2.2);
    spec = rd.number_or(m, p, "specular", 0.0);
    diff = rd.number_or(m, p, "diffuse", 0.0);
  };
  if (n.IsMap()) {
    rd.keys(n, path, {"box"});
    const YAML::Node b = rd.required(n, path, "box");
    const std::string bp = path + ".box";
    rd.keys(b, bp, {"size_m", "com_offset_m", "cd", "specular", "diffuse"});
    const Eigen::Vector3d size = rd.vec3(rd.required(b, bp, "size_m"), bp + ".size_m");
    for (int i = 0; i < 3; ++i)
      if (!(size[i] > 0.0)) rd.fail(b["size_m"], bp + ".size_m", "the box's sides must be positive");
    const Eigen::Vector3d off =
        b["com_offset_m"].IsDefined() ? rd.vec3(b["com_offset_m"], bp + ".com_offset_m") : Eigen::Vector3d::Zero();
    double cd = 0.0, spec = 0.0, diff = 0.0;
    optics(b, bp, cd, spec, diff);
    try {
      plates = env::box_plates(size.x(), size.y(), size.z(), off, cd, spec, diff);
      env::validate_plates(plates);
    } catch (const Error& e) {
      rd.fail(b, bp, e.what());
    }
    return plates;
  }
  if (!n.IsSequence() || n.size() == 0)
    rd.fail(n, path, "expected a list of plates {area_m2, normal, cp_m, cd, specular, diffuse} or {box: ...}");
  for (std::size_t i = 0; i < n.size(); ++i) {
    const YAML::Node m = n[i];
    const std::string pp = path + "[" + std::to_string(i) + "]";
    rd.keys(m, pp, {"area_m2", "normal", "cp_m", "cd", "specular", "diffuse"});
    env::Plate pl;
    pl.area_m2 = rd.positive(rd.required(m, pp, "area_m2"), pp + ".area_m2");
    pl.normal_body = rd.vec3(rd.required(m, pp, "normal"), pp + ".normal");
    if (std::abs(pl.normal_body.norm() - 1.0) > 1e-9)
      rd.fail(m["normal"], pp + ".normal", "must be a unit vector (its norm is " + std::to_string(pl.normal_body.norm()) + ")");
    pl.cp_body_m = rd.vec3(rd.required(m, pp, "cp_m"), pp + ".cp_m");
    optics(m, pp, pl.cd, pl.specular, pl.diffuse);
    try {
      env::validate_plates(std::span<const env::Plate>(&pl, 1));
    } catch (const Error& e) {
      rd.fail(m, pp, e.what());
    }
    plates.push_back(pl);
  }
  return plates;
}

// orbit.tle: the two or three lines of a set (a YAML block scalar), or {file, catalog | name}
// for a TLE file or a CelesTrak OMM file (.csv, .json) that may hold many sets.
orbit::Tle read_tle(const Reader& rd, const YAML::Node& n, const std::string& base_dir) {
  const std::string path = "orbit.tle";
  std::vector<orbit::Tle> sets;
  if (n.IsScalar()) {
    // the block's first line is the one after the key (yaml-cpp marks the scalar's start)
    const int line = n.Mark().line + 1;
    sets = orbit::parse_tle_text(n.Scalar(), rd.source() + ":" + std::to_string(line) + ": " + path);
    if (sets.size() != 1) rd.fail(n, path, "expected one element set, found " + std::to_string(sets.size()));
    return sets.front();
  }
  rd.keys(n, path, {"file", "catalog", "name"});
  std::string file = rd.text(rd.required(n, path, "file"), path + ".file");
  const std::filesystem::path fp(file);
  if (fp.is_relative()) file = (std::filesystem::path(base_dir) / fp).string();
  if (std::filesystem::is_directory(file)) rd.fail(n["file"], path + ".file", "'" + file + "' is a folder, not a file");
  const std::string ext = fp.extension().string();
  sets = ext == ".json" ? orbit::parse_omm_json_file(file)
         : ext == ".csv" ? orbit::parse_omm_csv_file(file)
                         : orbit::parse_tle_file(file);
  std::vector<orbit::Tle> pick;
  if (n["catalog"].IsDefined()) {
    const double c = rd.number(n["catalog"], path + ".catalog");
    for (const auto& t : sets)
      if (t.catalog_number == c) pick.push_back(t);
  } else if (n["name"].IsDefined()) {
    const std::string want = rd.text(n["name"], path + ".name");
    for (const auto& t : sets)
      if (t.name == want) pick.push_back(t);
  } else {
    pick = sets;
  }
  if (pick.empty()) rd.fail(n, path, "no element set in '" + file + "' matches");
  if (pick.size() > 1)
    rd.fail(n, path, std::to_string(pick.size()) + " element sets in '" + file + "' match: choose one with catalog or name");
  return pick.front();
}

// environment: {atmosphere: {model, f107_sfu, cos_exponent, above_top}, srp, eclipses, sun_step_s}
sim::Environment read_environment(const Reader& rd, const YAML::Node& n) {
  sim::Environment env;
  rd.keys(n, "environment", {"atmosphere", "srp", "eclipses", "sun_step_s"});
  env.shadow = sim::ShadowModel::conical;  // with an environment section, eclipses are on unless said
  if (n["atmosphere"].IsDefined()) {
    const YAML::Node a = n["atmosphere"];
    rd.keys(a, "environment.atmosphere", {"model", "f107_sfu", "cos_exponent", "above_top"});
    const std::string m = rd.choice(rd.required(a, "environment.atmosphere", "model"), "environment.atmosphere.model",
                                    {"none", "exponential", "harris-priester"});
    env.atmosphere = m == "none"          ? sim::AtmosphereModel::none
                     : m == "exponential" ? sim::AtmosphereModel::exponential
                                          : sim::AtmosphereModel::harris_priester;
    if (a["f107_sfu"].IsDefined()) {
      if (env.atmosphere != sim::AtmosphereModel::harris_priester)
        rd.fail(a["f107_sfu"], "environment.atmosphere.f107_sfu", "only the harris-priester model takes the solar flux");
      const double f = rd.number(a["f107_sfu"], "environment.atmosphere.f107_sfu");
      if (!(f >= env::HarrisPriester::kMinSolarFlux_sfu && f <= env::HarrisPriester::kMaxSolarFlux_sfu))
        rd.fail(a["f107_sfu"], "environment.atmosphere.f107_sfu", "must be in [65, 275] sfu (the fits' range)");
      env.f107_sfu = f;
    }
    if (a["cos_exponent"].IsDefined()) {
      env.hp_cos_exponent = rd.number(a["cos_exponent"], "environment.atmosphere.cos_exponent");
      if (!(env.hp_cos_exponent >= 1.0 && env.hp_cos_exponent <= 12.0))
        rd.fail(a["cos_exponent"], "environment.atmosphere.cos_exponent", "must be in [1, 12] (2 low inclination, 6 polar)");
    }
    if (a["above_top"].IsDefined()) {
      const std::string t = rd.choice(a["above_top"], "environment.atmosphere.above_top", {"error", "clamp", "zero"});
      env.above_top = t == "error" ? env::AboveTop::error : t == "clamp" ? env::AboveTop::clamp : env::AboveTop::zero;
    }
  }
  if (n["srp"].IsDefined()) env.srp = rd.boolean(n["srp"], "environment.srp");
  if (n["eclipses"].IsDefined()) {
    const std::string e = rd.choice(n["eclipses"], "environment.eclipses", {"none", "cylindrical", "conical"});
    env.shadow = e == "none" ? sim::ShadowModel::none : e == "cylindrical" ? sim::ShadowModel::cylindrical : sim::ShadowModel::conical;
  }
  if (n["sun_step_s"].IsDefined()) {
    env.sun_step_s = rd.positive(n["sun_step_s"], "environment.sun_step_s");
    if (env.sun_step_s > 86400.0) rd.fail(n["sun_step_s"], "environment.sun_step_s", "must be at most 86400 s");
  }
  return env;
}

// Whether n is a mapping whose type is one of `types` (a missing type is none of them: yaml-cpp
// throws InvalidNode for the type of a key a mapping does not have, so it is asked first).
bool has_type(const YAML::Node& n, std::initializer_list<const char*> types) {
  if (!n.IsDefined() || !n.IsMap()) return false;
  const YAML::Node t = n["type"];
  if (!t.IsDefined() || !t.IsScalar()) return false;
  for (const char* x : types)
    if (t.Scalar() == x) return true;
  return false;
}

control::DesignSpec read_controller(const Reader& rd, const YAML::Node& n, const std::string& P = "controller") {
  control::DesignSpec spec;
  if (!n.IsDefined() || n.IsNull()) return spec;
  if (has_type(n, {"bdot"})) return spec;  // read_bdot: no linear design
  rd.keys(n, P,
          {"type", "law", "Kp", "Kd", "Q", "R", "K", "form", "orbits", "sample_period_s", "gain_step_s"});
  const std::string type =
      rd.choice(rd.required(n, P, "type"), (P + ".type"), {"none", "pd", "lqr", "periodic_lqr", "bdot"});  // bdot: read_bdot
  if (type != "periodic_lqr" && n["gain_step_s"].IsDefined())
    rd.fail(n["gain_step_s"], (P + ".gain_step_s"), "used with type periodic_lqr only");
  if (type == "none") {
    for (const char* k : {"law", "Kp", "Kd", "Q", "R", "K"})
      if (n[k].IsDefined()) rd.fail(n[k], P + "." + k, "not used with type none");
    if (n["sample_period_s"].IsDefined())
      rd.fail(n["sample_period_s"], P + ".sample_period_s",
              "type none commands nothing: it has no sample period (the hardware's checks need a law that acts)");
    return spec;
  }
  spec.law = (n["law"].IsDefined() ? rd.choice(n["law"], (P + ".law"), {"projection", "mapping"})
                                   : std::string("mapping")) == "projection"
                 ? control::MomentLaw::projection
                 : control::MomentLaw::mapping;
  spec.sample_period_s = rd.number_or(n, P, "sample_period_s", 0.0);
  if (spec.sample_period_s < 0.0) rd.fail(n["sample_period_s"], (P + ".sample_period_s"), "must be >= 0");
  if (n["form"].IsDefined())
    spec.form = rd.choice(n["form"], (P + ".form"), {"quaternion", "euler"}) == "euler"
                    ? control::StateForm::euler
                    : control::StateForm::quaternion;
  if (n["orbits"].IsDefined()) {
    const double o = rd.number(n["orbits"], (P + ".orbits"));
    if (o < 1 || o != std::floor(o) || o > 1000) rd.fail(n["orbits"], (P + ".orbits"), "must be a whole number 1..1000");
    spec.orbits = static_cast<int>(o);
  }
  if (type == "pd") {
    spec.kind = control::LawKind::pd;
    for (const char* k : {"Q", "R", "K"})
      if (n[k].IsDefined()) rd.fail(n[k], P + "." + k, "not used with type pd (LQR only)");
    spec.Kp = rd.mat3(rd.required(n, P, "Kp"), (P + ".Kp"));
    spec.Kd = rd.mat3(rd.required(n, P, "Kd"), (P + ".Kd"));
    return spec;
  }
  spec.kind = type == "periodic_lqr" ? control::LawKind::periodic_lqr : control::LawKind::lqr;
  for (const char* k : {"Kp", "Kd"})
    if (n[k].IsDefined()) rd.fail(n[k], P + "." + k, "not used with type " + type + " (P-D only)");
  if (type == "periodic_lqr") {
    if (n["K"].IsDefined()) rd.fail(n["K"], (P + ".K"), "a periodic LQR is designed from Q and R (no given K)");
    if (n["gain_step_s"].IsDefined()) spec.gain_step_s = rd.positive(n["gain_step_s"], (P + ".gain_step_s"));
  }
  if (n["K"].IsDefined()) {
    const YAML::Node k = n["K"];
    if (!k.IsSequence() || k.size() != 3) rd.fail(k, (P + ".K"), "expected three rows of six numbers");
    control::Mat36 K;
    for (int i = 0; i < 3; ++i)
      K.row(i) = rd.vector(k[static_cast<std::size_t>(i)], (P + ".K[") + std::to_string(i) + "]", 6).transpose();
    spec.K = K;
    if (n["Q"].IsDefined()) rd.fail(n["Q"], (P + ".Q"), "give either Q (to design) or K (designed), not both");
  } else {
    spec.Q = mat6(rd, rd.required(n, P, "Q"), (P + ".Q"));
    check_weight(rd, n["Q"], (P + ".Q"), spec.Q, false);
  }
  if (n["R"].IsDefined()) {
    spec.R = rd.mat3(n["R"], (P + ".R"));
    check_weight(rd, n["R"], (P + ".R"), spec.R, true);
  }
  // the scale of Q against R: Q = 1e300 I was called "not detectable", Q = 1e8 I ended in
  // std::bad_alloc (a closed loop too fast to integrate over an orbit); 1e-20 is zero to the
  // Riccati solver. Refused with the ratio and what to change.
  if (!spec.K) {
    const double q = spec.Q.cwiseAbs().maxCoeff();
    const double r = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(spec.R).eigenvalues().minCoeff();
    const double ratio = q / r;
    const std::string at = "its largest weight " + format_number(q, 6) + " is " + format_number(ratio, 6) +
                           " times R's smallest eigenvalue " + format_number(r, 6);
    if (q > 0.0 && !(ratio <= 1e6))
      rd.fail(
          n["Q"], (P + ".Q"),
          at +
              ", more than 1e6: the closed loop would be too fast to check over an orbit; lower Q or raise R "
              "(the thesis's Q is at most 1 with R = I)");
    if (q > 0.0 && ratio < 1e-15)
      rd.fail(n["Q"], (P + ".Q"),
              at + ", less than 1e-15: the Riccati solver cannot tell it from zero; raise Q or lower R");
  }
  return spec;
}

// The node and key path of the linear law (design, Floquet): modes.pointing with modes, else
// controller (an undefined node where neither is given).
std::pair<YAML::Node, std::string> law_node(const YAML::Node& root) {
  if (root["modes"].IsDefined() && root["modes"].IsMap()) return {root["modes"]["pointing"], "modes.pointing"};
  return {root["controller"], "controller"};
}
// node[key] where node may be undefined (yaml-cpp throws for a key of an undefined node).
YAML::Node child(const YAML::Node& node, const char* key) {
  return node.IsDefined() && node.IsMap() ? node[key] : node;
}

// A number >= 0 (noise densities, windows, time constants), with the line of the key.
double non_negative(const Reader& rd, const YAML::Node& n, const std::string& path, const std::string& what) {
  const double v = rd.number(n, path);
  if (!(v >= 0.0)) rd.fail(n, path, "must be >= 0 (" + what + "), not " + format_number(v, 6));
  return v;
}
// One number for the three axes, or [x, y, z].
Eigen::Vector3d per_axis(const Reader& rd, const YAML::Node& n, const std::string& path) {
  return n.IsScalar() ? Eigen::Vector3d::Constant(rd.number(n, path)) : rd.vec3(n, path);
}
Eigen::Vector3d per_axis_non_negative(const Reader& rd, const YAML::Node& n, const std::string& path,
                                      const std::string& what) {
  const Eigen::Vector3d v = per_axis(rd, n, path);
  if (!(v.array() >= 0.0).all()) rd.fail(n, path, "must be >= 0 on every axis (" + what + ")");
  return v;
}

// hardware.gyro, .sun_sensors, .camera and .estimator: attitude determination in the loop
// (docs/scenario.md, docs/determination.md). The gyro's sample period is the flight computer's
// unless given (set once the controller is read).
void read_determination(const Reader& rd, const YAML::Node& n, sim::Hardware& hw) {
  const auto checked = [&](const YAML::Node& node, const std::string& P, auto&& validate_spec) {
    try {
      validate_spec();
    } catch (const Error& e) {
      rd.fail(node, P, e.what());
    }
  };
  constexpr double kDegph = kDeg / 3600.0;  // deg/h -> rad/s
  if (n["gyro"].IsDefined()) {
    const YAML::Node g = n["gyro"];
    const std::string P = "hardware.gyro";
    rd.keys(g, P,
            {"arw_deg_per_rth", "rrw_deg_per_h_per_rth", "bias_deg_per_h", "scale_factor", "misalignment_deg",
             "quantum_deg_per_s", "range_deg_per_s", "sample_period_s"});
    control::GyroSpec spec;
    // angle random walk deg/sqrt(h) -> rad/sqrt(s): / 60; rate random walk deg/h/sqrt(h) -> rad/s^(3/2)
    if (g["arw_deg_per_rth"].IsDefined())
      spec.angle_random_walk_rad_rts =
          non_negative(rd, g["arw_deg_per_rth"], P + ".arw_deg_per_rth", "an angle random walk") * kDeg / 60.0;
    if (g["rrw_deg_per_h_per_rth"].IsDefined())
      spec.rate_random_walk_rad_s_rts =
          non_negative(rd, g["rrw_deg_per_h_per_rth"], P + ".rrw_deg_per_h_per_rth", "a rate random walk") * kDegph / 60.0;
    if (g["bias_deg_per_h"].IsDefined()) spec.bias_radps = per_axis(rd, g["bias_deg_per_h"], P + ".bias_deg_per_h") * kDegph;
    if (g["scale_factor"].IsDefined()) spec.scale_factor = per_axis(rd, g["scale_factor"], P + ".scale_factor");
    if (g["misalignment_deg"].IsDefined()) spec.misalignment_rad = rd.vec3(g["misalignment_deg"], P + ".misalignment_deg") * kDeg;
    if (g["quantum_deg_per_s"].IsDefined())
      spec.quantum_radps = non_negative(rd, g["quantum_deg_per_s"], P + ".quantum_deg_per_s", "the LSB; 0: not quantised") * kDeg;
    if (g["range_deg_per_s"].IsDefined()) spec.range_radps = rd.positive(g["range_deg_per_s"], P + ".range_deg_per_s") * kDeg;
    if (g["sample_period_s"].IsDefined()) spec.sample_period_s = rd.positive(g["sample_period_s"], P + ".sample_period_s");
    if (spec.sample_period_s > 0.0) checked(g, P, [&] { control::validate(spec); });
    hw.gyro = spec;
  }
  if (n["sun_sensors"].IsDefined()) {
    const YAML::Node c = n["sun_sensors"];
    const std::string P = "hardware.sun_sensors";
    rd.keys(c, P, {"detectors", "noise_sigma", "threshold"});
    control::SunSensorSpec spec;
    const YAML::Node d = rd.required(c, P, "detectors");
    if (!d.IsSequence() || d.size() == 0)
      rd.fail(d, P + ".detectors", "expected a list of detectors, each {normal: [x, y, z], fov_deg: 90, scale_error: 0}");
    for (std::size_t i = 0; i < d.size(); ++i) {
      const std::string Q = P + ".detectors[" + std::to_string(i) + "]";
      const YAML::Node di = d[i];
      rd.keys(di, Q, {"normal", "fov_deg", "scale_error"});
      control::SunDetector det;
      det.normal_body = rd.vec3(rd.required(di, Q, "normal"), Q + ".normal");
      if (!(det.normal_body.norm() > 0.0)) rd.fail(di["normal"], Q + ".normal", "has zero length: a detector faces a direction");
      if (di["fov_deg"].IsDefined()) {
        const double f = rd.number(di["fov_deg"], Q + ".fov_deg");
        if (!(f > 0.0 && f <= 180.0))
          rd.fail(di["fov_deg"], Q + ".fov_deg", "the full field of view must be in (0, 180] deg, not " + format_number(f, 6));
        det.fov_half_angle_rad = 0.5 * f * kDeg;
      }
      if (di["scale_error"].IsDefined()) det.scale_error = rd.number(di["scale_error"], Q + ".scale_error");
      spec.detectors.push_back(det);
    }
    if (c["noise_sigma"].IsDefined())
      spec.noise_sigma = non_negative(rd, c["noise_sigma"], P + ".noise_sigma", "per reading, of the full-Sun reading");
    // a detector counts as lit above the threshold: 3 sigma of the noise unless given, so that
    // the noise alone (in umbra, or a face turned away) lights none
    spec.threshold = 3.0 * spec.noise_sigma;
    if (c["threshold"].IsDefined())
      spec.threshold = non_negative(rd, c["threshold"], P + ".threshold", "a detector counts as lit above it");
    checked(c, P, [&] { control::validate(spec); });
    hw.sun_sensors = spec;
  }
  if (n["camera"].IsDefined()) {
    const YAML::Node c = n["camera"];
    const std::string P = "hardware.camera";
    rd.keys(c, P, {"boresight", "fov_deg", "sun_sigma_deg", "nadir_sigma_deg"});
    control::VectorCameraSpec spec;
    if (c["boresight"].IsDefined()) {
      spec.boresight_body = rd.vec3(c["boresight"], P + ".boresight");
      if (!(spec.boresight_body.norm() > 0.0)) rd.fail(c["boresight"], P + ".boresight", "has zero length");
    }
    if (c["fov_deg"].IsDefined()) {
      const double f = rd.number(c["fov_deg"], P + ".fov_deg");
      if (!(f > 0.0 && f <= 180.0))
        rd.fail(c["fov_deg"], P + ".fov_deg",
                "the full field of view must be in (0, 180] deg (HokieSat's: 67), not " + format_number(f, 6));
      spec.fov_half_angle_rad = 0.5 * f * kDeg;
    }
    if (c["sun_sigma_deg"].IsDefined())
      spec.sun_sigma_rad = non_negative(rd, c["sun_sigma_deg"], P + ".sun_sigma_deg", "the Sun vector's noise") * kDeg;
    if (c["nadir_sigma_deg"].IsDefined())
      spec.nadir_sigma_rad = non_negative(rd, c["nadir_sigma_deg"], P + ".nadir_sigma_deg", "the nadir vector's noise") * kDeg;
    checked(c, P, [&] { control::validate(spec); });
    hw.camera = spec;
  }
  if (n["estimator"].IsDefined()) {
    const YAML::Node e = n["estimator"];
    const std::string P = "hardware.estimator";
    rd.keys(e, P,
            {"initial_error_deg", "attitude_sigma0_deg", "initial_bias_estimate_deg_per_h", "bias_sigma0_deg_per_h",
             "initial_rate_error_deg_per_s", "rate_sigma0_deg_per_s", "magnetometer_sigma_deg", "sun_sensor_sigma_deg",
             "camera_sigma_deg", "field_reference_sigma_deg", "gyro_arw_deg_per_rth", "gyro_rrw_deg_per_h_per_rth",
             "model_rate_walk_deg_per_s_per_rts", "model_rate_noise_deg_per_rts"});
    sim::EstimatorSpec spec;
    const bool gyro = hw.gyro.has_value();
    // the keys of the other configuration are refused: a gyro's bias, or the gyro-less model's rate
    const auto only = [&](const char* key, bool ok, const std::string& why) {
      if (e[key].IsDefined() && !ok) rd.fail(e[key], P + "." + key, why);
    };
    const std::string no_gyro = "is for a filter with a gyro (hardware.gyro); this one is gyro-less";
    const std::string has_gyro = "is for the gyro-less filter; this one reads hardware.gyro";
    only("initial_bias_estimate_deg_per_h", gyro, no_gyro);
    only("bias_sigma0_deg_per_h", gyro, no_gyro);
    only("gyro_arw_deg_per_rth", gyro, no_gyro);
    only("gyro_rrw_deg_per_h_per_rth", gyro, no_gyro);
    only("initial_rate_error_deg_per_s", !gyro, has_gyro);
    only("rate_sigma0_deg_per_s", !gyro, has_gyro);
    only("model_rate_walk_deg_per_s_per_rts", !gyro, has_gyro);
    only("model_rate_noise_deg_per_rts", !gyro, has_gyro);
    if (e["initial_error_deg"].IsDefined()) spec.initial_error_rad = rd.vec3(e["initial_error_deg"], P + ".initial_error_deg") * kDeg;
    if (e["attitude_sigma0_deg"].IsDefined())
      spec.attitude_sigma0_rad = rd.number(e["attitude_sigma0_deg"], P + ".attitude_sigma0_deg") * kDeg;
    if (gyro) {
      spec.rate_sigma0_radps = 10.0 * kDegph;  // a MEMS gyro's turn-on bias
      if (e["initial_bias_estimate_deg_per_h"].IsDefined())
        spec.initial_rate_error_radps = per_axis(rd, e["initial_bias_estimate_deg_per_h"], P + ".initial_bias_estimate_deg_per_h") * kDegph;
      if (e["bias_sigma0_deg_per_h"].IsDefined())
        spec.rate_sigma0_radps = rd.number(e["bias_sigma0_deg_per_h"], P + ".bias_sigma0_deg_per_h") * kDegph;
      // the filter's noise model: the gyro's own unless given
      spec.gyro_angle_random_walk_rad_rts = hw.gyro->angle_random_walk_rad_rts;
      spec.gyro_rate_random_walk_rad_s_rts = hw.gyro->rate_random_walk_rad_s_rts;
      if (e["gyro_arw_deg_per_rth"].IsDefined())
        spec.gyro_angle_random_walk_rad_rts =
            non_negative(rd, e["gyro_arw_deg_per_rth"], P + ".gyro_arw_deg_per_rth", "an angle random walk") * kDeg / 60.0;
      if (e["gyro_rrw_deg_per_h_per_rth"].IsDefined())
        spec.gyro_rate_random_walk_rad_s_rts =
            non_negative(rd, e["gyro_rrw_deg_per_h_per_rth"], P + ".gyro_rrw_deg_per_h_per_rth", "a rate random walk") *
            kDegph / 60.0;
    } else {
      if (e["initial_rate_error_deg_per_s"].IsDefined())
        spec.initial_rate_error_radps = per_axis(rd, e["initial_rate_error_deg_per_s"], P + ".initial_rate_error_deg_per_s") * kDeg;
      if (e["rate_sigma0_deg_per_s"].IsDefined())
        spec.rate_sigma0_radps = rd.number(e["rate_sigma0_deg_per_s"], P + ".rate_sigma0_deg_per_s") * kDeg;
      if (e["model_rate_walk_deg_per_s_per_rts"].IsDefined())
        spec.rate_walk_radps_rts = non_negative(rd, e["model_rate_walk_deg_per_s_per_rts"],
                                                P + ".model_rate_walk_deg_per_s_per_rts", "a random walk") * kDeg;
      if (e["model_rate_noise_deg_per_rts"].IsDefined())
        spec.rate_noise_rad_rts =
            non_negative(rd, e["model_rate_noise_deg_per_rts"], P + ".model_rate_noise_deg_per_rts", "a noise density") * kDeg;
    }
    const auto sigma = [&](const char* key, double& out) {
      if (e[key].IsDefined()) out = non_negative(rd, e[key], P + "." + key, "0: the sensor's own") * kDeg;
    };
    sigma("magnetometer_sigma_deg", spec.magnetometer_sigma_rad);
    sigma("sun_sensor_sigma_deg", spec.sun_sensor_sigma_rad);
    sigma("camera_sigma_deg", spec.camera_sigma_rad);
    sigma("field_reference_sigma_deg", spec.field_reference_sigma_rad);
    if (!(spec.attitude_sigma0_rad > 0.0))
      rd.fail(e["attitude_sigma0_deg"], P + ".attitude_sigma0_deg",
              "must be > 0: the filter's first covariance must be positive definite");
    if (!(spec.rate_sigma0_radps > 0.0))
      rd.fail(gyro ? e["bias_sigma0_deg_per_h"] : e["rate_sigma0_deg_per_s"],
              P + (gyro ? ".bias_sigma0_deg_per_h" : ".rate_sigma0_deg_per_s"),
              "must be > 0: the filter's first covariance must be positive definite");
    checked(e, P, [&] { sim::validate(spec); });
    hw.estimator = spec;
  } else {
    const char* sensor = hw.gyro ? "gyro" : hw.sun_sensors ? "sun_sensors" : hw.camera ? "camera" : nullptr;
    if (sensor != nullptr)
      rd.fail(n[sensor], std::string("hardware.") + sensor,
              "is read by the attitude filter: give hardware.estimator (without one the law is given the true "
              "attitude and rate)");
  }
}

// hardware: the magnetometer and the torquers' drive (docs/scenario.md, docs/hardware_loop.md)
sim::Hardware read_hardware(const Reader& rd, const YAML::Node& n, const sim::Scenario& sc,
                            const std::string& base_dir) {
  sim::Hardware hw;
  rd.keys(n, "hardware", {"magnetometer", "torquers", "flight_field", "gyro", "sun_sensors", "camera", "estimator"});
  if (n["flight_field"].IsDefined()) {
    const YAML::Node f = n["flight_field"];
    const std::string P = "hardware.flight_field";
    rd.keys(f, P, {"model", "degree", "year"});
    sim::Hardware::FlightField ff;
    const std::string model = rd.text(rd.required(f, P, "model"), P + ".model");
    std::string path = model;
    if (model.find('/') != std::string::npos || model.find('.') != std::string::npos) {
      const std::filesystem::path p(model);
      if (p.is_relative()) path = (std::filesystem::path(base_dir) / p).string();
    }
    std::shared_ptr<field::FieldModel> m;
    try {
      m = std::make_shared<field::FieldModel>(field::load_model(path));
    } catch (const Error& e) {
      rd.fail(f["model"], P + ".model", e.what());
    }
    if (f["degree"].IsDefined()) {
      const double d = rd.number(f["degree"], P + ".degree");
      if (!(d >= 1 && d == std::floor(d) && d <= m->degree()))
        rd.fail(f["degree"], P + ".degree", "must be a whole number 1.." + std::to_string(m->degree()) + " (" + m->name() + ")");
      ff.options.degree = static_cast<int>(d);
    }
    const double y0 = sc.epoch.decimal_year();
    if (f["year"].IsDefined()) {
      ff.frozen_year = rd.number(f["year"], P + ".year");
      if (!m->covers_year(*ff.frozen_year))
        rd.fail(f["year"], P + ".year", "is outside the span " + format_fixed(m->valid_from_year(), 4) + " to " +
                                            format_fixed(m->valid_to_year(), 4) + " of " + m->name());
    } else if (!m->covers_year(y0)) {
      rd.fail(f["model"], P + ".model", m->name() + " does not cover the epoch " + format_fixed(y0, 4) +
                                            ": give its year (an old epoch's coefficients, frozen)");
    }
    ff.model = std::move(m);
    hw.flight_field = std::move(ff);
  }
  constexpr double nT = 1e-9;
  if (n["magnetometer"].IsDefined()) {
    const YAML::Node m = n["magnetometer"];
    const std::string P = "hardware.magnetometer";
    rd.keys(m, P,
            {"noise_nT_per_rtHz", "sample_period_s", "bias_nT", "bias_walk_nT_per_rts", "scale_factor",
             "misalignment_deg", "quantum_nT", "range_nT", "coil_coupling_nT_per_Am2"});
    control::MagnetometerSpec spec;
    if (m["noise_nT_per_rtHz"].IsDefined())
      spec.noise_density_T_rtHz =
          non_negative(rd, m["noise_nT_per_rtHz"], P + ".noise_nT_per_rtHz", "a noise density") * nT;
    if (m["sample_period_s"].IsDefined())
      spec.sample_period_s =
          non_negative(rd, m["sample_period_s"], P + ".sample_period_s", "0: the flight computer's period");
    if (m["bias_nT"].IsDefined()) spec.bias_T = per_axis(rd, m["bias_nT"], P + ".bias_nT") * nT;
    if (m["bias_walk_nT_per_rts"].IsDefined())
      spec.bias_walk_T_rts =
          non_negative(rd, m["bias_walk_nT_per_rts"], P + ".bias_walk_nT_per_rts", "a random walk's density") * nT;
    if (m["scale_factor"].IsDefined()) {
      spec.scale_factor = per_axis(rd, m["scale_factor"], P + ".scale_factor");
      if (!(spec.scale_factor.array() > -1.0).all())
        rd.fail(m["scale_factor"], P + ".scale_factor", "must be above -1 on every axis (the reading is (1 + s) B)");
    }
    if (m["misalignment_deg"].IsDefined()) {
      spec.misalignment_rad = rd.vec3(m["misalignment_deg"], P + ".misalignment_deg") * kDeg;
      if (!(spec.misalignment_rad.norm() <= 0.5))
        rd.fail(m["misalignment_deg"], P + ".misalignment_deg", "a misalignment is a small rotation: at most 28.6 deg in all");
    }
    if (m["quantum_nT"].IsDefined())
      spec.quantum_T = non_negative(rd, m["quantum_nT"], P + ".quantum_nT", "the LSB; 0: not quantised") * nT;
    // magnitudes no magnetometer has: they pass as numbers and end the run as a zero or infinite
    // field far from the key (a magnetometer's LSB is tens of nT, its noise nT/sqrt(Hz), its bias
    // and walk at most some thousand nT)
    const auto at_most = [&](const char* key, double v, double max, const std::string& unit) {
      if (v > max) rd.fail(m[key], P + "." + key, "is " + format_number(v, 6) + " " + unit + ", above the " +
                                                       format_number(max, 6) + " " + unit + " of any magnetometer");
    };
    at_most("noise_nT_per_rtHz", spec.noise_density_T_rtHz / nT, 1e5, "nT/sqrt(Hz)");
    at_most("bias_walk_nT_per_rts", spec.bias_walk_T_rts / nT, 1e5, "nT/sqrt(s)");
    at_most("quantum_nT", spec.quantum_T / nT, 1e4, "nT");
    if (m["bias_nT"].IsDefined()) at_most("bias_nT", spec.bias_T.cwiseAbs().maxCoeff() / nT, 1e6, "nT");
    if (m["scale_factor"].IsDefined()) at_most("scale_factor", spec.scale_factor.cwiseAbs().maxCoeff(), 1.0, "(a fraction)");
    if (m["coil_coupling_nT_per_Am2"].IsDefined())
      at_most("coil_coupling_nT_per_Am2", spec.coil_coupling_T_per_Am2.cwiseAbs().maxCoeff() / nT, 1e6, "nT per A m^2");
    if (m["range_nT"].IsDefined()) spec.range_T = rd.positive(m["range_nT"], P + ".range_nT") * nT;
    if (m["coil_coupling_nT_per_Am2"].IsDefined()) {
      const YAML::Node c = m["coil_coupling_nT_per_Am2"];
      if (!c.IsSequence() || c.size() != 3 || !c[0].IsSequence())
        rd.fail(c, P + ".coil_coupling_nT_per_Am2", "expected a 3x3 matrix [[..],[..],[..]] (nT per A m^2 of each axis's moment)");
      spec.coil_coupling_T_per_Am2 = rd.mat3(c, P + ".coil_coupling_nT_per_Am2") * nT;
    }
    try {
      control::validate(spec);
    } catch (const Error& e) {
      rd.fail(m, P, e.what());
    }
    hw.magnetometer = spec;
  }
  if (n["torquers"].IsDefined()) {
    const YAML::Node t = n["torquers"];
    const std::string P = "hardware.torquers";
    rd.keys(t, P, {"time_constant_s", "pwm_levels", "duty", "blanking_s", "drive", "resistance_ohm", "turns_area_m2"});
    control::TorquerSpec spec;
    if (t["time_constant_s"].IsDefined())
      spec.time_constant_s = per_axis_non_negative(rd, t["time_constant_s"], P + ".time_constant_s", "L / R of a coil");
    if (t["pwm_levels"].IsDefined()) {
      const double l = rd.number(t["pwm_levels"], P + ".pwm_levels");
      if (!(l >= 0 && l <= (1 << 20) && l == std::floor(l)))
        rd.fail(t["pwm_levels"], P + ".pwm_levels", "must be a whole number 0..1048576 (0: not quantised)");
      spec.pwm_levels = static_cast<int>(l);
    }
    if (t["duty"].IsDefined()) {
      spec.duty = rd.number(t["duty"], P + ".duty");
      if (!(spec.duty > 0.0 && spec.duty <= 1.0))
        rd.fail(t["duty"], P + ".duty",
                "must be in (0, 1] (the fraction of the period after blanking the coils may be on), not " +
                    format_number(spec.duty, 6));
    }
    if (t["blanking_s"].IsDefined())
      spec.blanking_s = non_negative(rd, t["blanking_s"], P + ".blanking_s", "the coils' off window for the magnetometer");
    if (t["drive"].IsDefined())
      spec.drive = rd.choice(t["drive"], P + ".drive", {"linear", "pwm"}) == "pwm" ? control::DriveKind::pwm
                                                                                  : control::DriveKind::linear;
    if (t["resistance_ohm"].IsDefined())
      spec.resistance_ohm = per_axis_non_negative(rd, t["resistance_ohm"], P + ".resistance_ohm", "the coil's resistance");
    if (t["turns_area_m2"].IsDefined())
      spec.turns_area_m2 = per_axis_non_negative(rd, t["turns_area_m2"], P + ".turns_area_m2", "N A_c, the moment per ampere");
    try {
      control::validate(spec, sc.spacecraft.limits, 0.0);
    } catch (const Error& e) {
      rd.fail(t, P, e.what());
    }
    hw.torquers = spec;
  }
  read_determination(rd, n, hw);
  return hw;
}

// A B-dot law (controller.type bdot, or modes.detumble)
control::BdotSpec read_bdot(const Reader& rd, const YAML::Node& n, const std::string& P, const sim::Scenario& sc,
                            bool in_modes) {
  if (in_modes)
    rd.keys(n, P, {"law", "gain", "filter_s"});
  else
    rd.keys(n, P, {"type", "law", "gain", "filter_s", "sample_period_s"});
  control::BdotSpec spec;
  const std::string law = n["law"].IsDefined() ? rd.choice(n["law"], P + ".law", {"classical", "normalised", "bang_bang"})
                                               : std::string("classical");
  spec.law = law == "classical" ? control::BdotLaw::classical
             : law == "normalised" ? control::BdotLaw::normalised
                                   : control::BdotLaw::bang_bang;
  if (spec.law == control::BdotLaw::bang_bang) {
    if (n["gain"].IsDefined()) rd.fail(n["gain"], P + ".gain", "the bang-bang law has no gain: it commands the full moment");
    const Eigen::Vector3d& mx = sc.spacecraft.limits.max_Am2;
    if (!(mx.allFinite() && (mx.array() > 0.0).all()))
      rd.fail(n["law"], P + ".law", "bang_bang commands the torquers' full moment: give spacecraft.max_moment_Am2");
    spec.max_Am2 = mx;
  } else {
    const YAML::Node g = rd.required(n, P, "gain");
    if (g.IsScalar() && g.Scalar() == "avanzini_giulietti") {
      if (spec.law != control::BdotLaw::normalised)
        rd.fail(g, P + ".gain",
                "the Avanzini-Giulietti gain is for the normalised law (law: normalised; m = -(k_w / |B|) db/dt)");
      try {
        spec.gain = control::avanzini_giulietti_gain(sc).k_w_Nms;
      } catch (const Error& e) {
        rd.fail(g, P + ".gain", e.what());
      }
    } else {
      spec.gain = rd.positive(g, P + ".gain");
    }
  }
  if (n["filter_s"].IsDefined())
    spec.filter_s = non_negative(rd, n["filter_s"], P + ".filter_s", "the derivative filter's time constant");
  if (!in_modes) spec.sample_period_s = rd.number_or(n, P, "sample_period_s", 0.0);
  if (spec.sample_period_s < 0.0) rd.fail(n["sample_period_s"], P + ".sample_period_s", "must be >= 0");
  return spec;
}

control::ModeSwitching read_switching(const Reader& rd, const YAML::Node& n) {
  control::ModeSwitching sw;
  sw.sample_period_s = rd.positive(rd.required(n, "modes", "sample_period_s"), "modes.sample_period_s");
  const YAML::Node tp = rd.required(n, "modes", "to_pointing");
  rd.keys(tp, "modes.to_pointing", {"below_degps", "hold_s"});
  sw.to_pointing_below_radps = rd.positive(rd.required(tp, "modes.to_pointing", "below_degps"), "modes.to_pointing.below_degps") * kDeg;
  if (tp["hold_s"].IsDefined()) sw.hold_s = non_negative(rd, tp["hold_s"], "modes.to_pointing.hold_s", "a hold time");
  const YAML::Node td = rd.required(n, "modes", "to_detumble");
  rd.keys(td, "modes.to_detumble", {"above_degps"});
  sw.to_detumble_above_radps = rd.positive(rd.required(td, "modes.to_detumble", "above_degps"), "modes.to_detumble.above_degps") * kDeg;
  if (!(sw.to_detumble_above_radps > sw.to_pointing_below_radps))
    rd.fail(td["above_degps"], "modes.to_detumble.above_degps",
            "must be above modes.to_pointing.below_degps: the gap between the two is the hysteresis that keeps the "
            "modes from chattering");
  if (n["rate"].IsDefined())
    sw.inertial_rate = rd.choice(n["rate"], "modes.rate", {"body_orbit", "body_inertial"}) == "body_inertial";
  return sw;
}

// What sim::simulate would refuse or fail on part-way, refused here with the line of the key to
// change: more work than sim/simulator.hpp's bounds, an RK4 step that cannot follow the orbit,
// and an orbit or a run that leaves the field model's range (the model's error would name
// neither the orbit nor the duration).
void check_run(const Reader& rd, const YAML::Node& root, const sim::Scenario& sc,
               const control::DesignSpec& spec) {
  const YAML::Node dur = root["duration_s"].IsDefined() ? root["duration_s"] : root["duration_orbits"];
  const std::string dur_key = root["duration_s"].IsDefined() ? "duration_s" : "duration_orbits";
  const std::string D = format_number(sc.duration_s, 6);
  const auto count = [](double n) { return format_number(std::ceil(n), 6); };
  const double samples = sc.duration_s / sc.output_step_s;
  if (samples > sim::kMaxHistorySamples) {
    const bool given = root["output_step_s"].IsDefined();
    rd.fail(given ? root["output_step_s"] : dur, given ? "output_step_s" : dur_key,
            "a run of " + D + " s at an output step of " + format_number(sc.output_step_s, 6) +
                " s asks for " + count(samples) +
                " history samples, more than the limit of 1e7: lengthen output_step_s or " +
                "shorten the run");
  }
  const YAML::Node in = root["integrator"];
  const double T = orbit::period_s(sc.orbit0, sc.mu);
  if (sc.integrator.method == sim::Integrator::rk4) {
    const bool given = in.IsDefined() && in["step_s"].IsDefined();
    const YAML::Node n = given ? in["step_s"] : in;
    const double h = sc.integrator.step_s;
    if (h > T / sim::kMinRk4StepsPerOrbit)
      rd.fail(n, "integrator.step_s",
              "an RK4 step of " + format_number(h, 6) + " s cannot follow the orbit (period " +
                  format_number(T, 6) +
                  " s): at most period / 50 = " + format_number(T / sim::kMinRk4StepsPerOrbit, 6) +
                  " s (1 s is usual), or use method dopri5");
    if (sc.duration_s / h > sim::kMaxIntegratorSteps)
      rd.fail(n, "integrator.step_s",
              "a run of " + D + " s at an RK4 step of " + format_number(h, 6) + " s asks for " +
                  count(sc.duration_s / h) +
                  " steps, more than the limit of 1e9: lengthen step_s or shorten the run");
  } else if (const double h = std::min(sc.integrator.max_step_s, T / 10.0);
             sc.duration_s / h > sim::kMaxIntegratorSteps) {
    // the adaptive steps are at most max_step_s, and in practice below T / 10 for the orbit
    const bool by_max = sc.integrator.max_step_s < T / 10.0 && in.IsDefined() && in["max_step_s"].IsDefined();
    rd.fail(by_max ? in["max_step_s"] : dur, by_max ? "integrator.max_step_s" : dur_key,
            "a run of " + D + " s asks for at least " + count(sc.duration_s / h) + " steps of at most " +
                format_number(h, 6) + " s (" + (by_max ? "max_step_s" : "period / 10") +
                "), more than the limit of 1e9: " + (by_max ? "lengthen max_step_s or " : "") +
                "shorten the run");
  }
  const auto [ctl, ck] = law_node(root);
  const bool with_modes = root["modes"].IsDefined() && root["modes"].IsMap();
  if (spec.sample_period_s > 0.0 && sc.duration_s / spec.sample_period_s > sim::kMaxIntegratorSteps)
    rd.fail(with_modes ? root["modes"]["sample_period_s"] : child(ctl, "sample_period_s"),
            with_modes ? "modes.sample_period_s" : "controller.sample_period_s",
            "a run of " + D + " s at a sample period of " + format_number(spec.sample_period_s, 6) +
                " s asks for " + count(sc.duration_s / spec.sample_period_s) +
                " controller samples (each ends an integrator step), more than the limit of 1e9: lengthen " +
                "sample_period_s (0 for a continuous controller)");
  // the periodic LQR's gain table over the design's orbits (design.cpp's limit, with the line)
  if (spec.kind == control::LawKind::periodic_lqr && spec.orbits * T / spec.gain_step_s > 1e6)
    rd.fail(child(ctl, "gain_step_s").IsDefined() ? child(ctl, "gain_step_s") : ctl, ck + ".gain_step_s",
            "a gain step of " + format_number(spec.gain_step_s, 6) + " s over " +
                std::to_string(spec.orbits) + " orbit(s) of " + format_number(T, 6) + " s asks for " +
                count(spec.orbits * T / spec.gain_step_s) +
                " gain table nodes, more than the limit of 1e6: lengthen gain_step_s (10 s is usual)");
  if (sc.field.model && !sc.field.dipole && !sc.field.options.extrapolate) {
    const field::FieldModel& m = *sc.field.model;
    const orbit::Elements el = orbit::to_elements(sc.orbit0, sc.mu);
    const double r_apogee = el.a_m * (1.0 + el.e);
    // the orbit's key: elements or state, else the orbit section (any other way to give it)
    const YAML::Node o = root["orbit"];
    const char* orbit_key = o["elements"].IsDefined() ? "elements"
                            : o["state"].IsDefined()  ? "state"
                                                      : nullptr;
    if (r_apogee > m.max_radius_m())
      rd.fail(orbit_key ? o[orbit_key] : o,
              orbit_key ? std::string("orbit.") + orbit_key : std::string("orbit"),
              "the apogee radius " + format_number(r_apogee / 1e3, 6) + " km (a " +
                  format_number(el.a_m / 1e3, 6) + " km, e " + format_number(el.e, 6) +
                  ", perigee altitude " + format_number((el.a_m * (1.0 - el.e) - 6378137.0) / 1e3, 6) +
                  " km) is beyond the range " + format_number(m.max_radius_m() / 1e3, 6) +
                  " km of field model " + m.name() + ": lower e or a_km, or set field.extrapolate: true");
    const double end_year = sc.epoch.plus_seconds(sc.duration_s).decimal_year();
    if (!m.covers_year(end_year))
      rd.fail(dur, dur_key,
              "the run ends in " + format_fixed(end_year, 4) + ", outside the span " +
                  format_fixed(m.valid_from_year(), 4) + " to " + format_fixed(m.valid_to_year(), 4) +
                  " of field model " + m.name() + ": shorten the run, or set field.extrapolate: true");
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

LoadedScenario parse_scenario(const std::string& text, const std::string& source,
                              const std::string& base_dir) {
  return parse_scenario(text, source, base_dir, ParseOptions{});
}

LoadedScenario parse_scenario(const std::string& text, const std::string& source,
                              const std::string& base_dir, const ParseOptions& options) {
  const YAML::Node root = parse_yaml(text, source, "scenario");
  // the campaign's section: checked here so that a scenario file with a bad one fails in every
  // command, not only in magadcs campaign (the nominal run ignores it)
  if (root.IsMap() && root["dispersions"].IsDefined()) (void)detail::parse_dispersions(root, source);
  return detail::parse_scenario_root(root, source, base_dir, options);
}

LoadedScenario detail::parse_scenario_root(const YAML::Node& root, const std::string& source,
                                           const std::string& base_dir, const ParseOptions& options) {
  const Reader rd(source);
  rd.keys(root, "",
          {"name", "epoch", "spacecraft", "orbit", "field", "attitude", "controller", "integrator",
           "duration_s", "duration_orbits", "output_step_s", "settling", "gravity_gradient", "conventions",
           "environment", "hardware", "modes", "seed", "dispersions"});
  LoadedScenario out;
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
  // spacecraft
  {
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
      rd.fail(
          in, "spacecraft.inertia_kgm2",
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
  if (root["environment"].IsDefined()) {
    sc.environment = read_environment(rd, root["environment"]);
    if ((sc.environment.atmosphere != sim::AtmosphereModel::none || sc.environment.srp) && sc.spacecraft.plates.empty())
      rd.fail(root["environment"], "environment",
              "drag and solar radiation pressure act on the spacecraft's surface: give spacecraft.surface");
  }
  // orbit
  {
    const YAML::Node o = rd.required(root, "", "orbit");
    rd.keys(o, "orbit", {"elements", "state", "tle", "tle_node_step_s", "j2", "propagation"});
    if (o["j2"].IsDefined()) sc.j2 = rd.boolean(o["j2"], "orbit.j2");
    if (o["propagation"].IsDefined()) {
      sc.orbit_propagation = rd.choice(o["propagation"], "orbit.propagation", {"numerical", "kepler"}) == "kepler"
                                 ? sim::OrbitPropagation::kepler
                                 : sim::OrbitPropagation::numerical;
      if (sc.orbit_propagation == sim::OrbitPropagation::kepler && sc.j2)
        rd.fail(o["propagation"], "orbit.propagation", "kepler is two-body motion and cannot include J2 (orbit.j2)");
    }
    const int given = int(o["elements"].IsDefined()) + int(o["state"].IsDefined()) + int(o["tle"].IsDefined());
    if (given != 1) rd.fail(o, "orbit", "give one of elements, state or tle");
    if (o["tle_node_step_s"].IsDefined()) {
      if (!o["tle"].IsDefined()) rd.fail(o["tle_node_step_s"], "orbit.tle_node_step_s", "only with orbit.tle");
      sc.tle_node_step_s = rd.positive(o["tle_node_step_s"], "orbit.tle_node_step_s");
      if (sc.tle_node_step_s > 600.0) rd.fail(o["tle_node_step_s"], "orbit.tle_node_step_s", "must be at most 600 s");
    }
    if (o["tle"].IsDefined()) {
      if (sc.j2) rd.fail(o["j2"], "orbit.j2", "SGP4 (orbit.tle) includes J2 itself: leave orbit.j2 out");
      if (o["propagation"].IsDefined() && sc.orbit_propagation != sim::OrbitPropagation::numerical)
        rd.fail(o["propagation"], "orbit.propagation", "an orbit.tle is propagated by SGP4: leave orbit.propagation out");
      const orbit::Tle tle = read_tle(rd, o["tle"], base_dir);
      try {
        sim::set_tle_orbit(sc, tle);
      } catch (const Error& e) {
        rd.fail(o["tle"], "orbit.tle", std::string(e.what()) + " (at the scenario's epoch " + sc.epoch.iso() + ")");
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
  // field
  {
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
          options.field_model ? options.field_model : std::make_shared<const field::FieldModel>(field::load_model(path));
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
  // attitude
  {
    const YAML::Node a = root["attitude"];
    if (a.IsDefined()) {
      rd.keys(a, "attitude", {"q_bo", "w_radps", "w_degps", "w_frame", "target_q_bo"});
      if (a["target_q_bo"].IsDefined()) {
        const Eigen::Vector4d q = rd.vector(a["target_q_bo"], "attitude.target_q_bo", 4);
        if (q.cwiseAbs().maxCoeff() > 1e6)
          rd.fail(a["target_q_bo"], "attitude.target_q_bo",
                  "a component of " + format_number(q.cwiseAbs().maxCoeff(), 6) +
                      ": give a unit quaternion [q1, q2, q3, q4] (it is normalised; components up to 1e6)");
        if (!(q.norm() > 1e-12)) rd.fail(a["target_q_bo"], "attitude.target_q_bo", "the quaternion is zero");
        sc.q_bo_target = Quaternion(q).normalized();
        try {
          (void)sim::equilibrium(sc);
        } catch (const Error& e) {
          rd.fail(a["target_q_bo"], "attitude.target_q_bo", e.what());
        }
      }
      if (a["q_bo"].IsDefined()) {
        const Eigen::Vector4d q = rd.vector(a["q_bo"], "attitude.q_bo", 4);
        if (q.cwiseAbs().maxCoeff() > 1e6)
          rd.fail(a["q_bo"], "attitude.q_bo",
                  "a component of " + format_number(q.cwiseAbs().maxCoeff(), 6) +
                      ": give a unit quaternion [q1, q2, q3, q4] (it is normalised; components up to 1e6)");
        if (!(q.norm() > 1e-12)) rd.fail(a["q_bo"], "attitude.q_bo", "the quaternion is zero");
        sc.q_bo0 = Quaternion(q).normalized();
      }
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
  const YAML::Node modes = root["modes"];
  if (modes.IsDefined()) {
    if (root["controller"].IsDefined())
      rd.fail(root["controller"], "controller", "modes are given: the laws are modes.detumble and modes.pointing");
    rd.keys(modes, "modes", {"detumble", "pointing", "to_pointing", "to_detumble", "rate", "start", "sample_period_s"});
    const YAML::Node pt = rd.required(modes, "modes", "pointing");
    if (pt.IsMap() && pt["sample_period_s"].IsDefined())
      rd.fail(pt["sample_period_s"], "modes.pointing.sample_period_s", "the laws run at modes.sample_period_s");
    if (has_type(pt, {"bdot", "none"}))
      rd.fail(pt["type"], "modes.pointing.type", "the pointing law is pd, lqr or periodic_lqr");
    out.design = read_controller(rd, pt, "modes.pointing");
    out.design.sample_period_s = rd.positive(rd.required(modes, "modes", "sample_period_s"), "modes.sample_period_s");
  } else {
    out.design = read_controller(rd, root["controller"]);
  }
  if (root["seed"].IsDefined()) {
    const YAML::Node sd = root["seed"];
    const double v = rd.number(sd, "seed");
    if (!(v >= 0.0 && v == std::floor(v) && v < 9007199254740992.0))
      rd.fail(sd, "seed", "must be a whole number 0 .. 2^53 - 1 (the run's random numbers come from it)");
    sc.seed = static_cast<std::uint64_t>(v);
  }
  if (root["hardware"].IsDefined()) sc.hardware = read_hardware(rd, root["hardware"], sc, base_dir);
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
  sc.duration_s = root["duration_s"].IsDefined()
                      ? rd.positive(root["duration_s"], "duration_s")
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
  // the thesis's design conventions (thesis-errata item 6): applied to the field here so that
  // design and simulation see the same field
  if (root["conventions"].IsDefined()) {
    const YAML::Node c = root["conventions"];
    if (rd.choice(c, "conventions", {"physical", "thesis"}) == "thesis") {
      out.design.conventions = control::Conventions::thesis;
      const auto [ctl, ck] = law_node(root);
      if (child(ctl, "R").IsDefined() && !out.design.R.isIdentity(0.0))
        rd.fail(ctl["R"], ck + ".R", "conventions: thesis uses R = identity (thesis-errata item 6)");
      if (child(ctl, "orbits").IsDefined() && out.design.orbits != 1)
        rd.fail(ctl["orbits"], ck + ".orbits", "conventions: thesis averages over one orbit (thesis-errata item 6)");
      if (out.design.form != control::StateForm::quaternion)
        rd.fail(child(ctl, "form"), ck + ".form", "conventions: thesis designs on the quaternion form (eq. 5.21)");
      try {
        sc = control::apply_thesis_conventions(sc);
      } catch (const Error& e) {
        rd.fail(c, "conventions", e.what());
      }
    }
  }
  // the work and range of the run, before the design (the field as the conventions left it)
  check_run(rd, root, sc, out.design);
  // the controller of the nonlinear loop: an LQR is designed here (eq. 5.43-5.44)
  const YAML::Node ctl_node = modes.IsDefined() ? modes["pointing"] : root["controller"];
  const std::string ctl_key = modes.IsDefined() ? "modes.pointing" : "controller";
  auto pointing_law = [&]() -> std::unique_ptr<control::Controller> {
    try {
      control::Mat36 Kq = out.design.K ? *out.design.K : control::Mat36::Zero();
      if (out.design.kind == control::LawKind::periodic_lqr) {
        control::DesignSpec quick = out.design;
        quick.floquet_check = false;
        return control::make_controller(out.design, control::design(sc, quick));
      }
      if (out.design.kind == control::LawKind::lqr && !out.design.K) {
        control::DesignSpec quick = out.design;
        quick.floquet_check = false;
        Kq = control::design(sc, quick).K_quaternion;
      }
      return control::make_controller(out.design, Kq, sim::equilibrium(sc));
    } catch (const Error& e) {
      rd.fail(ctl_node, ctl_key, e.what());
    }
  };
  const YAML::Node ctl = root["controller"];
  double period = out.design.sample_period_s;
  if (modes.IsDefined()) {
    control::ModeSwitching sw = read_switching(rd, modes);
    control::BdotSpec b = read_bdot(rd, rd.required(modes, "modes", "detumble"), "modes.detumble", sc, true);
    b.sample_period_s = sw.sample_period_s;
    const bool start_pointing =
        modes["start"].IsDefined() && rd.choice(modes["start"], "modes.start", {"detumble", "pointing"}) == "pointing";
    if (options.design_controller)
      out.controller = std::make_unique<control::ModeManager>(
          std::make_unique<control::BdotController>(b), pointing_law(), sw,
          start_pointing ? control::ModeManager::pointing : control::ModeManager::detumble);
    period = sw.sample_period_s;
  } else if (has_type(ctl, {"bdot"})) {
    const control::BdotSpec b = read_bdot(rd, ctl, "controller", sc, false);
    if (options.design_controller) out.controller = std::make_unique<control::BdotController>(b);
    period = b.sample_period_s;
    if (period > 0.0 && sc.duration_s / period > sim::kMaxIntegratorSteps)
      rd.fail(ctl["sample_period_s"], "controller.sample_period_s", "asks for more than 1e9 controller samples: lengthen it");
  } else if (options.design_controller) {
    out.controller = pointing_law();
  }
  // the flight loop against the law's period (sim::simulate's checks, with the line of the key)
  const YAML::Node period_node = modes.IsDefined() ? modes["sample_period_s"] : ctl.IsDefined() ? ctl["sample_period_s"] : ctl;
  const std::string period_key = modes.IsDefined() ? "modes.sample_period_s" : "controller.sample_period_s";
  const YAML::Node hw = root["hardware"];
  if (sc.hardware.torquers) {
    const control::TorquerSpec& t = *sc.hardware.torquers;
    if (period > 0.0 && !(t.blanking_s < period))
      rd.fail(hw["torquers"]["blanking_s"], "hardware.torquers.blanking_s",
              "the blanking window of " + format_number(t.blanking_s, 6) + " s is not shorter than the flight computer's period " +
                  format_number(period, 6) + " s (" + period_key + "): the coils would never be on");
    if (period == 0.0 && !t.ideal())
      rd.fail(hw["torquers"], "hardware.torquers",
              "a time constant, PWM steps, blanking or a duty below 1 need a sampled flight computer: give " + period_key);
  }
  if (sc.hardware.flight_field && period == 0.0)
    rd.fail(hw["flight_field"], "hardware.flight_field",
            "the flight software's field model is evaluated by a sampled flight computer: give " + period_key);
  if (sc.hardware.magnetometer) {
    const control::MagnetometerSpec& m = *sc.hardware.magnetometer;
    if (period == 0.0 && !m.ideal())
      rd.fail(hw["magnetometer"], "hardware.magnetometer",
              "a magnetometer that is not ideal is read by a sampled flight computer: give " + period_key);
    if (period > 0.0 && m.sample_period_s > period * (1.0 + 1e-12))
      rd.fail(hw["magnetometer"]["sample_period_s"], "hardware.magnetometer.sample_period_s",
              format_number(m.sample_period_s, 6) + " s is longer than the flight computer's period " +
                  format_number(period, 6) + " s (" + period_key + "): it could not give a reading every cycle");
  }
  if (sc.hardware.estimator && period == 0.0)
    rd.fail(hw["estimator"], "hardware.estimator", "the attitude filter runs on a sampled flight computer: give " + period_key);
  if (sc.hardware.gyro) {
    control::GyroSpec& g = *sc.hardware.gyro;
    if (g.sample_period_s == 0.0) {
      g.sample_period_s = period;  // the flight computer's
      try {
        control::validate(g);
      } catch (const Error& e) {
        rd.fail(hw["gyro"], "hardware.gyro", e.what());
      }
    } else if (std::abs(g.sample_period_s - period) > 1e-9 * period) {
      rd.fail(hw["gyro"]["sample_period_s"], "hardware.gyro.sample_period_s",
              format_number(g.sample_period_s, 6) + " s differs from the flight computer's period " +
                  format_number(period, 6) + " s (" + period_key + "): the filter reads the gyro once a cycle");
    }
  }
  if (period > 0.0 && sc.integrator.method == sim::Integrator::rk4 && period < sc.integrator.step_s * (1.0 - 1e-12))
    rd.fail(period_node, period_key,
            "the sample period " + format_number(period, 6) + " s is shorter than the RK4 step (integrator.step_s) " +
                format_number(sc.integrator.step_s, 6) +
                " s: every sample ends a step, so the step would silently be the period; set integrator.step_s to at most " +
                format_number(period, 6) + " s");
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
      if (*r.settle_orbits > 1000.0) rd.fail(s["within_orbits"], "settle.within_orbits", "must be at most 1000");
    } else if (s["within_s"].IsDefined()) {
      r.settle_s = rd.positive(s["within_s"], "settle.within_s");
    } else {
      rd.fail(s, "settle", "needs within_orbits or within_s");
    }
    const double deg = rd.positive(rd.required(s, "settle", "to_deg"), "settle.to_deg");
    if (!(deg < 180.0)) rd.fail(s["to_deg"], "settle.to_deg", "must be below 180");
    r.settle_angle_rad = deg * kDeg;
  }
  if (root["peak_moment_Am2"].IsDefined()) r.peak_moment_Am2 = per_axis(root["peak_moment_Am2"], "peak_moment_Am2");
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
      rd.fail(root["floquet_radius_max"], "floquet_radius_max", "must be below 1 (a margin inside the unit circle)");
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

LoadedScenario load_scenario(const std::string& path) {
  if (std::filesystem::is_directory(path)) throw Error(path + ": is a folder, not a scenario file");
  std::ifstream f(path);
  if (!f) throw Error(path + ": cannot open the scenario file");
  std::stringstream ss;
  ss << f.rdbuf();
  return parse_scenario(ss.str(), path, std::filesystem::path(path).parent_path().string());
}

}  // namespace magadcs::io
