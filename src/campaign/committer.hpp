// The one writer of a campaign's results (run_campaign and run_campaign_mpi): records gathered
// as they finish, committed in transactions of at most options.max_batch runs, at least every
// options.commit_interval_s, and all at the end; a write that fails (a full disk) is kept to be
// rethrown once the runners have stopped. Internal to src/campaign.
#pragma once

#include <algorithm>
#include <chrono>
#include <exception>
#include <iterator>
#include <vector>

#include "magadcs/campaign/campaign.hpp"
#include "magadcs/campaign/database.hpp"

namespace magadcs::campaign::detail {

class Committer {
 public:
  Committer(Database& db, const RunOptions& options, std::uint64_t in_db)
      : db_(db), options_(options), in_db_(in_db) {}

  void add(RunRecord r) { pending_.push_back(std::move(r)); }
  // Commits what is due (everything with `all`); false once a write has failed.
  bool commit_due(bool all) {
    const auto now = std::chrono::steady_clock::now();
    const auto interval = std::chrono::duration<double>(options_.commit_interval_s);
    while (!error_ && !pending_.empty() &&
           (all || now - last_ >= interval || pending_.size() >= options_.max_batch)) {
      const std::size_t n = std::min(pending_.size(), options_.max_batch);
      std::vector<RunRecord> batch(std::make_move_iterator(pending_.begin()),
                                   std::make_move_iterator(pending_.begin() + static_cast<std::ptrdiff_t>(n)));
      try {
        db_.write(batch);
      } catch (...) {
        error_ = std::current_exception();
        break;
      }
      pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(n));
      for (const RunRecord& r : batch) failed_ += r.failure ? 1 : 0;
      ran_ += n;
      in_db_ += n;
      last_ = now;
      if (options_.progress) options_.progress(in_db_, db_.runs(), failed_);
    }
    return !error_;
  }
  [[nodiscard]] bool empty() const { return pending_.empty(); }
  [[nodiscard]] bool failed_write() const { return error_ != nullptr; }
  // The outcome once the runners have stopped (rethrows a failed write).
  RunOutcome finish(bool cancelled) const {
    if (error_) std::rethrow_exception(error_);
    RunOutcome out;
    out.ran = ran_;
    out.failed = failed_;
    out.missing = db_.runs() - in_db_;
    out.interrupted = cancelled && out.missing > 0;
    if (options_.progress) options_.progress(in_db_, db_.runs(), failed_);
    return out;
  }

 private:
  Database& db_;
  const RunOptions& options_;
  std::vector<RunRecord> pending_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  std::exception_ptr error_;
  std::uint64_t in_db_, ran_ = 0, failed_ = 0;
};

}  // namespace magadcs::campaign::detail
