#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace sedsph {

AtomicFile::AtomicFile(std::string path)
    : path_(std::move(path)), tmp_(path_ + ".tmp." + std::to_string(::getpid())) {
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw IoError("cannot write " + path_ + ": " + std::strerror(errno));
  buf_.reserve(1 << 16);
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) {  // not committed
    ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void AtomicFile::fail(const std::string& what, int err) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(tmp_.c_str());
  throw IoError(what + ": " + std::strerror(err));
}

void AtomicFile::flush() {
  const char* data = buf_.data();
  std::size_t left = buf_.size();
  while (left > 0) {
    const ssize_t w = ::write(fd_, data, left);
    if (w < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      fail("cannot write " + path_, e);
    }
    data += w;
    left -= static_cast<std::size_t>(w);
  }
  buf_.clear();
}

void AtomicFile::write(const char* data, std::size_t n) {
  while (n > 0) {
    if (buf_.size() == buf_.capacity()) flush();
    const std::size_t k = std::min(n, buf_.capacity() - buf_.size());
    buf_.insert(buf_.end(), data, data + k);
    data += k;
    n -= k;
  }
}

void AtomicFile::commit() {
  flush();
  if (::fsync(fd_) != 0) {
    const int e = errno;
    fail("cannot write " + path_, e);
  }
  const int fd = fd_;
  fd_ = -1;  // closed below whatever happens: fail() then only removes the temporary
  if (::close(fd) != 0) {
    const int e = errno;
    fail("cannot write " + path_, e);
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int e = errno;
    fail("cannot rename " + tmp_ + " to " + path_, e);
  }
}

void write_file_atomic(const std::string& path, const std::string& contents) {
  AtomicFile f(path);
  f.write(contents);
  f.commit();
}

void make_directories(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) throw IoError("cannot create directory " + path + ": " + ec.message());
}

}  // namespace sedsph
