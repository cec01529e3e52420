// Scenario files (YAML, yaml-cpp): a spacecraft, its orbit, the field, the initial attitude,
// the controller, the integrator and the run. docs/scenario.md documents every key.
//
// Every problem is an Error "FILE:LINE: KEY.PATH: cause": unknown keys, wrong types, missing
// required keys and values out of range.
#pragma once

#include <memory>
#include <string>

#include "magadcs/control/controller.hpp"
#include "magadcs/control/design.hpp"
#include "magadcs/sim/simulator.hpp"

namespace magadcs::io {

struct LoadedScenario {
  sim::Scenario scenario;
  std::unique_ptr<control::Controller> controller;  // the nonlinear loop's (an LQR is designed)
  control::DesignSpec design;                       // the controller section, for magadcs design
  std::string source;  // the file
};

LoadedScenario load_scenario(const std::string& path);
// The same from text; `source` names it in messages, `base_dir` resolves relative model paths.
LoadedScenario parse_scenario(const std::string& yaml_text, const std::string& source,
                              const std::string& base_dir = ".");

}  // namespace magadcs::io
