// The nonlinear simulator beside the peers a user would otherwise run (shared/peers/):
// scipy_sim.py (solve_ivp RK45 and a hand-written RK4) and octave_sim.m (ode45, RK4), on the
// problem stated in octave_sim.m's header: circular 380 km orbit at 51.6 deg, the thesis's tilted
// dipole, P-D mapping law, I = diag(1, 1.4, 0.6). Every case reports the wall time per simulated
// second ("s_per_sim_s") so that runs of different spans compare; run_sim_bench.sh prints the
// ratios. The peers are started as processes and timed by their own clocks (their printed wall
// times exclude interpreter start-up), on a shorter span.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <cstdlib>
#include <memory>
#include <regex>
#include <string>

#include "magadcs/control/bdot.hpp"
#include "magadcs/control/modes.hpp"
#include "magadcs/control/pd.hpp"
#include "magadcs/env/surface.hpp"
#include "magadcs/orbit/tle.hpp"
#include "magadcs/field/loaders.hpp"
#include "magadcs/orbit/elements.hpp"
#include "magadcs/assemble/assemble.hpp"
#include "magadcs/io/scenario.hpp"
#include "magadcs/sim/simulator.hpp"

namespace {

using namespace magadcs;
constexpr double kDeg = M_PI / 180.0;

sim::Scenario peer_problem(double T) {
  sim::Scenario sc;
  sc.epoch = Epoch::parse("2000-01-01T00:00:00");
  sc.spacecraft.inertia = Inertia::diagonal(1.0, 1.4, 0.6);
  sc.mu = 3.986004418e14;
  sc.orbit0 = orbit::to_state({6378137.0 + 380e3, 0.0, 51.6 * kDeg, 0.0, 0.0, 0.0}, sc.mu);
  sc.field.dipole = field::DipoleField::from_parameters(30115e-9, 169.54 * kDeg, 108.43 * kDeg, 6371.2e3);
  sc.field.theta_g0_rad = 0.0;
  sc.field.earth_rate_radps = 7.2921152e-5;
  sc.q_bo0 = Quaternion::from_axis_angle({1, 1, 1}, 30 * kDeg);
  sc.w0_radps = Eigen::Vector3d(0.02, -0.02, 0.01);
  sc.w0_frame = sim::RateFrame::body_orbit;
  sc.duration_s = T;
  sc.output_step_s = 60.0;
  return sc;
}

const control::PdController& peer_law() {
  static const control::PdController pd(Eigen::Matrix3d::Identity() * 1e-4,
                                        Eigen::Matrix3d::Identity() * 5e-3, control::MomentLaw::mapping);
  return pd;
}

double cpu_now_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Wall time per simulated day (the ratios to the peers, whose own clocks are wall clocks), and
// the thread's CPU time per simulated day, the smallest of the iterations: on this shared
// machine CPU time hardly moves with the load, so it is the figure to compare versions by.
void run_magadcs(benchmark::State& state, sim::Scenario sc, const control::Controller& law = peer_law()) {
  double wall = 0.0;
  double cpu_min = std::numeric_limits<double>::infinity();
  long n = 0;
  for (auto _ : state) {
    const double c0 = cpu_now_s();
    const sim::Result r = sim::simulate(sc, law);
    cpu_min = std::min(cpu_min, cpu_now_s() - c0);
    benchmark::DoNotOptimize(r.history.back().q_bi);
    wall += r.summary.wall_time_s;
    ++n;
  }
  state.counters["s_per_sim_s"] = wall / static_cast<double>(n) / sc.duration_s;
  state.counters["s_per_sim_day"] = wall / static_cast<double>(n) / sc.duration_s * 86400.0;
  state.counters["cpu_min_s_per_sim_day"] = cpu_min / sc.duration_s * 86400.0;
}

void BM_magadcs_rk4_1s_dipole(benchmark::State& state) {
  sim::Scenario sc = peer_problem(86400.0);
  sc.integrator.method = sim::Integrator::rk4;
  sc.integrator.step_s = 1.0;
  run_magadcs(state, sc);
}
BENCHMARK(BM_magadcs_rk4_1s_dipole)->Unit(benchmark::kMillisecond);

// The same with the orbit in closed form (sim::OrbitPropagation::kepler), the peers' own orbit
// model (u = wc t): magadcs above integrates r, v with the attitude, the peers do not.
void BM_magadcs_rk4_1s_dipole_kepler(benchmark::State& state) {
  sim::Scenario sc = peer_problem(86400.0);
  sc.orbit_propagation = sim::OrbitPropagation::kepler;
  sc.integrator.method = sim::Integrator::rk4;
  sc.integrator.step_s = 1.0;
  run_magadcs(state, sc);
}
BENCHMARK(BM_magadcs_rk4_1s_dipole_kepler)->Unit(benchmark::kMillisecond);

// The same day through the full flight hardware (docs/hardware_loop.md) at 1 Hz: a magnetometer
// with white noise, a drifting bias, scale factors, misalignment, quantisation and the coils'
// coupling; torquers with a 10 ms L/R, 255 PWM steps, a 0.1 s blanking window and a duty of 0.8
// (three events a second, so the RK4 takes steps of 0.1, 0.72 and 0.18 s), their power; and
// the mode manager running B-dot and the P-D law. The bound of the issue: under 0.1 s a day.
void BM_magadcs_rk4_1s_dipole_hardware_loop(benchmark::State& state) {
  sim::Scenario sc = peer_problem(86400.0);
  sc.integrator.method = sim::Integrator::rk4;
  sc.integrator.step_s = 1.0;
  sc.spacecraft.limits.max_Am2 = Eigen::Vector3d::Constant(0.5);
  control::MagnetometerSpec m;
  m.noise_density_T_rtHz = 50e-9, m.bias_T = Eigen::Vector3d(3e-7, -2e-7, 1e-7), m.bias_walk_T_rts = 0.5e-9;
  m.scale_factor = Eigen::Vector3d(2e-3, -1e-3, 1.5e-3), m.misalignment_rad = Eigen::Vector3d(0.5, -0.3, 0.4) * kDeg;
  m.quantum_T = 13e-9, m.range_T = 8e-4;
  m.coil_coupling_T_per_Am2 << 8e-7, 5e-8, 0, 3e-8, 1.2e-6, 2e-8, 0, 4e-8, 6e-7;
  sc.hardware.magnetometer = m;
  control::TorquerSpec t;
  t.time_constant_s = Eigen::Vector3d::Constant(0.01), t.pwm_levels = 255, t.duty = 0.8, t.blanking_s = 0.1;
  t.drive = control::DriveKind::pwm, t.resistance_ohm = Eigen::Vector3d::Constant(40.0);
  t.turns_area_m2 = Eigen::Vector3d::Constant(6.0);
  sc.hardware.torquers = t;
  sc.seed = 1;
  control::ModeSwitching sw;
  sw.to_pointing_below_radps = 0.5 * kDeg, sw.hold_s = 300.0, sw.to_detumble_above_radps = 2.0 * kDeg;
  sw.sample_period_s = 1.0;
  control::BdotSpec b;
  b.law = control::BdotLaw::normalised, b.gain = 1e-4, b.filter_s = 1.0, b.sample_period_s = 1.0;
  const control::ModeManager law(std::make_unique<control::BdotController>(b),
                                 std::make_unique<control::PdController>(peer_law()), sw);
  run_magadcs(state, sc, law);
}
BENCHMARK(BM_magadcs_rk4_1s_dipole_hardware_loop)->Unit(benchmark::kMillisecond);

// Attitude determination in the loop (docs/determination.md): HokieSat's day of
// examples/hokiesat_determination.yaml (the thesis's LQR at 1 Hz, RK4 at 1 s, its IGRF table
// to degree 10) with the App. A.3 sensors (magnetometer, Sun and horizon camera, six coarse Sun
// sensors, gyros) and the MEKF, beside the same day on the true state in the same run. The bound
// of the issue: under 0.2 s a day.
assemble::LoadedScenario hokiesat_determination(bool with_estimator) {
  assemble::LoadedScenario ls = assemble::load_scenario(std::string(MAGADCS_SOURCE_DIR) + "/examples/hokiesat_determination.yaml");
  ls.scenario.duration_s = 86400.0;
  ls.scenario.output_step_s = 60.0;
  ls.scenario.settling = sim::Settling{};
  if (!with_estimator) ls.scenario.hardware = sim::Hardware{};
  return ls;
}
void BM_magadcs_rk4_1s_hokiesat_true_state(benchmark::State& state) {
  const assemble::LoadedScenario ls = hokiesat_determination(false);
  run_magadcs(state, ls.scenario, *ls.controller);
}
BENCHMARK(BM_magadcs_rk4_1s_hokiesat_true_state)->Unit(benchmark::kMillisecond);
void BM_magadcs_rk4_1s_hokiesat_determination(benchmark::State& state) {
  const assemble::LoadedScenario ls = hokiesat_determination(true);
  run_magadcs(state, ls.scenario, *ls.controller);
}
BENCHMARK(BM_magadcs_rk4_1s_hokiesat_determination)->Unit(benchmark::kMillisecond);

// The same day with the environment's torques all on (sim::Environment): drag in the
// Harris-Priester atmosphere with its bulge, solar radiation pressure, conical eclipses, on a
// 1U-like box of six plates with a 1 cm offset of the centre of pressure.
sim::Scenario disturbed(sim::Scenario sc) {
  sc.spacecraft.plates = env::box_plates(0.1, 0.1, 0.1, Eigen::Vector3d(0.0, 0.0, 0.01), 2.2, 0.1, 0.3);
  sc.environment.atmosphere = sim::AtmosphereModel::harris_priester;
  sc.environment.srp = true;
  sc.environment.shadow = sim::ShadowModel::conical;
  return sc;
}
void BM_magadcs_rk4_1s_dipole_disturbed(benchmark::State& state) {
  sim::Scenario sc = peer_problem(86400.0);
  sc.integrator.method = sim::Integrator::rk4;
  sc.integrator.step_s = 1.0;
  run_magadcs(state, disturbed(sc));
}
BENCHMARK(BM_magadcs_rk4_1s_dipole_disturbed)->Unit(benchmark::kMillisecond);
void BM_magadcs_rk4_1s_dipole_kepler_disturbed(benchmark::State& state) {
  sim::Scenario sc = peer_problem(86400.0);
  sc.orbit_propagation = sim::OrbitPropagation::kepler;
  sc.integrator.method = sim::Integrator::rk4;
  sc.integrator.step_s = 1.0;
  run_magadcs(state, disturbed(sc));
}
BENCHMARK(BM_magadcs_rk4_1s_dipole_kepler_disturbed)->Unit(benchmark::kMillisecond);

// The disturbed day on an orbit from a TLE (the ISS's, a published set of 2025-10-01): SGP4 at
// nodes 30 s apart, the orbit interpolated between (sim/parts/orbit.hpp: TleOrbit).
void BM_magadcs_rk4_1s_tle_disturbed(benchmark::State& state) {
  sim::Scenario sc = peer_problem(86400.0);
  sc.epoch = Epoch::parse("2025-10-02T00:00:00");
  sim::set_tle_orbit(sc, orbit::parse_tle("1 25544U 98067A   25274.49975208  .00018288  00000-0  33242-3 0  9998",
                                          "2 25544  51.6325 140.1428 0001055 183.8834 176.2147 15.49589290531650"));
  sc.integrator.method = sim::Integrator::rk4;
  sc.integrator.step_s = 1.0;
  run_magadcs(state, disturbed(sc));
}
BENCHMARK(BM_magadcs_rk4_1s_tle_disturbed)->Unit(benchmark::kMillisecond);

void BM_magadcs_dopri5_1e8_dipole(benchmark::State& state) {
  sim::Scenario sc = peer_problem(86400.0);
  sc.integrator.method = sim::Integrator::dopri5;
  sc.integrator.rtol = 1e-8;
  sc.integrator.atol = 1e-10;
  run_magadcs(state, sc);
}
BENCHMARK(BM_magadcs_dopri5_1e8_dipole)->Unit(benchmark::kMillisecond);

// The same law on the HokieSat orbit (sec. 6.1.1) with the full field to degree 10 (the thesis's
// IGRF table) in place of the dipole, RK4 at 1 s.
sim::Scenario hokiesat_igrf10(sim::OrbitPropagation propagation) {
  sim::Scenario sc = peer_problem(86400.0);
  sc.epoch = Epoch::parse("1999-07-27T02:51:34.6");
  sc.orbit0 = orbit::to_state({6764.44e3, 9.877e-4, 51.6 * kDeg, 356.9 * kDeg, 143.5 * kDeg, 216.6 * kDeg});
  sc.mu = orbit::kMuEarth_m3ps2;
  sc.orbit_propagation = propagation;
  sc.field = {};
  sc.field.model = std::make_shared<field::FieldModel>(field::builtin_model("thesis-b1"));
  sc.field.options.degree = 10;
  sc.integrator.method = sim::Integrator::rk4;
  sc.integrator.step_s = 1.0;
  return sc;
}
void BM_magadcs_rk4_1s_igrf10_hokiesat(benchmark::State& state) {
  run_magadcs(state, hokiesat_igrf10(sim::OrbitPropagation::numerical));
}
BENCHMARK(BM_magadcs_rk4_1s_igrf10_hokiesat)->Unit(benchmark::kMillisecond);
void BM_magadcs_rk4_1s_igrf10_hokiesat_kepler(benchmark::State& state) {
  run_magadcs(state, hokiesat_igrf10(sim::OrbitPropagation::kepler));
}
BENCHMARK(BM_magadcs_rk4_1s_igrf10_hokiesat_kepler)->Unit(benchmark::kMillisecond);

// Runs a peer once and reads the median wall time it prints for `label`.
double run_peer(const std::string& cmd, const std::string& label) {
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
  if (!p) return -1.0;
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p.get())) out += buf;
  const std::regex re(label + R"(\s+wall \[s\]:.*median ([0-9.eE+-]+))");
  std::smatch m;
  if (!std::regex_search(out, m, re)) return -1.0;
  return std::stod(m[1]);
}

void peer_benchmark(benchmark::State& state, const std::string& cmd, const std::string& label, double T) {
  for (auto _ : state) {
    const double wall = run_peer(cmd, label);
    if (wall <= 0.0) {
      state.SkipWithError(("peer did not run: " + cmd).c_str());
      return;
    }
    state.SetIterationTime(wall);
    state.counters["s_per_sim_s"] = wall / T;
    state.counters["s_per_sim_day"] = wall / T * 86400.0;
  }
}

const std::string kPeers = std::string(MAGADCS_SHARED_DIR) + "/peers";

void BM_scipy_rk4_1s(benchmark::State& state) {
  const double T = 2000.0;
  peer_benchmark(state, "/usr/bin/python3 " + kPeers + "/scipy_sim.py " + std::to_string(T) + " 1 2>&1",
                 "rk4h1", T);
}
BENCHMARK(BM_scipy_rk4_1s)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_scipy_rk45_1e8(benchmark::State& state) {
  const double T = 2000.0;
  peer_benchmark(state, "/usr/bin/python3 " + kPeers + "/scipy_sim.py " + std::to_string(T) + " 1 2>&1",
                 "RK45", T);
}
BENCHMARK(BM_scipy_rk45_1e8)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_octave_rk4_1s(benchmark::State& state) {
  const double T = 300.0;
  peer_benchmark(
      state,
      "SIM_T=" + std::to_string(T) + " SIM_RUNS=1 octave --no-gui --quiet " + kPeers + "/octave_sim.m 2>&1",
      "rk4h1", T);
}
BENCHMARK(BM_octave_rk4_1s)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_octave_ode45(benchmark::State& state) {
  const double T = 300.0;
  peer_benchmark(
      state,
      "SIM_T=" + std::to_string(T) + " SIM_RUNS=1 octave --no-gui --quiet " + kPeers + "/octave_sim.m 2>&1",
      "ode45", T);
}
BENCHMARK(BM_octave_ode45)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
