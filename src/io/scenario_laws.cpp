// The scenario file's flight laws: controller (none, P-D, LQR, periodic LQR, B-dot) or modes
// (B-dot and a linear law under the mode manager), and the flight computer's period
// (docs/scenario.md). Read and checked; designed by the assembly (assemble/assemble.hpp).
#include <yaml-cpp/yaml.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <optional>
#include <string>
#include <utility>

#include "magadcs/control/bdot.hpp"
#include "magadcs/control/modes.hpp"
#include "magadcs/error.hpp"
#include "magadcs/orbit/elements.hpp"
#include "scenario_sections.hpp"

namespace magadcs::io::detail {
namespace {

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

}  // namespace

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

control::DesignSpec read_controller(const Reader& rd, const YAML::Node& n, const std::string& P) {
  control::DesignSpec spec;
  if (!n.IsDefined() || n.IsNull()) return spec;
  if (has_type(n, {"bdot"})) return spec;  // read_bdot: no linear design
  rd.keys(n, P,
          {"type", "law", "Kp", "Kd", "Q", "R", "K", "form", "orbits", "sample_period_s", "gain_step_s"});
  const std::string type = rd.choice(rd.required(n, P, "type"), (P + ".type"),
                                     {"none", "pd", "lqr", "periodic_lqr", "bdot"});  // bdot: read_bdot
  if (type != "periodic_lqr" && n["gain_step_s"].IsDefined())
    rd.fail(n["gain_step_s"], (P + ".gain_step_s"), "used with type periodic_lqr only");
  if (type == "none") {
    for (const char* k : {"law", "Kp", "Kd", "Q", "R", "K"})
      if (n[k].IsDefined()) rd.fail(n[k], P + "." + k, "not used with type none");
    if (n["sample_period_s"].IsDefined())
      rd.fail(
          n["sample_period_s"], P + ".sample_period_s",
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
    if (o < 1 || o != std::floor(o) || o > 1000)
      rd.fail(n["orbits"], (P + ".orbits"), "must be a whole number 1..1000");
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
    if (n["K"].IsDefined())
      rd.fail(n["K"], (P + ".K"), "a periodic LQR is designed from Q and R (no given K)");
    if (n["gain_step_s"].IsDefined()) spec.gain_step_s = rd.positive(n["gain_step_s"], (P + ".gain_step_s"));
  }
  if (n["K"].IsDefined()) {
    const YAML::Node k = n["K"];
    if (!k.IsSequence() || k.size() != 3) rd.fail(k, (P + ".K"), "expected three rows of six numbers");
    control::Mat36 K;
    for (int i = 0; i < 3; ++i)
      K.row(i) =
          rd.vector(k[static_cast<std::size_t>(i)], (P + ".K[") + std::to_string(i) + "]", 6).transpose();
    spec.K = K;
    if (n["Q"].IsDefined())
      rd.fail(n["Q"], (P + ".Q"), "give either Q (to design) or K (designed), not both");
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
  if (root["modes"].IsDefined() && root["modes"].IsMap())
    return {root["modes"]["pointing"], "modes.pointing"};
  return {root["controller"], "controller"};
}
// node[key] where node may be undefined (yaml-cpp throws for a key of an undefined node).
YAML::Node child(const YAML::Node& node, const char* key) {
  return node.IsDefined() && node.IsMap() ? node[key] : node;
}

namespace {

// A B-dot law (controller.type bdot, or modes.detumble)
// A formula gain (avanzini_giulietti) is left to the assembly: `formula_at` is set to where it is asked.
control::BdotSpec read_bdot(const Reader& rd, const YAML::Node& n, const std::string& P,
                            const sim::Scenario& sc, bool in_modes, std::optional<std::string>& formula_at) {
  if (in_modes)
    rd.keys(n, P, {"law", "gain", "filter_s"});
  else
    rd.keys(n, P, {"type", "law", "gain", "filter_s", "sample_period_s"});
  control::BdotSpec spec;
  const std::string law = n["law"].IsDefined()
                              ? rd.choice(n["law"], P + ".law", {"classical", "normalised", "bang_bang"})
                              : std::string("classical");
  spec.law = law == "classical"    ? control::BdotLaw::classical
             : law == "normalised" ? control::BdotLaw::normalised
                                   : control::BdotLaw::bang_bang;
  if (spec.law == control::BdotLaw::bang_bang) {
    if (n["gain"].IsDefined())
      rd.fail(n["gain"], P + ".gain", "the bang-bang law has no gain: it commands the full moment");
    const Eigen::Vector3d& mx = sc.spacecraft.limits.max_Am2;
    if (!(mx.allFinite() && (mx.array() > 0.0).all()))
      rd.fail(n["law"], P + ".law",
              "bang_bang commands the torquers' full moment: give spacecraft.max_moment_Am2");
    spec.max_Am2 = mx;
  } else {
    const YAML::Node g = rd.required(n, P, "gain");
    if (g.IsScalar() && g.Scalar() == "avanzini_giulietti") {
      if (spec.law != control::BdotLaw::normalised)
        rd.fail(g, P + ".gain",
                "the Avanzini-Giulietti gain is for the normalised law (law: normalised; m = -(k_w / |B|) "
                "db/dt)");
      formula_at = rd.where(g, P + ".gain");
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

// The rate of the change out of detumble: modes.to_pointing (two modes) or modes.to_capture.
void read_rate_exit(const Reader& rd, const YAML::Node& n, const std::string& key, control::ModeSwitching& sw) {
  const std::string P = "modes." + key;
  const YAML::Node tp = rd.required(n, "modes", key);
  rd.keys(tp, P, {"below_degps", "hold_s"});
  sw.to_pointing_below_radps = rd.positive(rd.required(tp, P, "below_degps"), P + ".below_degps") * kDeg;
  if (tp["hold_s"].IsDefined()) sw.hold_s = non_negative(rd, tp["hold_s"], P + ".hold_s", "a hold time");
}

// capture -> pointing (modes.to_pointing with an angle), pointing -> capture
// (modes.back_to_capture) and the bound on changes (modes.max_mode_changes).
void read_capture_switching(const Reader& rd, const YAML::Node& n, control::ModeSwitching& sw) {
  const std::string P = "modes.to_pointing";
  const YAML::Node tp = rd.required(n, "modes", "to_pointing");
  rd.keys(tp, P, {"below_deg", "below_degps", "hold_s"});
  const YAML::Node below = rd.required(tp, P, "below_deg");
  const double below_deg = rd.positive(below, P + ".below_deg");
  if (!(below_deg < 180.0)) rd.fail(below, P + ".below_deg", "an attitude error: must be below 180");
  sw.capture_to_pointing_below_rad = below_deg * kDeg;
  if (tp["hold_s"].IsDefined()) sw.capture_hold_s = non_negative(rd, tp["hold_s"], P + ".hold_s", "a hold time");
  if (tp["below_degps"].IsDefined()) {
    sw.capture_below_radps = rd.positive(tp["below_degps"], P + ".below_degps") * kDeg;
    if (!(sw.capture_below_radps < sw.to_detumble_above_radps))
      rd.fail(tp["below_degps"], P + ".below_degps",
              "must be below modes.to_detumble.above_degps (a rate above it sends the spacecraft to detumble)");
  }
  // the default hysteresis: twice the angle to pointing
  sw.pointing_to_capture_above_rad = std::min(2.0 * sw.capture_to_pointing_below_rad, 180.0 * kDeg);
  if (n["back_to_capture"].IsDefined()) {
    const YAML::Node bc = n["back_to_capture"];
    rd.keys(bc, "modes.back_to_capture", {"above_deg"});
    const YAML::Node above = rd.required(bc, "modes.back_to_capture", "above_deg");
    const double above_deg = rd.positive(above, "modes.back_to_capture.above_deg");
    if (!(above_deg > below_deg && above_deg <= 180.0))
      rd.fail(above, "modes.back_to_capture.above_deg",
              "must be above modes.to_pointing.below_deg (" + format_number(below_deg, 6) +
                  "; the gap is the hysteresis between capture and pointing) and at most 180");
    sw.pointing_to_capture_above_rad = above_deg * kDeg;
  }
  sw.max_changes = control::kDefaultMaxModeChanges;
  if (n["max_mode_changes"].IsDefined()) {
    const double k = rd.number(n["max_mode_changes"], "modes.max_mode_changes");
    if (!(k >= 2 && k <= 1e6 && k == std::floor(k)))
      rd.fail(n["max_mode_changes"], "modes.max_mode_changes",
              "must be a whole number 2..1000000 (detumble -> capture -> pointing is two changes)");
    sw.max_changes = static_cast<int>(k);
  }
}

control::ModeSwitching read_switching(const Reader& rd, const YAML::Node& n) {
  control::ModeSwitching sw;
  const bool capture = n["capture"].IsDefined();
  if (!capture)
    for (const char* k : {"to_capture", "back_to_capture", "max_mode_changes"})
      if (n[k].IsDefined()) rd.fail(n[k], std::string("modes.") + k, "used with modes.capture only");
  sw.sample_period_s = rd.positive(rd.required(n, "modes", "sample_period_s"), "modes.sample_period_s");
  const std::string exit_key = capture ? "to_capture" : "to_pointing";
  read_rate_exit(rd, n, exit_key, sw);
  const YAML::Node td = rd.required(n, "modes", "to_detumble");
  rd.keys(td, "modes.to_detumble", {"above_degps"});
  sw.to_detumble_above_radps =
      rd.positive(rd.required(td, "modes.to_detumble", "above_degps"), "modes.to_detumble.above_degps") *
      kDeg;
  if (!(sw.to_detumble_above_radps > sw.to_pointing_below_radps))
    rd.fail(td["above_degps"], "modes.to_detumble.above_degps",
            "must be above modes." + exit_key +
                ".below_degps: the gap between the two is the hysteresis that keeps the modes from chattering");
  if (capture) read_capture_switching(rd, n, sw);
  if (n["rate"].IsDefined())
    sw.inertial_rate = rd.choice(n["rate"], "modes.rate", {"body_orbit", "body_inertial"}) == "body_inertial";
  return sw;
}

// modes.capture: the scaled P-D (its gains designed by the assembly) or a P-D as given.
CaptureConfig read_capture(const Reader& rd, const YAML::Node& n) {
  const std::string P = "modes.capture";
  CaptureConfig c;
  c.at = rd.where(n, P);
  if (!n.IsMap()) rd.fail(n, P, "expected a mapping (type: scaled_pd, or type: pd with Kp and Kd)");
  const std::string type = rd.choice(rd.required(n, P, "type"), P + ".type", {"scaled_pd", "pd"});
  if (type == "scaled_pd") {
    rd.keys(n, P, {"type", "bandwidth_mean_motions", "damping", "integral_orbits", "integral_limit_deg"});
    if (n["integral_orbits"].IsDefined())
      c.integral_orbits = rd.positive(n["integral_orbits"], P + ".integral_orbits");
    if (n["integral_limit_deg"].IsDefined()) {
      if (!n["integral_orbits"].IsDefined())
        rd.fail(n["integral_limit_deg"], P + ".integral_limit_deg", "used with integral_orbits only");
      c.integral_limit_deg = rd.positive(n["integral_limit_deg"], P + ".integral_limit_deg");
      if (!(c.integral_limit_deg <= 90.0))
        rd.fail(n["integral_limit_deg"], P + ".integral_limit_deg", "must be at most 90");
    }
    if (n["bandwidth_mean_motions"].IsDefined()) {
      const double b = rd.positive(n["bandwidth_mean_motions"], P + ".bandwidth_mean_motions");
      if (!(b <= 100.0))
        rd.fail(n["bandwidth_mean_motions"], P + ".bandwidth_mean_motions",
                "must be at most 100 (the averaging the law rests on wants a loop slow against the orbit: 2 "
                "is the default)");
      c.bandwidth_mean_motions = b;
    }
    if (n["damping"].IsDefined()) c.damping = rd.positive(n["damping"], P + ".damping");
    return c;
  }
  c.kind = CaptureConfig::Kind::pd;
  rd.keys(n, P, {"type", "law", "Kp", "Kd"});
  c.pd = read_controller(rd, n, P);
  return c;
}

}  // namespace

// The periodic LQR's gain table over the design's orbits (design.cpp's limit, with the line).
void check_gain_table(const Reader& rd, const YAML::Node& root, const sim::Scenario& sc,
                      const control::DesignSpec& spec) {
  if (spec.kind != control::LawKind::periodic_lqr) return;
  const auto [ctl, ck] = law_node(root);
  const double T = orbit::period_s(sc.orbit0, sc.mu);
  if (spec.orbits * T / spec.gain_step_s > 1e6)
    rd.fail(child(ctl, "gain_step_s").IsDefined() ? child(ctl, "gain_step_s") : ctl, ck + ".gain_step_s",
            "a gain step of " + format_number(spec.gain_step_s, 6) + " s over " +
                std::to_string(spec.orbits) + " orbit(s) of " + format_number(T, 6) + " s asks for " +
                format_number(std::ceil(spec.orbits * T / spec.gain_step_s), 6) +
                " gain table nodes, more than the limit of 1e6: lengthen gain_step_s (10 s is usual)");
}

// The flight computer's laws (controller, or modes) and its period; the gyro's period is the
// flight computer's unless given.
void read_laws(const Reader& rd, const YAML::Node& root, ScenarioConfig& out) {
  sim::Scenario& sc = out.scenario;
  LawConfig& laws = out.laws;
  const YAML::Node modes = root["modes"];
  const YAML::Node ctl = root["controller"];
  {
    const auto [node, key] = law_node(root);
    laws.linear_at = rd.where(node, key);
  }
  laws.sample_period_s = out.design.sample_period_s;
  if (modes.IsDefined()) {
    laws.kind = LawConfig::Kind::modes;
    laws.switching = read_switching(rd, modes);
    if (modes["capture"].IsDefined()) laws.capture = read_capture(rd, modes["capture"]);
    laws.bdot = read_bdot(rd, rd.required(modes, "modes", "detumble"), "modes.detumble", sc, true,
                          laws.bdot_formula_gain_at);
    laws.bdot->sample_period_s = laws.switching->sample_period_s;
    if (modes["start"].IsDefined()) {
      const std::string st =
          laws.capture ? rd.choice(modes["start"], "modes.start", {"detumble", "capture", "pointing"})
                       : rd.choice(modes["start"], "modes.start", {"detumble", "pointing"});
      laws.start = st == "pointing"  ? control::ModeManager::pointing
                   : st == "capture" ? control::ModeManager::capture
                                     : control::ModeManager::detumble;
    }
    laws.sample_period_s = laws.switching->sample_period_s;
  } else if (has_type(ctl, {"bdot"})) {
    laws.kind = LawConfig::Kind::bdot;
    laws.bdot = read_bdot(rd, ctl, "controller", sc, false, laws.bdot_formula_gain_at);
    laws.sample_period_s = laws.bdot->sample_period_s;
  }
  if (sc.hardware.gyro && sc.hardware.gyro->sample_period_s == 0.0 && laws.sample_period_s > 0.0) {
    control::GyroSpec& g = *sc.hardware.gyro;
    g.sample_period_s = laws.sample_period_s;  // the flight computer's
    try {
      control::validate(g);
    } catch (const Error& e) {
      rd.fail(root["hardware"]["gyro"], "hardware.gyro", e.what());
    }
  }
}

}  // namespace magadcs::io::detail
