// The Floquet check (thesis sec. 5.2.3) and the Nelder-Mead optimisation of Q (sec. 5.2.4, 6.5)
// beside the same computation in numpy/scipy (bench/peers/floquet_scipy.py), timed in the same
// run; run_control_bench.sh prints the ratios (docs/PERFORMANCE.md).
//
// Problem: the thesis's gravity-gradient case. I = diag(1, 1.4, 0.6); F of eq. 5.34 with w_c the
// mean motion of the 6764.44 km orbit (eq. 3.44); G(t) of eq. 5.37 (halved, quaternion form,
// thesis-errata item 4) from the tilted dipole (30115.26 nT, co-elevation 169.54 deg, east
// longitude 108.43 deg, eq. 2.46-2.49 and errata item 1) along a circular orbit at 51.6 deg
// (RAAN 0, argument of latitude w_c t), the Earth turning at w_E from theta_g = 0, B in orbital
// axes (= body axes on the reference motion); one orbit from t = 0; G-bar (eq. 5.39) the
// Simpson average of the samples; Q0 = diag(1e-3, 1e-3, 1e-3, 1, 1, 1) (eq. 6.6), R = I.
//
// The peer gets magadcs's own samples of G(t) (the same nodes, the same step), so both sides
// do the same arithmetic; the check before timing: the peer's spectral radius for K(Q0) equals
// magadcs's to 1e-9 (both RK4 with the same step on the same samples; the difference is the
// order of the roundings), else the peer cases are skipped with the discrepancy.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <regex>
#include <string>
#include <unistd.h>

#include <sstream>

#include "magadcs/design/design.hpp"
#include "magadcs/design/floquet.hpp"
#include "magadcs/design/periodic_riccati.hpp"
#include "magadcs/design/tune.hpp"
#include "magadcs/assemble/assemble.hpp"
#include "magadcs/io/scenario.hpp"
#include "magadcs/design/optimize.hpp"
#include "magadcs/field/dipole.hpp"
#include "magadcs/orbit/earth_rotation.hpp"
#include "magadcs/orbit/elements.hpp"
#include "magadcs/orbit/orbital_frame.hpp"

namespace {

using namespace magadcs;
using namespace magadcs::control;
constexpr double kDeg = M_PI / 180.0;

struct Problem {
  double a_m = 6764.44e3;
  double inc = 51.6 * kDeg;
  double wc = orbit::mean_motion_radps(6764.44e3);  // eq. 3.44
  double T = orbit::period_s(6764.44e3);
  Eigen::Vector3d I{1.0, 1.4, 0.6};
  field::DipoleField dipole = field::DipoleField::from_parameters(30115.26e-9, 169.54 * kDeg, 108.43 * kDeg);

  [[nodiscard]] Mat6 F() const {  // eq. 5.34, 5.19
    const double s1 = (I(1) - I(2)) / I(0), s2 = (I(2) - I(0)) / I(1), s3 = (I(0) - I(1)) / I(2);
    Mat6 F = Mat6::Zero();
    F.topRightCorner<3, 3>().setIdentity();
    F(3, 0) = -4.0 * wc * wc * s1;
    F(3, 5) = wc - wc * s1;
    F(4, 1) = 3.0 * wc * wc * s2;
    F(5, 2) = wc * wc * s3;
    F(5, 3) = -wc - wc * s3;
    return F;
  }

  [[nodiscard]] Mat63 G(double t) const {  // eq. 5.37, halved (errata item 4)
    const Eigen::Matrix3d R_oi = orbit::R_oi_from_elements(inc, 0.0, wc * t);  // eq. 3.22
    const Eigen::Vector3d r_eci = -a_m * R_oi.row(2).transpose();            // o3 = -r / |r|
    const Eigen::Vector3d B = R_oi * dipole.eci(r_eci, orbit::kEarthRotationRate_radps * t);
    Eigen::Matrix3d bx;
    bx << 0, -B(2), B(1), B(2), 0, -B(0), -B(1), B(0), 0;
    Mat63 g = Mat63::Zero();
    g.bottomRows<3>() = -0.5 * I.cwiseInverse().asDiagonal() * (bx * bx) / B.norm();
    return g;
  }

  [[nodiscard]] QProblem q_problem() const {
    QProblem p;
    p.F = F();
    p.G = [this](double t) { return G(t); };
    p.period_s = T;
    p.G_bar = SampledInput(p.G, 0.0, T, 1.0).average();  // eq. 5.39
    p.q0_diag << 1e-3, 1e-3, 1e-3, 1.0, 1.0, 1.0;         // eq. 6.6
    return p;
  }
};

const Problem& problem() {
  static const Problem p;
  return p;
}

const QProblem& qproblem() {
  static const QProblem q = problem().q_problem();
  return q;
}

// The sample the optimiser makes for its start (step rule of floquet.hpp for K(Q0), margin 1.5).
const SampledInput& sample() {
  static const SampledInput s = [] {
    const QProblem& q = qproblem();
    const Mat36 K0 = lqr_gain(q.F, q.G_bar, q.q0_diag, q.R);
    const SampledInput coarse(q.G, 0.0, q.period_s, 10.0);
    const double h = rk4_step_for(q.F, coarse.max_abs(), K0, q.period_s) / 1.5;
    return SampledInput(q.G, 0.0, q.period_s, h);
  }();
  return s;
}

void BM_magadcs_monodromy_sampled(benchmark::State& state) {
  const QProblem& q = qproblem();
  const Mat36 K0 = lqr_gain(q.F, q.G_bar, q.q0_diag, q.R);
  const SampledInput& s = sample();
  for (auto _ : state) {
    const FloquetResult r = floquet(q.F, s, K0);
    benchmark::DoNotOptimize(r.spectral_radius);
  }
  state.counters["steps"] = static_cast<double>(s.steps());
  state.counters["step_s"] = s.step_s();
  state.counters["rho0"] = floquet(q.F, s, K0).spectral_radius;
}
BENCHMARK(BM_magadcs_monodromy_sampled)->Unit(benchmark::kMicrosecond);

// With the field evaluated inside (automatic step, dipole along the orbit): information.
void BM_magadcs_monodromy_from_field(benchmark::State& state) {
  const QProblem& q = qproblem();
  const Mat36 K0 = lqr_gain(q.F, q.G_bar, q.q0_diag, q.R);
  for (auto _ : state) {
    const FloquetResult r = floquet(q.F, q.G, K0, 0.0, q.period_s);
    benchmark::DoNotOptimize(r.spectral_radius);
  }
}
BENCHMARK(BM_magadcs_monodromy_from_field)->Unit(benchmark::kMicrosecond);

void BM_magadcs_care(benchmark::State& state) {
  const QProblem& q = qproblem();
  for (auto _ : state) {
    const Mat36 K = lqr_gain(q.F, q.G_bar, q.q0_diag, q.R);
    benchmark::DoNotOptimize(K(0, 0));
  }
}
BENCHMARK(BM_magadcs_care)->Unit(benchmark::kMicrosecond);

// The whole optimisation: sampling G from the field, every evaluation, the final monodromies.
void BM_magadcs_nelder_mead(benchmark::State& state) {
  const QProblem& q = qproblem();
  QOptimizeResult r;
  for (auto _ : state) {
    r = optimize_q_nelder_mead(q);
    const QOptimizeResult& cr = r;  // the const overload: GCC's "+r" on a non-const double clobbers it
    benchmark::DoNotOptimize(cr.cost);
  }
  state.counters["evaluations"] = r.evaluations;
  state.counters["cost0"] = r.cost0;
  state.counters["cost"] = r.cost;
  state.counters["rho"] = r.floquet.spectral_radius;
}
BENCHMARK(BM_magadcs_nelder_mead)->Unit(benchmark::kMillisecond)->Iterations(3);

// The periodic LQR (sec. 5.1.5) of the same problem: one periodic Riccati solution over one
// orbit (multiple shooting + doubling, periodic_riccati.hpp), G(t) from the field each time.
void BM_magadcs_periodic_riccati(benchmark::State& state) {
  const QProblem& q = qproblem();
  const Eigen::MatrixXd Q = q.q0_diag.asDiagonal().toDenseMatrix(), R = q.R;
  PeriodicRiccatiResult r;
  for (auto _ : state) {
    r = solve_periodic_riccati([&q](double) { return Eigen::MatrixXd(q.F); },
                               [&q](double t) { return Eigen::MatrixXd(q.G(t)); }, Q, R, 0.0, q.period_s);
    const double& rho = r.spectral_radius;  // the const overload (see BM_magadcs_nelder_mead)
    benchmark::DoNotOptimize(rho);
  }
  state.counters["rho"] = r.spectral_radius;
  state.counters["intervals"] = r.intervals;
  state.counters["G_evaluations"] = static_cast<double>(r.evaluations);
}
BENCHMARK(BM_magadcs_periodic_riccati)->Unit(benchmark::kMillisecond);

// The HokieSat scenario's whole periodic-LQR design (examples/thesis/6_3_gg_lqr.yaml as type
// periodic_lqr, the thesis's IGRF table at degree 10): linear model, periodic Riccati, gain
// table and the Floquet check of the tabled loop.
void BM_magadcs_periodic_lqr_design_hokiesat(benchmark::State& state) {
  const std::string path = std::string(MAGADCS_SOURCE_DIR) + "/examples/thesis/6_3_gg_lqr.yaml";
  std::ifstream f(path);
  std::stringstream text;
  text << f.rdbuf();
  std::string yaml = text.str();
  yaml.replace(yaml.find("type: lqr"), 9, "type: periodic_lqr");
  const assemble::LoadedScenario ls = assemble::parse_scenario(yaml, path, std::string(MAGADCS_SOURCE_DIR) + "/examples/thesis");
  double rho = 0.0;
  for (auto _ : state) {
    const Design d = design(ls.scenario, ls.design);
    rho = d.floquet.spectral_radius;
    const double& cr = rho;
    benchmark::DoNotOptimize(cr);
  }
  state.counters["rho"] = rho;
}
BENCHMARK(BM_magadcs_periodic_lqr_design_hokiesat)->Unit(benchmark::kMillisecond);

// magadcs tune on the CubeSat example with examples/requirements/cubesat.yaml (each design one
// nonlinear run of 4 orbits).
void BM_magadcs_tune_cubesat(benchmark::State& state) {
  const assemble::LoadedScenario ls = assemble::load_scenario(std::string(MAGADCS_SOURCE_DIR) + "/examples/cubesat_wmm2025.yaml");
  const Requirements req = io::load_requirements(std::string(MAGADCS_SOURCE_DIR) + "/examples/requirements/cubesat.yaml");
  TuneResult r;
  for (auto _ : state) {
    r = tune(ls.scenario, ls.design, req);
    const double& e = r.effort;
    benchmark::DoNotOptimize(e);
  }
  state.counters["designs"] = r.evaluations;
  state.counters["all_met"] = r.all_met ? 1.0 : 0.0;
}
BENCHMARK(BM_magadcs_tune_cubesat)->Unit(benchmark::kSecond)->Iterations(1);

// ---- the peer --------------------------------------------------------------------------------

struct PeerOutput {
  std::string text;
  bool ok = false;
};

std::string peer_prefix() {
  static const std::string prefix = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string p = std::string(tmp ? tmp : "/tmp") + "/bench_control_" + std::to_string(getpid());
    const QProblem& q = qproblem();
    const SampledInput& s = sample();
    std::ofstream t(p + ".txt");
    t.precision(17);
    t << s.steps() << ' ' << s.step_s() << '\n';
    auto put = [&](const auto& M) {
      for (int i = 0; i < M.rows(); ++i)
        for (int j = 0; j < M.cols(); ++j) t << M(i, j) << ' ';
      t << '\n';
    };
    put(q.F);
    put(q.G_bar);
    put(q.R);
    put(q.q0_diag.transpose());
    std::ofstream b(p + ".bin", std::ios::binary);
    for (long k = 0; k <= 2 * s.steps(); ++k) {
      const Eigen::Matrix<double, 6, 3, Eigen::RowMajor> g = s.node(k);
      b.write(reinterpret_cast<const char*>(g.data()), sizeof(double) * 18);
    }
    return p;
  }();
  return prefix;
}

const PeerOutput& peer() {
  static const PeerOutput out = [] {
    PeerOutput o;
    const std::string cmd = "/usr/bin/python3 " + std::string(MAGADCS_SOURCE_DIR) +
                            "/bench/peers/floquet_scipy.py " + peer_prefix() + " 5 2>&1";
    std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
    if (!p) return o;
    char buf[1024];
    while (std::fgets(buf, sizeof buf, p.get())) o.text += buf;
    o.ok = true;
    std::remove((peer_prefix() + ".txt").c_str());
    std::remove((peer_prefix() + ".bin").c_str());
    return o;
  }();
  return out;
}

double peer_number(const std::string& pattern) {
  std::smatch m;
  const std::string& t = peer().text;
  if (!std::regex_search(t, m, std::regex(pattern))) return std::nan("");
  return std::stod(m[1]);
}

double peer_wall(const std::string& label) { return peer_number(label + R"( wall \[s\]:.*median ([0-9.eE+-]+))"); }

// The agreement check before any peer figure is used.
std::string peer_disagreement() {
  const QProblem& q = qproblem();
  const double rho = floquet(q.F, sample(), lqr_gain(q.F, q.G_bar, q.q0_diag, q.R)).spectral_radius;
  const double rho_peer = peer_number(R"(monodromy value: rho0 ([0-9.eE+-]+))");
  if (!std::isfinite(rho_peer)) return "peer printed no rho0: " + peer().text.substr(0, 400);
  if (std::abs(rho - rho_peer) > 1e-9)
    return "spectral radius differs: magadcs " + std::to_string(rho) + ", scipy " + std::to_string(rho_peer);
  return "";
}

void peer_case(benchmark::State& state, const std::string& label) {
  const std::string bad = peer_disagreement();
  for (auto _ : state) {
    if (!bad.empty()) {
      state.SkipWithError(bad.c_str());
      return;
    }
    const double w = peer_wall(label);
    if (!std::isfinite(w)) {
      state.SkipWithError(("peer printed no time for " + label).c_str());
      return;
    }
    state.SetIterationTime(w);
  }
  if (label == "neldermead") {
    state.counters["evaluations"] = peer_number(R"(neldermead value:.*evaluations ([0-9]+))");
    state.counters["cost"] = peer_number(R"(neldermead value:.*cost ([0-9.eE+-]+) evaluations)");
    state.counters["cost0"] = peer_number(R"(neldermead value: cost0 ([0-9.eE+-]+))");
  }
}

void BM_scipy_monodromy(benchmark::State& state) { peer_case(state, "monodromy"); }
BENCHMARK(BM_scipy_monodromy)->UseManualTime()->Iterations(1)->Unit(benchmark::kMicrosecond);
void BM_scipy_monodromy_rk4loop(benchmark::State& state) { peer_case(state, "rk4loop"); }
BENCHMARK(BM_scipy_monodromy_rk4loop)->UseManualTime()->Iterations(1)->Unit(benchmark::kMicrosecond);
void BM_scipy_nelder_mead(benchmark::State& state) { peer_case(state, "neldermead"); }
BENCHMARK(BM_scipy_nelder_mead)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
