// Runs a case end to end: run directory, frames, time series, log, progress and the checks
// that stop a run loudly (the last good output is always kept).
#pragma once
#include <string>

#include "io/config.hpp"

namespace sedsph {

// Process exit codes.
enum ExitCode : int { kOk = 0, kRuntimeError = 1, kBadInput = 2, kBlowUp = 3, kIoFailure = 4 };

struct RunOptions {
  std::string out_dir;   // default runs/<case name>
  int threads = 0;       // 0 -> OpenMP default
  bool force = false;    // overwrite an existing output directory
  bool progress = true;  // progress line on stderr
};

// Returns an ExitCode; diagnostics go to stderr and to the run's log.
int run_case(const Config& cfg, const RunOptions& opt);

}  // namespace sedsph
