// A campaign's runs and the pool that runs them (magadcs/campaign/campaign.hpp).
//
// The pool: `threads` std::jthreads take indices of the missing runs from one atomic counter
// (a slow run holds no other), and hand each finished record to the calling thread through a
// queue; the calling thread alone writes the database, committing what has arrived at least
// every commit_interval_s (and at most max_batch runs a transaction), so a kill loses the
// runs of the last interval at most, and the runs in the database never depend on the number
// of threads or the order they finished in.
#include "magadcs/campaign/campaign.hpp"

#include <bit>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "magadcs/campaign/database.hpp"
#include "committer.hpp"
#include "magadcs/error.hpp"

namespace magadcs::campaign {
namespace {

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

std::string show(const std::optional<double>& v) { return v ? format_round_trip(*v) : "null"; }

// The largest pointing error over the samples, on the way to the next sink (if any).
class PeakErrorSink final : public sim::SampleSink {
 public:
  explicit PeakErrorSink(sim::SampleSink* next) : next_(next) {}
  void add(const sim::Sample& s) override {
    if (s.pointing_error_rad > peak_rad) peak_rad = s.pointing_error_rad;
    if (next_) next_->add(s);
  }
  double peak_rad = 0.0;

 private:
  sim::SampleSink* next_;
};

}  // namespace

bool same_result(const RunRecord& a, const RunRecord& b, std::string* why) {
  auto differ = [&](const std::string& what) {
    if (why) *why = "run " + std::to_string(a.index) + ": " + what;
    return false;
  };
  if (a.index != b.index) return differ("index " + std::to_string(b.index) + " in the other");
  if (a.failure != b.failure)
    return differ("failure '" + a.failure.value_or("none") + "' against '" + b.failure.value_or("none") +
                  "'");
  if (a.dispersed.size() != b.dispersed.size()) return differ("a different number of dispersed values");
  for (std::size_t k = 0; k < a.dispersed.size(); ++k) {
    if (a.dispersed[k].name != b.dispersed[k].name)
      return differ("dispersed " + a.dispersed[k].name + " against " + b.dispersed[k].name);
    if (!same_bits(a.dispersed[k].value, b.dispersed[k].value))
      return differ("dispersed " + a.dispersed[k].name + " = " + format_round_trip(a.dispersed[k].value) +
                    " against " + format_round_trip(b.dispersed[k].value));
  }
  for (std::size_t k = 0; k < kFigureNames.size(); ++k) {
    const auto& x = a.figures[k];
    const auto& y = b.figures[k];
    if (x.has_value() != y.has_value() || (x && !same_bits(*x, *y)))
      return differ(std::string(kFigureNames[k]) + " = " + show(x) + " against " + show(y));
  }
  if (a.time_in_mode_s.size() != b.time_in_mode_s.size()) return differ("a different number of modes");
  for (std::size_t k = 0; k < a.time_in_mode_s.size(); ++k) {
    if (a.time_in_mode_s[k].first != b.time_in_mode_s[k].first ||
        !same_bits(a.time_in_mode_s[k].second, b.time_in_mode_s[k].second))
      return differ("time in mode " + a.time_in_mode_s[k].first + " = " +
                    format_round_trip(a.time_in_mode_s[k].second) + " against " + b.time_in_mode_s[k].first +
                    " = " + format_round_trip(b.time_in_mode_s[k].second));
  }
  return true;
}

Campaign::Campaign(std::string scenario_text, std::string source, std::string base_dir,
                   std::optional<std::uint64_t> seed)
    : text_(std::move(scenario_text)), source_(std::move(source)), base_dir_(std::move(base_dir)) {
  nominal_ = assemble::parse_scenario(text_, source_, base_dir_);
  dispersions_ = io::parse_dispersions(text_, source_);
  seed_ = seed ? *seed : dispersions_.seed;
  if (seed_ >= (std::uint64_t{1} << 53))
    throw Error("campaign seed " + std::to_string(seed_) + ": must be below 2^53");
}

Campaign Campaign::from_file(const std::string& path, std::optional<std::uint64_t> seed) {
  if (std::filesystem::is_directory(path)) throw Error(path + ": is a folder, not a scenario file");
  std::ifstream f(path);
  if (!f) throw Error(path + ": cannot open the scenario file");
  std::stringstream ss;
  ss << f.rdbuf();
  std::string base = std::filesystem::path(path).parent_path().string();
  // absolute, so that a resume from another working folder finds relative model files
  base = std::filesystem::absolute(base.empty() ? "." : base).lexically_normal().string();
  return Campaign(ss.str(), path, base, seed);
}

io::DispersedScenario Campaign::truth(std::uint64_t index) const {
  io::ParseOptions o;
  o.field_model = nominal_.scenario.field.model;
  return io::disperse(text_, source_, base_dir_, dispersions_, seed_, index, o);
}

RunRecord Campaign::run(std::uint64_t index, sim::SampleSink* sink, sim::Result* result) const {
  RunRecord r;
  r.index = index;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    io::DispersedScenario d = truth(index);
    r.dispersed = d.applied;
    if (d.failure) {
      r.failure = *d.failure;
    } else {
      PeakErrorSink peak(sink);
      sim::Result res = sim::simulate(d.config.scenario, *nominal_.controller, &peak);
      const sim::Summary& s = res.summary;
      r.figures = {
          s.settling_time_s,           s.detumble_time_s,  s.final_error_rad,      peak.peak_rad,
          s.final_body_error_rad,      s.final_rate_radps, s.peak_moment_norm_Am2, s.rms_moment_norm_Am2,
          s.moment_squared_integral,   s.coil_energy_J,    s.peak_coil_power_W,    s.final_time_s,
          static_cast<double>(s.steps)};
      for (std::size_t k = 0; k < s.modes.size() && k < s.time_in_mode_s.size(); ++k)
        r.time_in_mode_s.emplace_back(s.modes[k], s.time_in_mode_s[k]);
      if (result) *result = std::move(res);
    }
  } catch (const std::exception& e) {
    r.failure = e.what();
    r.figures = {};
    r.time_in_mode_s.clear();
  }
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

RunOutcome run_campaign(const Campaign& c, Database& db, const RunOptions& options) {
  const std::vector<std::uint64_t> todo = db.missing();
  unsigned n_threads = options.threads ? options.threads : std::max(1u, std::thread::hardware_concurrency());
  n_threads = static_cast<unsigned>(std::min<std::size_t>(n_threads, std::max<std::size_t>(todo.size(), 1)));
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop_writing{false};  // the writer failed: hand out nothing more
  std::mutex m;
  std::condition_variable cv;
  std::deque<RunRecord> queue;
  unsigned finished = 0;
  auto cancelled = [&] { return options.cancel && options.cancel->load(std::memory_order_relaxed); };
  auto worker = [&] {
    while (!cancelled() && !stop_writing.load(std::memory_order_relaxed)) {
      const std::size_t k = next.fetch_add(1);
      if (k >= todo.size()) break;
      RunRecord r = c.run(todo[k]);
      {
        const std::lock_guard<std::mutex> lock(m);
        queue.push_back(std::move(r));
      }
      cv.notify_one();
    }
    {
      const std::lock_guard<std::mutex> lock(m);
      ++finished;
    }
    cv.notify_one();
  };
  detail::Committer writer(db, options, db.runs() - todo.size());
  {
    std::vector<std::jthread> pool;
    pool.reserve(n_threads);
    for (unsigned i = 0; i < n_threads && !todo.empty(); ++i) pool.emplace_back(worker);
    const unsigned started = static_cast<unsigned>(pool.size());
    for (;;) {
      bool all_done = false;
      {
        std::unique_lock<std::mutex> lock(m);
        cv.wait_for(lock, std::chrono::milliseconds(50),
                    [&] { return !queue.empty() || finished == started; });
        while (!queue.empty()) {
          writer.add(std::move(queue.front()));
          queue.pop_front();
        }
        all_done = finished == started;
      }
      if (!writer.commit_due(all_done)) {
        stop_writing = true;
        break;
      }
      if (all_done) break;
    }
    // the pool stops here (jthread joins): after a failed write the workers finish their run
    // in flight and take no other
  }
  return writer.finish(cancelled());
}

std::string export_json(const Database& db) {
  nlohmann::ordered_json j;
  j["scenario"] = db.info().scenario_name;
  j["seed"] = db.info().seed;
  j["runs_asked"] = db.info().runs;
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  for (const RunRecord& r : db.read_all()) {
    nlohmann::ordered_json o;
    o["index"] = r.index;
    nlohmann::ordered_json d = nlohmann::ordered_json::object();
    for (const io::AppliedValue& v : r.dispersed) d[v.name] = v.value;
    o["dispersed"] = d;
    nlohmann::ordered_json f = nlohmann::ordered_json::object();
    for (std::size_t k = 0; k < kFigureNames.size(); ++k)
      f[kFigureNames[k]] =
          r.figures[k] ? nlohmann::ordered_json(*r.figures[k]) : nlohmann::ordered_json(nullptr);
    for (const auto& [mode, t] : r.time_in_mode_s) f["time_in_mode." + mode + "_s"] = t;
    o["figures"] = f;
    o["failure"] = r.failure ? nlohmann::ordered_json(*r.failure) : nlohmann::ordered_json(nullptr);
    runs.push_back(o);
  }
  j["runs"] = runs;
  return j.dump(1) + "\n";
}

}  // namespace magadcs::campaign
