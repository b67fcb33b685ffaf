#pragma once
/// The processes of an `mpirun` launch (docs/campaign.md, "Several machines"): rank 0 reads
/// and writes every file and receives the records the other ranks compute. Built with MPI
/// when CMake finds it (Debian's libopenmpi-dev); without it, or outside mpirun, a world of
/// one process.

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "heliotrope/campaign/dispersion.h"
#include "heliotrope/campaign/runner.h"
#include "heliotrope/sim/simulation.h"

namespace heliotrope::mpi {

/// The MPI library cannot serve this program (it does not allow calls from several threads).
class WorldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// MPI from construction to destruction, when the process was started by mpirun.
class World {
 public:
  World();
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }

  /// Rank 0's verdict (0: go on) and, when it is 0, the cases still to run, from rank 0 to
  /// every rank. Returns whether to go on.
  bool Share(int* status, std::vector<long>* todo) const;

  /// This rank's part of `todo`: every size()-th case from its rank on.
  std::vector<long> Part(const std::vector<long>& todo) const;

  /// A record's text (or, empty, "this rank is done") to rank 0.
  void Send(const std::string& text) const;

  /// On rank 0: calls `text` with what each other rank sends, until every one is done.
  void Receive(const std::function<void(const std::string&)>& text) const;

 private:
  bool active_ = false;
  int rank_ = 0, size_ = 1;
};

/// Runs this rank's Part of `todo` with campaign::RunCases on `threads` workers. On rank 0
/// `keep` is called, one call at a time, with every record: its own workers' and the ones
/// the other ranks send (as cases.csv and failures.csv rows, which read back exactly); the
/// first exception from the local run is rethrown after every rank is done. On the other
/// ranks `keep` is not called.
void RunCasesOnWorld(const World& world, const sim::Scenario& base,
                     const campaign::DispersionParams& dispersion, std::uint64_t campaign_seed,
                     const std::vector<long>& todo, int threads,
                     const std::function<void(const campaign::CaseRecord&)>& keep,
                     const std::function<bool()>& stop);

}  // namespace heliotrope::mpi
