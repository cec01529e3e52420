// A campaign's results database: DIR/campaign.sqlite (SQLite 3, WAL journal).
//
// Tables (schema version kSchemaVersion, also PRAGMA user_version):
//   campaign(schema_version, magadcs_version, scenario_name, scenario_text, source, base_dir,
//            seed, runs, created)                       one row
//   runs(idx PRIMARY KEY, failure, wall_time_s, one REAL column per kFigureNames)
//   dispersed(run, name, value)        the values run `run` applied, PRIMARY KEY (run, name)
//   mode_times(run, mode, time_s)      the time spent in each mode
// A run's rows are written in the transaction that commits it, so a process killed at any
// moment leaves every run either whole or absent (SQLite's atomic commit), and a committed run
// is never lost. Doubles are stored as IEEE doubles (SQLite REAL), unchanged.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "magadcs/campaign/campaign.hpp"

struct sqlite3;

namespace magadcs::campaign {

inline constexpr int kSchemaVersion = 1;

struct CampaignInfo {
  std::string scenario_name, scenario_text, source, base_dir, created, magadcs_version;
  std::uint64_t seed = 0;
  std::uint64_t runs = 0;
  int schema_version = kSchemaVersion;
};

class Database {
 public:
  // A new campaign in dir (created if needed), or the same campaign continued: Error when dir
  // holds a different campaign (another scenario text or seed), a database of a newer schema,
  // or a file that is not a campaign database. A same campaign with another run count takes
  // the larger one.
  static Database create(const std::string& dir, const Campaign& c, std::uint64_t runs);
  // The campaign in dir: Error when there is none, or for a newer schema. A writer (create,
  // or open for writing) holds DIR/campaign.lock (flock) while it lives: a second process
  // writing the same folder is an Error ("in use by another magadcs campaign"); the lock goes
  // with the process, however it ends. Readers (export, rerun) take no lock.
  enum class Access { write, read };
  static Database open(const std::string& dir, Access access = Access::write);

  Database(Database&&) noexcept;
  Database& operator=(Database&&) noexcept;
  ~Database();

  [[nodiscard]] const CampaignInfo& info() const { return info_; }
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] std::uint64_t runs() const { return info_.runs; }
  // The indices 0 .. runs - 1 not in the database, ascending.
  [[nodiscard]] std::vector<std::uint64_t> missing() const;
  [[nodiscard]] std::uint64_t count() const;  // runs in the database
  // One transaction for all of them: all are committed or none (then Error, naming the file,
  // the runs and SQLite's cause, e.g. a full disk).
  void write(const std::vector<RunRecord>& records);
  [[nodiscard]] std::optional<RunRecord> read(std::uint64_t index) const;
  [[nodiscard]] std::vector<RunRecord> read_all() const;

  // For tests of a full disk: limits the database file to `pages` pages (PRAGMA
  // max_page_count), so that a write beyond them fails as SQLITE_FULL does.
  void limit_pages_for_test(long pages);

 private:
  Database(sqlite3* db, std::string path, CampaignInfo info);
  sqlite3* db_ = nullptr;
  int lock_fd_ = -1;
  std::string path_;
  CampaignInfo info_;
};

}  // namespace magadcs::campaign
