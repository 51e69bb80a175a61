// Atomic output: write to a temporary name in the same directory, fsync, then rename, so a
// reader (or a crash) never sees a half-written file.
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

namespace sedsph {

struct IoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A file written through a buffer to a temporary name and renamed onto its path by commit();
// destroyed uncommitted (an error on the way), it removes the temporary and leaves any earlier
// file at the path untouched. Streaming: a large document need not exist in memory as a whole.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  void write(const char* data, std::size_t n);
  void write(const std::string& s) { write(s.data(), s.size()); }
  void put(char c) {
    if (buf_.size() == buf_.capacity()) flush();
    buf_.push_back(c);
  }
  void commit();

 private:
  void flush();
  [[noreturn]] void fail(const std::string& what, int err);
  std::string path_, tmp_;
  int fd_ = -1;
  std::vector<char> buf_;
};

void write_file_atomic(const std::string& path, const std::string& contents);
// Create a directory and its parents; throws IoError naming the path on failure.
void make_directories(const std::string& path);

}  // namespace sedsph
