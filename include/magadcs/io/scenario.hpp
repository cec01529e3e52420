// Scenario files (YAML, yaml-cpp): a spacecraft, its orbit, the field, the initial attitude,
// the controller, the integrator and the run. docs/scenario.md documents every key. The reader
// gives a checked configuration; assemble/assemble.hpp designs its laws and gives what runs.
//
// Every problem is an Error "FILE:LINE: KEY.PATH: cause": unknown keys, wrong types, missing
// required keys and values out of range.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include "magadcs/control/bdot.hpp"
#include "magadcs/control/modes.hpp"
#include "magadcs/design/design.hpp"
#include "magadcs/design/tune.hpp"
#include "magadcs/sim/scenario.hpp"

namespace magadcs::io {

// The capture law of modes.capture (control/modes.hpp, design/capture.hpp), read, not designed.
struct CaptureConfig {
  enum class Kind {
    scaled_pd,  // Lovera & Astolfi's scaled P-D, its gains designed by the assembly
    pd,         // a P-D with the file's Kp and Kd
  };
  Kind kind = Kind::scaled_pd;
  std::optional<double> bandwidth_mean_motions;  // scaled_pd: w_n / n (unset: the design's default)
  std::optional<double> damping;                 // scaled_pd: zeta (unset: the design's default)
  std::optional<double> integral_orbits;         // scaled_pd: integral action's time T_i in orbits (unset: none)
  double integral_limit_deg = 10.0;              // scaled_pd with integral: the clip of z / T_i
  control::DesignSpec pd;                        // pd: its Kp, Kd and moment law
  std::string at;                                // "FILE:LINE: modes.capture"
};

// The flight computer's laws as the file gives them (controller, or modes), read and checked but
// not designed: assemble/assemble.hpp designs and builds them.
struct LawConfig {
  enum class Kind {
    linear,  // controller.type none, pd, lqr or periodic_lqr (ScenarioConfig::design)
    bdot,    // controller.type bdot
    modes,   // modes: B-dot (detumble), a capture law where given and the linear law (pointing) under a mode manager
  };
  Kind kind = Kind::linear;
  // Kind::bdot: the law; Kind::modes: the detumble law (its period the manager's)
  std::optional<control::BdotSpec> bdot;
  // its gain is the Avanzini-Giulietti formula of the scenario (gain: avanzini_giulietti),
  // computed by the assembly; where the file asks for it ("FILE:LINE: KEY" of the gain)
  std::optional<std::string> bdot_formula_gain_at;
  std::optional<control::ModeSwitching> switching;  // Kind::modes
  std::optional<CaptureConfig> capture;             // Kind::modes with modes.capture
  control::ModeManager::Mode start = control::ModeManager::detumble;  // Kind::modes: modes.start
  // The flight computer's period [s] (0: a continuous law)
  double sample_period_s = 0.0;
  // "FILE:LINE: KEY" of the linear law's section (controller or modes.pointing): its design's
  // errors are reported there
  std::string linear_at;
};

// A scenario file read and checked: the truth (sim::Scenario), the linear law's section and the
// flight computer's laws. Nothing is designed.
struct ScenarioConfig {
  sim::Scenario scenario;
  control::DesignSpec design;  // the linear law's section (controller or modes.pointing), for magadcs design
  LawConfig laws;
  std::string source;  // the file
};

// A scenario's name: it names the run in messages, JSON and the report, and its case folder
// there. Throws Error "name '...': cause" unless it is valid UTF-8 of 1 to kMaxNameBytes bytes,
// without control characters or a path separator (/ or \\), and does not start with '.'
// (".." would be the report's own folder).
inline constexpr std::size_t kMaxNameBytes = 100;
void check_scenario_name(const std::string& name);

// How a scenario is read.
struct ParseOptions {
  // used in place of loading field.model (the runs of a campaign share the nominal's model,
  // which no dispersion can change); empty: loaded from the file's name
  std::shared_ptr<const field::FieldModel> field_model;
  // added to the file's epoch as it is read, before anything depends on it [s]
  double epoch_offset_s = 0.0;
};

// Reads and checks a scenario: every key's type and range, and every rule between keys
// (sim/rules.hpp), each with the file and line. Designs nothing.
ScenarioConfig read_scenario_file(const std::string& path);
// The same from text; `source` names it in messages, `base_dir` resolves relative model paths.
ScenarioConfig read_scenario(const std::string& yaml_text, const std::string& source,
                             const std::string& base_dir = ".", const ParseOptions& options = {});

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
