// A campaign's throughput (docs/PERFORMANCE.md, "Campaigns"): examples/hokiesat_campaign.yaml,
// one-day runs of the HokieSat LQR (RK4 at 1 s, tilted dipole), timed
// - as bare simulations (sim::simulate of each run's truth, read beforehand), one thread;
// - through run_campaign (each run's truth read from the text, the pool, the one writer, the
//   SQLite commits) on 1 and 2 threads, into a fresh database each iteration.
// Every case runs the same run indices, so "per_run_s" (wall) and "cpu_per_run_s" (the process's
// CPU time over all its threads, which hardly moves with the load of this shared machine)
// compare directly: the overhead of the campaign is campaign / bare_simulate - 1 (issue 14's
// bound: under 5 %).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "magadcs/campaign/campaign.hpp"
#include "magadcs/campaign/database.hpp"

namespace {

using namespace magadcs;
constexpr std::uint64_t kRuns = 16;  // a batch: the same indices 0..15 in every case

double process_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

const campaign::Campaign& hokiesat() {
  static const campaign::Campaign c =
      campaign::Campaign::from_file(std::string(MAGADCS_SOURCE_DIR) + "/examples/hokiesat_campaign.yaml");
  return c;
}

void BM_bare_simulate_per_run(benchmark::State& state) {
  const campaign::Campaign& c = hokiesat();
  std::vector<sim::Scenario> truths;
  for (std::uint64_t i = 0; i < kRuns; ++i) truths.push_back(c.truth(i).config.scenario);
  double wall = 0.0, cpu = 0.0;
  long n = 0;
  for (auto _ : state) {
    const double c0 = process_cpu_s();
    const auto t0 = std::chrono::steady_clock::now();
    for (const sim::Scenario& sc : truths) {
      const sim::Result r = sim::simulate(sc, *c.nominal().controller);
      benchmark::DoNotOptimize(r.summary.final_error_rad);
    }
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cpu += process_cpu_s() - c0;
    n += static_cast<long>(kRuns);
  }
  state.counters["per_run_s"] = wall / static_cast<double>(n);
  state.counters["cpu_per_run_s"] = cpu / static_cast<double>(n);
}
BENCHMARK(BM_bare_simulate_per_run)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

// The campaign's own work apart, per run: reading run i's dispersed truth from the text (the
// YAML, the draws, the scenario reader without the design), and committing a run's record.
void BM_truth_per_run(benchmark::State& state) {
  const campaign::Campaign& c = hokiesat();
  std::uint64_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(c.truth(i++ % kRuns).config.scenario.duration_s);
}
BENCHMARK(BM_truth_per_run)->Unit(benchmark::kMicrosecond);

void BM_commit_per_run(benchmark::State& state) {
  const campaign::Campaign& c = hokiesat();
  const auto dir =
      std::filesystem::temp_directory_path() / ("magadcs_bench_commit_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  campaign::RunRecord r = c.run(0);
  const std::size_t batch = static_cast<std::size_t>(state.range(0));
  {
    campaign::Database db = campaign::Database::create(dir.string(), c, 1u << 30);
    std::uint64_t next = 0;
    for (auto _ : state) {
      std::vector<campaign::RunRecord> records(batch, r);
      for (auto& x : records) x.index = next++;
      db.write(records);
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(next));
  }
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_commit_per_run)->Arg(1)->Arg(16)->Unit(benchmark::kMicrosecond);

void BM_campaign_per_run(benchmark::State& state) {
  const campaign::Campaign& c = hokiesat();
  const auto dir =
      std::filesystem::temp_directory_path() / ("magadcs_bench_campaign_" + std::to_string(::getpid()));
  campaign::RunOptions o;
  o.threads = static_cast<unsigned>(state.range(0));
  double wall = 0.0, cpu = 0.0;
  long n = 0;
  for (auto _ : state) {
    std::filesystem::remove_all(dir);
    const double c0 = process_cpu_s();
    const auto t0 = std::chrono::steady_clock::now();
    campaign::Database db = campaign::Database::create(dir.string(), c, kRuns);
    const campaign::RunOutcome r = campaign::run_campaign(c, db, o);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cpu += process_cpu_s() - c0;
    n += static_cast<long>(r.ran);
  }
  std::filesystem::remove_all(dir);
  state.counters["per_run_s"] = wall / static_cast<double>(n);
  state.counters["cpu_per_run_s"] = cpu / static_cast<double>(n);
  state.counters["runs_per_hour"] = 3600.0 * static_cast<double>(n) / wall;
  state.counters["s_for_10000_runs"] = 10000.0 * wall / static_cast<double>(n);
}
BENCHMARK(BM_campaign_per_run)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
