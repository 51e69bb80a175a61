// Checkpoint format: a round trip restores every saved field exactly; any damaged file
// (flipped byte, truncation, wrong magic) is refused with a CheckpointError, never read as state.
#include <gtest/gtest.h>

#include <cstring>

#include "io/checkpoint.hpp"

using namespace sedsph;

namespace {
Particles sample(std::size_t n) {
  Particles p;
  for (std::size_t i = 0; i < n; ++i)
    p.push(Vec{{0.1 * i, 0.2 + 1e-17 * i}}, Vec{{-1.0 * i, 3.0}}, 1000 + i, 0.01,
           i % 3 ? Kind::Fluid : Kind::Boundary, static_cast<std::uint8_t>(i % 2));
  p.wall[1] = 2;
  p.normal[2] = Vec{{0.0, 1.0}};
  p.pos0[3] = Vec{{5.0, 6.0}};
  return p;
}
RunState state() {
  RunState s;
  s.time = 0.123456789012345;
  s.dt = 1.5e-5;
  s.step = 4242;
  s.escaped = 3;
  s.initial_fluid = 77;
  s.ke_peak = 2.5;
  s.next_frame = 0.2;
  s.next_row = 0.13;
  s.next_checkpoint = 1.0;
  s.series_rows = 12;
  s.frames = {{0.0, "frames/frame_00000.vtu"}, {0.1, "frames/frame_00001.vtu"}};
  s.config_fingerprint = "[run]\nname = 'x'\n";
  return s;
}
}  // namespace

TEST(Checkpoint, RoundTripIsExact) {
  const Particles p = sample(50);
  const std::string b = checkpoint_bytes(p, state());
  const Checkpoint c = parse_checkpoint(b, "mem");
  ASSERT_EQ(c.particles.size(), p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(c.particles.pos[i][0], p.pos[i][0]);
    EXPECT_EQ(c.particles.pos[i][1], p.pos[i][1]);
    EXPECT_EQ(c.particles.vel[i][0], p.vel[i][0]);
    EXPECT_EQ(c.particles.rho[i], p.rho[i]);
    EXPECT_EQ(c.particles.kind[i], p.kind[i]);
    EXPECT_EQ(c.particles.phase[i], p.phase[i]);
    EXPECT_EQ(c.particles.wall[i], p.wall[i]);
    EXPECT_EQ(c.particles.id[i], p.id[i]);
    EXPECT_EQ(c.particles.normal[i][1], p.normal[i][1]);
    EXPECT_EQ(c.particles.pos0[i][0], p.pos0[i][0]);
  }
  EXPECT_EQ(c.particles.acc.size(), p.size());  // derived fields sized for the solver
  const RunState s = state();
  EXPECT_EQ(c.state.time, s.time);
  EXPECT_EQ(c.state.step, s.step);
  EXPECT_EQ(c.state.initial_fluid, s.initial_fluid);
  EXPECT_EQ(c.state.series_rows, s.series_rows);
  ASSERT_EQ(c.state.frames.size(), 2u);
  EXPECT_EQ(c.state.frames[1].file, s.frames[1].file);
  EXPECT_EQ(c.state.config_fingerprint, s.config_fingerprint);
  EXPECT_EQ(checkpoint_bytes(c.particles, c.state), b);  // and back to the same bytes
}

// The positions at the list's last build (format 5) come back exactly, one per particle.
TEST(Checkpoint, ListPositionsRoundTrip) {
  const Particles p = sample(20);
  RunState s = state();
  for (std::size_t i = 0; i < p.size(); ++i)
    s.list_built_at.push_back(Vec{{0.1 * i + 1e-17, -0.3 * i}});
  const std::string b = checkpoint_bytes(p, s);
  const Checkpoint c = parse_checkpoint(b, "mem");
  ASSERT_EQ(c.state.list_built_at.size(), p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(c.state.list_built_at[i][0], s.list_built_at[i][0]);
    EXPECT_EQ(c.state.list_built_at[i][1], s.list_built_at[i][1]);
  }
  EXPECT_EQ(checkpoint_bytes(c.particles, c.state), b);
  EXPECT_TRUE(parse_checkpoint(checkpoint_bytes(p, state()), "mem").state.list_built_at.empty());
}

// The optional state fields (the lagged SPS stress and rheology, the background pressure, the wall
// geometry) are saved with the cases that keep them, and left out (their memory freed) by the
// others: both round trips restore the flags and the fields.
TEST(Checkpoint, OptionalFieldsSavedOnlyWhereKept) {
  Particles with = sample(20);
  for (std::size_t i = 0; i < with.size(); ++i) {
    with.sps_lagged[i] = {1.0 * i, -2.0, 3e-9 * i};
    with.p_background[i] = 9.81 * i;
    with.shear_lagged[i] = 0.5 * i;
    with.conc_lagged[i] = 1.0 / (1.0 + i);
    with.viscous_rate[i] = {{-1.0 * i, 2.5}};
  }
  const Checkpoint a = parse_checkpoint(checkpoint_bytes(with, state()), "mem");
  ASSERT_TRUE(a.particles.lagged_sps);
  ASSERT_EQ(a.particles.sps_lagged.size(), with.size());
  ASSERT_TRUE(a.particles.background);
  for (std::size_t i = 0; i < with.size(); ++i) {
    EXPECT_EQ(a.particles.sps_lagged[i].zz, with.sps_lagged[i].zz);
    EXPECT_EQ(a.particles.background_pressure(i), with.p_background[i]);
    EXPECT_EQ(a.particles.shear_lagged[i], with.shear_lagged[i]);
    EXPECT_EQ(a.particles.conc_lagged[i], with.conc_lagged[i]);
    EXPECT_EQ(a.particles.viscous_rate[i][0], with.viscous_rate[i][0]);
  }
  ASSERT_TRUE(a.particles.viscous_guess);
  ASSERT_TRUE(a.particles.lagged_rheology);

  ASSERT_TRUE(a.particles.wall_geometry);
  EXPECT_EQ(a.particles.normal[2][1], 1.0);

  Particles without = sample(20);
  without.keep_lagged_sps(false);
  without.keep_background(false);
  without.keep_wall_geometry(false);
  without.keep_lagged_rheology(false);
  without.keep_viscous_guess(false);
  EXPECT_EQ(without.sps_lagged.capacity(), 0u);
  EXPECT_EQ(without.shear_lagged.capacity(), 0u);
  EXPECT_EQ(without.p_background.capacity(), 0u);
  EXPECT_EQ(without.normal.capacity(), 0u);
  EXPECT_EQ(without.spacing.capacity(), 0u);
  EXPECT_EQ(without.background_pressure(7), 0.0);
  const std::string bytes = checkpoint_bytes(without, state());
  // each left-out field: its length and its data
  EXPECT_EQ(checkpoint_bytes(with, state()).size(),
            bytes.size() + 8 * 8 +
                20 * (sizeof(SymTensor) + sizeof(double) + 2 * sizeof(Vec) + 4 * sizeof(double)));
  const Checkpoint b = parse_checkpoint(bytes, "mem");
  EXPECT_FALSE(b.particles.lagged_sps);
  EXPECT_FALSE(b.particles.background);
  EXPECT_FALSE(b.particles.wall_geometry);
  EXPECT_FALSE(b.particles.lagged_rheology);
  EXPECT_FALSE(b.particles.viscous_guess);
  EXPECT_TRUE(b.particles.viscous_rate.empty());
  EXPECT_TRUE(b.particles.conc_lagged.empty());
  EXPECT_TRUE(b.particles.sps_lagged.empty());
  EXPECT_TRUE(b.particles.p_background.empty());
  EXPECT_TRUE(b.particles.normal.empty());
  EXPECT_TRUE(b.particles.wall_dist.empty());
  EXPECT_EQ(b.particles.size(), without.size());
  EXPECT_EQ(b.particles.pos0[3][0], 5.0);  // the fields after the flag are read in their places
}

// A format-3 file (written before the wall geometry became optional: it always holds it, and its
// flags have no geometry bit) is still read, with the geometry.
TEST(Checkpoint, ReadsFormat3WithItsWallGeometry) {
  Particles p = sample(12);
  p.keep_lagged_sps(false);
  p.keep_lagged_rheology(false);
  p.keep_viscous_guess(false);
  std::string b = checkpoint_bytes(p, state());
  // the format-3 bytes: the version field 3, the flag byte without the geometry bit, no list
  // flag (format 5's last byte before the checksum) (the flag byte sits after the header and run
  // state, which a file without particles shows: it ends with the flags, one (length) u64 per
  // field, the list flag and the checksum)
  Particles none;
  none.keep_lagged_sps(false);
  none.keep_lagged_rheology(false);
  none.keep_viscous_guess(false);
  const std::size_t fields = 17;  // the state fields of p (lagged fields left out)
  const std::size_t flag_at = checkpoint_bytes(none, state()).size() - 8 - 1 - fields * 8 - 1;
  ASSERT_EQ(static_cast<std::uint8_t>(b[flag_at]), 2u | 4u);  // background and wall geometry
  ASSERT_EQ(b[b.size() - 9], 0);                              // no list positions in this state
  b.erase(b.size() - 9, 1);
  const std::uint32_t v3 = 3;
  std::memcpy(b.data() + 8, &v3, sizeof v3);
  b[flag_at] = 2;
  const std::uint64_t sum = fnv1a64(b.data(), b.size() - 8);
  std::memcpy(b.data() + b.size() - 8, &sum, sizeof sum);
  const Checkpoint c = parse_checkpoint(b, "mem");
  EXPECT_TRUE(c.particles.wall_geometry);
  ASSERT_EQ(c.particles.normal.size(), p.size());
  EXPECT_EQ(c.particles.normal[2][1], 1.0);
  EXPECT_EQ(c.particles.pos0[3][0], 5.0);
  // and a format-3 file cannot carry the format-4 geometry bit
  b[flag_at] = 2 | 4;
  const std::uint64_t sum4 = fnv1a64(b.data(), b.size() - 8);
  std::memcpy(b.data() + b.size() - 8, &sum4, sizeof sum4);
  EXPECT_THROW(parse_checkpoint(b, "mem"), CheckpointError);
}

TEST(Checkpoint, EveryFlippedByteIsDetected) {
  const std::string b = checkpoint_bytes(sample(5), state());
  for (std::size_t k = 0; k < b.size(); ++k) {
    std::string d = b;
    d[k] = static_cast<char>(d[k] ^ 0x10);
    EXPECT_THROW(parse_checkpoint(d, "mem"), CheckpointError) << "byte " << k;
  }
}

TEST(Checkpoint, TruncatedOrForeignFilesAreRefused) {
  const std::string b = checkpoint_bytes(sample(5), state());
  for (std::size_t len :
       {std::size_t{0}, std::size_t{7}, std::size_t{20}, b.size() / 2, b.size() - 1})
    EXPECT_THROW(parse_checkpoint(b.substr(0, len), "mem"), CheckpointError) << len;
  EXPECT_THROW(parse_checkpoint(std::string(200, 'x'), "mem"), CheckpointError);
  EXPECT_THROW(read_checkpoint("/nonexistent/ckpt.bin"), CheckpointError);
}
