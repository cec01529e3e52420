// The campaign database (magadcs/campaign/database.hpp), on SQLite's C API.
//
// Durability: WAL journal with synchronous=NORMAL. A commit is atomic, and it survives the
// process being killed (SIGKILL) at any moment; an operating-system crash or power loss may
// take back the last commits (not corrupt the file), which a resume runs again.
#include "magadcs/campaign/database.hpp"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <utility>

#include "magadcs/error.hpp"
#include "magadcs/version.hpp"

namespace magadcs::campaign {
namespace {

namespace fs = std::filesystem;

// A prepared statement, finalised on every path.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& path, const char* sql) : db_(db), path_(path) {
    if (sqlite3_prepare_v2(db, sql, -1, &st_, nullptr) != SQLITE_OK) fail("preparing a query");
  }
  ~Statement() { sqlite3_finalize(st_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  [[noreturn]] void fail(const std::string& doing) const {
    throw Error(path_ + ": " + doing + ": " + sqlite3_errmsg(db_));
  }
  void bind(int i, std::int64_t v) { check(sqlite3_bind_int64(st_, i, v)); }
  void bind(int i, double v) { check(sqlite3_bind_double(st_, i, v)); }
  void bind(int i, const std::string& v) {
    check(sqlite3_bind_text(st_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
  }
  void bind_null(int i) { check(sqlite3_bind_null(st_, i)); }
  // true while a row is there; the statement's error code is kept for the caller's message
  bool step() {
    rc_ = sqlite3_step(st_);
    if (rc_ == SQLITE_ROW) return true;
    if (rc_ != SQLITE_DONE) throw StepError{rc_};
    return false;
  }
  void reset() {
    sqlite3_reset(st_);
    sqlite3_clear_bindings(st_);
  }
  [[nodiscard]] std::int64_t integer(int c) const { return sqlite3_column_int64(st_, c); }
  [[nodiscard]] double real(int c) const { return sqlite3_column_double(st_, c); }
  [[nodiscard]] bool null(int c) const { return sqlite3_column_type(st_, c) == SQLITE_NULL; }
  [[nodiscard]] std::string text(int c) const {
    const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(st_, c));
    return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(st_, c))) : std::string();
  }
  struct StepError {
    int rc;
  };

 private:
  void check(int rc) const {
    if (rc != SQLITE_OK) fail("binding a value");
  }
  sqlite3* db_;
  std::string path_;
  sqlite3_stmt* st_ = nullptr;
  int rc_ = SQLITE_OK;
};

void exec(sqlite3* db, const std::string& path, const std::string& sql, const std::string& doing) {
  char* msg = nullptr;
  if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &msg) != SQLITE_OK) {
    const std::string m = msg ? msg : sqlite3_errmsg(db);
    sqlite3_free(msg);
    throw Error(path + ": " + doing + ": " + m);
  }
}

std::int64_t scalar_int(sqlite3* db, const std::string& path, const char* sql, const std::string& doing) {
  Statement s(db, path, sql);
  try {
    if (!s.step()) return 0;
  } catch (const Statement::StepError&) {
    s.fail(doing);
  }
  return s.integer(0);
}

std::string now_iso() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string figure_columns() {
  std::string s;
  for (const char* f : kFigureNames) s += std::string(", ") + f + " REAL";
  return s;
}

sqlite3* open_file(const std::string& path, bool create) {
  sqlite3* db = nullptr;
  const int flags = SQLITE_OPEN_READWRITE | (create ? SQLITE_OPEN_CREATE : 0) | SQLITE_OPEN_FULLMUTEX;
  if (sqlite3_open_v2(path.c_str(), &db, flags, nullptr) != SQLITE_OK) {
    const std::string m = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw Error(path + ": cannot open the campaign database: " + m);
  }
  sqlite3_busy_timeout(db, 10000);
  return db;
}

// Reads the campaign row after checking the schema version (the file may be anything).
CampaignInfo read_info(sqlite3* db, const std::string& path) {
  std::int64_t version = 0;
  try {
    version = scalar_int(db, path, "PRAGMA user_version", "reading the schema version");
  } catch (const Error& e) {
    throw Error(std::string(e.what()) + " (not a campaign database)");
  }
  if (version > kSchemaVersion)
    throw Error(path + ": schema version " + std::to_string(version) + " is newer than this magadcs's " +
                std::to_string(kSchemaVersion) + " (magadcs " + kVersion + "): open it with a newer magadcs");
  if (version < 1) throw Error(path + ": not a campaign database (no schema version)");
  Statement s(db, path,
              "SELECT schema_version, magadcs_version, scenario_name, scenario_text, source, base_dir, seed, "
              "runs, created "
              "FROM campaign WHERE id = 1");
  try {
    if (!s.step()) throw Error(path + ": not a campaign database (its campaign row is missing)");
  } catch (const Statement::StepError&) {
    s.fail("reading the campaign");
  }
  CampaignInfo info;
  info.schema_version = static_cast<int>(s.integer(0));
  info.magadcs_version = s.text(1);
  info.scenario_name = s.text(2);
  info.scenario_text = s.text(3);
  info.source = s.text(4);
  info.base_dir = s.text(5);
  info.seed = static_cast<std::uint64_t>(s.integer(6));
  info.runs = static_cast<std::uint64_t>(s.integer(7));
  info.created = s.text(8);
  return info;
}

// DIR/campaign.lock, held (flock, exclusive) by the one process that writes the campaign.
int lock_folder(const std::string& dir) {
  const std::string path = (fs::path(dir) / "campaign.lock").string();
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw Error(path + ": cannot open the campaign's lock file");
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    throw Error(dir + ": in use by another magadcs campaign process (it holds " + path +
                "): wait for it to end, or stop it");
  }
  return fd;
}

void set_pragmas(sqlite3* db, const std::string& path) {
  exec(db, path, "PRAGMA journal_mode = WAL; PRAGMA synchronous = NORMAL;", "setting the journal");
}

}  // namespace

Database::Database(sqlite3* db, std::string path, CampaignInfo info)
    : db_(db), path_(std::move(path)), info_(std::move(info)) {}

Database::Database(Database&& o) noexcept
    : db_(std::exchange(o.db_, nullptr)),
      lock_fd_(std::exchange(o.lock_fd_, -1)),
      path_(std::move(o.path_)),
      info_(std::move(o.info_)) {}

Database& Database::operator=(Database&& o) noexcept {
  if (this != &o) {
    sqlite3_close(db_);
    if (lock_fd_ >= 0) ::close(lock_fd_);
    db_ = std::exchange(o.db_, nullptr);
    lock_fd_ = std::exchange(o.lock_fd_, -1);
    path_ = std::move(o.path_);
    info_ = std::move(o.info_);
  }
  return *this;
}

Database::~Database() {
  sqlite3_close(db_);
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

Database Database::create(const std::string& dir, const Campaign& c, std::uint64_t runs) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw Error(dir + ": is a file, not a campaign folder");
  fs::create_directories(dir, ec);
  if (ec) throw Error(dir + ": cannot create the campaign folder: " + ec.message());
  const std::string path = (fs::path(dir) / "campaign.sqlite").string();
  const bool existed = fs::exists(path, ec);
  const int lock = lock_folder(dir);
  sqlite3* raw = nullptr;
  try {
    raw = open_file(path, true);
  } catch (...) {
    ::close(lock);
    throw;
  }
  Database db(raw, path, {});
  db.lock_fd_ = lock;
  // a file without a single table is what a process killed while creating the campaign leaves
  // (the creation is one transaction): it is created again
  const bool empty = existed && scalar_int(raw, path, "SELECT COUNT(*) FROM sqlite_master",
                                           "reading the schema (not a campaign database?)") == 0;
  if (existed && !empty) {
    db.info_ = read_info(raw, path);
    if (db.info_.scenario_text != c.text() || db.info_.seed != c.seed()) {
      throw Error(dir + ": holds another campaign (scenario '" + db.info_.scenario_name + "' from " +
                  db.info_.source + ", seed " + std::to_string(db.info_.seed) + ", created " +
                  db.info_.created + ")" +
                  (db.info_.seed != c.seed() ? " with another seed" : " of another scenario text") +
                  ": give another folder, or continue it with magadcs campaign resume " + dir);
    }
    set_pragmas(raw, path);
    if (runs > db.info_.runs) {
      exec(raw, path, "UPDATE campaign SET runs = " + std::to_string(runs) + " WHERE id = 1",
           "extending the run count");
      db.info_.runs = runs;
    }
    return db;
  }
  set_pragmas(raw, path);
  CampaignInfo info;
  info.scenario_name = c.nominal().scenario.name;
  info.scenario_text = c.text();
  info.source = c.source();
  info.base_dir = c.base_dir();
  info.seed = c.seed();
  info.runs = runs;
  info.created = now_iso();
  info.magadcs_version = kVersion;
  exec(raw, path,
       "BEGIN IMMEDIATE;"
       "CREATE TABLE campaign(id INTEGER PRIMARY KEY CHECK (id = 1), schema_version INTEGER NOT NULL, "
       "magadcs_version TEXT NOT NULL, scenario_name TEXT NOT NULL, scenario_text TEXT NOT NULL, source TEXT "
       "NOT NULL, "
       "base_dir TEXT NOT NULL, seed INTEGER NOT NULL, runs INTEGER NOT NULL, created TEXT NOT NULL);"
       "CREATE TABLE runs(idx INTEGER PRIMARY KEY, failure TEXT, wall_time_s REAL" +
           figure_columns() +
           ");"
           "CREATE TABLE dispersed(run INTEGER NOT NULL, ord INTEGER NOT NULL, name TEXT NOT NULL, value "
           "REAL NOT NULL, "
           "PRIMARY KEY (run, ord)) WITHOUT ROWID;"
           "CREATE TABLE mode_times(run INTEGER NOT NULL, ord INTEGER NOT NULL, mode TEXT NOT NULL, time_s "
           "REAL NOT NULL, "
           "PRIMARY KEY (run, ord)) WITHOUT ROWID;",
       "creating the tables");
  {
    Statement s(raw, path, "INSERT INTO campaign VALUES (1, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    s.bind(1, std::int64_t{kSchemaVersion});
    s.bind(2, info.magadcs_version);
    s.bind(3, info.scenario_name);
    s.bind(4, info.scenario_text);
    s.bind(5, info.source);
    s.bind(6, info.base_dir);
    s.bind(7, static_cast<std::int64_t>(info.seed));
    s.bind(8, static_cast<std::int64_t>(info.runs));
    s.bind(9, info.created);
    try {
      s.step();
    } catch (const Statement::StepError&) {
      exec(raw, path, "ROLLBACK", "rolling back");
      s.fail("writing the campaign");
    }
  }
  exec(raw, path, "PRAGMA user_version = " + std::to_string(kSchemaVersion) + "; COMMIT;",
       "creating the tables");
  db.info_ = info;
  return db;
}

Database Database::open(const std::string& dir, Access access) {
  const std::string path = (fs::path(dir) / "campaign.sqlite").string();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw Error(dir + ": no campaign here (" + path + " does not exist)");
  const int lock = access == Access::write ? lock_folder(dir) : -1;
  sqlite3* raw = nullptr;
  try {
    raw = open_file(path, false);
  } catch (...) {
    if (lock >= 0) ::close(lock);
    throw;
  }
  Database db(raw, path, {});
  db.lock_fd_ = lock;
  db.info_ = read_info(raw, path);
  set_pragmas(raw, path);
  return db;
}

std::uint64_t Database::count() const {
  return static_cast<std::uint64_t>(scalar_int(db_, path_, "SELECT COUNT(*) FROM runs", "counting the runs"));
}

std::vector<std::uint64_t> Database::missing() const {
  std::vector<std::uint64_t> out;
  Statement s(db_, path_, "SELECT idx FROM runs ORDER BY idx");
  std::uint64_t expect = 0;
  try {
    while (s.step()) {
      const auto i = static_cast<std::uint64_t>(s.integer(0));
      for (; expect < i && expect < info_.runs; ++expect) out.push_back(expect);
      expect = i + 1;
    }
  } catch (const Statement::StepError&) {
    s.fail("reading the runs");
  }
  for (; expect < info_.runs; ++expect) out.push_back(expect);
  return out;
}

void Database::write(const std::vector<RunRecord>& records) {
  if (records.empty()) return;
  const std::string which = records.size() == 1 ? "run " + std::to_string(records.front().index)
                                                : std::to_string(records.size()) + " runs (" +
                                                      std::to_string(records.front().index) + " .. " +
                                                      std::to_string(records.back().index) + ")";
  std::string q = "INSERT INTO runs(idx, failure, wall_time_s";
  for (const char* f : kFigureNames) q += std::string(", ") + f;
  q += ") VALUES (?, ?, ?";
  for (std::size_t k = 0; k < kFigureNames.size(); ++k) q += ", ?";
  q += ")";
  int rc = SQLITE_OK;
  try {
    exec(db_, path_, "BEGIN IMMEDIATE", "beginning a transaction");
    Statement run(db_, path_, q.c_str());
    Statement disp(db_, path_, "INSERT INTO dispersed(run, ord, name, value) VALUES (?, ?, ?, ?)");
    Statement mode(db_, path_, "INSERT INTO mode_times(run, ord, mode, time_s) VALUES (?, ?, ?, ?)");
    for (const RunRecord& r : records) {
      const auto idx = static_cast<std::int64_t>(r.index);
      run.bind(1, idx);
      if (r.failure)
        run.bind(2, *r.failure);
      else
        run.bind_null(2);
      run.bind(3, r.wall_time_s);
      for (std::size_t k = 0; k < kFigureNames.size(); ++k) {
        if (r.figures[k])
          run.bind(static_cast<int>(k) + 4, *r.figures[k]);
        else
          run.bind_null(static_cast<int>(k) + 4);
      }
      run.step();
      run.reset();
      for (std::size_t k = 0; k < r.dispersed.size(); ++k) {
        disp.bind(1, idx);
        disp.bind(2, static_cast<std::int64_t>(k));
        disp.bind(3, r.dispersed[k].name);
        disp.bind(4, r.dispersed[k].value);
        disp.step();
        disp.reset();
      }
      for (std::size_t k = 0; k < r.time_in_mode_s.size(); ++k) {
        mode.bind(1, idx);
        mode.bind(2, static_cast<std::int64_t>(k));
        mode.bind(3, r.time_in_mode_s[k].first);
        mode.bind(4, r.time_in_mode_s[k].second);
        mode.step();
        mode.reset();
      }
    }
    if (sqlite3_exec(db_, "COMMIT", nullptr, nullptr, nullptr) != SQLITE_OK)
      throw Statement::StepError{sqlite3_errcode(db_)};
    return;
  } catch (const Statement::StepError& e) {
    rc = e.rc;
  } catch (const Error& e) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw Error(std::string(e.what()) + " (writing " + which + "; nothing of them was committed)");
  }
  const std::string cause = sqlite3_errmsg(db_);
  sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  const std::string dir = fs::path(path_).parent_path().string();
  std::string msg = path_ + ": cannot commit " + which + ": " + cause;
  if ((rc & 0xff) == SQLITE_FULL)
    msg += " (the disk, or the database's size limit, is full): nothing of them was committed, and the " +
           std::to_string(count()) +
           " runs committed before are kept; free space, then magadcs campaign resume " + dir;
  else if ((rc & 0xff) == SQLITE_CONSTRAINT)
    msg += " (a run already in the database: each run is committed once)";
  else
    msg += ": nothing of them was committed; the runs committed before are kept";
  throw Error(msg);
}

namespace {

RunRecord read_row(const Statement& s) {
  RunRecord r;
  r.index = static_cast<std::uint64_t>(s.integer(0));
  if (!s.null(1)) r.failure = s.text(1);
  r.wall_time_s = s.real(2);
  for (std::size_t k = 0; k < kFigureNames.size(); ++k)
    if (!s.null(static_cast<int>(k) + 3)) r.figures[k] = s.real(static_cast<int>(k) + 3);
  return r;
}

std::string select_runs(const char* where) {
  std::string q = "SELECT idx, failure, wall_time_s";
  for (const char* f : kFigureNames) q += std::string(", ") + f;
  return q + " FROM runs " + where + " ORDER BY idx";
}

}  // namespace

std::optional<RunRecord> Database::read(std::uint64_t index) const {
  const std::string q = select_runs("WHERE idx = ?");
  Statement s(db_, path_, q.c_str());
  s.bind(1, static_cast<std::int64_t>(index));
  RunRecord r;
  try {
    if (!s.step()) return std::nullopt;
    r = read_row(s);
    Statement d(db_, path_, "SELECT name, value FROM dispersed WHERE run = ? ORDER BY ord");
    d.bind(1, static_cast<std::int64_t>(index));
    while (d.step()) r.dispersed.push_back({d.text(0), d.real(1)});
    Statement m(db_, path_, "SELECT mode, time_s FROM mode_times WHERE run = ? ORDER BY ord");
    m.bind(1, static_cast<std::int64_t>(index));
    while (m.step()) r.time_in_mode_s.emplace_back(m.text(0), m.real(1));
  } catch (const Statement::StepError&) {
    s.fail("reading run " + std::to_string(index));
  }
  return r;
}

std::vector<RunRecord> Database::read_all() const {
  std::vector<RunRecord> out;
  const std::string q = select_runs("");
  Statement s(db_, path_, q.c_str());
  try {
    while (s.step()) out.push_back(read_row(s));
    // the rows of the other tables in the runs' order: one pass each
    std::size_t at = 0;
    Statement d(db_, path_, "SELECT run, name, value FROM dispersed ORDER BY run, ord");
    while (d.step()) {
      const auto run = static_cast<std::uint64_t>(d.integer(0));
      while (at < out.size() && out[at].index < run) ++at;
      if (at < out.size() && out[at].index == run) out[at].dispersed.push_back({d.text(1), d.real(2)});
    }
    at = 0;
    Statement m(db_, path_, "SELECT run, mode, time_s FROM mode_times ORDER BY run, ord");
    while (m.step()) {
      const auto run = static_cast<std::uint64_t>(m.integer(0));
      while (at < out.size() && out[at].index < run) ++at;
      if (at < out.size() && out[at].index == run) out[at].time_in_mode_s.emplace_back(m.text(1), m.real(2));
    }
  } catch (const Statement::StepError&) {
    s.fail("reading the runs");
  }
  return out;
}

void Database::limit_pages_for_test(long pages) {
  // the WAL is checkpointed into the file first, so the limit counts every committed page
  exec(db_, path_, "PRAGMA wal_checkpoint(TRUNCATE); PRAGMA max_page_count = " + std::to_string(pages),
       "limiting the size");
}

}  // namespace magadcs::campaign
