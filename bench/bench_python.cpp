// The Python module's overhead beside its C++ peers, in the same run (docs/PERFORMANCE.md,
// "The Python module"):
//  - the batch field call magadcs.field.Model.ecef on 1e5 ECEF points beside
//    FieldModel::ecef_batch on the same points (target: within 10 %);
//  - one magadcs.simulate(Scenario.from_file(...)) beside the command line's `magadcs simulate`
//    on the same file, examples/cubesat_wmm2025.yaml (target: within 5 %), and beside load_scenario + sim::simulate in-process.
// The Python figures come from bench/peers/python_overhead.py run by /usr/bin/python3 with the
// build tree's module (PYTHONPATH), which times its own calls (median of REPEATS after one
// untimed call; manual time here, so interpreter start-up is not counted). The CLI is timed
// from outside as a whole process (start-up, load, run, history.csv and summary.json).
// Run it with bench/run_python_bench.sh, which prints the ratios.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <regex>
#include <string>
#include <vector>

#include "magadcs/field/loaders.hpp"
#include "magadcs/field/model.hpp"
#include "magadcs/assemble/assemble.hpp"
#include "magadcs/io/scenario.hpp"
#include "magadcs/sim/simulator.hpp"

namespace {

constexpr int kPoints = 100000;
constexpr int kRepeats = 15;

// The points of python_overhead.py: the same linear congruential sequence and formula.
std::vector<Eigen::Vector3d> points(int n) {
  std::vector<double> u(4 * static_cast<std::size_t>(n));
  std::uint64_t x = 15;
  for (double& v : u) {
    x = 6364136223846793005ULL * x + 1442695040888963407ULL;
    v = static_cast<double>(x >> 11) / static_cast<double>(1ULL << 53);
  }
  std::vector<Eigen::Vector3d> r(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double* w = &u[4 * static_cast<std::size_t>(i)];
    const double z = 2.0 * w[0] - 1.0;
    const double phi = 2.0 * M_PI * w[1];
    const double s = std::sqrt(1.0 - z * z);
    const double rr = 6.6e6 + 0.6e6 * w[2];
    r[static_cast<std::size_t>(i)] = {rr * s * std::cos(phi), rr * s * std::sin(phi), rr * z};
  }
  return r;
}

// The scenario both sides run: the CubeSat example as it is (15 orbits, settling stop).
std::string scenario_file() { return std::string(MAGADCS_SOURCE_DIR) + "/examples/cubesat_wmm2025.yaml"; }

std::string run_peer(const std::string& args) {
  const std::string cmd = "PYTHONPATH=" + std::string(MAGADCS_PYTHON_DIR) + " /usr/bin/python3 " +
                          std::string(MAGADCS_SOURCE_DIR) + "/bench/peers/python_overhead.py " + args + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
  std::string text;
  if (!p) return text;
  char buf[1024];
  while (std::fgets(buf, sizeof buf, p.get())) text += buf;
  return text;
}

double number(const std::string& text, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex(pattern))) return std::nan("");
  return std::stod(m[1]);
}

// Timed as the peer times its call: the median of kRepeats calls after one untimed call, on a
// steady clock (manual time), so that both figures see the same share of a loaded machine.
void BM_cpp_ecef_batch_1e5(benchmark::State& state) {
  const magadcs::field::FieldModel m = magadcs::field::builtin_model("wmm-2025");
  const auto r = points(kPoints);
  std::vector<Eigen::Vector3d> B(r.size());
  for (auto _ : state) {
    m.ecef_batch(2026.5, r, B);
    std::vector<double> w;
    for (int k = 0; k < kRepeats; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      m.ecef_batch(2026.5, r, B);
      benchmark::DoNotOptimize(B.data());
      w.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(w.begin(), w.end());
    state.SetIterationTime(w[w.size() / 2]);
  }
  state.counters["B0x_nT"] = B[0].x() * 1e9;
}
BENCHMARK(BM_cpp_ecef_batch_1e5)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_python_ecef_batch_1e5(benchmark::State& state) {
  const std::string out = run_peer("field " + std::to_string(kPoints) + " " + std::to_string(kRepeats));
  const double w = number(out, R"(field wall \[s\]: median ([0-9.eE+-]+))");
  // the same input as the C++ case: the first point's field agrees to rounding
  const magadcs::field::FieldModel m = magadcs::field::builtin_model("wmm-2025");
  const Eigen::Vector3d B0 = m.ecef(2026.5, points(1)[0]);
  const double b0 = number(out, R"(field check: B0 ([0-9.eE+-]+))");
  for (auto _ : state) {
    if (!std::isfinite(w)) {
      state.SkipWithError(("the Python peer printed no time: " + out.substr(0, 400)).c_str());
      return;
    }
    if (!(std::abs(b0 - B0.x()) <= 1e-12 * B0.norm())) {
      state.SkipWithError("the Python peer evaluated other points");
      return;
    }
    state.SetIterationTime(w);
  }
}
BENCHMARK(BM_python_ecef_batch_1e5)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_cpp_simulate(benchmark::State& state) {
  for (auto _ : state) {
    const magadcs::assemble::LoadedScenario ls = magadcs::assemble::load_scenario(scenario_file());
    benchmark::DoNotOptimize(magadcs::sim::simulate(ls.scenario, *ls.controller).summary.final_error_rad);
  }
}
BENCHMARK(BM_cpp_simulate)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_cli_simulate(benchmark::State& state) {
  const auto out = std::filesystem::temp_directory_path() / "magadcs_bench_python" / "cli_out";
  const std::string cmd = std::string(MAGADCS_CLI) + " simulate " + scenario_file() + " -o " + out.string() +
                          " >/dev/null 2>&1";
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    if (std::system(cmd.c_str()) != 0) {
      state.SkipWithError(("failed: " + cmd).c_str());
      return;
    }
    state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
}
BENCHMARK(BM_cli_simulate)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_python_simulate(benchmark::State& state) {
  const std::string out = run_peer("simulate " + scenario_file() + " 5");
  const double w = number(out, R"(simulate wall \[s\]: median ([0-9.eE+-]+))");
  for (auto _ : state) {
    if (!std::isfinite(w)) {
      state.SkipWithError(("the Python peer printed no time: " + out.substr(0, 400)).c_str());
      return;
    }
    state.SetIterationTime(w);
  }
}
BENCHMARK(BM_python_simulate)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
