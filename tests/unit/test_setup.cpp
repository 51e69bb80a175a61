// The hydrostatic start (MODEL.md §7): each particle starts at the weight of the fluid above it.
#include <gtest/gtest.h>

#include <cmath>

#include "io/case_file.hpp"
#include "solver/setup.hpp"

using namespace sedsph;

namespace {
// A 10 x 8 block whose lattice columns sit at x = k dx exactly (the block starts at dx/2), so
// that x/dx is an integer up to round-off; walls along the floor and the sides.
Config tank(const std::string& boundary, const std::string& start_mass = "rest") {
  const std::string text = R"([run]
end_time = 1.0
output_interval = 0.1
[domain]
min = [-0.1, -0.1]
max = [0.3, 0.3]
[numerics]
dx = 0.01
sound_speed = 20.0
start_mass = ")" + start_mass +
                           R"("
[boundary]
method = ")" + boundary + R"("
[[phase]]
name = "water"
rho0 = 1000.0
[[fluid]]
phase = "water"
min = [0.005, 0.005]
max = [0.105, 0.085]
[[wall]]
points = [[0.0, 0.2], [0.0, 0.0], [0.11, 0.0], [0.11, 0.2]]
layers = 3
)";
  return parse_case(text, "tank.toml");
}
}  // namespace

TEST(HydrostaticStart, EveryFluidParticleStartsAtTheWeightAboveIt) {
  const Config cfg = tank("repulsive");
  const std::vector<TaitEOS> eos{TaitEOS(1000.0, 20.0)};
  const Particles p = create_particles(cfg, eos);
  const double g = 9.81, dx = 0.01, top = 0.08;  // the top row's height
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fluid(i)) continue;
    ++n;
    const double rows_above = std::round((top - p.pos[i][1]) / dx);
    const double expected = 1000.0 * g * dx * (rows_above + 0.5);  // half its own layer
    EXPECT_NEAR(eos[0].pressure(p.rho[i], 0.0), expected, 1e-9 * expected)
        << "particle at " << p.pos[i][0] << ", " << p.pos[i][1];
    EXPECT_EQ(p.mass[i], 1000.0 * dx * dx);  // MODEL.md §1's rest mass
  }
  EXPECT_EQ(n, 80u);
}

namespace {
// g dx times the sum of the densities of the fluid particles of the column at x above z (a
// column: |x_j - x| < dx/2), plus half of the particle's own at z if given.
double weight_above(const Particles& p, double x, double z, double dx) {
  double w = 0;
  for (std::size_t j = 0; j < p.size(); ++j)
    if (p.is_fluid(j) && std::fabs(p.pos[j][0] - x) < 0.5 * dx && p.pos[j][1] > z + 1e-12)
      w += p.rho[j];
  return 9.81 * dx * w;
}
}  // namespace

// numerics.start_mass = "compressed": each fluid particle starts at the weight of the fluid above
// it with the fluid's compressed densities (to second order in the compression P/(rho c^2),
// 0.2 % at this column's floor: the rest-density weight is off by half of it), and its mass is
// its density times its lattice cell (the rest start keeps rho0 dx^2, tests above).
TEST(HydrostaticStart, CompressedStartWeighsTheCompressedFluidAndGivesEachParticleItsCellsMass) {
  const Config cfg = tank("repulsive", "compressed");
  const std::vector<TaitEOS> eos{TaitEOS(1000.0, 20.0)};
  const Particles p = create_particles(cfg, eos);
  const double dx = 0.01;
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fluid(i)) continue;
    ++n;
    const double expected =
        weight_above(p, p.pos[i][0], p.pos[i][1], dx) + 0.5 * 9.81 * dx * p.rho[i];
    EXPECT_NEAR(eos[0].pressure(p.rho[i], 0.0), expected, 1e-5 * expected)
        << "particle at " << p.pos[i][0] << ", " << p.pos[i][1];
    EXPECT_NEAR(p.mass[i], p.rho[i] * dx * dx, 1e-12 * p.mass[i]);
    EXPECT_GT(p.rho[i], 1000.0);
  }
  EXPECT_EQ(n, 80u);
}

// Dynamic boundary particles start at the weight of the fluid above them, extended below the
// column's lowest particle at its density: rho0 with the rest start, the compressed densities
// (and m = rho dx^2) with the compressed start.
TEST(HydrostaticStart, DynamicBoundaryParticlesStartAtTheHydrostaticPressureOfTheirDepth) {
  for (const bool compressed : {false, true}) {
    const Config cfg = tank("dynamic", compressed ? "compressed" : "rest");
    const std::vector<TaitEOS> eos{TaitEOS(1000.0, 20.0)};
    const Particles p = create_particles(cfg, eos);
    const double g = 9.81, dx = 0.01, surface = 0.085,
                 bottom = 0.005;  // top row + dx/2; bottom row - dx/2
    std::size_t floor_particles = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.is_fluid(i)) continue;
      const double x = p.pos[i][0], z = p.pos[i][1];
      const double P = eos[0].pressure(p.rho[i], 0.0);
      if (z < 1e-9 && x > 0.0 &&
          x < 0.105) {  // floor under the fluid: the full column, extended below it
        ++floor_particles;
        if (!compressed) {
          EXPECT_NEAR(P, 1000.0 * g * (surface - z), 1e-9 * P)
              << "floor particle at " << x << ", " << z;
          continue;
        }
        double rho_low = 0;  // the density of the column's lowest particle
        for (std::size_t j = 0; j < p.size(); ++j)
          if (p.is_fluid(j) && std::fabs(p.pos[j][0] - x) < 0.5 * dx &&
              std::fabs(p.pos[j][1] - 0.01) < 1e-9)
            rho_low = p.rho[j];
        ASSERT_GT(rho_low, 1000.0) << "no fluid above the floor particle at " << x;
        const double expected = weight_above(p, x, z, dx) + rho_low * g * (bottom - z);
        EXPECT_NEAR(P, expected, 1e-5 * expected) << "floor particle at " << x << ", " << z;
        EXPECT_GT(P, 1000.0 * g * (surface - z));  // (the column's compressed weight)
        EXPECT_NEAR(p.mass[i], p.rho[i] * dx * dx, 1e-12 * p.mass[i]);
      }
      if (z > surface) {
        EXPECT_EQ(P, 0.0) << "wall particle above the water at " << x << ", " << z;
      }
      EXPECT_GE(P, 0.0);
    }
    EXPECT_GE(floor_particles, 30u);  // 3 layers under the 10 columns
  }
}

// [[fluid]] lattice = "staggered" (SPHysics2D's BCC start): rows s/2 apart, s = sqrt(2) dx,
// alternately at min_x + s/2 + i s and min_x + i s up to max (inclusive). A particle's column is
// s wide, both interleaved sub-columns, every particle of it weighing rho0 g dx^2/s: the pressure
// is rho0 g (H - z) with one surface H a quarter pitch above the top row, in every column.
TEST(HydrostaticStart, StaggeredLatticeHasItsRowsAndWeighsItsColumn) {
  const double dx = 0.02 / std::sqrt(2.0), s = 0.02, g = 9.81;
  Config cfg = tank("repulsive");
  cfg.dx = dx;
  cfg.blocks[0].min = Vec{{0.02, 0.0}};
  cfg.blocks[0].max = Vec{{0.1, 0.08}};
  cfg.blocks[0].lattice = Lattice::Staggered;
  const std::vector<TaitEOS> eos{TaitEOS(1000.0, 20.0)};
  const Particles p = create_particles(cfg, eos);
  std::size_t n = 0;
  double top = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i)) top = std::max(top, p.pos[i][1]);
  EXPECT_NEAR(top, 0.08, 1e-12);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fluid(i)) continue;
    ++n;
    const double x = p.pos[i][0], z = p.pos[i][1];
    const long row = std::lround(z / (0.5 * s)) - 1;  // 0, 1, ... from z = s/2
    EXPECT_NEAR(z, (row + 1) * 0.5 * s, 1e-12);
    const double offset = row % 2 == 0 ? 0.5 * s : 0.0;  // even rows at the cells' centres
    EXPECT_NEAR(std::remainder(x - 0.02 - offset, s), 0.0, 1e-12) << x << ", " << z;
    const double expected = 1000.0 * g * (top + 0.25 * s - z);
    EXPECT_NEAR(eos[0].pressure(p.rho[i], 0.0), expected, 1e-9 * expected) << x << ", " << z;
    EXPECT_EQ(p.mass[i], 1000.0 * dx * dx);  // the same particle density as the square lattice
  }
  // 8 rows: 4 of x = 0.03..0.09 (4 each) and 4 of x = 0.02..0.10 (5 each)
  EXPECT_EQ(n, 36u);
  EXPECT_GE(estimate_particles(cfg), n - 12);  // the estimate (a memory guard) is of that order
}
