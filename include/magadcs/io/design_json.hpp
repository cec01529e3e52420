// The JSON documents of the design commands (indented by 2, numbers round-trip): `magadcs
// design --json`, `floquet --json`, `robustness --json`, and the result of `optimize`'s
// search. The command line writes them and the Python module returns them parsed, so both
// give the same numbers to the last digit. Keys are documented in docs/control.md.
#pragma once

#include <optional>
#include <string>

#include "magadcs/design/design.hpp"
#include "magadcs/design/robustness.hpp"
#include "magadcs/design/scenario_optimize.hpp"
#include "magadcs/io/scenario.hpp"

namespace magadcs::io {

std::string floquet_json(const control::FloquetResult& f);

// The design of ls's controller section; with the check over several orbits (design's
// multi_orbit_check) where one was made: keys floquet_5_orbits and verdict_5_orbits.
std::string design_json(const ScenarioConfig& ls, const control::Design& d,
                        const std::optional<control::FloquetResult>& over_orbits = std::nullopt);

// The search's start and result (kind lqr: q_diag, K; kind pd: Kp, Kd), with the options that
// shaped it.
std::string optimize_json(const ScenarioConfig& ls, const control::ScenarioOptimizeOptions& opt,
                          const control::ScenarioOptimizeResult& r);

// The capture angles, with the options as the user gave them in degrees.
struct RobustnessRequest {
  double resolution_deg, min_angle_deg, max_angle_deg;
};
// controller: the name of the law the runs flew (control::Controller::name).
std::string robustness_json(const ScenarioConfig& ls, const std::string& controller,
                            const control::RobustnessOptions& o, const RobustnessRequest& given,
                            const control::RobustnessResult& r);

}  // namespace magadcs::io
