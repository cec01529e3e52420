// Scenario files (YAML, yaml-cpp): a spacecraft, its orbit, the field, the initial attitude,
// the controller, the integrator and the run. docs/scenario.md documents every key.
//
// Every problem is an Error "FILE:LINE: KEY.PATH: cause": unknown keys, wrong types, missing
// required keys and values out of range.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include "magadcs/control/controller.hpp"
#include "magadcs/design/design.hpp"
#include "magadcs/design/tune.hpp"
#include "magadcs/sim/simulator.hpp"

namespace magadcs::io {

struct LoadedScenario {
  sim::Scenario scenario;
  std::unique_ptr<control::Controller> controller;  // the nonlinear loop's (an LQR is designed)
  control::DesignSpec design;                       // the controller section, for magadcs design
  std::string source;  // the file
};

// A scenario's name: it names the run in messages, JSON and the report, and its case folder
// there. Throws Error "name '...': cause" unless it is valid UTF-8 of 1 to kMaxNameBytes bytes,
// without control characters or a path separator (/ or \\), and does not start with '.'
// (".." would be the report's own folder).
inline constexpr std::size_t kMaxNameBytes = 100;
void check_scenario_name(const std::string& name);

LoadedScenario load_scenario(const std::string& path);
// The same from text; `source` names it in messages, `base_dir` resolves relative model paths.
LoadedScenario parse_scenario(const std::string& yaml_text, const std::string& source,
                              const std::string& base_dir = ".");

// How much of a scenario parse_scenario builds. A campaign designs its controller once, on the
// nominal scenario, and reads each run's dispersed truth without it (io/dispersions.hpp).
struct ParseOptions {
  // false: the truth only (LoadedScenario::controller stays empty and no LQR is designed; the
  // controller section is still read and checked, and LoadedScenario::design is filled)
  bool design_controller = true;
  // used in place of loading field.model (the runs of a campaign share the nominal's model,
  // which no dispersion can change); empty: loaded from the file's name
  std::shared_ptr<const field::FieldModel> field_model;
  // added to the file's epoch as it is read, before anything depends on it [s]
  double epoch_offset_s = 0.0;
};
LoadedScenario parse_scenario(const std::string& yaml_text, const std::string& source,
                              const std::string& base_dir, const ParseOptions& options);

// A requirements file for `magadcs tune` (control/tune.hpp), every key with its unit:
//   settle: {within_orbits: 5, to_deg: 2}
//   peak_moment_Am2: 0.1                 # or [x, y, z], per body axis
//   mean_power: {max_W: 0.2, W_per_Am2_squared: 12.5}   # or [kx, ky, kz]
//   floquet_radius_max: 0.8
// Errors name the file, the line and the key: unknown keys (a unit the key does not carry, say
// peak_moment_mAm2, is an unknown key), wrong types, values out of range, and requirements that
// contradict each other (settle given both in orbits and seconds that disagree).
control::Requirements load_requirements(const std::string& path);
control::Requirements parse_requirements(const std::string& yaml_text, const std::string& source);

}  // namespace magadcs::io
