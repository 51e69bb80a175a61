// The run directory and its marker: sedsph deletes only files it can prove it wrote, i.e. the
// files it names (frames, profiles, checkpoints, run files) inside a directory it marked.
#pragma once
#include <string>
#include <vector>

namespace sedsph {

inline constexpr const char* kRunMarker = ".sedsph-run";

// What the marker records: the format, the case's name and the fingerprint of its resolved
// configuration (restart-invariant), and when the run directory was created.
struct RunMarker {
  int format = 1;
  std::string case_name, case_file, fingerprint, created;
};

// A stable 64-bit hash (FNV-1a) of the configuration fingerprint, as 16 hex digits.
std::string fingerprint_hash(const std::string& config_fingerprint);

// An exclusive advisory lock (flock) on a run directory, held by the run that writes it for
// its whole life: another sedsph cannot --force or --restart into a directory a live run is
// writing. Released when the object (or the process) ends.
class RunLock {
 public:
  RunLock() = default;
  RunLock(RunLock&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  RunLock& operator=(RunLock&& o) noexcept;
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;
  ~RunLock();
  // Takes the lock on dir (which must exist); "" on success, else why not.
  std::string take(const std::string& dir);
  bool held() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

// The outcome of preparing or checking a directory: empty `error` means it may be used.
struct DirectoryCheck {
  std::string error;              // the refusal, for stderr (exit 2)
  std::vector<std::string> kept;  // files --force left alone (not sedsph's), relative paths
  RunLock lock;                   // held from the check on, where the directory existed
};

// For a new run in dir: absent or empty is fine; a non-empty one needs `force` and the marker,
// and then only sedsph's own outputs are deleted (what else is there is listed in `kept`).
DirectoryCheck prepare_run_directory(const std::string& dir, bool force);

// For --restart: dir must carry a marker written for the same case (fingerprint hash).
DirectoryCheck check_restart_directory(const std::string& dir, const std::string& fingerprint);

// The marker's text, written atomically as the first file of a new run.
void write_run_marker(const std::string& dir, const RunMarker& m);

}  // namespace sedsph
