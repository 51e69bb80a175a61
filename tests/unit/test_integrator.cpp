// The time integrators converge at their orders in the step: the symplectic step and the leapfrog
// (MODEL.md M-40, M-52) at second order, DualSPHysics's Verlet (M-53) at first (its forward-Euler
// steps). A free patch of water falls from its hydrostatic start, its pressure released in
// acoustic waves; the positions at T from CFL 0.4, 0.2 and 0.1 against those from CFL 0.025,
// each run's overshoot of T taken back by its particles' velocities and accelerations (a
// third-order remainder).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <utility>

#include "io/case_file.hpp"
#include "solver/simulation.hpp"

using namespace sedsph;

namespace {
constexpr double kEnd = 0.04;

std::map<std::uint32_t, Vec> positions_at_end(const std::string& integrator, double cfl) {
  Config cfg = parse_case(R"(
[run]
end_time = 0.04
output_interval = 0.04
[domain]
min = [-0.2, -0.2]
max = [0.4, 0.4]
[numerics]
dx = 0.01
kernel = "wendland_c2"
h_factor = 2.0
sound_speed = 10.0
artificial_viscosity = 0.01
[[phase]]
name = "water"
rho0 = 1000.0
nu = 1.0e-6
[[fluid]]
phase = "water"
min = [0.0, 0.0]
max = [0.1, 0.1]
)",
                          "patch.toml");
  cfg.integrator = integrator == "leapfrog" ? Integrator::Leapfrog
                   : integrator == "verlet" ? Integrator::Verlet
                                            : Integrator::Symplectic;
  cfg.cfl = cfl;
  Simulation sim(cfg);
  sim.set_serial(true);
  while (sim.time() < kEnd) sim.step();
  const double back = sim.time() - kEnd;
  const Particles& p = sim.particles();
  std::map<std::uint32_t, Vec> out;
  for (std::size_t i = 0; i < p.size(); ++i)
    out[p.id[i]] = p.pos[i] - p.vel[i] * back + p.acc[i] * (0.5 * back * back);
  return out;
}

double largest_difference(const std::map<std::uint32_t, Vec>& a,
                          const std::map<std::uint32_t, Vec>& b) {
  double e = 0;
  for (const auto& [id, x] : a) e = std::max(e, norm(x - b.at(id)));
  return e;
}
}  // namespace

TEST(Integrators, EachConvergesAtItsOrderInTheStep) {
  // (Verlet measures 2.4 and 1.6 here: its Euler steps, one in 40, make it first order as the
  // step shrinks)
  for (const auto& [integrator, order] :
       {std::pair{"symplectic", 2.0}, std::pair{"leapfrog", 2.0}, std::pair{"verlet", 1.0}}) {
    const auto reference = positions_at_end(integrator, 0.025);
    double e[3];
    const double cfl[3] = {0.4, 0.2, 0.1};
    for (int k = 0; k < 3; ++k)
      e[k] = largest_difference(positions_at_end(integrator, cfl[k]), reference);
    // observed orders (the reference's own error is 1/16 of the CFL 0.1 one's at second order)
    const double order1 = std::log2(e[0] / e[1]), order2 = std::log2(e[1] / e[2]);
    EXPECT_GT(order1, order - 0.3)
        << integrator << ": errors " << e[0] << ", " << e[1] << ", " << e[2];
    EXPECT_GT(order2, order - 0.3)
        << integrator << ": errors " << e[0] << ", " << e[1] << ", " << e[2];
  }
}
