#include "io/run_directory.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <regex>
#include <sstream>

#include "io/atomic_file.hpp"

namespace sedsph {

namespace {

namespace fs = std::filesystem;

// The names sedsph gives its outputs, per folder of a run directory; a temporary of the atomic
// writer is such a name followed by ".tmp.<pid>".
const std::regex kTopFiles(
    R"((config\.toml|run\.log|series\.csv|forces\.csv|frames\.pvd|performance\.json)(\.tmp\.[0-9]+)?)");
const std::regex kMarkerTemp(R"(\.sedsph-run\.tmp\.[0-9]+)");
struct OutputFolder {
  const char* name;
  std::regex files;
};
const OutputFolder kFolders[] = {
    {"frames", std::regex(R"((frame_[0-9]{5,}|blowup|interrupted)\.vtu(\.tmp\.[0-9]+)?)")},
    {"profiles", std::regex(R"(frame_[0-9]{5,}\.csv(\.tmp\.[0-9]+)?)")},
    {"checkpoints", std::regex(R"(ckpt_[0-9]{10,}\.bin(\.tmp\.[0-9]+)?)")},
    {"gauges", std::regex(R"([A-Za-z0-9_-][A-Za-z0-9_.-]{0,63}\.csv(\.tmp\.[0-9]+)?)")},
};

bool regular_file(const fs::path& p) {
  std::error_code ec;
  return fs::symlink_status(p, ec).type() == fs::file_type::regular;
}
bool real_directory(const fs::path& p) {
  std::error_code ec;
  return fs::symlink_status(p, ec).type() == fs::file_type::directory;
}

// The marker's value of `key = "value"`, or "" if absent.
std::string marker_value(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  std::string line;
  const std::string prefix = key + " = \"";
  while (std::getline(in, line))
    if (line.rfind(prefix, 0) == 0 && line.size() > prefix.size() && line.back() == '"')
      return line.substr(prefix.size(), line.size() - prefix.size() - 1);
  return "";
}

std::string read_marker(const fs::path& dir) {
  if (!regular_file(dir / kRunMarker)) return "";
  std::ifstream in(dir / kRunMarker);
  std::ostringstream s;
  s << in.rdbuf();
  return marker_value(s.str(), "format").empty() ? "" : s.str();
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::ostringstream os;
  os << std::put_time(&tm, "%Y-%m-%dT%H:%M:%SZ");
  return os.str();
}

}  // namespace

std::string fingerprint_hash(const std::string& config_fingerprint) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : config_fingerprint) h = (h ^ c) * 1099511628211ull;
  std::ostringstream os;
  os << std::hex << std::setw(16) << std::setfill('0') << h;
  return os.str();
}

RunLock& RunLock::operator=(RunLock&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}
RunLock::~RunLock() {
  if (fd_ >= 0) ::close(fd_);
}
std::string RunLock::take(const std::string& dir) {
  if (fd_ >= 0) return "";
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return "cannot open " + dir + ": " + std::strerror(errno);
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    ::close(fd);
    if (e == EWOULDBLOCK)
      return dir +
             " is in use by another sedsph run (it holds the directory's lock); wait for it "
             "to end or stop it (Ctrl-C, SIGTERM) first, or choose another --out";
    return "cannot lock " + dir + ": " + std::strerror(e);
  }
  fd_ = fd;
  return "";
}

DirectoryCheck prepare_run_directory(const std::string& dir, bool force) {
  DirectoryCheck r;
  std::error_code ec;
  const fs::path d(dir);
  if (!fs::exists(d, ec)) return r;
  if (!fs::is_directory(d, ec)) {
    r.error = "output directory " + dir + " exists and is not a directory; choose another --out";
    return r;
  }
  if (fs::is_empty(d, ec)) return r;
  const bool marked = !read_marker(d).empty();
  if (!force || !marked) {
    r.error = "output directory " + dir + " exists and is not empty";
    r.error +=
        marked ? "; use --force to replace the run in it or --restart " + dir + " to continue it"
               : " and holds no sedsph run (no " + std::string(kRunMarker) +
                     " marker), so sedsph will not delete anything in it, even with --force; "
                     "choose a new or empty --out directory";
    return r;
  }
  // --force on a marked directory: not while another run writes it; then delete sedsph's own
  // outputs, keep and name everything else.
  r.error = r.lock.take(dir);
  if (!r.error.empty()) return r;
  for (const auto& e : fs::directory_iterator(d, ec)) {
    const std::string name = e.path().filename().string();
    if (name == kRunMarker) continue;
    if (regular_file(e.path()) &&
        (std::regex_match(name, kTopFiles) || std::regex_match(name, kMarkerTemp))) {
      fs::remove(e.path(), ec);
      continue;
    }
    const OutputFolder* folder = nullptr;
    for (const auto& f : kFolders)
      if (name == f.name) folder = &f;
    if (!folder || !real_directory(e.path())) {
      r.kept.push_back(name);
      continue;
    }
    for (const auto& f : fs::directory_iterator(e.path(), ec)) {
      const std::string fname = f.path().filename().string();
      if (regular_file(f.path()) && std::regex_match(fname, folder->files))
        fs::remove(f.path(), ec);
      else
        r.kept.push_back(name + "/" + fname);
    }
    if (fs::is_empty(e.path(), ec)) fs::remove(e.path(), ec);
  }
  std::sort(r.kept.begin(), r.kept.end());
  // A folder name taken by something else (a file, a symlink) would send the outputs elsewhere.
  for (const auto& f : kFolders) {
    const fs::path p = d / f.name;
    if (fs::symlink_status(p, ec).type() != fs::file_type::not_found && !real_directory(p)) {
      r.error = dir + "/" + f.name +
                " is not a directory sedsph made (a file or a symlink); move it away";
      return r;
    }
  }
  return r;
}

DirectoryCheck check_restart_directory(const std::string& dir, const std::string& fingerprint) {
  DirectoryCheck r;
  const std::string text = read_marker(dir);
  if (text.empty()) {
    r.error = dir + " is not a sedsph run directory (no " + std::string(kRunMarker) +
              " marker): --restart continues a run sedsph wrote, from its checkpoints";
    return r;
  }
  if (marker_value(text, "fingerprint") != fingerprint) {
    r.error = dir + "/" + kRunMarker + " belongs to another case ('" + marker_value(text, "case") +
              "', " + marker_value(text, "case_file") +
              "): only run.end_time and run.checkpoint_interval may change on "
              "restart";
    return r;
  }
  r.error = r.lock.take(dir);
  return r;
}

void write_run_marker(const std::string& dir, const RunMarker& m) {
  auto quoted =
      [](std::string v) {  // one line, no quote: the marker stays readable by marker_value
        for (char& c : v)
          if (c == '"' || c == '\n' || c == '\r') c = '_';
        return v;
      };
  std::ostringstream os;
  os << "# sedsph run directory. sedsph --force deletes only its own outputs in a directory with "
        "this file.\n"
     << "format = \"" << m.format << "\"\n"
     << "case = \"" << quoted(m.case_name) << "\"\n"
     << "case_file = \"" << quoted(m.case_file) << "\"\n"
     << "fingerprint = \"" << m.fingerprint << "\"\n"
     << "created = \"" << (m.created.empty() ? utc_now() : m.created) << "\"\n";
  write_file_atomic(dir + "/" + kRunMarker, os.str());
}

}  // namespace sedsph
