// Campaigns across the nodes of a cluster with MPI (docs/campaign.md, "Across nodes"): built
// where the build finds an MPI (Debian libopenmpi-dev; MAGADCS_HAVE_MPI), else these say so.
//
//   mpirun -n N magadcs campaign run SCENARIO -n RUNS -o DIR
//
// Rank 0 holds the results database (campaign/database.hpp) and hands out the missing runs
// dynamically: each rank asks for a few runs at a time, sending the records of the ones it
// finished with the request, so a slow rank holds no other; rank 0 runs simulations too, on
// threads beside its messages. Rank 0 alone commits, in transactions as run_campaign does, so
// the database is the threaded run's bit for bit (a run is a pure function of the scenario,
// the seed and its index) and a killed rank loses only its runs in flight (resume runs them).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "magadcs/campaign/campaign.hpp"
#include "magadcs/campaign/database.hpp"

namespace magadcs::campaign {

// Whether this build has MPI.
bool mpi_built();
// Whether this process was started by an MPI launcher (mpirun sets OMPI_COMM_WORLD_SIZE, or
// PMI_SIZE / PMIX_RANK for other launchers) with more than one rank or asked for with force.
bool under_mpi_launcher();

// MPI_Init_thread (funnelled: only the thread that made the session calls MPI) and
// MPI_Finalize. Throws Error where the build has no MPI or MPI cannot start.
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  [[nodiscard]] int rank() const { return rank_; }
  [[nodiscard]] int size() const { return size_; }
  // Every rank's error stops the campaign: a rank that throws calls this (MPI_Abort).
  [[noreturn]] static void abort(int code);

 private:
  int rank_ = 0, size_ = 1;
};

// A run's record as bytes, for the messages between ranks (doubles as their IEEE bits).
std::vector<char> serialise(const RunRecord& r);
// Appends the records of `bytes` (one or more serialise() outputs back to back) to out.
// Throws Error for bytes that are not such records.
void deserialise(const std::vector<char>& bytes, std::vector<RunRecord>& out);

// The campaign rank 0 holds, on every rank: rank 0 passes it (or nullptr where it could not
// make it, after printing why: every rank then gets nullptr and stops) and gets nullptr back;
// the others pass nullptr and get their copy, made from rank 0's scenario text, source, folder
// and seed (the controller designed again, the same design).
std::unique_ptr<Campaign> share_campaign(const MpiSession& session, const Campaign* on_rank0, bool* failed);

// Runs the database's missing runs over the session's ranks. Rank 0 passes the database, every
// other rank nullptr; options.threads is the simulation threads of each rank (0: the cores
// over the ranks on this node), options.cancel each rank's own stop (a rank asked to stop
// finishes its runs in flight, sends them and takes no more). The outcome is rank 0's (the
// others report what they ran).
RunOutcome run_campaign_mpi(const MpiSession& session, const Campaign& c, Database* db, const RunOptions& options);

}  // namespace magadcs::campaign
