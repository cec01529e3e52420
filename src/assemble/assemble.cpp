#include "magadcs/assemble/assemble.hpp"

#include <utility>

#include "magadcs/control/bdot.hpp"
#include "magadcs/control/modes.hpp"
#include "magadcs/design/design.hpp"
#include "magadcs/design/detumble.hpp"
#include "magadcs/error.hpp"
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

}  // namespace

std::unique_ptr<control::Controller> flight_law(const io::ScenarioConfig& c) {
  switch (c.laws.kind) {
    case io::LawConfig::Kind::linear:
      return linear_law(c);
    case io::LawConfig::Kind::bdot:
      return std::make_unique<control::BdotController>(bdot_law(c));
    case io::LawConfig::Kind::modes: {
      const control::BdotSpec b = bdot_law(c);
      return std::make_unique<control::ModeManager>(
          std::make_unique<control::BdotController>(b), linear_law(c), *c.laws.switching,
          c.laws.start_pointing ? control::ModeManager::pointing : control::ModeManager::detumble);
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
