#include "io/checkpoint.hpp"

#include <cstring>
#include <fstream>
#include <type_traits>

namespace sedsph {

namespace {

constexpr char kMagic[8] = {'S', 'E', 'D', 'S', 'P', 'H', 'C', 'K'};
constexpr std::uint64_t kFnvOffset = 1469598103934665603ull;

std::uint64_t fnv1a64_update(std::uint64_t h, const char* data, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ull;
  }
  return h;
}

// Appends the format's fields to a sink (a string, or a file streamed as it is written) and
// keeps the running checksum of every byte, so that no copy of the state is made.
template <class Sink>
class Writer {
 public:
  explicit Writer(Sink& out) : out_(out) {}
  void raw(const char* data, std::size_t n) {
    sum_ = fnv1a64_update(sum_, data, n);
    out_.write(data, n);
  }
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    raw(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    pod<std::uint64_t>(v.size());
    raw(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void str(const std::string& s) {
    pod<std::uint64_t>(s.size());
    raw(s.data(), s.size());
  }
  void finish() {  // the checksum of everything before it
    const std::uint64_t sum = sum_;
    out_.write(reinterpret_cast<const char*>(&sum), sizeof sum);
  }

 private:
  Sink& out_;
  std::uint64_t sum_ = kFnvOffset;
};

struct StringSink {
  std::string& s;
  void write(const char* data, std::size_t n) { s.append(data, n); }
};

class Reader {
 public:
  Reader(const std::string& b, std::size_t end, const std::string& path)
      : b_(b), end_(end), path_(path) {}
  template <class T>
  T pod() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, b_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  template <class T>
  void vec(std::vector<T>& v, std::uint64_t expected) {
    const auto n = pod<std::uint64_t>();
    if (n != expected)
      fail("field length " + std::to_string(n) + " != particle count " + std::to_string(expected));
    need(n * sizeof(T));
    v.resize(n);
    std::memcpy(v.data(), b_.data() + at_, n * sizeof(T));
    at_ += n * sizeof(T);
  }
  std::string str() {
    const auto n = pod<std::uint64_t>();
    need(n);
    std::string s = b_.substr(at_, n);
    at_ += n;
    return s;
  }
  bool done() const { return at_ == end_; }
  [[noreturn]] void fail(const std::string& why) const {
    throw CheckpointError(path_ + ": not a valid sedsph checkpoint: " + why);
  }

 private:
  void need(std::uint64_t n) const {
    if (n > end_ - at_) fail("truncated");
  }
  const std::string& b_;
  std::size_t at_ = 0, end_;
  const std::string& path_;
};

}  // namespace

std::uint64_t fnv1a64(const char* data, std::size_t n) {
  return fnv1a64_update(kFnvOffset, data, n);
}

namespace {
// The flags of the optional state fields (format 3: the first two; 4: all five), written before
// the fields.
constexpr std::uint8_t kLaggedSps = 1, kBackground = 2, kWallGeometry = 4, kLaggedRheology = 8,
                       kViscousGuess = 16, kPoreState = 32, kCurrent = 64;

template <class Sink>
void write_checkpoint_to(Sink& out, const Particles& particles, const RunState& s,
                         const std::vector<Vec>* list_built_at) {
  const std::vector<Vec>& built = list_built_at ? *list_built_at : s.list_built_at;
  Writer<Sink> w(out);
  w.raw(kMagic, sizeof kMagic);
  w.template pod<std::uint32_t>(kCheckpointVersion);
  w.template pod<std::uint32_t>(kDim);
  w.pod(s.time);
  w.pod(s.dt);
  w.template pod<std::int64_t>(s.step);
  w.pod(s.escaped);
  w.pod(s.initial_fluid);
  w.pod(s.dt_limit);
  w.pod(s.ke_peak);
  w.pod(s.next_frame);
  w.pod(s.next_row);
  w.pod(s.next_checkpoint);
  w.pod(s.wall_seconds);
  w.pod(s.series_rows);
  w.template pod<std::uint64_t>(s.frames.size());
  for (const auto& f : s.frames) {
    w.pod(f.time);
    w.str(f.file);
  }
  w.str(s.config_fingerprint);
  w.template pod<std::uint64_t>(particles.size());
  w.template pod<std::uint8_t>(
      (particles.lagged_sps ? kLaggedSps : 0) | (particles.background ? kBackground : 0) |
      (particles.wall_geometry ? kWallGeometry : 0) |
      (particles.lagged_rheology ? kLaggedRheology : 0) |
      (particles.viscous_guess ? kViscousGuess : 0) | (particles.pore_state ? kPoreState : 0) |
      (s.current ? kCurrent : 0));
  for_each_state_field(particles, [&](const auto& v) { w.vec(v); });
  if (s.current) {  // (physics.target_velocity: the controller's state)
    w.pod(s.current_integral);
    w.pod(s.current_force);
  }
  const bool list = !built.empty() && built.size() == particles.size();
  w.template pod<std::uint8_t>(list ? 1 : 0);
  if (list) w.vec(built);
  w.finish();
}
}  // namespace

std::string checkpoint_bytes(const Particles& particles, const RunState& s,
                             const std::vector<Vec>* list_built_at) {
  std::string b;
  StringSink sink{b};
  write_checkpoint_to(sink, particles, s, list_built_at);
  return b;
}

void write_checkpoint(const std::string& path, const Particles& particles, const RunState& s,
                      const std::vector<Vec>* list_built_at) {
  AtomicFile f(path);
  write_checkpoint_to(f, particles, s, list_built_at);
  f.commit();
}

Checkpoint parse_checkpoint(const std::string& b, const std::string& path) {
  if (b.size() < sizeof kMagic + 8 + 8 || std::memcmp(b.data(), kMagic, sizeof kMagic) != 0)
    throw CheckpointError(path + ": not a sedsph checkpoint (bad magic or too short)");
  const std::size_t body = b.size() - sizeof(std::uint64_t);
  std::uint64_t stored;
  std::memcpy(&stored, b.data() + body, sizeof stored);
  if (fnv1a64(b.data(), body) != stored)
    throw CheckpointError(path + ": checkpoint checksum mismatch (corrupt file)");
  Reader r(b, body, path);
  for (std::size_t i = 0; i < sizeof kMagic; ++i) (void)r.pod<char>();
  const auto version = r.pod<std::uint32_t>();
  if (version < 3 || version > kCheckpointVersion)
    r.fail("format version " + std::to_string(version) + ", this build reads versions 3 to " +
           std::to_string(kCheckpointVersion));
  if (r.pod<std::uint32_t>() != kDim) r.fail("written by a build with another dimension");
  Checkpoint c;
  RunState& s = c.state;
  s.time = r.pod<double>();
  s.dt = r.pod<double>();
  s.step = r.pod<std::int64_t>();
  s.escaped = r.pod<std::uint64_t>();
  s.initial_fluid = r.pod<std::uint64_t>();
  s.dt_limit = r.pod<std::uint32_t>();
  s.ke_peak = r.pod<double>();
  s.next_frame = r.pod<double>();
  s.next_row = r.pod<double>();
  s.next_checkpoint = r.pod<double>();
  s.wall_seconds = r.pod<double>();
  s.series_rows = r.pod<std::uint64_t>();
  const auto nframes = r.pod<std::uint64_t>();
  if (nframes > body) r.fail("frame count out of range");
  for (std::uint64_t i = 0; i < nframes; ++i) {
    const double t = r.pod<double>();
    s.frames.push_back({t, r.str()});
  }
  s.config_fingerprint = r.str();
  const auto n = r.pod<std::uint64_t>();
  if (n > body) r.fail("particle count out of range");
  const auto optional = r.pod<std::uint8_t>();  // which optional state fields follow
  const std::uint8_t known = version == 3
                                 ? (kLaggedSps | kBackground)
                                 : (kLaggedSps | kBackground | kWallGeometry | kLaggedRheology |
                                    kViscousGuess | kPoreState | kCurrent);
  if (optional & ~known) r.fail("bad optional-field flags");
  c.particles.lagged_sps = (optional & kLaggedSps) != 0;
  c.particles.background = (optional & kBackground) != 0;
  c.particles.lagged_rheology = (optional & kLaggedRheology) != 0;
  c.particles.viscous_guess = (optional & kViscousGuess) != 0;
  c.particles.pore_state = (optional & kPoreState) != 0;
  c.particles.wall_geometry = version == 3 || (optional & kWallGeometry) != 0;
  for_each_state_field(c.particles, [&](auto& v) { r.vec(v, n); });
  s.current = (optional & kCurrent) != 0;
  if (s.current) {
    s.current_integral = r.pod<double>();
    s.current_force = r.pod<double>();
  }
  if (version >= 5) {
    const auto has_list = r.pod<std::uint8_t>();
    if (has_list > 1) r.fail("bad list flag");
    if (has_list) r.vec(s.list_built_at, n);
  }
  if (!r.done()) r.fail("trailing bytes");
  // Derived fields are recomputed by the solver; give them their size.
  c.particles.resize(n);
  return c;
}

Checkpoint read_checkpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw CheckpointError("cannot read checkpoint " + path);
  std::string b(static_cast<std::size_t>(in.tellg()), '\0');  // read in place: one copy of the file
  in.seekg(0);
  if (!in.read(b.data(), static_cast<std::streamsize>(b.size())))
    throw CheckpointError("cannot read checkpoint " + path);
  return parse_checkpoint(b, path);
}

}  // namespace sedsph
