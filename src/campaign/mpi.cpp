#include "magadcs/campaign/mpi.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>

#include "magadcs/error.hpp"
#include "committer.hpp"

#ifdef MAGADCS_HAVE_MPI
#include <mpi.h>
#endif

namespace magadcs::campaign {
namespace {

// ---- records as bytes: every field in order, integers and doubles as their bytes (one host
// kind: the ranks of one campaign run the same build), strings with their length

void put_bytes(std::vector<char>& o, const void* p, std::size_t n) {
  const char* c = static_cast<const char*>(p);
  o.insert(o.end(), c, c + n);
}
template <class T>
void put(std::vector<char>& o, const T& v) {
  put_bytes(o, &v, sizeof v);
}
void put_string(std::vector<char>& o, const std::string& s) {
  put<std::uint64_t>(o, s.size());
  put_bytes(o, s.data(), s.size());
}

class Reader {
 public:
  explicit Reader(const std::vector<char>& b) : b_(b) {}
  [[nodiscard]] bool done() const { return at_ == b_.size(); }
  template <class T>
  T get() {
    T v;
    need(sizeof v);
    std::memcpy(&v, b_.data() + at_, sizeof v);
    at_ += sizeof v;
    return v;
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    need(n);
    std::string s(b_.data() + at_, b_.data() + at_ + n);
    at_ += n;
    return s;
  }

 private:
  void need(std::size_t n) const {
    if (n > b_.size() - at_)
      throw Error("campaign (MPI): a run's record from another rank is cut short (" + std::to_string(b_.size()) +
                  " bytes)");
  }
  const std::vector<char>& b_;
  std::size_t at_ = 0;
};

constexpr std::uint32_t kRecordMagic = 0x4d52756eU;  // "MRun"

#ifdef MAGADCS_HAVE_MPI
constexpr int kTagResults = 1;  // a rank's finished records, asking for more
constexpr int kTagLast = 2;     // its last records: it stops (cancelled)
constexpr int kTagWork = 3;     // rank 0's indices for it; none: stop

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw Error(std::string("campaign (MPI): ") + what + " failed (MPI error " + std::to_string(rc) + ")");
}

// The simulation threads of a rank: the cores over the ranks on this node, at least one.
unsigned threads_of(const RunOptions& o) {
  if (o.threads) return o.threads;
  unsigned local = 1;
  if (const char* s = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE")) local = std::max(1, std::atoi(s));
  return std::max(1u, std::max(1u, std::thread::hardware_concurrency()) / local);
}

std::vector<char> serialise_all(const std::vector<RunRecord>& rs) {
  std::vector<char> o;
  for (const RunRecord& r : rs) {
    const std::vector<char> b = serialise(r);
    o.insert(o.end(), b.begin(), b.end());
  }
  return o;
}

// Runs `indices` on n threads (one index at a time from a counter), in any order.
std::vector<RunRecord> run_here(const Campaign& c, const std::vector<std::uint64_t>& indices, unsigned n) {
  std::vector<RunRecord> out(indices.size());
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t k; (k = next.fetch_add(1)) < indices.size();) out[k] = c.run(indices[k]);
  };
  {
    std::vector<std::jthread> pool;
    for (unsigned i = 1; i < std::min<std::size_t>(n, indices.size()); ++i) pool.emplace_back(work);
    work();
  }
  return out;
}

RunOutcome worker(const Campaign& c, const RunOptions& options) {
  RunOutcome out;
  const unsigned n = threads_of(options);
  std::vector<RunRecord> done;
  for (;;) {
    const bool last = options.cancel && options.cancel->load();
    std::vector<char> bytes = serialise_all(done);
    check(MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, 0, last ? kTagLast : kTagResults,
                   MPI_COMM_WORLD),
          "sending results");
    if (last) break;
    MPI_Status st;
    check(MPI_Probe(0, kTagWork, MPI_COMM_WORLD, &st), "waiting for work");
    int count = 0;
    MPI_Get_count(&st, MPI_UINT64_T, &count);
    std::vector<std::uint64_t> indices(static_cast<std::size_t>(count));
    check(MPI_Recv(indices.data(), count, MPI_UINT64_T, 0, kTagWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
          "receiving work");
    if (indices.empty()) break;
    done = run_here(c, indices, n);
    out.ran += done.size();
    for (const RunRecord& r : done) out.failed += r.failure ? 1 : 0;
  }
  return out;
}

RunOutcome coordinator(const MpiSession& s, const Campaign& c, Database& db, const RunOptions& options) {
  const std::vector<std::uint64_t> todo = db.missing();
  const unsigned n_local = threads_of(options);
  const std::size_t chunk = 2;  // runs a rank asks for at once: small, so that the ends stay even
  std::mutex m;
  std::condition_variable cv;
  std::size_t next = 0;  // into todo, under m
  bool stop = false;     // hand out nothing more (cancelled, or a write failed)
  std::deque<RunRecord> local_done;
  unsigned local_finished = 0;
  auto cancelled = [&] { return options.cancel && options.cancel->load(std::memory_order_relaxed); };
  auto take = [&](std::size_t k) {  // under m
    std::vector<std::uint64_t> v;
    while (v.size() < k && next < todo.size() && !stop && !cancelled()) v.push_back(todo[next++]);
    return v;
  };
  auto local = [&] {
    for (;;) {
      std::uint64_t i = 0;
      {
        const std::lock_guard<std::mutex> lock(m);
        const std::vector<std::uint64_t> v = take(1);
        if (v.empty()) break;
        i = v[0];
      }
      RunRecord r = c.run(i);
      {
        const std::lock_guard<std::mutex> lock(m);
        local_done.push_back(std::move(r));
      }
      cv.notify_one();
    }
    {
      const std::lock_guard<std::mutex> lock(m);
      ++local_finished;
    }
    cv.notify_one();
  };
  detail::Committer writer(db, options, db.runs() - todo.size());
  int remote_active = s.size() - 1;
  {
    std::vector<std::jthread> pool;
    for (unsigned k = 0; k < n_local; ++k) pool.emplace_back(local);
    std::vector<RunRecord> received;
    for (;;) {
      // the other ranks' messages: their records in, their next runs out
      for (;;) {
        int flag = 0;
        MPI_Status st;
        check(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st), "polling");
        if (!flag) break;
        int count = 0;
        MPI_Get_count(&st, MPI_BYTE, &count);
        std::vector<char> bytes(static_cast<std::size_t>(count));
        check(MPI_Recv(bytes.data(), count, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
              "receiving results");
        received.clear();
        deserialise(bytes, received);
        for (RunRecord& r : received) writer.add(std::move(r));
        if (st.MPI_TAG == kTagLast) {
          --remote_active;
          continue;
        }
        std::vector<std::uint64_t> v;
        {
          const std::lock_guard<std::mutex> lock(m);
          v = take(chunk);
        }
        check(MPI_Send(v.data(), static_cast<int>(v.size()), MPI_UINT64_T, st.MPI_SOURCE, kTagWork, MPI_COMM_WORLD),
              "sending work");
        if (v.empty()) --remote_active;  // told to stop
      }
      bool local_all_done = false;
      {
        std::unique_lock<std::mutex> lock(m);
        cv.wait_for(lock, std::chrono::milliseconds(1), [&] { return !local_done.empty(); });
        while (!local_done.empty()) {
          writer.add(std::move(local_done.front()));
          local_done.pop_front();
        }
        local_all_done = local_finished == n_local;
      }
      const bool all_done = local_all_done && remote_active == 0;
      if (!writer.commit_due(all_done)) {
        const std::lock_guard<std::mutex> lock(m);
        stop = true;  // hand out nothing more; the ranks are told to stop as they ask
      }
      if (all_done && (writer.empty() || writer.failed_write())) break;
    }
  }
  return writer.finish(cancelled());
}
#endif

}  // namespace

std::vector<char> serialise(const RunRecord& r) {
  std::vector<char> o;
  put(o, kRecordMagic);
  put(o, r.index);
  put<std::uint64_t>(o, r.dispersed.size());
  for (const io::AppliedValue& v : r.dispersed) put_string(o, v.name), put(o, v.value);
  for (const std::optional<double>& f : r.figures) {
    put<std::uint8_t>(o, f ? 1 : 0);
    put(o, f.value_or(0.0));
  }
  put<std::uint64_t>(o, r.time_in_mode_s.size());
  for (const auto& [mode, t] : r.time_in_mode_s) put_string(o, mode), put(o, t);
  put<std::uint8_t>(o, r.failure ? 1 : 0);
  put_string(o, r.failure.value_or(""));
  put(o, r.wall_time_s);
  return o;
}

void deserialise(const std::vector<char>& bytes, std::vector<RunRecord>& out) {
  Reader rd(bytes);
  while (!rd.done()) {
    if (rd.get<std::uint32_t>() != kRecordMagic) throw Error("campaign (MPI): bytes from another rank are not a run's record");
    RunRecord r;
    r.index = rd.get<std::uint64_t>();
    const auto nd = rd.get<std::uint64_t>();
    if (nd > bytes.size()) throw Error("campaign (MPI): a run's record claims " + std::to_string(nd) + " dispersed values");
    for (std::uint64_t k = 0; k < nd; ++k) {
      io::AppliedValue v;
      v.name = rd.get_string();
      v.value = rd.get<double>();
      r.dispersed.push_back(std::move(v));
    }
    for (std::optional<double>& f : r.figures) {
      const bool has = rd.get<std::uint8_t>() != 0;
      const double v = rd.get<double>();
      if (has) f = v;
    }
    const auto nm = rd.get<std::uint64_t>();
    if (nm > bytes.size()) throw Error("campaign (MPI): a run's record claims " + std::to_string(nm) + " modes");
    for (std::uint64_t k = 0; k < nm; ++k) {
      std::string mode = rd.get_string();
      r.time_in_mode_s.emplace_back(std::move(mode), rd.get<double>());
    }
    const bool failed = rd.get<std::uint8_t>() != 0;
    std::string why = rd.get_string();
    if (failed) r.failure = std::move(why);
    r.wall_time_s = rd.get<double>();
    out.push_back(std::move(r));
  }
}

bool under_mpi_launcher() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

#ifdef MAGADCS_HAVE_MPI
bool mpi_built() { return true; }

MpiSession::MpiSession() {
  int provided = 0;
  check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  if (provided < MPI_THREAD_FUNNELED) {
    MPI_Finalize();
    throw Error("campaign (MPI): this MPI cannot run threads beside its calls (MPI_THREAD_FUNNELED)");
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}
MpiSession::~MpiSession() { MPI_Finalize(); }
void MpiSession::abort(int code) {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::abort();
}

std::unique_ptr<Campaign> share_campaign(const MpiSession& s, const Campaign* on_rank0, bool* failed) {
  std::vector<char> b;
  if (s.rank() == 0 && on_rank0 != nullptr) {
    put<std::uint8_t>(b, 1);
    put_string(b, on_rank0->text());
    put_string(b, on_rank0->source());
    put_string(b, on_rank0->base_dir());
    put(b, on_rank0->seed());
  } else if (s.rank() == 0) {
    put<std::uint8_t>(b, 0);
  }
  std::uint64_t n = b.size();
  check(MPI_Bcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD), "sharing the campaign");
  b.resize(n);
  check(MPI_Bcast(b.data(), static_cast<int>(n), MPI_BYTE, 0, MPI_COMM_WORLD), "sharing the campaign");
  Reader rd(b);
  const bool ok = rd.get<std::uint8_t>() != 0;
  if (failed) *failed = !ok;
  if (!ok || s.rank() == 0) return nullptr;
  std::string text = rd.get_string(), source = rd.get_string(), base = rd.get_string();
  const auto seed = rd.get<std::uint64_t>();
  return std::make_unique<Campaign>(std::move(text), std::move(source), std::move(base), seed);
}

RunOutcome run_campaign_mpi(const MpiSession& s, const Campaign& c, Database* db, const RunOptions& options) {
  if (s.rank() == 0) {
    if (db == nullptr) throw Error("campaign (MPI): rank 0 needs the database");
    return coordinator(s, c, *db, options);
  }
  return worker(c, options);
}
#else
bool mpi_built() { return false; }
MpiSession::MpiSession() {
  throw Error("campaign: this magadcs was built without MPI (Debian libopenmpi-dev; configure with MAGADCS_MPI=ON)");
}
MpiSession::~MpiSession() = default;
void MpiSession::abort(int) { std::abort(); }
std::unique_ptr<Campaign> share_campaign(const MpiSession&, const Campaign*, bool*) {
  throw Error("campaign: this magadcs was built without MPI");
}
RunOutcome run_campaign_mpi(const MpiSession&, const Campaign&, Database*, const RunOptions&) {
  throw Error("campaign: this magadcs was built without MPI");
}
#endif

}  // namespace magadcs::campaign
