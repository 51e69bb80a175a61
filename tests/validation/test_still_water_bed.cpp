// Still water over a saturated sand bed (cases/still_water_bed.toml) at dx = 0.01 m for 2 s:
// the bed surface moves by less than dx/2 everywhere, no sand particle rises into the water, and
// the floor carries the weight of the water and the saturated sand above it (within 3 %).
#include <gtest/gtest.h>

#include <map>

#include "validation/validation_util.hpp"

using namespace sedsph;

namespace {
constexpr double kDx = 0.01;
// Top of the sand on bins of width 2 dx (every bin holds at least one column of the lattice).
std::map<long, double> bed_top(const Particles& p) {
  std::map<long, double> top;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fluid(i) || p.phase[i] != 1) continue;
    const long b = std::lround(std::floor(p.pos[i][0] / (2 * kDx)));
    auto [it, fresh] = top.try_emplace(b, p.pos[i][1]);
    if (!fresh) it->second = std::max(it->second, p.pos[i][1]);
  }
  return top;
}
}  // namespace

TEST(StillWaterBed, BedStaysPutAndFloorCarriesTheWeight) {
  Config cfg = validation::load(
      "still_water_bed.toml",
      {"numerics.dx=0.01", "fluid.0.min=[0.005,0.005]", "fluid.0.max=[0.495,0.105]",
       "fluid.1.min=[0.005,0.105]", "fluid.1.max=[0.495,0.355]"});
  ASSERT_EQ(cfg.phases[1].name, "sand");
  const double rho_w = cfg.phases[0].rho0, rho_s = cfg.phases[1].rho0, g = cfg.g();
  Simulation sim(cfg);
  const auto top0 = bed_top(sim.particles());
  double z_bed = -1, z_water = -1;  // initial bed top and water surface (top particle + dx/2)
  for (std::size_t i = 0; i < sim.particles().size(); ++i) {
    if (!sim.particles().is_fluid(i)) continue;
    double& z = sim.particles().phase[i] == 1 ? z_bed : z_water;
    z = std::max(z, sim.particles().pos[i][1] + 0.5 * kDx);
  }
  double worst_move = 0, highest_sand = 0, next_check = 0.1;
  double p_sum = 0, z_sum = 0;
  long samples = 0;
  validation::run_until(sim, 2.0, [&](const Simulation& s) {
    const Particles& p = s.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.is_fluid(i) && p.phase[i] == 1)
        highest_sand = std::max(highest_sand, p.pos[i][1] + 0.5 * kDx);
    if (s.time() >= next_check) {
      next_check += 0.1;
      for (const auto& [b, z] : bed_top(p))
        worst_move = std::max(worst_move, std::fabs(z - top0.at(b)));
    }
    if (s.time() > 1.5) {  // floor pressure: bottom sand layer away from the side walls, last 0.5 s
      for (std::size_t i = 0; i < p.size(); ++i)
        if (p.is_fluid(i) && p.phase[i] == 1 && p.pos[i][1] < 1.5 * kDx && p.pos[i][0] > 0.1 &&
            p.pos[i][0] < 0.4) {
          p_sum += p.press[i];
          z_sum += p.pos[i][1];
          ++samples;
        }
    }
  });
  ASSERT_GT(samples, 0);
  const double p_floor = p_sum / samples, z_floor = z_sum / samples;
  const double weight = rho_w * g * (z_water - z_bed) + rho_s * g * (z_bed - z_floor);
  EXPECT_LT(worst_move, 0.5 * kDx) << "bed surface movement";
  EXPECT_LE(highest_sand, z_bed + 0.5 * kDx) << "a sand particle rose into the water";
  EXPECT_NEAR(p_floor, weight, 0.03 * weight) << "floor pressure";
  EXPECT_EQ(sim.escaped(), 0u);
  std::printf(
      "still water over sand, dx=%.3f, 2 s: largest bed-surface movement %.2f mm (dx/2 = %.1f mm), "
      "highest sand %.4f m (bed top %.4f m), floor pressure %.1f Pa vs weight %.1f Pa (%+.2f %%)\n",
      kDx, 1e3 * worst_move, 0.5e3 * kDx, highest_sand, z_bed, p_floor, weight,
      100 * (p_floor / weight - 1));
}
