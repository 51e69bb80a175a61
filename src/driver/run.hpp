// Runs a case end to end: run directory, frames, time series, log, progress, checkpoints and the
// checks that stop a run loudly (the last good output is always kept).
#pragma once
#include <string>

#include "io/config.hpp"

namespace sedsph {

// Process exit codes (docs/RELIABILITY.md).
enum ExitCode : int {
  kOk = 0,
  kRuntimeError = 1,
  kBadInput = 2,     // malformed case, refused directory, no usable checkpoint
  kBlowUp = 3,       // NaN, density out of band, dt collapse, too many particles escaped
  kIoFailure = 4,    // a write failed (disk full, permissions)
  kInterrupted = 5,  // SIGINT/SIGTERM: checkpoint and frame written, restart with --restart
};

struct RunOptions {
  std::string out_dir;      // default runs/<case name>
  std::string restart_dir;  // continue the run in this directory from its newest checkpoint
  int threads = 0;          // 0 -> OpenMP default
  bool force = false;       // replace the run in a marked directory (io/run_directory.hpp)
  bool progress = true;     // progress line on stderr
};

// Returns an ExitCode; diagnostics go to stderr and to the run's log.
int run_case(const Config& cfg, const RunOptions& opt);

// The resolved configuration with the keys a restart may change (end time, checkpoint interval)
// normalised: a restart is refused when this differs from the checkpoint's.
std::string config_fingerprint(const Config& cfg);

}  // namespace sedsph
