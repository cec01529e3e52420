// Assembly: a checked scenario (io/scenario.hpp) made into what runs. The flight computer's laws
// are designed here (the LQR of eq. 5.43-5.44, the periodic LQR, B-dot's formula gain) and
// built (P-D, LQR, B-dot, the mode manager); the command line, campaigns, the thesis's
// reproduction and the Python module all assemble through this one step.
#pragma once

#include <memory>
#include <string>

#include "magadcs/control/controller.hpp"
#include "magadcs/io/scenario.hpp"

namespace magadcs::assemble {

// The flight computer's law of a checked scenario, designed. Throws Error "FILE:LINE: KEY:
// cause" (the line of the law's section) when the design fails.
std::unique_ptr<control::Controller> flight_law(const io::ScenarioConfig& config);

// A scenario and its assembled law.
struct LoadedScenario : io::ScenarioConfig {
  std::unique_ptr<control::Controller> controller;  // the nonlinear loop's
};

LoadedScenario assemble(io::ScenarioConfig config);

// Reads, checks and assembles a scenario file (io::read_scenario_file, then assemble).
LoadedScenario load_scenario(const std::string& path);
// The same from text; `source` names it in messages, `base_dir` resolves relative model paths.
LoadedScenario parse_scenario(const std::string& yaml_text, const std::string& source,
                              const std::string& base_dir = ".", const io::ParseOptions& options = {});

}  // namespace magadcs::assemble
