// Forces on named walls (forces.csv): a water column at rest in a tank whose floor and side walls
// are three named walls, for each wall method.
//  - Newton's third law: the loads on the walls are the reactions of the fluid's momentum terms,
//    so their sum plus sum_i m_i (a_i - g) over the fluid (whose own pairs cancel) is zero to
//    round-off, in every evaluation.
//  - At rest the floor carries the water's weight: its mean over the second half of 0.5 s
//    (through the acoustic oscillation that the start leaves) within 1 % of the weight (the
//    issue's criterion), and its moment about the floor's left end is the weight times the arm
//    of the water's centre, within 1 %. (The side walls' thrust is printed, not asserted: near
//    the corners the floor's particles take part of it, about 4 % at this dx.)
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/wall_loads.hpp"
#include "io/case_file.hpp"

using namespace sedsph;

namespace {
constexpr double kDepth = 0.2, kWidth = 0.4, kG = 9.81, kRho0 = 1000.0;

Config tank(const std::string& method) {
  const std::string t = R"(
[run]
end_time = 0.5
output_interval = 0.1
[domain]
min = [-0.1, -0.1]
max = [0.5, 0.4]
[numerics]
dx = 0.02
cfl = 0.2
continuity = "grenier"
artificial_viscosity = 0.1
density_diffusion = "fourtakas"
start_mass = "compressed"
[boundary]
method = ")" + method + R"("
[[phase]]
name = "water"
rho0 = 1000.0
nu = 1.0e-6
[[fluid]]
phase = "water"
min = [0.01, 0.01]
max = [0.41, 0.21]
[[wall]]
name = "left"
points = [[0.0, 0.3], [0.0, 0.02]]
layers = 3
[[wall]]
name = "floor"
moment_about = [0.01, 0.0]
points = [[-0.04, 0.0], [0.46, 0.0]]
layers = 3
[[wall]]
name = "right"
points = [[0.42, 0.02], [0.42, 0.3]]
layers = 3
)";
  return parse_case(t, "tank.toml");
}

// |sum of the walls' loads + sum_i m_i (a_i - g)| over the weight
double third_law_residual(const Simulation& sim, double weight) {
  const Particles& p = sim.particles();
  Vec sum;
  for (const auto& wall : wall_loads(sim)) sum += wall[0].force;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i)) sum += (p.acc[i] - sim.config().gravity) * p.mass[i];
  return norm(sum) / weight;
}
}  // namespace

TEST(WallLoads, ColumnAtRestCarriesItsWeightAndNewtonsThirdLawHolds) {
  for (const std::string method : {"dynamic", "extrapolated", "repulsive"}) {
    Simulation sim(tank(method));
    const Particles& p = sim.particles();
    double mass = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.is_fluid(i)) mass += p.mass[i];
    const double weight = mass * kG, thrust = 0.5 * kRho0 * kG * kDepth * kDepth;
    double floor_fz = 0, left_fx = 0, right_fx = 0, floor_m = 0, worst = 0;
    int n = 0;
    while (sim.time() < 0.5) {
      sim.step();
      worst = std::max(worst, third_law_residual(sim, weight));
      if (sim.time() < 0.25) continue;
      const auto loads = wall_loads(sim);  // left, floor, right, in the case's order
      left_fx += loads[0][0].force[0];
      floor_fz += loads[1][0].force[1];
      floor_m += loads[1][0].moment;
      right_fx += loads[2][0].force[0];
      ++n;
    }
    floor_fz /= n, left_fx /= n, right_fx /= n, floor_m /= n;
    std::printf(
        "%s: floor %.4f of the weight, its moment %.4f of 0.2 W; side walls %.4f and "
        "%.4f of the thrust; third law residual %.1e of the weight\n",
        method.c_str(), -floor_fz / weight, -floor_m / (0.5 * kWidth * weight), -left_fx / thrust,
        right_fx / thrust, worst);
    EXPECT_LT(worst, 1e-12) << method;
    EXPECT_NEAR(-floor_fz, weight, 0.01 * weight) << method;  // (the fluid pushes down)
    // the water's centre at x = 0.21, 0.2 from (0.01, 0): M = (x - 0.01) Fz = -0.2 W
    EXPECT_NEAR(floor_m, -0.5 * kWidth * weight, 0.01 * 0.5 * kWidth * weight) << method;
  }
}
