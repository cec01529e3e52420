// Monte Carlo campaigns (docs/campaign.md): a scenario's controller designed once on the
// nominal scenario and flown on every dispersed truth (io/dispersions.hpp), each run's figures
// committed to a results database (campaign/database.hpp) by one writer while a pool of
// threads runs the simulations.
//
// Run i is a pure function of (scenario text, campaign seed, i): the same on any number of
// threads, in any order, bit for bit (the simulator has no global state).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "magadcs/assemble/assemble.hpp"
#include "magadcs/io/dispersions.hpp"
#include "magadcs/io/scenario.hpp"
#include "magadcs/sim/simulator.hpp"

namespace magadcs::campaign {

// A run's summary figures, SI, in this order in the database's columns and the export. Those
// that may be absent (not settled, never detumbled, a failed run) are empty.
inline constexpr std::array<const char*, 13> kFigureNames = {
    "settling_time_s",       // sim::Summary::settling_time_s
    "detumble_time_s",       // the first change into pointing (a mode manager's)
    "final_error_rad",       // from the equilibrium, at the end
    "peak_error_rad",        // the largest over the output samples (the initial one included)
    "final_body_error_rad",  // of the body axes from the orbital axes
    "final_rate_radps",      // |w_bo| at the end
    "peak_moment_norm_Am2",  // max |M| of the applied moment
    "rms_moment_norm_Am2",
    "moment_squared_integral_A2m4s",  // int |M|^2 dt
    "coil_energy_J",
    "peak_coil_power_W",
    "final_time_s",
    "steps",  // the integrator's steps
};
using Figures = std::array<std::optional<double>, kFigureNames.size()>;

struct RunRecord {
  std::uint64_t index = 0;
  std::vector<io::AppliedValue> dispersed;
  Figures figures{};
  std::vector<std::pair<std::string, double>> time_in_mode_s;  // per mode of the law
  std::optional<std::string> failure;                          // the Error of a run that threw
  double wall_time_s = 0.0;                                    // not part of the run's result
};

// Two records hold the same result: the dispersed values, figures, mode times and failure
// equal bit for bit (the wall time aside). `why` gets the first difference.
bool same_result(const RunRecord& a, const RunRecord& b, std::string* why = nullptr);

// A campaign's nominal: the scenario text, its dispersions and the controller designed on it.
class Campaign {
 public:
  // Reads the scenario (designing its controller) and its dispersions section; a seed given
  // here replaces dispersions.seed. Throws the reader's Error "FILE:LINE: KEY: cause".
  Campaign(std::string scenario_text, std::string source, std::string base_dir,
           std::optional<std::uint64_t> seed = std::nullopt);
  static Campaign from_file(const std::string& path, std::optional<std::uint64_t> seed = std::nullopt);

  [[nodiscard]] const std::string& text() const { return text_; }
  [[nodiscard]] const std::string& source() const { return source_; }
  [[nodiscard]] const std::string& base_dir() const { return base_dir_; }
  [[nodiscard]] std::uint64_t seed() const { return seed_; }
  [[nodiscard]] const assemble::LoadedScenario& nominal() const { return nominal_; }
  [[nodiscard]] const io::Dispersions& dispersions() const { return dispersions_; }

  // Run i's truth (the scenario it simulates) and applied values.
  [[nodiscard]] io::DispersedScenario truth(std::uint64_t index) const;
  // Run i: its truth simulated with the nominal controller. A run whose truth or simulation
  // throws is returned failed with the message, never thrown. With `sink`, every sample also
  // goes there (campaign rerun writes the history).
  [[nodiscard]] RunRecord run(std::uint64_t index, sim::SampleSink* sink = nullptr,
                              sim::Result* result = nullptr) const;

 private:
  std::string text_, source_, base_dir_;
  std::uint64_t seed_ = 0;
  assemble::LoadedScenario nominal_;
  io::Dispersions dispersions_;
};

class Database;

struct RunOptions {
  unsigned threads = 0;  // 0: std::thread::hardware_concurrency()
  // set (from a signal handler, say) to stop handing out runs: the runs in flight finish and
  // are committed, the rest stay missing for a resume
  const std::atomic<bool>* cancel = nullptr;
  double commit_interval_s = 0.5;  // a commit at least this often while runs complete
  std::size_t max_batch = 256;     // and at most this many runs in one transaction
  // called by the writer after each commit and at the end: (runs in the database, runs asked for)
  std::function<void(std::uint64_t done, std::uint64_t total, std::uint64_t failed)> progress;
};

struct RunOutcome {
  std::uint64_t ran = 0;      // runs committed by this call
  std::uint64_t failed = 0;   // of those, failed ones
  std::uint64_t missing = 0;  // runs still absent from the database
  bool interrupted = false;   // stopped by RunOptions::cancel
};

// Runs the database's missing runs (0 .. db.runs() - 1 not yet in it) on a pool of threads,
// handed out one at a time by an atomic counter, and commits them from this thread in
// transactions. A write that fails (a full disk) stops the campaign and throws its Error
// after the pool has stopped; what was committed before stays.
RunOutcome run_campaign(const Campaign& c, Database& db, const RunOptions& options);

// The campaign's JSON for the statistics (docs/campaign.md): {"scenario", "seed", "runs":
// [{"index", "dispersed": {name: value}, "figures": {name: value or null}, "failure"}]};
// figures include time_in_mode.MODE_s for each mode. Numbers in shortest round-trip form.
std::string export_json(const Database& db);

}  // namespace magadcs::campaign
