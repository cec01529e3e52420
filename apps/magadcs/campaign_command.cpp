// magadcs campaign: Monte Carlo campaigns over a scenario's dispersions (docs/campaign.md), a
// thin layer over magadcs/campaign/campaign.hpp:
//   magadcs campaign SCENARIO -n RUNS -o DIR [-j N] [--seed S] [--progress]
//   magadcs campaign resume DIR [-j N] [--progress]
//   magadcs campaign rerun DIR --run I [-o OUT]
//   magadcs campaign export DIR [-o FILE]
//   magadcs campaign report DIR [-o OUT]
// and under an MPI launcher (mpirun -n N magadcs campaign ...), the runs over its ranks.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <functional>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "commands.hpp"
#include "magadcs/campaign/campaign.hpp"
#include "magadcs/campaign/database.hpp"
#include "magadcs/campaign/mpi.hpp"
#include "magadcs/io/campaign_report.hpp"
#include "magadcs/error.hpp"
#include "magadcs/io/results.hpp"

namespace magadcs::cli {
namespace {

std::atomic<bool> g_interrupted{false};  // lock-free: safe to store from a signal handler
extern "C" void on_sigint(int) { g_interrupted.store(true); }

// SIGINT (Ctrl-C) and SIGTERM stop handing out runs while this lives.
class InterruptGuard {
 public:
  InterruptGuard() {
    struct sigaction sa {};
    sa.sa_handler = on_sigint;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~InterruptGuard() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

std::string clock_text(double s) {
  if (!(s >= 0.0) || s > 1e8) return "?";
  const long t = static_cast<long>(s + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  return buf;
}

// The progress line on stderr: runs done of the total, failed, rate and time left, redrawn in
// place at most 5 times a second.
class Progress {
 public:
  Progress(bool on, std::uint64_t done_at_start) : on_(on), start_done_(done_at_start) {}
  void operator()(std::uint64_t done, std::uint64_t total, std::uint64_t failed) {
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    if (done < total && now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - t0_).count();
    const double rate = elapsed > 0.0 ? static_cast<double>(done - start_done_) / elapsed : 0.0;
    const double eta = rate > 0.0 ? static_cast<double>(total - done) / rate : -1.0;
    std::fprintf(stderr, "\rcampaign: %llu/%llu runs (%.1f %%), %llu failed, %.2f runs/s, ETA %s   ",
                 static_cast<unsigned long long>(done), static_cast<unsigned long long>(total),
                 total ? 100.0 * static_cast<double>(done) / static_cast<double>(total) : 100.0,
                 static_cast<unsigned long long>(failed), rate, clock_text(eta).c_str());
    std::fflush(stderr);
    drawn_ = true;
  }
  void end() {
    if (drawn_) std::fputc('\n', stderr);
  }

 private:
  bool on_;
  std::uint64_t start_done_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now(), last_{};
};

int run_missing(const campaign::Campaign& c, campaign::Database& db, unsigned threads, bool progress_flag) {
  const std::uint64_t before = db.runs() - db.missing().size();
  Progress progress(progress_flag || isatty(STDERR_FILENO) != 0, before);
  campaign::RunOptions o;
  o.threads = threads;
  o.cancel = &g_interrupted;
  o.progress = [&](std::uint64_t d, std::uint64_t t, std::uint64_t f) { progress(d, t, f); };
  const auto t0 = std::chrono::steady_clock::now();
  campaign::RunOutcome r;
  {
    const InterruptGuard guard;
    try {
      r = campaign::run_campaign(c, db, o);
    } catch (...) {
      progress.end();
      throw;
    }
  }
  progress.end();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string dir = std::filesystem::path(db.path()).parent_path().string();
  std::cerr << "campaign: " << r.ran << " runs in " << format_number(wall, 4) << " s (" << r.failed
            << " failed); " << db.count() << " of " << db.runs() << " in " << db.path() << "\n";
  if (r.interrupted) {
    std::cerr << "campaign: interrupted: " << r.missing
              << " runs not run; continue with magadcs campaign resume " << dir << "\n";
    return 130;
  }
  return 0;
}

// Under an MPI launcher with more than one rank (campaign/mpi.hpp): rank 0 makes the campaign
// and its database with `make` (an Error there is printed and stops every rank with status 2),
// every rank gets the campaign, and the runs go over the ranks. Only rank 0 prints.
using MakeOnRank0 = std::function<void(std::unique_ptr<campaign::Campaign>&, std::optional<campaign::Database>&)>;
int run_distributed(const MakeOnRank0& make, unsigned threads, bool progress_flag) {
  campaign::MpiSession session;
  std::unique_ptr<campaign::Campaign> own;
  std::optional<campaign::Database> db;
  bool failed = false;
  if (session.rank() == 0) {
    try {
      make(own, db);
    } catch (const Error& e) {
      std::cerr << "error: " << e.what() << "\n";
      (void)campaign::share_campaign(session, nullptr, &failed);
      return 2;
    }
    (void)campaign::share_campaign(session, own.get(), &failed);
  } else {
    own = campaign::share_campaign(session, nullptr, &failed);
    if (failed) return 2;
  }
  const bool root = session.rank() == 0;
  const std::uint64_t before = root ? db->runs() - db->missing().size() : 0;
  Progress progress(root && (progress_flag || isatty(STDERR_FILENO) != 0), before);
  campaign::RunOptions o;
  o.threads = threads;
  o.cancel = &g_interrupted;
  if (root) o.progress = [&](std::uint64_t d, std::uint64_t t, std::uint64_t f) { progress(d, t, f); };
  const auto t0 = std::chrono::steady_clock::now();
  campaign::RunOutcome r;
  {
    const InterruptGuard guard;
    try {
      r = campaign::run_campaign_mpi(session, *own, root ? &*db : nullptr, o);
    } catch (const std::exception& e) {
      progress.end();
      std::cerr << "error: rank " << session.rank() << ": " << e.what() << "\n";
      campaign::MpiSession::abort(1);
    }
  }
  progress.end();
  if (!root) return 0;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string dir = std::filesystem::path(db->path()).parent_path().string();
  std::cerr << "campaign: " << r.ran << " runs in " << format_number(wall, 4) << " s over " << session.size()
            << " MPI ranks (" << r.failed << " failed); " << db->count() << " of " << db->runs() << " in "
            << db->path() << "\n";
  if (r.interrupted) {
    std::cerr << "campaign: interrupted: " << r.missing << " runs not run; continue with magadcs campaign resume "
              << dir << "\n";
    return 130;
  }
  return 0;
}

// Whether to go over MPI ranks: under a launcher, where the build has MPI; a launcher's several
// ranks without it would each run the whole campaign into one folder, so that is an Error.
bool distributed() {
  if (!campaign::under_mpi_launcher()) return false;
  if (campaign::mpi_built()) return true;
  const char* n = std::getenv("OMPI_COMM_WORLD_SIZE");
  if (n != nullptr && std::atoi(n) > 1)
    throw Error("campaign: started by mpirun with " + std::string(n) +
                " ranks, but this magadcs was built without MPI (Debian libopenmpi-dev)");
  return false;
}

campaign::Campaign campaign_of(const campaign::Database& db) {
  const campaign::CampaignInfo& i = db.info();
  return campaign::Campaign(i.scenario_text, i.source, i.base_dir, i.seed);
}

}  // namespace

std::function<int()> add_campaign_command(CLI::App& app) {
  struct Args {
    std::string scenario, dir, out;
    std::uint64_t runs = 0;
    unsigned threads = 0;
    std::optional<std::uint64_t> seed;
    bool progress = false;
    std::uint64_t run_index = 0;
  };
  auto a = std::make_shared<Args>();
  CLI::App* sub =
      app.add_subcommand("campaign", "Monte Carlo campaign over a scenario's dispersions (docs/campaign.md)");
  sub->add_option("scenario", a->scenario, "Scenario file with a dispersions section (docs/scenario.md)");
  sub->add_option("-n,--runs", a->runs, "Number of runs");
  sub->add_option("-o,--output", a->dir, "Campaign folder: DIR/campaign.sqlite holds the results");
  sub->add_option("-j,--threads", a->threads, "Threads (default: every core)");
  sub->add_option("--seed", a->seed, "Campaign seed, in place of dispersions.seed");
  sub->add_flag("--progress", a->progress, "Progress bar on stderr even when it is not a terminal");
  sub->require_subcommand(0, 1);
  sub->footer(
      "Runs 0 .. RUNS-1 of the campaign: the controller is designed once on the nominal scenario and\n"
      "flown on each run's dispersed truth. Results are committed to DIR/campaign.sqlite at least\n"
      "every 0.5 s; a killed campaign keeps every committed run, and `campaign resume DIR` runs the\n"
      "rest. Run i is a function of the scenario, the seed and i alone, on any number of threads.\n"
      "Ctrl-C stops handing out runs, commits those in flight and exits with status 130.\n"
      "Under an MPI launcher (mpirun -n N magadcs campaign ...) the runs go over its ranks, rank 0\n"
      "writing the database; -j is then the threads of each rank (default: the cores over the ranks).\n"
      "Exit status 2 for bad input (a bad dispersion, a folder holding another campaign).");

  CLI::App* resume = sub->add_subcommand("resume", "Run the runs a campaign folder is missing");
  resume->add_option("dir", a->dir, "Campaign folder")->required();
  resume->add_option("-j,--threads", a->threads, "Threads (default: every core)");
  resume->add_flag("--progress", a->progress, "Progress bar on stderr even when it is not a terminal");

  CLI::App* rerun = sub->add_subcommand(
      "rerun", "Reproduce one run: its history, and its figures checked against the database");
  rerun->add_option("dir", a->dir, "Campaign folder")->required();
  rerun->add_option("--run", a->run_index, "The run's index")->required();
  rerun->add_option("-o,--output", a->out, "Folder for history.csv and summary.json (default DIR/run-I)");
  rerun->footer("Exit status 0 when the run's figures equal the database's bit for bit, 1 when they differ.");

  CLI::App* exp = sub->add_subcommand("export", "Write the campaign's runs as JSON for the statistics");
  exp->add_option("dir", a->dir, "Campaign folder")->required();
  exp->add_option("-o,--output", a->out, "The JSON file (default DIR/campaign.json)");

  CLI::App* rep = sub->add_subcommand(
      "report", "The campaign's statistics and plots: percentiles with intervals, histograms, worst runs");
  rep->add_option("dir", a->dir, "Campaign folder")->required();
  rep->add_option("-o,--output", a->out, "Report folder (default DIR/report)");
  rep->footer(
      "Exports DIR/campaign.json, then writes OUT/statistics.json and OUT/campaign_report.html with its\n"
      "plots in OUT/plots/ (docs/campaign.md, \"Statistics\"). Needs /usr/bin/python3 with matplotlib.");

  return [a, sub, resume, rerun, exp, rep]() -> int {
    const bool has_sub = resume->parsed() || rerun->parsed() || exp->parsed() || rep->parsed();
    if (has_sub && !a->scenario.empty())
      throw Error("campaign: give a scenario file or a subcommand (resume, rerun, export), not both");
    if (resume->parsed() && distributed()) {
      return run_distributed(
          [&](std::unique_ptr<campaign::Campaign>& c, std::optional<campaign::Database>& db) {
            db.emplace(campaign::Database::open(a->dir));
            c = std::make_unique<campaign::Campaign>(campaign_of(*db));
          },
          a->threads, a->progress);
    }
    if (resume->parsed()) {
      campaign::Database db = campaign::Database::open(a->dir);
      const campaign::Campaign c = campaign_of(db);
      return run_missing(c, db, a->threads, a->progress);
    }
    if (rerun->parsed()) {
      campaign::Database db = campaign::Database::open(a->dir, campaign::Database::Access::read);
      const std::optional<campaign::RunRecord> stored = db.read(a->run_index);
      if (!stored)
        throw Error(a->dir + ": run " + std::to_string(a->run_index) + " is not in the database (" +
                    std::to_string(db.count()) + " of " + std::to_string(db.runs()) + " runs are)");
      const campaign::Campaign c = campaign_of(db);
      const std::string out =
          a->out.empty() ? (std::filesystem::path(a->dir) / ("run-" + std::to_string(a->run_index))).string()
                         : a->out;
      const io::DispersedScenario truth = c.truth(a->run_index);
      campaign::RunRecord r;
      if (truth.failure) {
        r = c.run(a->run_index);
      } else {
        io::ResultsWriter writer(out, truth.config.scenario);
        sim::Result result;
        r = c.run(a->run_index, &writer, &result);
        if (!r.failure) {
          writer.finish(truth.config.scenario, result, c.nominal().controller->name());
          std::cerr << "wrote " << out << "/history.csv (" << writer.rows() << " rows) and " << out
                    << "/summary.json\n";
        }
      }
      std::string why;
      if (!campaign::same_result(r, *stored, &why)) {
        std::cerr << "campaign rerun: run " << a->run_index << " differs from the database: " << why << "\n";
        return 1;
      }
      std::cerr << "campaign rerun: run " << a->run_index << " reproduced: its " << r.dispersed.size()
                << " dispersed values and " << campaign::kFigureNames.size()
                << " figures equal the database's bit for bit"
                << (r.failure ? " (a failed run: " + *r.failure + ")" : std::string()) << "\n";
      return 0;
    }
    if (exp->parsed() || rep->parsed()) {
      const campaign::Database db = campaign::Database::open(a->dir, campaign::Database::Access::read);
      const std::string out = a->out.empty() || rep->parsed()
                                  ? (std::filesystem::path(a->dir) / "campaign.json").string()
                                  : a->out;
      const std::string tmp = out + ".partial";
      {
        std::ofstream f(tmp, std::ios::binary);
        if (!f) throw Error(tmp + ": cannot write");
        f << campaign::export_json(db);
        f.close();
        if (!f) throw Error(tmp + ": cannot write (disk full?)");
      }
      std::filesystem::rename(tmp, out);
      std::cerr << "wrote " << out << " (" << db.count() << " runs)\n";
      if (rep->parsed()) {
        const std::string dir = a->out.empty() ? (std::filesystem::path(a->dir) / "report").string() : a->out;
        io::CampaignReportOptions ro;
        ro.campaign_dir = a->dir;
        const io::CampaignReportFiles f = io::write_campaign_report(out, dir, ro);
        std::cerr << "wrote " << f.statistics_json << "\n";
        std::cout << "report: " << f.html << "\n";
      }
      return 0;
    }
    if (a->scenario.empty())
      throw Error(
          "campaign: give a scenario file (campaign SCENARIO -n RUNS -o DIR), or resume, rerun or export");
    if (a->runs == 0) throw Error("campaign: -n RUNS: give the number of runs (at least 1)");
    if (a->dir.empty()) throw Error("campaign: -o DIR: give the campaign folder");
    if (distributed()) {
      return run_distributed(
          [&](std::unique_ptr<campaign::Campaign>& c, std::optional<campaign::Database>& db) {
            c = std::make_unique<campaign::Campaign>(campaign::Campaign::from_file(a->scenario, a->seed));
            db.emplace(campaign::Database::create(a->dir, *c, a->runs));
          },
          a->threads, a->progress);
    }
    const campaign::Campaign c = campaign::Campaign::from_file(a->scenario, a->seed);
    campaign::Database db = campaign::Database::create(a->dir, c, a->runs);
    (void)sub;
    return run_missing(c, db, a->threads, a->progress);
  };
}

}  // namespace magadcs::cli
