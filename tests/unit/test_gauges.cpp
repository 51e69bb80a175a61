// Point gauges: the Shepard interpolation over the fluid neighbours. In the hydrostatic start of
// cases/hydrostatic_tank.toml the pressure is a function of z alone, nearly linear (the weight of
// the compressed column above): away from the free surface and the walls the interpolation gives
// the particles' own field (their rows' pressure, linear between rows) to 1e-3; above the water
// a point is dry.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/gauges.hpp"
#include "io/case_file.hpp"

using namespace sedsph;

TEST(Gauges, PointInterpolatesTheHydrostaticStart) {
  const Config cfg = load_case(std::string(SEDSPH_CASES_DIR) + "/hydrostatic_tank.toml");
  Simulation sim(cfg);
  const Particles& p = sim.particles();
  // the rows' pressure near x = 0.5 (the lattice's rows z_k = 0.01 k)
  auto row_pressure = [&](double zk) {
    double s = 0;
    int n = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.is_fluid(i) && std::fabs(p.pos[i][1] - zk) < 1e-6 &&
          std::fabs(p.pos[i][0] - 0.5) < 0.1) {
        s += p.press[i];
        ++n;
      }
    return s / n;
  };
  for (double z : {0.05, 0.1234, 0.25, 0.375}) {
    PointValues v;
    ASSERT_TRUE(interpolate_point(sim, Vec{{0.5, z}}, v)) << "z = " << z;
    EXPECT_NEAR(v.kernel_sum, 1.0, 0.01) << "z = " << z;
    const double z0 = 0.01 * std::floor(z / 0.01);
    const double p0 = row_pressure(z0), p1 = row_pressure(z0 + 0.01);
    const double want = p0 + (p1 - p0) * (z - z0) / 0.01;
    EXPECT_NEAR(v.pressure, want, 1e-3 * want) << "z = " << z;
    EXPECT_EQ(v.u, 0.0);
    EXPECT_EQ(v.w, 0.0);
  }
  PointValues v;
  EXPECT_FALSE(interpolate_point(sim, Vec{{0.5, 0.6}}, v));  // in the air above the water
  EXPECT_LT(v.kernel_sum, 0.5);
}

// A line gauge's surface: where the fluid's kernel sum falls to 1/2 on the line, within dx/2 of
// the water's face (the top row + dx/2) in the hydrostatic start; none beyond the tank's walls.
TEST(Gauges, LineFindsTheStillSurface) {
  const Config cfg = load_case(std::string(SEDSPH_CASES_DIR) + "/hydrostatic_tank.toml");
  Simulation sim(cfg);
  for (double x : {0.2, 0.5, 0.777}) {
    const double z = surface_on_line(sim, x, -1);
    std::printf("x = %g: surface at %.5f m (the face 0.505 m)\n", x, z);
    EXPECT_NEAR(z, 0.505, 0.5 * cfg.dx) << "x = " << x;
    EXPECT_EQ(z, surface_on_line(sim, x, 0));  // (its one phase)
  }
  EXPECT_TRUE(std::isnan(surface_on_line(sim, 1.09, -1)));
}
