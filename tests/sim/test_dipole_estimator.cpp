// The residual dipole's in-flight estimate and its cancellation (control/dipole_estimator.hpp,
// docs/control.md section 7d), against the truth the plant flies: random dipoles of up to 1e-3
// A m^2 per axis on a 3U CubeSat pointing by the scaled P-D, with ideal sensors (the estimate's
// model then leaves nothing out but the trapezoid's error) and with the example's noisy, biased
// magnetometer, PWM steps, duty and blanking.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <string>

#include "io/scenario_error.hpp"
#include "magadcs/assemble/assemble.hpp"
#include "magadcs/sim/simulator.hpp"
#include "support.hpp"

namespace magadcs::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

// line numbers matter for the bad-input test below
const std::string kScenario = R"(name: dipole
epoch: 2026-03-01T00:00:00
seed: 5
spacecraft:
  inertia_kgm2: [[0.035, 0.0002, 0.0], [0.0002, 0.034, 0.0001], [0.0, 0.0001, 0.007]]
  residual_dipole_Am2: [0.0, 0.0, 0.0]
  max_moment_Am2: 0.2
orbit:
  elements: {a_km: 6878.137, e: 0.001, i_deg: 97.4, raan_deg: 45.0}
attitude:
  q_bo: [0.0616, 0.0436, 0.0218, 0.9969]
  w_degps: [0.01, -0.005, 0.01]
  w_frame: body_orbit
hardware:
  dipole_estimator: {time_constant_s: 0}
controller: {type: pd, law: projection, Kp: [2.57e-7, 2.57e-7, 2.57e-7], Kd: [3.49e-4, 3.49e-4, 3.49e-4], sample_period_s: 1.0}
integrator: {method: rk4, step_s: 0.5}
duration_orbits: 4
output_step_s: 60
)";

const std::string kHardware = R"(hardware:
  magnetometer:
    noise_nT_per_rtHz: 50
    bias_nT: [300, -200, 150]
    quantum_nT: 13
  torquers: {time_constant_s: 0.01, pwm_levels: 255, quantisation: error_feedback, duty: 0.8, blanking_s: 0.1}
)";

struct Flown {
  Eigen::Vector3d estimate = Eigen::Vector3d::Constant(std::nan(""));
  double final_error_deg = 0.0;
};

Flown fly(std::string text, const Eigen::Vector3d& m_res, bool compensate) {
  if (!compensate) text = test::replace_first(text, "{time_constant_s: 0}", "{time_constant_s: 0, compensate: false}");
  assemble::LoadedScenario ls = assemble::parse_scenario(text, "s.yaml");
  ls.scenario.spacecraft.residual_dipole_Am2 = m_res;
  const Result r = simulate(ls.scenario, *ls.controller);
  Flown f;
  if (r.summary.residual_dipole_estimate_Am2) f.estimate = *r.summary.residual_dipole_estimate_Am2;
  f.final_error_deg = r.summary.final_error_rad / kDeg;
  return f;
}

// Ideal sensors: the estimate is the truth to 1e-9 A m^2, 1e-6 of the largest dipoles drawn
// (what is left is the trapezoid's error over a 1 s cycle: 2.6e-11 to 6.1e-11 A m^2 measured on
// these draws, so the bound leaves a factor of 16), and cancelling it takes the final error down
// by more than half.
TEST(DipoleEstimator, EstimatesTheTruthAndItsCancellationHelps) {
  std::mt19937_64 rng(20261225);
  std::uniform_real_distribution<double> u(-1e-3, 1e-3);
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d m(u(rng), u(rng), u(rng));
    const Flown without = fly(kScenario, m, false), with = fly(kScenario, m, true);
    EXPECT_LT((without.estimate - m).norm(), 1e-9) << "truth " << m.transpose() << ", estimate " << without.estimate.transpose();
    EXPECT_LT((with.estimate - m).norm(), 1e-9);
    EXPECT_LT(with.final_error_deg, 0.5 * without.final_error_deg);
    std::cout << "[ measured ] dipole " << m.transpose() * 1e3 << " mA m^2: estimate off by "
              << (without.estimate - m).norm() << " A m^2; final error " << without.final_error_deg << " deg, "
              << with.final_error_deg << " deg cancelled\n";
  }
}

// The example's magnetometer (bias 300 nT, about 1 % of the field, noise, 13 nT steps) and
// drive: the estimate is within 1 % of the dipole, the bias's share of the field (0.13 %
// measured), and cancelling it still helps.
TEST(DipoleEstimator, WithTheFlightHardware) {
  const std::string text = test::replace_first(kScenario, "hardware:\n", kHardware);
  const Eigen::Vector3d m(6e-4, -4e-4, 3e-4);
  const Flown without = fly(text, m, false), with = fly(text, m, true);
  EXPECT_LT((without.estimate - m).norm(), 0.01 * m.norm()) << without.estimate.transpose();
  EXPECT_LT(with.final_error_deg, without.final_error_deg);
  std::cout << "[ measured ] flight hardware: estimate off by " << (without.estimate - m).norm() / m.norm() * 100
            << " % of the dipole; final error " << without.final_error_deg << " deg, " << with.final_error_deg
            << " deg cancelled\n";
}

TEST(DipoleEstimator, BadInputNamesTheKey) {
  using test::expect_scenario_error;
  const std::string& s = kScenario;
  expect_scenario_error(test::replace_first(s, "{time_constant_s: 0}", "{time_constant_s: -1}"), 15,
                        "hardware.dipole_estimator.time_constant_s", ">= 0");
  expect_scenario_error(test::replace_first(s, "{time_constant_s: 0}", "{max_rate_degps: 0}"), 15,
                        "hardware.dipole_estimator.max_rate_degps", "positive");
  expect_scenario_error(test::replace_first(s, "{time_constant_s: 0}", "{compensate: maybe}"), 15,
                        "hardware.dipole_estimator.compensate", "is not true or false");
  expect_scenario_error(test::replace_first(s, "{time_constant_s: 0}", "{tau_s: 1}"), 15, "hardware.dipole_estimator",
                        "tau_s");
  // a continuous law has no flight computer to run it
  expect_scenario_error(test::replace_first(s, ", sample_period_s: 1.0}", "}"), 15, "hardware.dipole_estimator",
                        "sampled flight computer");
}

}  // namespace
}  // namespace magadcs::sim
