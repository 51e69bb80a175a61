// Hydrostatic tank (cases/hydrostatic_tank.toml) at dx = 0.02 m: no fluid particle ever crosses
// a wall, and after 1 s of settling the pressure of every layer below the top three is within
// 2 % of rho0 g (H - z) (the criterion), averaged over the frames of 1-2 s (the tank
// keeps sloshing slightly: single frames carry its dynamic pressure), as tools/hydrostatic.py
// does for a run; the least-squares dP/dz is rho0 g within 2 % too.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "validation/validation_util.hpp"

using namespace sedsph;

TEST(Hydrostatic, PressureAgainstDepthAndNoWallCrossing) {
  const double dx = 0.02;
  Config cfg =
      validation::load("hydrostatic_tank.toml",
                       {"numerics.dx=0.02", "fluid.0.min=[0.01,0.01]", "fluid.0.max=[0.99,0.51]"});
  Simulation sim(cfg);
  std::size_t crossings = 0;
  auto count_crossings = [&](const Simulation& s) {
    const Particles& p = s.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.is_fluid(i) && (p.pos[i][0] < 0.0 || p.pos[i][0] > 1.0 || p.pos[i][1] < 0.0))
        ++crossings;
  };
  // Layers are lattice rows (z binned by round(z/dx)), each at the mean height of its particles;
  // only particles more than 0.1 m from the side walls count (the walls disturb their neighbours).
  struct Layer {
    double p = 0, z = 0;
    long n = 0;
  };
  std::map<long, Layer> layers;
  int frames = 0;
  for (double t = 1.0; t <= 2.0 + 1e-9; t += 0.05) {
    validation::run_until(sim, t, count_crossings);
    const Particles& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!p.is_fluid(i) || p.pos[i][0] < 0.1 || p.pos[i][0] > 0.9) continue;
      auto& l = layers[std::lround(p.pos[i][1] / dx)];
      l.p += p.press[i];
      l.z += p.pos[i][1];
      l.n += 1;
    }
    ++frames;
  }
  EXPECT_EQ(crossings, 0u);
  EXPECT_EQ(sim.escaped(), 0u);
  ASSERT_EQ(frames, 21);
  ASSERT_GT(layers.size(), 20u);
  const Layer& top = layers.rbegin()->second;
  const double H = top.z / top.n + 0.5 * dx;  // free surface: the top layer's mean height plus dx/2
  const double rho_g = 1000.0 * 9.81;
  double worst = 0, sz = 0, sp = 0, szz = 0, szp = 0;
  int below = 0, rank = 0;
  for (auto it = layers.rbegin(); it != layers.rend(); ++it, ++rank) {
    const double z = it->second.z / it->second.n, P = it->second.p / it->second.n;
    const double e = P / (rho_g * (H - z)) - 1.0;
    std::printf("  layer z = %.4f m: P = %.1f Pa, rho0 g (H - z) = %.1f Pa, %+.2f %%%s\n", z, P,
                rho_g * (H - z), 100 * e, rank < 3 ? "  (top three)" : "");
    if (rank < 3) continue;
    EXPECT_NEAR(P, rho_g * (H - z), 0.02 * rho_g * (H - z)) << "layer at z = " << z;
    worst = std::max(worst, std::fabs(e));
    sz += z;
    sp += P;
    szz += z * z;
    szp += z * P;
    ++below;
  }
  const double slope = (below * szp - sz * sp) / (below * szz - sz * sz);
  EXPECT_NEAR(-slope, rho_g, 0.02 * rho_g) << "dP/dz";
  std::printf(
      "hydrostatic dx=%.3f, frames of 1-2 s: dP/dz = %.1f Pa/m (rho0 g = %.1f), H = %.4f m, "
      "worst layer error below the top three layers = %.2f %%\n",
      dx, -slope, rho_g, H, 100 * worst);
}
