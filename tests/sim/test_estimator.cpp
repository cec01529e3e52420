// Attitude determination in the loop (control/attitude_estimator.hpp flown by the flight computer,
// control/flight_computer.hpp; the sensors sim/attitude_sensors.hpp): the law on the filter's estimate.
// References: the true-state run of the same scenario (ideal sensors), the chi-square
// distribution of the normalised estimation error squared (Boost.Math), the Earth's shadow.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <numbers>
#include <string>

#include "../support.hpp"
#include "magadcs/assemble/assemble.hpp"
#include "magadcs/io/scenario.hpp"
#include "magadcs/random.hpp"
#include "magadcs/sim/simulator.hpp"

namespace magadcs {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// HokieSat's LQR (thesis sec. 6.3.2) sampled at 1 Hz, RK4 at 1 s, N orbits; `hardware` is
// appended (empty: the law on the true state).
std::string hokiesat(double orbits, const std::string& hardware) {
  return "name: est\n"
         "epoch: 1999-07-27T02:51:34.6\n"
         "orbit:\n"
         "  elements: {a_km: 6764.44, e: 9.877e-4, i_deg: 51.6, raan_deg: 356.9, argp_deg: 143.5, nu_deg: 216.6}\n"
         "field: {model: thesis-b1}\n"
         "spacecraft: {inertia_kgm2: [1, 1.4, 0.6]}\n"
         "attitude:\n"
         "  q_bo: [0.04963, 0.11436, 0.00138, 0.99220]\n"
         "  w_degps: [3.1540e-3, 6.9167e-3, 1.2041e-3]\n"
         "controller: {type: lqr, law: mapping, Q: [1.0e-3, 1.0e-3, 1.0e-3, 1, 1, 1], R: [1, 1, 1], sample_period_s: 1}\n"
         "environment: {eclipses: conical}\n"
         "integrator: {method: rk4, step_s: 1}\n"
         "duration_orbits: " +
         format_number(orbits, 6) +
         "\n"
         "output_step_s: 10\n" +
         hardware;
}

const char* kIdealSuite =
    "hardware:\n"
    "  gyro: {}\n"
    "  camera: {boresight: [0.9397, 0, 0.342], fov_deg: 67}\n"
    "  sun_sensors:\n"
    "    detectors: [{normal: [1, 0, 0]}, {normal: [-1, 0, 0]}, {normal: [0, 1, 0]}, {normal: [0, -1, 0]},\n"
    "                {normal: [0, 0, 1]}, {normal: [0, 0, -1]}]\n";

sim::Result run_text(const std::string& text) {
  assemble::LoadedScenario ls = assemble::parse_scenario(text, "test.yaml");
  return sim::simulate(ls.scenario, *ls.controller);
}

// Ideal sensors and a filter that starts on the truth (and is told so: a small first
// covariance): the loop on the estimate is the loop on the truth. The estimate's error is the
// propagation's over each 1 s period (the rate linear over it, with the coning term: about 1e-11
// rad, corrected by the exact vectors at each cycle); 1e-9 rad bounds what it moves the closed loop in five orbits.
// The same run with a 1 deg initial error must differ: the law does read the estimate.
// Eclipses are off (no environment section): in umbra the magnetometer alone leaves the attitude
// about B to the gyro's propagation, whose error of some 3e-12 rad a period adds up to 7e-9 rad
// over the 35-min eclipse (measured with the trapezoid of two readings).
TEST(EstimatorLoop, IdealSensorsMatchTheTrueStateRun) {
  const auto sunlit = [](const std::string& text) { return test::replace_first(text, "environment: {eclipses: conical}\n", ""); };
  const sim::Result truth = run_text(sunlit(hokiesat(5, "")));
  const std::string filter = "  estimator: {attitude_sigma0_deg: 1.0e-6, bias_sigma0_deg_per_h: 1.0e-4}\n";
  const sim::Result est = run_text(sunlit(hokiesat(5, std::string(kIdealSuite) + filter)));
  ASSERT_EQ(truth.history.size(), est.history.size());
  double worst = 0.0, worst_est = 0.0;
  for (std::size_t i = 0; i < truth.history.size(); ++i) {
    worst = std::max(worst, std::abs(truth.history[i].pointing_error_rad - est.history[i].pointing_error_rad));
    worst = std::max(worst, (truth.history[i].q_bo.conjugate() * est.history[i].q_bo).angle_rad());
    ASSERT_TRUE(est.history[i].estimate.has_value());
    worst_est = std::max(worst_est, est.history[i].estimate->attitude_error_rad.norm());

  }
  std::cout << "[ measured ] ideal loop against the true state: " << worst << " rad; the estimate's error "
            << worst_est << " rad\n";
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(worst_est, 1e-9);
  EXPECT_FALSE(truth.history.back().estimate.has_value());

  const std::string off = "  estimator: {initial_error_deg: [1, 0, 0], attitude_sigma0_deg: 1}\n";
  const sim::Result shifted = run_text(sunlit(hokiesat(5, std::string(kIdealSuite) + off)));
  double diff = 0.0;
  for (std::size_t i = 0; i < truth.history.size(); ++i)
    diff = std::max(diff, std::abs(truth.history[i].pointing_error_rad - shifted.history[i].pointing_error_rad));
  EXPECT_GT(diff, 1e-4);
}

// examples/hokiesat_determination.yaml: the thesis's LQR on its estimate from the thesis's
// initial condition (eq. 6.1) converges; against the same law on the true state (the example's
// hardware removed), its pointing error is reported.
TEST(EstimatorLoop, HokieSatExampleConvergesOnItsEstimate) {
  assemble::LoadedScenario ls = assemble::load_scenario(test::source_path("examples/hokiesat_determination.yaml"));
  const sim::Result est = sim::simulate(ls.scenario, *ls.controller);
  sim::Scenario truth_sc = ls.scenario;
  truth_sc.hardware = sim::Hardware{};
  const sim::Result truth = sim::simulate(truth_sc, *ls.controller);
  double worst_late = 0.0, worst_truth_late = 0.0;
  for (std::size_t i = 0; i < est.history.size(); ++i) {
    if (est.history[i].t_s < 8.0 * 5560.0) continue;  // the last 7 of 15 orbits
    worst_late = std::max(worst_late, est.history[i].pointing_error_rad);
    worst_truth_late = std::max(worst_truth_late, truth.history[i].pointing_error_rad);
  }
  std::cout << "[ measured ] on the estimate: settled (1 deg) at " << est.summary.settling_time_s.value_or(-1.0)
            << " s, final " << est.summary.final_error_rad / kDeg << " deg, worst over the last 7 orbits "
            << worst_late / kDeg << " deg; on the truth: settled at " << truth.summary.settling_time_s.value_or(-1.0)
            << " s, final " << truth.summary.final_error_rad / kDeg << " deg, worst " << worst_truth_late / kDeg
            << " deg\n";
  ASSERT_TRUE(est.summary.settling_time_s.has_value());
  EXPECT_LT(est.summary.final_error_rad, 1.0 * kDeg);
  EXPECT_LT(worst_late, 1.5 * kDeg);
  EXPECT_LT(est.history.front().estimate->attitude_error_rad.norm(), 6.0 * kDeg);  // it starts off the truth
}

// HokieSat's suite with noise (examples/hokiesat_determination.yaml's): 50 runs, each with its
// own seed, its initial attitude error drawn from the filter's first covariance and its gyro's
// true bias from the bias's. At each output time the mean NEES over the runs is chi-square with
// 50 x 6 degrees of freedom over 50 where the filter is consistent (Bar-Shalom, Li &
// Kirubarajan 2001, sec. 5.4); it must lie in the two-sided 95 % band at least 95 % of the time.
// Each run's final bias error lies within its 3 sigma (99.7 % each: all but 3 of the 150 axes).
TEST(EstimatorLoop, FiftyRunCampaignIsConsistent) {
  constexpr int kRuns = 50;
  const double sigma0_deg = 2.0, bias0_degph = 30.0;
  std::vector<std::vector<double>> nees;
  int bias_outside = 0;
  RandomStream rng(stream_seed(2026, 17));
  for (int k = 0; k < kRuns; ++k) {
    const Eigen::Vector3d e0(rng.normal() * sigma0_deg, rng.normal() * sigma0_deg, rng.normal() * sigma0_deg);
    const Eigen::Vector3d b(rng.normal() * bias0_degph, rng.normal() * bias0_degph, rng.normal() * bias0_degph);
    const auto v3 = [](const Eigen::Vector3d& v) {
      return "[" + format_number(v.x(), 17) + ", " + format_number(v.y(), 17) + ", " + format_number(v.z(), 17) + "]";
    };
    const std::string hw =
        "hardware:\n"
        "  magnetometer: {noise_nT_per_rtHz: 10, quantum_nT: 4, range_nT: 200000}\n"
        "  camera: {boresight: [0.9397, 0, 0.342], fov_deg: 67, sun_sigma_deg: 0.1, nadir_sigma_deg: 0.2}\n"
        "  sun_sensors:\n"
        "    noise_sigma: 0.01\n"
        "    threshold: 0.05\n"
        "    detectors: [{normal: [1, 0, 0]}, {normal: [-1, 0, 0]}, {normal: [0, 1, 0]}, {normal: [0, -1, 0]},\n"
        "                {normal: [0, 0, 1]}, {normal: [0, 0, -1]}]\n"
        "  gyro: {arw_deg_per_rth: 0.6, rrw_deg_per_h_per_rth: 2, range_deg_per_s: 10, bias_deg_per_h: " +
        v3(b) +
        "}\n"
        "  estimator: {attitude_sigma0_deg: " +
        format_number(sigma0_deg, 6) + ", bias_sigma0_deg_per_h: " + format_number(bias0_degph, 6) +
        ", initial_error_deg: " + v3(e0) + "}\n"
        "seed: " +
        std::to_string(1000 + k) + "\n";
    const sim::Result r = run_text(hokiesat(2, hw));
    if (nees.empty()) nees.resize(r.history.size());
    ASSERT_EQ(nees.size(), r.history.size());
    for (std::size_t i = 0; i < r.history.size(); ++i) nees[i].push_back(r.history[i].estimate->nees);
    const sim::EstimateRecord& last = *r.history.back().estimate;
    for (int a = 0; a < 3; ++a) bias_outside += std::abs(last.bias_error_radps[a]) > last.bias_3sigma_radps[a];
  }
  // the first 600 s are the filter's convergence from its 2-deg first error, where the first
  // updates' linearisation (an error of (2 deg)^2 = 1e-3 rad against sigmas of 2e-3 rad) makes
  // it overconfident: measured mean NEES 47 at t = 0, 9 at 400 s, 6.7 at 800 s
  constexpr std::size_t kSkip = 60;
  const boost::math::chi_squared chi2(6.0 * kRuns);
  const double lo = boost::math::quantile(chi2, 0.025) / kRuns, hi = boost::math::quantile(chi2, 0.975) / kRuns;
  int inside = 0;
  double grand = 0.0;
  std::size_t j = 0, counted = 0;
  for (const auto& v : nees) {
    if (j++ < kSkip) continue;
    ++counted;
    double m = 0.0;
    for (double x : v) m += x;
    m /= kRuns;
    grand += m;
    inside += (m >= lo && m <= hi);
  }
  const double frac = static_cast<double>(inside) / static_cast<double>(counted);
  std::cout << "[ measured ] mean NEES in [" << lo << ", " << hi << "] at " << 100.0 * frac << " % of "
            << counted << " times after 600 s; grand mean " << grand / static_cast<double>(counted)
            << " (6 when consistent); final bias outside 3 sigma: " << bias_outside << " of " << 3 * kRuns << "\n";
  // (a propagation by the trapezoid of two readings, whose increments share a reading that the
  // filter's white-noise model does not know, measured 94.7 % with a mean of 5.80)
  EXPECT_GE(frac, 0.95);
  EXPECT_LE(bias_outside, 3);
}

// In umbra the Sun sensors and the camera report nothing: the filter updates with the
// magnetometer alone, its covariance grows, and it shrinks again once the Sun is back.
TEST(EstimatorLoop, EclipseCoastsAndRecovers) {
  const std::string hw =
      "hardware:\n"
      "  magnetometer: {noise_nT_per_rtHz: 10, quantum_nT: 4}\n"
      "  camera: {boresight: [0.9397, 0, 0.342], fov_deg: 67, sun_sigma_deg: 0.1, nadir_sigma_deg: 0.2}\n"
      "  sun_sensors:\n"
      "    noise_sigma: 0.01\n"
      "    detectors: [{normal: [1, 0, 0]}, {normal: [-1, 0, 0]}, {normal: [0, 1, 0]}, {normal: [0, -1, 0]},\n"
      "                {normal: [0, 0, 1]}, {normal: [0, 0, -1]}]\n"
      "  gyro: {arw_deg_per_rth: 0.6, rrw_deg_per_h_per_rth: 2}\n"
      "  estimator: {attitude_sigma0_deg: 2}\n";
  const sim::Result r = run_text(hokiesat(2, hw));
  // the first umbra after the filter has settled (t > 1000 s), and the samples around it
  std::size_t enter = 0, leave = 0;
  for (std::size_t i = 1; i < r.history.size(); ++i) {
    if (r.history[i].t_s < 1000.0) continue;
    if (!enter && r.history[i].sun_fraction == 0.0 && r.history[i - 1].sun_fraction > 0.0) enter = i;
    if (enter && r.history[i].sun_fraction > 0.0 && r.history[i - 1].sun_fraction == 0.0) {
      leave = i;
      break;
    }
  }
  ASSERT_GT(enter, 0u);
  ASSERT_GT(leave, enter + 100);  // a HokieSat eclipse lasts some 35 min: 200 samples at 10 s
  for (std::size_t i = enter + 1; i < leave; ++i) {
    ASSERT_EQ(r.history[i].estimate->vectors, 1) << "at t = " << r.history[i].t_s << " s in umbra";
  }
  const auto sigma = [&](std::size_t i) { return r.history[i].estimate->attitude_3sigma_rad.norm(); };
  const double lit = sigma(enter - 1), dark = sigma(leave - 1), back = sigma(std::min(leave + 30, r.history.size() - 1));
  std::cout << "[ measured ] |3 sigma| before umbra " << lit / kDeg << " deg, at its end " << dark / kDeg
            << " deg, 300 s after " << back / kDeg << " deg\n";
  EXPECT_GT(dark, 2.0 * lit);
  EXPECT_LT(back, 0.5 * dark);
  EXPECT_GE(r.history[leave + 5].estimate->vectors, 2);
}

// The gyro-less filter (vectors and the dynamics model): it converges and stays consistent on
// average over a run with the Sun sensors and magnetometer.
TEST(EstimatorLoop, GyroLessFilterConverges) {
  const std::string hw =
      "hardware:\n"
      "  magnetometer: {noise_nT_per_rtHz: 10, quantum_nT: 4}\n"
      "  camera: {boresight: [0.9397, 0, 0.342], fov_deg: 67, sun_sigma_deg: 0.1, nadir_sigma_deg: 0.2}\n"
      "  estimator: {attitude_sigma0_deg: 2, initial_error_deg: [1, -1, 1], rate_sigma0_deg_per_s: 0.01,\n"
      "              initial_rate_error_deg_per_s: [0.005, 0, -0.005], model_rate_walk_deg_per_s_per_rts: 1.0e-5}\n";
  const sim::Result r = run_text(hokiesat(3, hw));
  double worst_late = 0.0, nees = 0.0;
  int n = 0;
  for (const sim::Sample& s : r.history) {
    if (s.t_s < 3000.0) continue;
    worst_late = std::max(worst_late, s.estimate->attitude_error_rad.norm());
    nees += s.estimate->nees, ++n;
  }
  std::cout << "[ measured ] gyro-less: worst attitude error after 3000 s " << worst_late / kDeg
            << " deg, mean NEES " << nees / n << "\n";
  EXPECT_LT(worst_late, 2.0 * kDeg);
  EXPECT_LT(nees / n, 30.0);
  EXPECT_LT(r.summary.final_error_rad, 5.0 * kDeg);
}

// Bad input: each a clear error naming the key.
TEST(EstimatorLoop, BadInputIsRefusedWithTheKey) {
  const auto refused = [&](const std::string& hw, std::initializer_list<std::string_view> parts) {
    test::expect_error([&] { (void)assemble::parse_scenario(hokiesat(1, hw), "bad.yaml"); }, parts);
  };
  refused("hardware:\n  camera: {fov_deg: 0}\n  estimator: {}\n", {"bad.yaml:", "hardware.camera.fov_deg", "(0, 180]"});
  refused("hardware:\n  gyro: {arw_deg_per_rth: -1}\n  estimator: {}\n", {"hardware.gyro.arw_deg_per_rth", ">= 0"});
  refused("hardware:\n  sun_sensors: {detectors: [{normal: [0, 0, 0]}]}\n  estimator: {}\n",
          {"hardware.sun_sensors.detectors[0].normal", "zero length"});
  refused("hardware:\n  sun_sensors: {detectors: [{normal: [1, 0, 0], fov_deg: 0}]}\n  estimator: {}\n",
          {"detectors[0].fov_deg", "(0, 180]"});
  refused("hardware:\n  sun_sensors: {noise_sigma: -0.1, detectors: [{normal: [1, 0, 0]}]}\n  estimator: {}\n",
          {"hardware.sun_sensors.noise_sigma", ">= 0"});
  refused("hardware:\n  gyro: {}\n  estimator: {attitude_sigma0_deg: 0}\n",
          {"hardware.estimator.attitude_sigma0_deg", "positive definite"});
  refused("hardware:\n  gyro: {}\n  estimator: {bias_sigma0_deg_per_h: -1}\n",
          {"hardware.estimator.bias_sigma0_deg_per_h", "positive definite"});
  refused("hardware:\n  estimator: {rate_sigma0_deg_per_s: 0}\n", {"hardware.estimator.rate_sigma0_deg_per_s", "positive definite"});
  refused("hardware:\n  estimator: {magnetometer_sigma_deg: -1}\n", {"hardware.estimator.magnetometer_sigma_deg", ">= 0"});
  refused("hardware:\n  camera: {sun_sigma_deg: -1}\n  estimator: {}\n", {"hardware.camera.sun_sigma_deg", ">= 0"});
  refused("hardware:\n  gyro: {}\n", {"hardware.gyro", "hardware.estimator"});
  refused("hardware:\n  estimator: {bias_sigma0_deg_per_h: 10}\n", {"bias_sigma0_deg_per_h", "gyro-less"});
  refused("hardware:\n  gyro: {}\n  estimator: {rate_sigma0_deg_per_s: 0.1}\n", {"rate_sigma0_deg_per_s", "hardware.gyro"});
  refused("hardware:\n  gyro: {sample_period_s: 2}\n  estimator: {}\n", {"hardware.gyro.sample_period_s", "once a cycle"});
  refused("hardware:\n  estimator: {initial_error_deg: [1, 2]}\n", {"hardware.estimator.initial_error_deg"});
  // the filter needs a sampled law
  const std::string continuous = test::replace_first(hokiesat(1, "hardware:\n  estimator: {}\n"), ", sample_period_s: 1", "");
  test::expect_error([&] { (void)assemble::parse_scenario(continuous, "bad.yaml"); },
                     {"hardware.estimator", "sampled flight computer"});
  // and the library refuses the same without the file
  assemble::LoadedScenario ls = assemble::parse_scenario(hokiesat(1, "hardware:\n  estimator: {}\n"), "ok.yaml");
  ls.scenario.hardware.estimator->attitude_sigma0_rad = -1.0;
  test::expect_error([&] { (void)sim::simulate(ls.scenario, *ls.controller); },
                     {"hardware.estimator.attitude_sigma0_deg", "positive definite"});
}

}  // namespace
}  // namespace magadcs
