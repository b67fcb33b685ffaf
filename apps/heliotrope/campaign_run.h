#pragma once
// The pieces of running one campaign folder that `campaign` and `sweep` share: the progress
// bar, the folder's preparation on rank 0 (lock, io::CampaignStore, the cases still to run),
// and running those cases across the ranks of an mpirun launch (mpi::World).

#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "apps/heliotrope/common.h"
#include "apps/heliotrope/folder_lock.h"
#include "heliotrope/io/campaign_store.h"
#include "heliotrope/io/config.h"
#include "heliotrope/mpi/world.h"

namespace heliotrope::cli {

/// Progress on stderr: a bar redrawn in place on a terminal, a plain line every 5 s elsewhere.
/// Cases counted by Already (finished by an earlier run) are done but not in the rate.
class Progress {
 public:
  explicit Progress(long total);
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  ~Progress();
  void Already(long cases, long successes);  ///< cases an earlier run finished
  void Count(bool success);                  ///< one case finished by this run

 private:
  void Loop(std::stop_token stop);
  void Print(bool final);

  long total_;
  bool tty_;
  std::atomic<long> done_{0}, successes_{0}, already_{0}, already_successes_{0};
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::jthread thread_;
};

/// The folder of one campaign: where (`out`), whether to finish one already there
/// (`resume`), and the lock and store that rank 0 holds while it runs.
struct CampaignFolder {
  std::string out;
  bool resume = false;
  std::optional<FolderLock> lock;
  std::unique_ptr<io::CampaignStore> store;  ///< on every rank; only rank 0's is loaded
};

/// Rank 0 prepares `folder` (creates it, locks it, loads or checks its campaign against
/// `fingerprint`, writes campaign.txt, opens cases.csv to append) and tells the other ranks
/// the cases still to run (or that it failed: rank 0 rethrows its UsageError, the others
/// end with status 2). Returns those cases.
std::vector<long> PrepareCampaignFolder(const std::string& fingerprint, std::uint64_t seed,
                                        long cases, const mpi::World& world,
                                        CampaignFolder* folder);

/// Runs `todo` across the world with `config`'s scenario and dispersion; on rank 0 appends
/// each record to `store` as it comes, adds its simulated time to `simulated_s` and counts
/// it on `progress`. Stops starting cases once interrupted.
void RunCampaignCases(const io::Config& config, std::uint64_t seed, int threads,
                      const mpi::World& world, const std::vector<long>& todo,
                      io::CampaignStore* store, Progress* progress, double* simulated_s);

/// The processes of this launch (one outside mpirun); a UsageError if MPI cannot serve.
std::unique_ptr<mpi::World> StartWorld();

}  // namespace heliotrope::cli
