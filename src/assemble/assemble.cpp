#include "magadcs/assemble/assemble.hpp"

#include <cmath>
#include <utility>

#include "magadcs/control/bdot.hpp"
#include "magadcs/control/modes.hpp"
#include "magadcs/control/pid.hpp"
#include "magadcs/design/capture.hpp"
#include "magadcs/design/design.hpp"
#include "magadcs/design/detumble.hpp"
#include "magadcs/error.hpp"
#include "magadcs/orbit/elements.hpp"
#include "magadcs/sim/simulator.hpp"

namespace magadcs::assemble {
namespace {

// The linear law (P-D, LQR, periodic LQR; none): an LQR without a given K is designed here
// (eq. 5.43-5.44), without the Floquet check (magadcs design and floquet make it).
std::unique_ptr<control::Controller> linear_law(const io::ScenarioConfig& c) {
  try {
    const control::DesignSpec& spec = c.design;
    control::Mat36 Kq = spec.K ? *spec.K : control::Mat36::Zero();
    if (spec.kind == control::LawKind::periodic_lqr) {
      control::DesignSpec quick = spec;
      quick.floquet_check = false;
      return control::make_controller(spec, control::design(c.scenario, quick));
    }
    if (spec.kind == control::LawKind::lqr && !spec.K) {
      control::DesignSpec quick = spec;
      quick.floquet_check = false;
      Kq = control::design(c.scenario, quick).K_quaternion;
    }
    return control::make_controller(spec, Kq, sim::equilibrium(c.scenario));
  } catch (const Error& e) {
    throw Error(c.laws.linear_at + ": " + e.what());
  }
}

control::BdotSpec bdot_law(const io::ScenarioConfig& c) {
  control::BdotSpec b = *c.laws.bdot;
  if (c.laws.bdot_formula_gain_at) {
    try {
      b.gain = control::avanzini_giulietti_gain(c.scenario).k_w_Nms;
    } catch (const Error& e) {
      throw Error(*c.laws.bdot_formula_gain_at + ": " + e.what());
    }
  }
  return b;
}

// The capture law of modes.capture: the scaled P-D (design/capture.hpp) or the file's P-D, at the
// manager's period, about the pointing law's equilibrium.
std::unique_ptr<control::Controller> capture_law(const io::ScenarioConfig& c) {
  const io::CaptureConfig& cc = *c.laws.capture;
  const double period = c.laws.switching->sample_period_s;
  try {
    const Equilibrium eq = sim::equilibrium(c.scenario);
    if (cc.kind == io::CaptureConfig::Kind::pd) {
      control::DesignSpec spec = cc.pd;
      spec.sample_period_s = period;
      return control::make_controller(spec, control::Mat36::Zero(), eq);
    }
    // neither given: the defaults, or the Floquet search's pair where they do not hold
    double bandwidth = cc.bandwidth_mean_motions.value_or(control::kCaptureBandwidth);
    double damping = cc.damping.value_or(control::kCaptureDamping);
    if (!cc.bandwidth_mean_motions && !cc.damping) {
      const control::CaptureChoice ch = control::choose_scaled_pd(c.scenario, period);
      bandwidth = ch.bandwidth, damping = ch.damping;
    }
    const control::CaptureGains g = control::scaled_pd_gains(c.scenario, bandwidth, damping);
    if (!cc.integral_orbits)
      return control::make_controller(control::scaled_pd_spec(g, period), control::Mat36::Zero(), eq);
    const double T_i = *cc.integral_orbits * orbit::period_s(c.scenario.orbit0, c.scenario.mu);
    return control::make_in_frame(
        std::make_unique<control::PidController>(g.kp_Nm_per_rad, g.kd_Nms_per_rad, T_i,
                                                 cc.integral_limit_deg * M_PI / 180.0, control::MomentLaw::projection,
                                                 period),
        eq.R_be);
  } catch (const Error& e) {
    throw Error(cc.at + ": " + e.what());
  }
}

}  // namespace

std::unique_ptr<control::Controller> flight_law(const io::ScenarioConfig& c) {
  switch (c.laws.kind) {
    case io::LawConfig::Kind::linear:
      return linear_law(c);
    case io::LawConfig::Kind::bdot:
      return std::make_unique<control::BdotController>(bdot_law(c));
    case io::LawConfig::Kind::modes: {
      const control::BdotSpec b = bdot_law(c);
      if (!c.laws.capture)
        return std::make_unique<control::ModeManager>(std::make_unique<control::BdotController>(b), linear_law(c),
                                                      *c.laws.switching, c.laws.start);
      control::ModeSwitching sw = *c.laws.switching;
      sw.target_q_bo = sim::equilibrium(c.scenario).q_bo;  // the pointing law's (and the capture law's)
      return std::make_unique<control::ModeManager>(std::make_unique<control::BdotController>(b), capture_law(c),
                                                    linear_law(c), sw, c.laws.start);
    }
  }
  throw Error("assemble: unknown law kind");
}

LoadedScenario assemble(io::ScenarioConfig config) {
  LoadedScenario out;
  static_cast<io::ScenarioConfig&>(out) = std::move(config);
  out.controller = flight_law(out);
  return out;
}

LoadedScenario load_scenario(const std::string& path) { return assemble(io::read_scenario_file(path)); }

LoadedScenario parse_scenario(const std::string& yaml_text, const std::string& source,
                              const std::string& base_dir, const io::ParseOptions& options) {
  return assemble(io::read_scenario(yaml_text, source, base_dir, options));
}

}  // namespace magadcs::assemble
