// Binary checkpoints for restart (docs/RELIABILITY.md). A checkpoint holds the complete particle
// state, the solver's counters and the driver's output schedule, so that a restarted run
// reproduces an uninterrupted one bit for bit on one thread.
//
// Layout (little-endian, native doubles): "SEDSPHCK", u32 format version, u32 dimension,
// the payload, then a u64 FNV-1a checksum of every byte before it.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/particles.hpp"
#include "io/atomic_file.hpp"
#include "io/vtu.hpp"

namespace sedsph {

// 2: the lagged SPS stress is a state field; 3: it and the background pressure saved only by
// the cases that use them (flags); 4: the wall geometry too (format 3 is still read: its files
// always hold the wall geometry); 5: the positions at the neighbour list's last build (formats
// 3 and 4 are still read: their restarts build the list afresh)
inline constexpr std::uint32_t kCheckpointVersion = 5;

// Everything besides the particles that a run needs to continue exactly.
struct RunState {
  // solver
  double time = 0, dt = 0;
  long step = 0;
  std::uint64_t escaped = 0, initial_fluid = 0;
  std::uint32_t dt_limit = 0;
  // driver: output schedule and bookkeeping
  double ke_peak = 0, next_frame = 0, next_row = 0, next_checkpoint = 0, wall_seconds = 0;
  std::uint64_t series_rows = 0;   // data rows of series.csv written up to this state
  std::vector<PvdEntry> frames;    // frames written up to this state
  std::string config_fingerprint;  // resolved configuration, run-schedule keys normalised
  // solver: the positions at the neighbour list's last build, in the particles' order (empty in
  // formats 3 and 4)
  std::vector<Vec> list_built_at;
  // solver: the current's controller (physics.target_velocity; saved only with it)
  bool current = false;
  double current_integral = 0, current_force = 0;
};

struct Checkpoint {
  Particles particles;
  RunState state;
};

// A file that is not a valid checkpoint (wrong magic, version, size or checksum).
struct CheckpointError : IoError {
  using IoError::IoError;
};

// list_built_at: the neighbour list's build positions to save (s.list_built_at if null), passed
// apart so that a run does not copy them into its RunState.
std::string checkpoint_bytes(const Particles& p, const RunState& s,
                             const std::vector<Vec>* list_built_at = nullptr);
// The same bytes streamed to path, atomically (io/atomic_file.hpp): no copy of the state in memory.
void write_checkpoint(const std::string& path, const Particles& p, const RunState& s,
                      const std::vector<Vec>* list_built_at = nullptr);
Checkpoint parse_checkpoint(const std::string& bytes, const std::string& path_for_errors);
Checkpoint read_checkpoint(const std::string& path);

// 64-bit FNV-1a, the checksum of the format.
std::uint64_t fnv1a64(const char* data, std::size_t n);

}  // namespace sedsph
