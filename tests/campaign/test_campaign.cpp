// Campaigns (magadcs/campaign, magadcs/io/dispersions.hpp): every dispersible key reaches the
// run's scenario, bad dispersions are errors naming file, line and key, runs are the same bit
// for bit on 1 and 2 threads, the database refuses another campaign and a newer schema, and a
// full disk loses no committed run.
#include <gtest/gtest.h>

#include <algorithm>
#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "magadcs/campaign/campaign.hpp"
#include "magadcs/campaign/database.hpp"
#include "magadcs/error.hpp"
#include "magadcs/orbit/elements.hpp"
#include "support.hpp"

namespace {

using namespace magadcs;
namespace fs = std::filesystem;
constexpr double kDeg = M_PI / 180.0;

// A scenario in which every dispersible key of the elements form is present and used.
const std::string kEveryKey = R"(name: every-key
epoch: 2026-03-01T00:00:00
spacecraft:
  inertia_kgm2: [0.035, 0.034, 0.007]
  residual_dipole_Am2: [0.0002, 0.0, -0.0001]
  max_moment_Am2: 0.2
  surface: {box: {size_m: [0.1, 0.1, 0.3], com_offset_m: [0.001, 0.002, 0.01], cd: 2.2, specular: 0.1, diffuse: 0.2}}
orbit:
  elements: {a_km: 6878.137, e: 0.001, i_deg: 97.4, raan_deg: 45, argp_deg: 10, nu_deg: 20}
field:
  model: igrf-14
  degree: 8
  earth_rotation: {angle_at_epoch_deg: 100, rate_radps: 7.2921158553e-5}
attitude:
  q_bo: [0.0616, 0.0436, 0.0218, 0.9969]
  w_radps: [0.0002, -0.0001, 0.00015]
environment:
  atmosphere: {model: harris-priester, f107_sfu: 150, cos_exponent: 4}
  sun_step_s: 3600
hardware:
  magnetometer: {noise_nT_per_rtHz: 50, sample_period_s: 0.5, bias_nT: [300, -200, 150], bias_walk_nT_per_rts: 0.5,
                 scale_factor: [0.002, -0.001, 0.0015], misalignment_deg: [0.5, -0.3, 0.4], quantum_nT: 13, range_nT: 800000}
  torquers: {time_constant_s: 0.01, pwm_levels: 255, duty: 0.8, blanking_s: 0.1, drive: pwm, resistance_ohm: 40, turns_area_m2: 2.5}
  gyro: {arw_deg_per_rth: 0.3, rrw_deg_per_h_per_rth: 2, bias_deg_per_h: [10, -5, 3], scale_factor: [0.001, 0, 0],
         misalignment_deg: [0.1, 0, 0], quantum_deg_per_s: 0.001, range_deg_per_s: 250}
  sun_sensors: {noise_sigma: 0.01, threshold: 0.05, detectors: [{normal: [1, 0, 0]}, {normal: [-1, 0, 0]}, {normal: [0, 1, 0]},
                {normal: [0, -1, 0]}, {normal: [0, 0, 1]}, {normal: [0, 0, -1]}]}
  camera: {boresight: [0.94, 0, 0.34], fov_deg: 67, sun_sigma_deg: 0.1, nadir_sigma_deg: 0.2}
  estimator: {initial_error_deg: [1, 2, 3], initial_bias_estimate_deg_per_h: [1, 1, 1], attitude_sigma0_deg: 5}
controller: {type: lqr, Q: [3.0e-3, 3.0e-3, 3.0e-3, 1, 1, 1], sample_period_s: 1.0}
integrator: {method: rk4, step_s: 1}
duration_s: 100
)";
// The other forms: the orbit as a state, the rate in deg/s.
const std::string kStateForm = R"(name: state-form
epoch: 2026-03-01T00:00:00
spacecraft: {inertia_kgm2: [0.035, 0.034, 0.007]}
orbit:
  state: {r_km: [6878.137, 0, 0], v_kmps: [0, 1.0, 7.5]}
attitude: {w_degps: [0.01, -0.02, 0.005]}
field: {model: igrf-14, kind: tilted_dipole}
controller: {type: lqr, Q: [3.0e-3, 3.0e-3, 3.0e-3, 1, 1, 1]}
integrator: {method: rk4, step_s: 1}
duration_s: 100
)";

// A short, fast campaign: 10 min of LQR on the tilted dipole.
const std::string kQuick = R"(name: quick
epoch: 2026-03-01T00:00:00
spacecraft:
  inertia_kgm2: [0.035, 0.034, 0.007]
  max_moment_Am2: 0.2
orbit:
  elements: {a_km: 6878.137, e: 0.001, i_deg: 97.4}
field: {model: igrf-14, kind: tilted_dipole}
attitude:
  q_bo: [0.0616, 0.0436, 0.0218, 0.9969]
  w_radps: [0.0002, -0.0001, 0.00015]
controller:
  type: lqr
  Q: [3.0e-3, 3.0e-3, 3.0e-3, 1, 1, 1]
  sample_period_s: 1.0
integrator: {method: rk4, step_s: 1}
duration_s: 600
output_step_s: 30
settling: {angle_deg: 5}
dispersions:
  seed: 42
  spacecraft.residual_dipole_Am2: {normal: {sd: 0.001}}
  spacecraft.inertia_kgm2: {moment_sd_rel: 0.05, axis_sd_deg: 1}
  attitude.q_bo: {rotation_deg: 5}
  attitude.w_radps: {uniform: {lo: -0.001, hi: 0.001}}
  epoch: {offset_s: {uniform: {lo: 0, hi: 86400}}}
  orbit.elements.raan_deg: {uniform: {lo: 0, hi: 360}}
)";

std::string with_dispersion(const std::string& base, const std::string& key, const std::string& spec) {
  return base + "dispersions:\n  seed: 7\n  " + key + ": " + spec + "\n";
}

double applied(const io::DispersedScenario& d, const std::string& name) {
  for (const io::AppliedValue& v : d.applied)
    if (v.name == name) return v.value;
  ADD_FAILURE() << "no applied value " << name;
  return NAN;
}

const env::Plate& face(const sim::Scenario& sc, int axis, double sign) {
  for (const env::Plate& p : sc.spacecraft.plates)
    if (p.normal_body[axis] * sign > 0.5) return p;
  throw Error("no face");
}

struct KeyCase {
  std::string key, spec;
  int n;                                                 // components (1: a number)
  std::function<double(const sim::Scenario&, int)> get;  // in the file's unit
};

std::vector<KeyCase> key_cases() {
  auto el = [](const sim::Scenario& sc) { return orbit::to_elements(sc.orbit0, sc.mu); };
  return {
      {"spacecraft.residual_dipole_Am2", "{normal: {sd: 1.0e-3}}", 3,
       [](const sim::Scenario& sc, int j) { return sc.spacecraft.residual_dipole_Am2[j]; }},
      {"spacecraft.max_moment_Am2", "{uniform: {lo: 0.1, hi: 0.3}}", 1,
       [](const sim::Scenario& sc, int) { return sc.spacecraft.limits.max_Am2[2]; }},
      {"spacecraft.surface.box.size_m", "{uniform: {lo: 0.09, hi: 0.11}}", 3,
       [](const sim::Scenario& sc, int j) {
         return face(sc, j, 1).cp_body_m[j] - face(sc, j, -1).cp_body_m[j];
       }},
      {"spacecraft.surface.box.com_offset_m", "{normal: {sd: 0.001}}", 3,
       [](const sim::Scenario& sc, int j) {
         return -(face(sc, j, 1).cp_body_m[j] + face(sc, j, -1).cp_body_m[j]) / 2;
       }},
      {"spacecraft.surface.box.cd", "{uniform: {lo: 2.0, hi: 2.4}}", 1,
       [](const sim::Scenario& sc, int) { return sc.spacecraft.plates[3].cd; }},
      {"spacecraft.surface.box.specular", "{uniform: {lo: 0.05, hi: 0.15}}", 1,
       [](const sim::Scenario& sc, int) { return sc.spacecraft.plates[3].specular; }},
      {"spacecraft.surface.box.diffuse", "{uniform: {lo: 0.25, hi: 0.35}}", 1,
       [](const sim::Scenario& sc, int) { return sc.spacecraft.plates[3].diffuse; }},
      {"orbit.elements.a_km", "{normal: {sd: 1}}", 1,
       [=](const sim::Scenario& sc, int) { return el(sc).a_m / 1e3; }},
      {"orbit.elements.e", "{uniform: {lo: 0.002, hi: 0.003}}", 1,
       [=](const sim::Scenario& sc, int) { return el(sc).e; }},
      {"orbit.elements.i_deg", "{normal: {sd: 0.5}}", 1,
       [=](const sim::Scenario& sc, int) { return el(sc).i_rad / kDeg; }},
      {"orbit.elements.raan_deg", "{normal: {sd: 1}}", 1,
       [=](const sim::Scenario& sc, int) { return el(sc).raan_rad / kDeg; }},
      {"orbit.elements.argp_deg", "{normal: {sd: 1}}", 1,
       [=](const sim::Scenario& sc, int) { return el(sc).argp_rad / kDeg; }},
      {"orbit.elements.nu_deg", "{normal: {sd: 1}}", 1,
       [=](const sim::Scenario& sc, int) { return el(sc).nu_rad / kDeg; }},
      {"field.degree", "{uniform: {lo: 5, hi: 5}}", 1,
       [](const sim::Scenario& sc, int) { return static_cast<double>(sc.field.options.degree); }},
      {"field.earth_rotation.angle_at_epoch_deg", "{uniform: {lo: 0, hi: 90}}", 1,
       [](const sim::Scenario& sc, int) { return *sc.field.theta_g0_rad / kDeg; }},
      {"field.earth_rotation.rate_radps", "{normal: {sd: 1.0e-7}}", 1,
       [](const sim::Scenario& sc, int) { return sc.field.earth_rate_radps; }},
      {"attitude.w_radps", "{normal: {sd: 1.0e-4}}", 3,
       [](const sim::Scenario& sc, int j) { return sc.w0_radps[j]; }},
      {"environment.atmosphere.f107_sfu", "{uniform: {lo: 70, hi: 140}}", 1,
       [](const sim::Scenario& sc, int) { return *sc.environment.f107_sfu; }},
      {"environment.atmosphere.cos_exponent", "{uniform: {lo: 2, hi: 3.5}}", 1,
       [](const sim::Scenario& sc, int) { return sc.environment.hp_cos_exponent; }},
      {"environment.sun_step_s", "{uniform: {lo: 600, hi: 3000}}", 1,
       [](const sim::Scenario& sc, int) { return sc.environment.sun_step_s; }},
      {"hardware.magnetometer.noise_nT_per_rtHz", "{uniform: {lo: 60, hi: 100}}", 1,
       [](const sim::Scenario& sc, int) { return sc.hardware.magnetometer->noise_density_T_rtHz * 1e9; }},
      {"hardware.magnetometer.sample_period_s", "{uniform: {lo: 0.1, hi: 0.4}}", 1,
       [](const sim::Scenario& sc, int) { return sc.hardware.magnetometer->sample_period_s; }},
      {"hardware.magnetometer.bias_nT", "{normal: {sd: 100}}", 3,
       [](const sim::Scenario& sc, int j) { return sc.hardware.magnetometer->bias_T[j] * 1e9; }},
      {"hardware.magnetometer.bias_walk_nT_per_rts", "{uniform: {lo: 0.6, hi: 1}}", 1,
       [](const sim::Scenario& sc, int) { return sc.hardware.magnetometer->bias_walk_T_rts * 1e9; }},
      {"hardware.magnetometer.scale_factor", "{normal: {sd: 0.001}}", 3,
       [](const sim::Scenario& sc, int j) { return sc.hardware.magnetometer->scale_factor[j]; }},
      {"hardware.magnetometer.misalignment_deg", "{normal: {sd: 0.1}}", 3,
       [](const sim::Scenario& sc, int j) { return sc.hardware.magnetometer->misalignment_rad[j] / kDeg; }},
      {"hardware.magnetometer.quantum_nT", "{uniform: {lo: 14, hi: 20}}", 1,
       [](const sim::Scenario& sc, int) { return sc.hardware.magnetometer->quantum_T * 1e9; }},
      {"hardware.magnetometer.range_nT", "{uniform: {lo: 600000, hi: 700000}}", 1,
       [](const sim::Scenario& sc, int) { return sc.hardware.magnetometer->range_T * 1e9; }},
      {"hardware.torquers.time_constant_s", "{uniform: {lo: 0.02, hi: 0.05}}", 1,
       [](const sim::Scenario& sc, int) { return sc.hardware.torquers->time_constant_s[1]; }},
      {"hardware.torquers.pwm_levels", "{uniform: {lo: 127, hi: 127}}", 1,
       [](const sim::Scenario& sc, int) { return static_cast<double>(sc.hardware.torquers->pwm_levels); }},
      {"hardware.torquers.duty", "{uniform: {lo: 0.5, hi: 0.7}}", 1,
       [](const sim::Scenario& sc, int) { return sc.hardware.torquers->duty; }},
      {"hardware.torquers.blanking_s", "{uniform: {lo: 0.15, hi: 0.2}}", 1,
       [](const sim::Scenario& sc, int) { return sc.hardware.torquers->blanking_s; }},
      {"hardware.torquers.resistance_ohm", "{uniform: {lo: 45, hi: 50}}", 1,
       [](const sim::Scenario& sc, int) { return sc.hardware.torquers->resistance_ohm[0]; }},
      {"hardware.torquers.turns_area_m2", "{uniform: {lo: 2.6, hi: 3}}", 1,
       [](const sim::Scenario& sc, int) { return sc.hardware.torquers->turns_area_m2[2]; }},
      {"hardware.gyro.arw_deg_per_rth", "{uniform: {lo: 0.4, hi: 0.6}}", 1,
       [](const sim::Scenario& sc, int) { return sc.hardware.gyro->angle_random_walk_rad_rts * 60.0 / kDeg; }},
      {"hardware.gyro.rrw_deg_per_h_per_rth", "{uniform: {lo: 3, hi: 4}}", 1,
       [](const sim::Scenario& sc, int) { return sc.hardware.gyro->rate_random_walk_rad_s_rts * 216000.0 / kDeg; }},
      {"hardware.gyro.bias_deg_per_h", "{normal: {sd: 20}}", 3,
       [](const sim::Scenario& sc, int j) { return sc.hardware.gyro->bias_radps[j] * 3600.0 / kDeg; }},
      {"hardware.gyro.scale_factor", "{normal: {sd: 0.001}}", 3,
       [](const sim::Scenario& sc, int j) { return sc.hardware.gyro->scale_factor[j]; }},
      {"hardware.gyro.misalignment_deg", "{normal: {sd: 0.1}}", 3,
       [](const sim::Scenario& sc, int j) { return sc.hardware.gyro->misalignment_rad[j] / kDeg; }},
      {"hardware.gyro.quantum_deg_per_s", "{uniform: {lo: 0.002, hi: 0.003}}", 1,
       [](const sim::Scenario& sc, int) { return sc.hardware.gyro->quantum_radps / kDeg; }},
      {"hardware.gyro.range_deg_per_s", "{uniform: {lo: 100, hi: 200}}", 1,
       [](const sim::Scenario& sc, int) { return sc.hardware.gyro->range_radps / kDeg; }},
      {"hardware.sun_sensors.noise_sigma", "{uniform: {lo: 0.02, hi: 0.03}}", 1,
       [](const sim::Scenario& sc, int) { return sc.hardware.sun_sensors->noise_sigma; }},
      {"hardware.sun_sensors.threshold", "{uniform: {lo: 0.06, hi: 0.08}}", 1,
       [](const sim::Scenario& sc, int) { return sc.hardware.sun_sensors->threshold; }},
      {"hardware.camera.boresight", "{normal: {sd: 0.01}}", 3,
       [](const sim::Scenario& sc, int j) { return sc.hardware.camera->boresight_body[j]; }},
      {"hardware.camera.fov_deg", "{uniform: {lo: 60, hi: 66}}", 1,
       [](const sim::Scenario& sc, int) { return 2.0 * sc.hardware.camera->fov_half_angle_rad / kDeg; }},
      {"hardware.camera.sun_sigma_deg", "{uniform: {lo: 0.2, hi: 0.3}}", 1,
       [](const sim::Scenario& sc, int) { return sc.hardware.camera->sun_sigma_rad / kDeg; }},
      {"hardware.camera.nadir_sigma_deg", "{uniform: {lo: 0.3, hi: 0.4}}", 1,
       [](const sim::Scenario& sc, int) { return sc.hardware.camera->nadir_sigma_rad / kDeg; }},
      {"hardware.estimator.initial_error_deg", "{normal: {sd: 2}}", 3,
       [](const sim::Scenario& sc, int j) { return sc.hardware.estimator->initial_error_rad[j] / kDeg; }},
      {"hardware.estimator.initial_bias_estimate_deg_per_h", "{normal: {sd: 5}}", 3,
       [](const sim::Scenario& sc, int j) { return sc.hardware.estimator->initial_rate_error_radps[j] * 3600.0 / kDeg; }},
  };
}

std::vector<KeyCase> state_cases() {
  return {
      {"orbit.state.r_km", "{normal: {sd: 1}}", 3,
       [](const sim::Scenario& sc, int j) { return sc.orbit0.r_eci_m[j] / 1e3; }},
      {"orbit.state.v_kmps", "{normal: {sd: 0.001}}", 3,
       [](const sim::Scenario& sc, int j) { return sc.orbit0.v_eci_mps[j] / 1e3; }},
      {"attitude.w_degps", "{normal: {sd: 0.01}}", 3,
       [](const sim::Scenario& sc, int j) { return sc.w0_radps[j] / kDeg; }},
  };
}

// Each case: the run's scenario holds the applied value (to the unit conversion's rounding,
// 1e-9 relative and 1e-15 absolute: km -> m, deg -> rad and the elements recovered from the
// state round a few times near 1e-15), and differs from the nominal by more than 1e-6 relative
// (every spread here is above 1e-4 relative), so a value not applied fails.
void check_cases(const std::string& base, const std::vector<KeyCase>& cases) {
  const sim::Scenario nominal = io::read_scenario(base, "base.yaml", ".").scenario;
  for (const KeyCase& k : cases) {
    SCOPED_TRACE(k.key);
    const std::string text = with_dispersion(base, k.key, k.spec);
    const campaign::Campaign c(text, "case.yaml", ".");
    for (std::uint64_t run : {0u, 1u, 2u}) {
      const io::DispersedScenario d = c.truth(run);
      ASSERT_FALSE(d.failure) << *d.failure;
      for (int j = 0; j < k.n; ++j) {
        const std::string name = k.n > 1 ? k.key + "[" + std::to_string(j) + "]" : k.key;
        const double want = applied(d, name);
        const double got = k.get(d.config.scenario, j);
        EXPECT_NEAR(got, want, 1e-9 * std::abs(want) + 1e-15) << name << " run " << run;
        EXPECT_GT(std::abs(got - k.get(nominal, j)), 1e-6 * std::abs(want))
            << name << ": the run's value is the nominal's";
      }
    }
  }
}

TEST(CampaignDispersions, EveryKeyReachesTheRunsScenario) {
  check_cases(kEveryKey, key_cases());
  check_cases(kStateForm, state_cases());
  // keys the file leaves out, with their defaults as the nominal: added to the run's document
  std::vector<KeyCase> absent;
  for (const KeyCase& k : key_cases())
    if (k.key == "spacecraft.residual_dipole_Am2" || k.key == "field.earth_rotation.rate_radps")
      absent.push_back(k);
  ASSERT_EQ(absent.size(), 2u);
  ASSERT_EQ(kStateForm.find("residual_dipole"), std::string::npos);
  ASSERT_EQ(kStateForm.find("earth_rotation"), std::string::npos);
  check_cases(kStateForm, absent);
}

TEST(CampaignDispersions, TheTestCoversEveryDispersibleKey) {
  // the reader lists the dispersible keys in its unknown-key message
  std::string msg;
  try {
    (void)io::parse_dispersions(with_dispersion(kEveryKey, "spacecraft.nonsense", "{normal: {sd: 1}}"),
                                "f.yaml");
  } catch (const Error& e) {
    msg = e.what();
  }
  const std::string tag = "(dispersible: ";
  ASSERT_NE(msg.find(tag), std::string::npos) << msg;
  std::string list = msg.substr(msg.find(tag) + tag.size());
  list = list.substr(0, list.find(')'));
  std::set<std::string> tested = {"epoch", "attitude.q_bo", "spacecraft.inertia_kgm2"};
  for (const KeyCase& k : key_cases()) tested.insert(k.key);
  for (const KeyCase& k : state_cases()) tested.insert(k.key);
  std::stringstream ss(list);
  std::string key;
  int n = 0;
  while (std::getline(ss, key, ',')) {
    if (key.front() == ' ') key.erase(0, 1);
    EXPECT_TRUE(tested.count(key)) << key << " is dispersible but not tested";
    ++n;
  }
  EXPECT_EQ(n, static_cast<int>(tested.size()));
}

TEST(CampaignDispersions, EpochAttitudeAndInertiaForms) {
  const std::string text = with_dispersion(kEveryKey, "epoch", "{offset_s: {uniform: {lo: 0, hi: 86400}}}") +
                           "  attitude.q_bo: {rotation_deg: 5}\n"
                           "  spacecraft.inertia_kgm2: {moment_sd_rel: 0.05, axis_sd_deg: 2}\n";
  const campaign::Campaign c(text, "forms.yaml", ".");
  const sim::Scenario& nom = c.nominal().scenario;
  for (std::uint64_t run = 0; run < 5; ++run) {
    const io::DispersedScenario d = c.truth(run);
    ASSERT_FALSE(d.failure) << *d.failure;
    const sim::Scenario& sc = d.config.scenario;
    // the epoch: exactly the nominal's plus the offset (the same plus_seconds)
    EXPECT_EQ(sc.epoch, nom.epoch.plus_seconds(applied(d, "epoch.offset_s")));
    // the attitude: the applied quaternion, 5 deg from the nominal (to 1e-12 rad: the product
    // and the normalisation round near 1e-16)
    for (int j = 0; j < 4; ++j)
      EXPECT_NEAR(sc.q_bo0.coeffs()[j], applied(d, "attitude.q_bo[" + std::to_string(j) + "]"), 1e-15);
    EXPECT_NEAR((nom.q_bo0.conjugate() * sc.q_bo0).angle_rad(), 5 * kDeg, 1e-12);
    // the inertia: the applied matrix, symmetric and physical, not the nominal
    const Eigen::Matrix3d J = sc.spacecraft.inertia.matrix();
    for (int i = 0; i < 3; ++i)
      for (int j = i; j < 3; ++j) {
        const std::string name =
            "spacecraft.inertia_kgm2[" + std::to_string(i) + "][" + std::to_string(j) + "]";
        EXPECT_EQ(J(i, j), applied(d, name)) << name;
        EXPECT_EQ(J(j, i), J(i, j));
      }
    EXPECT_GT((J - nom.spacecraft.inertia.matrix()).cwiseAbs().maxCoeff(), 1e-6);
    // the sensor seed: derived from the run, different between runs
    EXPECT_EQ(sc.seed, c.truth(run).config.scenario.seed);
    EXPECT_NE(sc.seed, c.truth(run + 1).config.scenario.seed);
  }
}

// Each message: the file, the line of the key in the dispersions section, the key, the cause.
void expect_error(const std::string& text, const std::string& want) {
  try {
    (void)assemble::parse_scenario(text, "bad.yaml");
    ADD_FAILURE() << "no error; wanted " << want;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
  }
}

TEST(CampaignDispersions, BadInputIsAnErrorNamingFileLineAndKey) {
  // the line of the dispersed key: kEveryKey's lines, then "dispersions:", "seed:"
  const int line = static_cast<int>(std::count(kEveryKey.begin(), kEveryKey.end(), '\n')) + 3;
  const std::string at = "bad.yaml:" + std::to_string(line) + ": dispersions.";
  expect_error(with_dispersion(kEveryKey, "spacecraft.nonsense_Am2", "{normal: {sd: 1}}"),
               at + "spacecraft.nonsense_Am2: unknown key: not a numeric key of the scenario's truth model");
  expect_error(
      with_dispersion(kEveryKey, "spacecraft.residual_dipole_Am2", "{normal: {sd: -0.001}}"),
      "bad.yaml:" + std::to_string(line) +
          ": dispersions.spacecraft.residual_dipole_Am2.normal[0]: standard deviation -0.001 is below zero");
  expect_error(
      with_dispersion(kEveryKey, "controller.Q", "{normal: {sd: 1}}"),
      at + "controller.Q: is the controller's: the controller is designed once on the nominal scenario");
  expect_error(with_dispersion(kEveryKey, "integrator.step_s", "{normal: {sd: 1}}"),
               at + "integrator.step_s: is a setting of the run");
  expect_error(with_dispersion(kEveryKey, "hardware.torquers.drive", "{normal: {sd: 1}}"),
               at + "hardware.torquers.drive: is not a number");
  expect_error(with_dispersion(kStateForm, "spacecraft.max_moment_Am2", "{normal: {sd: 1}}"),
               "dispersions.spacecraft.max_moment_Am2: not in the scenario file, and it has no default");
  expect_error(with_dispersion(kEveryKey, "attitude.w_radps", "{normal: {sd: [1, 2]}}"),
               "dispersions.attitude.w_radps.normal.sd: expected a number, or a list of 3");
  expect_error(with_dispersion(kEveryKey, "orbit.elements.e", "{uniform: {lo: 0.1, hi: 0.01}}"),
               "dispersions.orbit.elements.e.uniform: uniform lo 0.1 is above hi 0.01");
  expect_error(with_dispersion(kEveryKey, "orbit.elements.e", "{gamma: {k: 1}}"),
               "dispersions.orbit.elements.e.gamma: unknown key (allowed here: log_normal, normal, "
               "truncated_normal, uniform)");
  expect_error(with_dispersion(kEveryKey, "attitude.q_bo", "{rotation_deg: -1}"),
               "dispersions.attitude.q_bo.rotation_deg: must be >= 0");
  expect_error(with_dispersion(kEveryKey, "spacecraft.inertia_kgm2", "{moment_sd_rel: -0.1}"),
               "dispersions.spacecraft.inertia_kgm2.moment_sd_rel: must be >= 0");
}

TEST(CampaignRun, ADrawOutOfRangeIsAFailedRunNotACrash) {
  const std::string text = with_dispersion(kQuick.substr(0, kQuick.find("dispersions:")),
                                           "spacecraft.max_moment_Am2", "{uniform: {lo: -0.2, hi: 0.2}}");
  const campaign::Campaign c(text, "q.yaml", ".");
  int failed = 0;
  for (std::uint64_t i = 0; i < 20; ++i) {
    const campaign::RunRecord r = c.run(i);
    if (r.failure) {
      ++failed;
      EXPECT_NE(r.failure->find("spacecraft.max_moment_Am2: must be positive"), std::string::npos)
          << *r.failure;
      EXPECT_LE(applied(c.truth(i), "spacecraft.max_moment_Am2"), 0.0);
      EXPECT_FALSE(r.figures[2]);
    } else {
      EXPECT_TRUE(r.figures[2]);
    }
  }
  EXPECT_GT(failed, 3);
  EXPECT_LT(failed, 17);
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("magadcs_campaign_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

TEST(CampaignRun, OneAndTwoThreadsGiveIdenticalDatabases) {
  const campaign::Campaign c(kQuick, "quick.yaml", ".");
  const fs::path d1 = fresh_dir("t1"), d2 = fresh_dir("t2");
  campaign::Database db1 = campaign::Database::create(d1.string(), c, 200);
  campaign::Database db2 = campaign::Database::create(d2.string(), c, 200);
  campaign::RunOptions o;
  o.threads = 1;
  EXPECT_EQ(campaign::run_campaign(c, db1, o).ran, 200u);
  o.threads = 2;
  o.max_batch = 7;  // commits in other groups than the first
  EXPECT_EQ(campaign::run_campaign(c, db2, o).ran, 200u);
  const auto a = db1.read_all(), b = db2.read_all();
  ASSERT_EQ(a.size(), 200u);
  ASSERT_EQ(b.size(), 200u);
  int settled = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    std::string why;
    EXPECT_TRUE(campaign::same_result(a[i], b[i], &why)) << why;
    EXPECT_EQ(a[i].index, i);
    EXPECT_FALSE(a[i].failure);
    settled += a[i].figures[0].has_value();
  }
  // the runs differ from each other (the dispersions were applied) and some settle, some not
  EXPECT_NE(a[0].figures[3], a[1].figures[3]);
  EXPECT_GT(settled, 0);
  // run i alone, out of order, is the database's run i
  for (std::uint64_t i : {199u, 3u, 77u}) {
    std::string why;
    EXPECT_TRUE(campaign::same_result(c.run(i), a[i], &why)) << why;
  }
  fs::remove_all(d1);
  fs::remove_all(d2);
}

TEST(CampaignDatabase, AFolderHoldingAnotherCampaignIsRefused) {
  const fs::path d = fresh_dir("other");
  const campaign::Campaign c(kQuick, "quick.yaml", ".");
  (void)campaign::Database::create(d.string(), c, 10);
  const campaign::Campaign other_seed(kQuick, "quick.yaml", ".", 43);
  try {
    (void)campaign::Database::create(d.string(), other_seed, 10);
    ADD_FAILURE() << "another seed was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(
                  d.string() + ": holds another campaign (scenario 'quick' from quick.yaml, seed 42"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("with another seed"), std::string::npos) << e.what();
  }
  const campaign::Campaign other_text(test::replace_first(kQuick, "sd: 0.001", "sd: 0.002"), "quick.yaml",
                                      ".");
  try {
    (void)campaign::Database::create(d.string(), other_text, 10);
    ADD_FAILURE() << "another scenario was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("of another scenario text"), std::string::npos) << e.what();
  }
  // the same campaign continues, and a larger run count extends it
  EXPECT_EQ(campaign::Database::create(d.string(), c, 12).runs(), 12u);
  fs::remove_all(d);
}

void sql(const fs::path& file, const std::string& statement) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
  EXPECT_EQ(sqlite3_exec(db, statement.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  sqlite3_close(db);
}

TEST(CampaignDatabase, OneWriterAFolder) {
  const fs::path d = fresh_dir("lock");
  const campaign::Campaign c(kQuick, "quick.yaml", ".");
  {
    const campaign::Database writer = campaign::Database::create(d.string(), c, 10);
    for (int pass = 0; pass < 2; ++pass) {
      try {
        if (pass == 0)
          (void)campaign::Database::create(d.string(), c, 10);
        else
          (void)campaign::Database::open(d.string());
        ADD_FAILURE() << "a second writer was let in";
      } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(d.string() + ": in use by another magadcs campaign process"),
                  std::string::npos)
            << e.what();
      }
    }
    // readers (export, rerun) are let in
    EXPECT_EQ(campaign::Database::open(d.string(), campaign::Database::Access::read).runs(), 10u);
  }
  EXPECT_EQ(campaign::Database::open(d.string()).runs(), 10u);  // the writer has gone
  fs::remove_all(d);
}

TEST(CampaignDatabase, ANewerSchemaOrAnotherFileIsRefused) {
  const fs::path d = fresh_dir("schema");
  const campaign::Campaign c(kQuick, "quick.yaml", ".");
  (void)campaign::Database::create(d.string(), c, 10);
  sql(d / "campaign.sqlite", "PRAGMA user_version = 2");
  for (int pass = 0; pass < 2; ++pass) {
    try {
      if (pass == 0)
        (void)campaign::Database::open(d.string());
      else
        (void)campaign::Database::create(d.string(), c, 10);
      ADD_FAILURE() << "a newer schema was accepted";
    } catch (const Error& e) {
      EXPECT_NE(
          std::string(e.what()).find("campaign.sqlite: schema version 2 is newer than this magadcs's 1"),
          std::string::npos)
          << e.what();
    }
  }
  fs::remove_all(d);
  fs::create_directories(d);
  { std::ofstream(d / "campaign.sqlite") << "not a database, but text of 4 kB or so\n"; }
  try {
    (void)campaign::Database::open(d.string());
    ADD_FAILURE() << "a text file was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not a campaign database"), std::string::npos) << e.what();
  }
  // an empty database (a process killed while creating the campaign) is created again
  { std::ofstream(d / "campaign.sqlite", std::ios::trunc); }
  EXPECT_EQ(campaign::Database::create(d.string(), c, 10).runs(), 10u);
  EXPECT_EQ(campaign::Database::open(d.string()).info().seed, 42u);
  fs::remove_all(d);
}

TEST(CampaignDatabase, AFullDiskIsAClearErrorAndLosesNothing) {
  const fs::path d = fresh_dir("full");
  const campaign::Campaign c(kQuick, "quick.yaml", ".");
  std::uint64_t committed = 0;
  {
    campaign::Database db = campaign::Database::create(d.string(), c, 30);
    campaign::RunOptions o;
    o.threads = 2;
    EXPECT_EQ(campaign::run_campaign(c, db, o).ran, 30u);
    // a limit a few pages above the file: the runs that follow fill it
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open((d / "campaign.sqlite").c_str(), &raw), SQLITE_OK);
    sqlite3_stmt* st = nullptr;
    sqlite3_prepare_v2(raw, "PRAGMA page_count", -1, &st, nullptr);
    ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
    const long pages = sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
    sqlite3_close(raw);
    db = campaign::Database::open(d.string(), campaign::Database::Access::read);  // lets go of the lock
    db = campaign::Database::create(d.string(), c, 5000);
    db.limit_pages_for_test(pages + 3);
    o.max_batch = 5;
    try {
      (void)campaign::run_campaign(c, db, o);
      ADD_FAILURE() << "the full disk was not reported";
    } catch (const Error& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("campaign.sqlite: cannot commit 5 runs"), std::string::npos) << m;
      EXPECT_NE(m.find("database or disk is full (the disk, or the database's size limit, is full): nothing "
                       "of them was committed"),
                std::string::npos)
          << m;
      EXPECT_NE(m.find("free space, then magadcs campaign resume"), std::string::npos) << m;
    }
    committed = db.count();
  }
  EXPECT_GT(committed, 30u);
  EXPECT_LT(committed, 5000u);
  // reopened without the limit: every committed run whole and right, the missing ones exactly the rest
  campaign::Database db = campaign::Database::open(d.string());
  EXPECT_EQ(db.count(), committed);
  const auto all = db.read_all();
  for (const campaign::RunRecord& r : all) {
    std::string why;
    if (r.index % 50 == 0 || r.index + 1 == committed) {
      EXPECT_TRUE(campaign::same_result(c.run(r.index), r, &why)) << why;
    }
    EXPECT_EQ(r.dispersed.size(), 18u) << "run " << r.index;
  }
  EXPECT_EQ(db.missing().size() + committed, 5000u);
  fs::remove_all(d);
}

TEST(CampaignRun, CancelStopsHandingOutRunsAndResumeCompletes) {
  const fs::path d = fresh_dir("cancel");
  const campaign::Campaign c(kQuick, "quick.yaml", ".");
  std::atomic<bool> cancel{false};
  {
    campaign::Database db = campaign::Database::create(d.string(), c, 600);
    campaign::RunOptions o;
    o.threads = 2;
    o.cancel = &cancel;
    o.commit_interval_s = 0.0;
    o.progress = [&](std::uint64_t done, std::uint64_t, std::uint64_t) {
      if (done >= 20) cancel = true;
    };
    const campaign::RunOutcome r = campaign::run_campaign(c, db, o);
    EXPECT_TRUE(r.interrupted);
    EXPECT_GT(r.missing, 0u);
    EXPECT_EQ(db.count() + r.missing, 600u);
    EXPECT_LT(db.count(), 300u);
  }
  campaign::Database db =
      campaign::Database::create(d.string(), c, 300);  // the same campaign: its 600 runs stand
  EXPECT_EQ(db.runs(), 600u);
  const campaign::RunOutcome r = campaign::run_campaign(c, db, {});
  EXPECT_FALSE(r.interrupted);
  EXPECT_EQ(r.missing, 0u);
  EXPECT_EQ(db.count(), 600u);
  std::string why;
  EXPECT_TRUE(campaign::same_result(c.run(599), *db.read(599), &why)) << why;
  fs::remove_all(d);
}

}  // namespace
