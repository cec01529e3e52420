// The dispersions of a Monte Carlo campaign, read from a scenario file's `dispersions:` section
// (docs/campaign.md documents every key), and run i's dispersed truth.
//
//   dispersions:
//     seed: 42                                                   # the campaign's seed
//     spacecraft.residual_dipole_Am2: {normal: {sd: 0.001}}      # per component, about the nominal
//     spacecraft.inertia_kgm2: {moment_sd_rel: 0.05, axis_sd_deg: 1}   # control::perturb_inertia
//     attitude.q_bo: {rotation_deg: 5}                           # the nominal turned by 5 deg
//     attitude.w_radps: {uniform: {lo: -1e-3, hi: 1e-3}}
//     orbit.elements.raan_deg: {truncated_normal: {sd: 2, lo: 350, hi: 360}}
//     epoch: {offset_s: {uniform: {lo: 0, hi: 86400}}}
//
// A key is a scenario key of the truth model, in the scenario file's own unit: the value drawn
// replaces the file's value (or its default, for the keys that have one) before the run's
// scenario is read, so the reader's checks apply to every draw. The controller's keys
// (controller, modes, attitude.target_q_bo, hardware.flight_field) and the run's settings
// (integrator, output_step_s, duration, settling, seed, name, conventions) are not
// dispersible: the controller is designed once on the nominal scenario and flown on every
// dispersed truth, which is what a campaign tests.
//
// Run i is a pure function of (scenario text, campaign seed, i): its seed is
// stream_seed(campaign seed, i), each key draws from its own stream stream_seed(run seed,
// hash of the key) (so adding a key changes no other key's draws), and the run's sensor seed
// (sim::Scenario::seed) is stream_seed(run seed, hash of "seed") cut to 53 bits.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "magadcs/design/dispersion.hpp"
#include "magadcs/io/scenario.hpp"

namespace magadcs::io {

struct Dispersion {
  enum class Form {
    distribution,  // a number or each component of a list: `per_component`
    rotation,      // attitude.q_bo: the nominal turned by a rotation of rotation_rad
    inertia,       // spacecraft.inertia_kgm2: control::perturb_inertia of the nominal
    epoch_offset,  // epoch: an offset [s] drawn from per_component[0]
  };
  std::string key;  // as written, without "dispersions."
  Form form = Form::distribution;
  std::vector<control::Distribution> per_component;
  bool is_list = false;  // a list in the file (names carry [j]) rather than one number
  bool absent = false;   // not in the scenario file: its default is the nominal
  double rotation_rad = 0.0;
  double moment_sd_rel = 0.0, axis_sd_rad = 0.0;
  int line = 0;  // of the key in the dispersions section
};

struct Dispersions {
  std::uint64_t seed = 0;
  std::vector<Dispersion> keys;  // in the file's order
};

// The dispersions section of a scenario file (none: no keys, seed 0). Every problem is an Error
// "FILE:LINE: dispersions.KEY: cause": an unknown key, a controller's key or a run setting, a
// key neither in the file nor with a default, a negative standard deviation, an empty interval,
// a parameter list of the wrong length.
Dispersions parse_dispersions(const std::string& yaml_text, const std::string& source);

// One value a run applied: "spacecraft.residual_dipole_Am2[1]", "attitude.q_bo[3]" (the
// turned quaternion), "spacecraft.inertia_kgm2[0][1]" (the six of the upper triangle),
// "epoch.offset_s"; in the scenario file's unit.
struct AppliedValue {
  std::string name;
  double value = 0.0;
};

struct DispersedScenario {
  ScenarioConfig config;  // the run's truth and laws, read and checked (nothing designed)
  std::vector<AppliedValue> applied;
  std::uint64_t run_seed = 0;
  // the reader's Error for a draw out of a key's range (the run fails; `config` is then empty)
  std::optional<std::string> failure;
};

std::uint64_t run_seed(std::uint64_t campaign_seed, std::uint64_t index);

// Run `index` of the campaign: the scenario text with its dispersions drawn and applied, read
// with `options` (a campaign reads the truth only, with the nominal's field model). A draw out
// of a key's range (a truncated normal keeps draws in range) is DispersedScenario::failure;
// Errors of the text itself (as parse_scenario's) are thrown.
DispersedScenario disperse(const std::string& yaml_text, const std::string& source,
                           const std::string& base_dir, const Dispersions& dispersions,
                           std::uint64_t campaign_seed, std::uint64_t index, ParseOptions options);

}  // namespace magadcs::io
