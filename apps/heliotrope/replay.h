#pragma once
// The 3-D replay of a run (docs/report.md, "The replay"): one self-contained HTML page, from
// a trace.csv and the configuration of the run that wrote it (the spacecraft's geometry),
// with three.js and the run's data inlined, that opens offline from disk.

#include <string>
#include <string_view>

#include "heliotrope/sim/simulation.h"

namespace heliotrope::cli {

/// The scene's frames by default: a longer trace is decimated for the scene (each frame
/// keeps every thruster that fired since the one before), the plots keep every row.
inline constexpr long kReplayFrames = 2000;
/// The fewest and the most frames --frames allows.
inline constexpr long kReplayMinFrames = 2, kReplayMaxFrames = 100000;

/// What the page shows beside the scene.
struct ReplayText {
  std::string title;    ///< the page's title and heading
  std::string command;  ///< the commands that make the run and this page
};

/// The page for `trace_csv` (trace.csv's text, as `simulate --out` writes it) of a run of
/// `scenario`. Throws UsageError naming `trace_name`, the row and the column, for a trace
/// that is not one (a column missing, a value that is not a finite number, a thruster the
/// scenario does not have, no rows, time going back). `warning`, when given, is set when the
/// trace does not start where the scenario's run starts (its first attitude or rate differ):
/// it is likely another run's, drawn with this scenario's geometry.
std::string ReplayPage(const sim::Scenario& scenario, std::string_view trace_csv,
                       std::string_view trace_name, const ReplayText& text,
                       long frames = kReplayFrames, std::string* warning = nullptr);

/// Reads the trace at `trace_path` and writes its page to `out_path` (through an
/// AtomicFile), printing ReplayPage's warning to stderr; returns the page's size in bytes.
/// UsageError when `out_path` is the trace itself.
std::size_t WriteReplay(const sim::Scenario& scenario, const std::string& trace_path,
                        const std::string& out_path, const ReplayText& text,
                        long frames = kReplayFrames);

}  // namespace heliotrope::cli
