// Scenario files with the flight hardware, B-dot and modes (docs/scenario.md): the keys reach
// the specs in SI units, and each kind of bad input is refused at its file, line and key.
#include <gtest/gtest.h>

#include <string>

#include "io/scenario_error.hpp"
#include "magadcs/control/bdot.hpp"
#include "magadcs/control/modes.hpp"
#include "magadcs/control/pd.hpp"
#include "magadcs/design/capture.hpp"
#include "magadcs/design/detumble.hpp"
#include "magadcs/assemble/assemble.hpp"
#include "magadcs/io/scenario.hpp"
#include "magadcs/orbit/elements.hpp"
#include "support.hpp"

namespace magadcs::io {
namespace {
using assemble::LoadedScenario;
using assemble::load_scenario;
using assemble::parse_scenario;

constexpr double kDeg = M_PI / 180.0;

// line numbers matter: each test below names the line of the key it breaks
const std::string kGood = R"(name: hw
epoch: 2026-03-01T00:00:00
seed: 77
spacecraft:
  inertia_kgm2: [0.0018, 0.0017, 0.0016]
  max_moment_Am2: 0.05
orbit:
  elements: {a_km: 6878.137, e: 0.001, i_deg: 97.4}
attitude:
  w_degps: [10, -10, 10]
  w_frame: body_inertial
hardware:
  magnetometer:
    noise_nT_per_rtHz: 50
    bias_nT: [300, -200, 150]
    bias_walk_nT_per_rts: 0.5
    misalignment_deg: [0.5, -0.3, 0.4]
    quantum_nT: 13
    coil_coupling_nT_per_Am2: [[800, 50, 0], [30, 1200, 20], [0, 40, 600]]
  torquers:
    time_constant_s: [0.01, 0.02, 0.03]
    pwm_levels: 255
    duty: 0.8
    blanking_s: 0.1
    drive: pwm
    resistance_ohm: 40
    turns_area_m2: 0.6
modes:
  sample_period_s: 1.0
  detumble: {law: normalised, gain: avanzini_giulietti, filter_s: 1.0}
  pointing: {type: pd, Kp: [1.0e-4, 1.0e-4, 1.0e-4], Kd: [5.0e-3, 5.0e-3, 5.0e-3]}
  to_pointing: {below_degps: 0.5, hold_s: 300}
  to_detumble: {above_degps: 2.0}
integrator: {method: rk4, step_s: 1.0}
duration_s: 600
)";

std::string edit(const std::string& from, const std::string& to) { return test::replace_first(kGood, from, to); }

using test::expect_scenario_error;

TEST(ScenarioHardware, KeysReachTheSpecsInSiUnits) {
  const LoadedScenario ls = parse_scenario(kGood, "s.yaml");
  const sim::Scenario& sc = ls.scenario;
  EXPECT_EQ(sc.seed, 77u);
  ASSERT_TRUE(sc.hardware.magnetometer && sc.hardware.torquers);
  const control::MagnetometerSpec& m = *sc.hardware.magnetometer;
  EXPECT_DOUBLE_EQ(m.noise_density_T_rtHz, 50e-9);
  EXPECT_DOUBLE_EQ(m.bias_T[1], -200e-9);
  EXPECT_DOUBLE_EQ(m.bias_walk_T_rts, 0.5e-9);
  EXPECT_DOUBLE_EQ(m.misalignment_rad[2], 0.4 * kDeg);
  EXPECT_DOUBLE_EQ(m.quantum_T, 13e-9);
  EXPECT_DOUBLE_EQ(m.coil_coupling_T_per_Am2(1, 0), 30e-9);  // row 2, column 1: y's field of x's coil
  const control::TorquerSpec& t = *sc.hardware.torquers;
  EXPECT_DOUBLE_EQ(t.time_constant_s[2], 0.03);
  EXPECT_EQ(t.pwm_levels, 255);
  EXPECT_DOUBLE_EQ(t.duty, 0.8);
  EXPECT_DOUBLE_EQ(t.blanking_s, 0.1);
  EXPECT_EQ(t.drive, control::DriveKind::pwm);
  EXPECT_EQ(t.resistance_ohm, Eigen::Vector3d::Constant(40.0));
  const auto* mm = dynamic_cast<const control::ModeManager*>(ls.controller.get());
  ASSERT_NE(mm, nullptr);
  EXPECT_DOUBLE_EQ(mm->switching().to_pointing_below_radps, 0.5 * kDeg);
  EXPECT_DOUBLE_EQ(mm->switching().to_detumble_above_radps, 2.0 * kDeg);
  EXPECT_DOUBLE_EQ(mm->switching().hold_s, 300.0);
  EXPECT_EQ(mm->sample_period_s(), 1.0);
  const auto& b = dynamic_cast<const control::BdotController&>(mm->law(control::ModeManager::detumble));
  EXPECT_EQ(b.spec().law, control::BdotLaw::normalised);
  EXPECT_DOUBLE_EQ(b.spec().gain, control::avanzini_giulietti_gain(sc).k_w_Nms);
  EXPECT_DOUBLE_EQ(b.spec().filter_s, 1.0);
  EXPECT_EQ(b.spec().sample_period_s, 1.0);
  {
    const LoadedScenario f = parse_scenario(edit("hardware:\n", "hardware:\n  flight_field: {model: wmm-2025, degree: 3}\n"), "s.yaml");
    ASSERT_TRUE(f.scenario.hardware.flight_field.has_value());
    EXPECT_EQ(f.scenario.hardware.flight_field->options.degree, 3);
    EXPECT_FALSE(f.scenario.hardware.flight_field->frozen_year.has_value());
  }
  // the run goes, and reports its two modes
  const sim::Result r = sim::simulate(sc, *ls.controller);
  EXPECT_EQ(r.summary.modes.size(), 2u);
}

TEST(ScenarioHardware, BdotAsTheController) {
  const std::string modes = kGood.substr(kGood.find("modes:"), kGood.find("integrator:") - kGood.find("modes:"));
  std::string s = kGood;
  s.replace(s.find(modes), modes.size(), "controller: {type: bdot, law: bang_bang, sample_period_s: 1.0}\n");
  const LoadedScenario ls = parse_scenario(s, "s.yaml");
  const auto* b = dynamic_cast<const control::BdotController*>(ls.controller.get());
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->spec().law, control::BdotLaw::bang_bang);
  EXPECT_EQ(b->spec().max_Am2, Eigen::Vector3d::Constant(0.05));
  // bang-bang needs the torquers' full moment
  std::string no_max = s;
  no_max.replace(no_max.find("  max_moment_Am2: 0.05\n"), 23, "");
  no_max.replace(no_max.find("    pwm_levels: 255\n"), 20, "");
  no_max.replace(no_max.find("    drive: pwm\n"), 15, "");
  expect_scenario_error(no_max, 25, "controller.law", "give spacecraft.max_moment_Am2");
  // a classical law's gain is a number
  std::string cls = s;
  cls.replace(cls.find("law: bang_bang"), 14, "law: classical, gain: avanzini_giulietti");
  expect_scenario_error(cls, 28, "controller.gain", "for the normalised law");
}

// Acceptance 5: the bad input of the issue, each refused at its line and key.
TEST(ScenarioHardware, BadInputNamesTheKey) {
  expect_scenario_error(edit("noise_nT_per_rtHz: 50", "noise_nT_per_rtHz: -50"), 14,
                        "hardware.magnetometer.noise_nT_per_rtHz", "must be >= 0 (a noise density)");
  // magnitudes no magnetometer has (a run would end on a zero or infinite field, far from the key)
  expect_scenario_error(edit("noise_nT_per_rtHz: 50", "noise_nT_per_rtHz: 1e300"), 14,
                        "hardware.magnetometer.noise_nT_per_rtHz", "of any magnetometer");
  expect_scenario_error(edit("quantum_nT: 13", "quantum_nT: 1e5"), 18, "hardware.magnetometer.quantum_nT",
                        "above the 10000 nT of any magnetometer");
  expect_scenario_error(edit("bias_nT: [300, -200, 150]", "bias_nT: [3e300, -200, 150]"), 15,
                        "hardware.magnetometer.bias_nT", "of any magnetometer");
  expect_scenario_error(edit("bias_walk_nT_per_rts: 0.5", "bias_walk_nT_per_rts: -0.5"), 16,
                        "hardware.magnetometer.bias_walk_nT_per_rts", "must be >= 0");
  expect_scenario_error(edit("blanking_s: 0.1", "blanking_s: 1.0"), 24, "hardware.torquers.blanking_s",
                        "not shorter than the flight computer's period 1 s (modes.sample_period_s)");
  expect_scenario_error(edit("blanking_s: 0.1", "blanking_s: 2.5"), 24, "hardware.torquers.blanking_s",
                        "the coils would never be on");
  for (const char* d : {"0", "-0.2", "1.01"})
    expect_scenario_error(edit("duty: 0.8", std::string("duty: ") + d), 23, "hardware.torquers.duty", "must be in (0, 1]");
  expect_scenario_error(edit("{method: rk4, step_s: 1.0}", "{method: rk4, step_s: 2.0}"), 29, "modes.sample_period_s",
                        "shorter than the RK4 step (integrator.step_s) 2 s");
  expect_scenario_error(edit("    quantum_nT: 13\n", "    quantum_nT: 13\n    sample_period_s: 2\n"), 19,
                        "hardware.magnetometer.sample_period_s", "could not give a reading every cycle");
  expect_scenario_error(edit("to_detumble: {above_degps: 2.0}", "to_detumble: {above_degps: 0.4}"), 33,
                        "modes.to_detumble.above_degps", "hysteresis");
  expect_scenario_error(edit("time_constant_s: [0.01, 0.02, 0.03]", "time_constant_s: [0.01, -0.02, 0.03]"), 21,
                        "hardware.torquers.time_constant_s", "must be >= 0 on every axis");
  expect_scenario_error(edit("pwm_levels: 255", "pwm_levels: 2.5"), 22, "hardware.torquers.pwm_levels", "whole number");
  expect_scenario_error(edit("drive: pwm", "drive: h-bridge"), 25, "hardware.torquers.drive", "linear, pwm");
  expect_scenario_error(edit("seed: 77", "seed: -1"), 3, "seed", "whole number");
  expect_scenario_error(edit("seed: 77", "seed: 1.5"), 3, "seed", "whole number");
  expect_scenario_error(edit("misalignment_deg: [0.5, -0.3, 0.4]", "misalignment_deg: [40, 0, 0]"), 17,
                        "hardware.magnetometer.misalignment_deg", "small rotation");
  expect_scenario_error(edit("  to_pointing: {below_degps: 0.5, hold_s: 300}", "  to_pointing: {below_degps: 0.5, hold_s: -3}"),
                        32, "modes.to_pointing.hold_s", "must be >= 0");
  expect_scenario_error(edit("name: hw", "name: hw\ncontroller: {type: none}"), 2, "controller", "modes are given");
  expect_scenario_error(edit("hardware:\n", "hardware:\n  flight_field: {model: wmm-2025, year: 1990}\n"), 13,
                        "hardware.flight_field.year", "outside the span");
  expect_scenario_error(edit("hardware:\n", "hardware:\n  flight_field: {model: wmm-2025, degree: 13}\n"), 13,
                        "hardware.flight_field.degree", "1..12");
  expect_scenario_error(edit("hardware:\n", "hardware:\n  flight_field: {model: nosuch.cof}\n"), 13,
                        "hardware.flight_field.model", "nosuch.cof");
  expect_scenario_error(edit("pointing: {type: pd,", "pointing: {type: bdot,"), 31, "modes.pointing.type", "pd, lqr or periodic_lqr");
  // a noisy magnetometer with a continuous law: no flight computer to read it
  const std::string modes = kGood.substr(kGood.find("modes:"), kGood.find("integrator:") - kGood.find("modes:"));
  std::string cont = kGood;
  cont.replace(cont.find(modes), modes.size(),
               "controller: {type: pd, Kp: [1.0e-4, 1.0e-4, 1.0e-4], Kd: [5.0e-3, 5.0e-3, 5.0e-3]}\n");
  expect_scenario_error(cont, 21, "hardware.torquers", "need a sampled flight computer: give controller.sample_period_s");
}

// A law without a type: yaml-cpp threw InvalidNode ("internal: invalid node; first invalid key:
// \"type\"") where the reader asked whether the missing type was bdot (found by reasoning for
// the fuzz run of docs/robustness.md; fuzz/regressions/scenario/*-without-type-invalid-node.yaml).
TEST(ScenarioHardware, ALawWithoutATypeIsRefusedAtItsKey) {
  expect_scenario_error(edit("pointing: {type: pd, ", "pointing: {"), 31, "modes.pointing.type", "required key is missing");
  const std::string modes = kGood.substr(kGood.find("modes:"), kGood.find("integrator:") - kGood.find("modes:"));
  std::string ctl = kGood;
  ctl.replace(ctl.find(modes), modes.size(),
              "controller: {Kp: [1.0e-4, 1.0e-4, 1.0e-4], Kd: [5.0e-3, 5.0e-3, 5.0e-3], sample_period_s: 1.0}\n");
  expect_scenario_error(ctl, 28, "controller.type", "required key is missing");
}

// modes with a capture law (docs/scenario.md, "modes"): the keys, the designed gains and each
// kind of bad input at its line.
std::string with_capture(const std::string& text = kGood) {
  return test::replace_first(text, "  to_pointing: {below_degps: 0.5, hold_s: 300}\n",
                             "  to_capture: {below_degps: 0.5, hold_s: 300}\n"   // line 32
                             "  capture: {type: scaled_pd, damping: 1.5}\n"      // 33
                             "  to_pointing: {below_deg: 10, hold_s: 600}\n"     // 34
                             "  back_to_capture: {above_deg: 30}\n");            // 35
}

TEST(ScenarioHardware, CaptureKeysAndTheDesignedGains) {
  const LoadedScenario ls = parse_scenario(with_capture(), "s.yaml");
  const auto* mm = dynamic_cast<const control::ModeManager*>(ls.controller.get());
  ASSERT_NE(mm, nullptr);
  ASSERT_TRUE(mm->has_capture());
  const control::ModeSwitching& sw = mm->switching();
  EXPECT_DOUBLE_EQ(sw.to_pointing_below_radps, 0.5 * kDeg);
  EXPECT_DOUBLE_EQ(sw.hold_s, 300.0);
  EXPECT_DOUBLE_EQ(sw.capture_to_pointing_below_rad, 10.0 * kDeg);
  EXPECT_DOUBLE_EQ(sw.capture_hold_s, 600.0);
  EXPECT_DOUBLE_EQ(sw.pointing_to_capture_above_rad, 30.0 * kDeg);
  EXPECT_EQ(sw.max_changes, control::kDefaultMaxModeChanges);
  EXPECT_EQ(mm->mode_names().size(), 3u);
  // the capture law: the scaled P-D of the inertia's largest moment at the orbit's mean motion
  // (a key given: no Floquet choice, tests/sim/test_capture_examples.cpp checks that one)
  const auto* pd = mm->law(control::ModeManager::capture).pd_form();
  ASSERT_NE(pd, nullptr);
  const double a = 6878.137e3, n = std::sqrt(ls.scenario.mu / (a * a * a));
  const control::CaptureGains g = control::scaled_pd_gains(ls.scenario.spacecraft.inertia, n);
  EXPECT_NEAR(g.J_max_kgm2, 0.0018, 1e-15);
  EXPECT_NEAR(pd->Kp(0, 0), g.kp_Nm_per_rad, 1e-9 * g.kp_Nm_per_rad);  // a from the elements: 1e-9
  EXPECT_NEAR(pd->Kd(2, 2), g.kd_Nms_per_rad, 1e-9 * g.kd_Nms_per_rad);
  EXPECT_EQ(pd->Kp(0, 1), 0.0);
  EXPECT_EQ(pd->law, control::MomentLaw::projection);
  // given, the bandwidth is used as it is
  const LoadedScenario l1 = parse_scenario(
      test::replace_first(with_capture(), "damping: 1.5}", "damping: 1.5, bandwidth_mean_motions: 1.0}"),
      "s.yaml");
  const auto* m1 = dynamic_cast<const control::ModeManager*>(l1.controller.get());
  ASSERT_NE(m1, nullptr);
  const control::CaptureGains g1 = control::scaled_pd_gains(ls.scenario.spacecraft.inertia, n, 1.0);
  EXPECT_NEAR(m1->law(control::ModeManager::capture).pd_form()->Kp(1, 1), g1.kp_Nm_per_rad, 1e-9 * g1.kp_Nm_per_rad);
  // an explicit P-D, the bound and the start
  const LoadedScenario l2 = parse_scenario(
      test::replace_first(with_capture(), "  capture: {type: scaled_pd, damping: 1.5}\n",
                          "  capture: {type: pd, law: projection, Kp: [1.0e-7, 1.0e-7, 1.0e-7], Kd: [1.0e-4, 1.0e-4, "
                          "1.0e-4]}\n  max_mode_changes: 4\n  start: capture\n"),
      "s.yaml");
  const auto* m2 = dynamic_cast<const control::ModeManager*>(l2.controller.get());
  ASSERT_NE(m2, nullptr);
  EXPECT_EQ(m2->switching().max_changes, 4);
  EXPECT_EQ(m2->mode(), control::ModeManager::capture);
  EXPECT_DOUBLE_EQ(m2->law(control::ModeManager::capture).pd_form()->Kd(1, 1), 1.0e-4);
}

TEST(ScenarioHardware, CaptureBadInputNamesTheKey) {
  const std::string c = with_capture();
  expect_scenario_error(test::replace_first(kGood, "  to_detumble:", "  to_capture: {below_degps: 0.5}\n  to_detumble:"), 33,
                        "modes.to_capture", "used with modes.capture only");
  expect_scenario_error(test::replace_first(c, "{above_deg: 30}", "{above_deg: 5}"), 35,
                        "modes.back_to_capture.above_deg", "must be above modes.to_pointing.below_deg");
  expect_scenario_error(test::replace_first(c, "{below_deg: 10,", "{below_deg: 180,"), 34,
                        "modes.to_pointing.below_deg", "must be below 180");
  expect_scenario_error(test::replace_first(c, "{below_deg: 10, hold_s: 600}", "{below_degps: 0.5, hold_s: 600}"), 34,
                        "modes.to_pointing.below_deg", "required key is missing");
  expect_scenario_error(test::replace_first(c, "{below_deg: 10,", "{below_deg: 10, below_degps: 3.0,"), 34,
                        "modes.to_pointing.below_degps", "must be below modes.to_detumble.above_degps");
  expect_scenario_error(test::replace_first(c, "type: scaled_pd", "type: bdot"), 33, "modes.capture.type", "scaled_pd");
  expect_scenario_error(test::replace_first(c, "type: scaled_pd", "type: scaled_pd, bandwidth_mean_motions: 0"), 33,
                        "modes.capture.bandwidth_mean_motions", "positive");
  expect_scenario_error(test::replace_first(c, "type: scaled_pd", "type: scaled_pd, Kp: 1"), 33, "modes.capture", "Kp");
  expect_scenario_error(test::replace_first(c, "type: scaled_pd", "type: scaled_pd, integral_limit_deg: 5"), 33,
                        "modes.capture.integral_limit_deg", "used with integral_orbits only");
  expect_scenario_error(test::replace_first(c, "type: scaled_pd", "type: scaled_pd, integral_orbits: 0"), 33,
                        "modes.capture.integral_orbits", "positive");
  expect_scenario_error(
      test::replace_first(c, "type: scaled_pd", "type: scaled_pd, integral_orbits: 2, integral_limit_deg: 100"), 33,
      "modes.capture.integral_limit_deg", "at most 90");
  expect_scenario_error(test::replace_first(c, "  back_to_capture:", "  max_mode_changes: 1\n  back_to_capture:"), 35,
                        "modes.max_mode_changes", "2..1000000");
  expect_scenario_error(test::replace_first(kGood, "  to_detumble:", "  start: capture\n  to_detumble:"), 33, "modes.start",
                        "capture");
  // the torquers' error feedback needs duty steps to feed back
  expect_scenario_error(test::replace_first(kGood, "    pwm_levels: 255\n", "    quantisation: error_feedback\n"), 22,
                        "hardware.torquers.quantisation", "give hardware.torquers.pwm_levels");
  const LoadedScenario ok =
      parse_scenario(test::replace_first(kGood, "    pwm_levels: 255\n", "    pwm_levels: 255\n    quantisation: error_feedback\n"),
                     "s.yaml");
  EXPECT_EQ(ok.scenario.hardware.torquers->quantisation, control::Quantisation::error_feedback);
}

// An orbit the reader accepted and the run's checks could not use: the period of a hyperbolic or
// rectilinear orbit.state, or of elements whose state's norms overflow (a_km 1e200), failed as
// "orbit state: ..." without the file and the line (the fuzz run of 2026-12-18, docs/robustness.md;
// fuzz/regressions/scenario/orbit-*.yaml).
TEST(ScenarioHardware, AnOrbitWithoutAPeriodIsRefusedAtItsKey) {
  const std::string el = "  elements: {a_km: 6878.137, e: 0.001, i_deg: 97.4}";
  expect_scenario_error(edit(el, "  elements: {a_km: 1.0e200, e: 0.001, i_deg: 97.4}"), 8, "orbit.elements",
                        "a_km 1e+200 km is too large to compute with");
  expect_scenario_error(edit(el, "  state: {r_km: [7000, 0, 0], v_kmps: [0, 20, 0]}"), 8, "orbit.state",
                        "is not on an elliptic orbit");
  expect_scenario_error(edit(el, "  state: {r_km: [7000, 0, 0], v_kmps: [7, 0, 0]}"), 8, "orbit.state",
                        "rectilinear motion");
}

}  // namespace
}  // namespace magadcs::io
