// Atomic output: write to a temporary name in the same directory, fsync, then rename, so a
// reader (or a crash) never sees a half-written file.
#pragma once
#include <stdexcept>
#include <string>

namespace sedsph {

struct IoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void write_file_atomic(const std::string& path, const std::string& contents);
// Create a directory and its parents; throws IoError naming the path on failure.
void make_directories(const std::string& path);

}  // namespace sedsph
