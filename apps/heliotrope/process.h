#pragma once
// What the process as a whole does about signals, broken pipes, MPI ranks and the test-only
// hook that stops it at a chosen point.
//
// SIGINT and SIGTERM: main installs the handler before anything else. A command that can
// stop cleanly (the campaign) watches for them with WatchInterrupts and polls Interrupted();
// any other command, or a campaign still starting, is ended by the signal as usual, after
// one line on stderr. SIGPIPE and SIGXFSZ are ignored, so that a closed stdout or stderr,
// or a file-size limit, is a write error and not a silent death before the results are
// written.

#include <atomic>
#include <string>
#include <string_view>

namespace heliotrope::cli {

/// Installs the SIGINT/SIGTERM handler and ignores SIGPIPE. First thing in main.
void InstallSignalHandlers();

/// True once SIGINT or SIGTERM arrived while a WatchInterrupts was alive.
bool Interrupted();

/// While alive, SIGINT and SIGTERM only set Interrupted(); the command stops by itself.
class WatchInterrupts {
 public:
  WatchInterrupts();
  ~WatchInterrupts();
  WatchInterrupts(const WatchInterrupts&) = delete;
  WatchInterrupts& operator=(const WatchInterrupts&) = delete;
};

/// True in an `mpirun` launch on every rank but 0: errors that every rank meets alike
/// (options, configuration) are printed by rank 0 alone.
bool IsSecondaryMpiRank();

/// Prints `text` to stderr; a closed or full stderr is ignored (progress and notes must not
/// stop a campaign from writing its results).
void Note(std::string_view text);

/// Test-only: when the environment variable HELIOTROPE_TEST_SIGNAL_AT is POINT:SIGNAL[:N]
/// (SIGNAL one of KILL, TERM, INT, STOP; N-th arrival at POINT, default 1), raises SIGNAL
/// the N-th time the program reaches `point`. Lets tests kill or stop a run at an exact
/// moment. Points: "campaign-start", "campaign-locked", "campaign-reason-written" (between
/// a failure's reason and its row), "campaign-row-written".
void TestHook(std::string_view point);

}  // namespace heliotrope::cli
