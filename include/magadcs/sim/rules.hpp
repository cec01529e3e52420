// The cross-key rules of a scenario: what no key's own range can say, because it relates two or
// more keys (an RK4 step against the orbit's period, the flight hardware against the flight
// computer's period, the run against the field model's span, the work a run asks for against
// the limits of scenario.hpp). Each rule exists here once, with one text. simulate() refuses a
// scenario that breaks one ("scenario: KEY: message"); the scenario file's reader names the
// file and the line of KEY (io/scenario.hpp). docs/architecture.md lists them.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "magadcs/sim/scenario.hpp"

namespace magadcs::sim {

struct RuleViolation {
  // The scenario keys to change, as dotted paths of the file (docs/scenario.md), in order of
  // preference: a reader names the first one its file gives (a rule on the run's length names
  // duration_s or duration_orbits, whichever was written). Never empty.
  std::vector<std::string> keys;
  std::string message;
};

// The first rule sc breaks when flown by a flight computer of period_s (0: a continuous law),
// or nullopt; period_key names the key of that period in messages (modes.sample_period_s with
// a mode manager). sc must have passed the single-key checks (finite, positive where it says so).
std::optional<RuleViolation> first_violation(const Scenario& sc, double period_s,
                                             const std::string& period_key = "controller.sample_period_s");

// Throws Error("scenario: KEY: message") for the first rule sc breaks.
void check_rules(const Scenario& sc, double period_s,
                 const std::string& period_key = "controller.sample_period_s");

}  // namespace magadcs::sim
