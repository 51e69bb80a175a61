// physics.body_force_phases: the body force drives the phases named and no other. Weightless and
// at rest at the reference density, every other term of the momentum equation is exactly zero, so
// a driven particle's acceleration is the body force and an undriven one's is zero.
#include <gtest/gtest.h>

#include "io/case_file.hpp"
#include "solver/simulation.hpp"

using namespace sedsph;

namespace {
Config side_by_side(const std::string& driven) {
  std::string t = R"(
[run]
end_time = 1.0
output_interval = 0.1
[domain]
min = [-0.5, -0.5]
max = [1.5, 1.5]
[physics]
gravity = [0.0, 0.0]
body_force = [0.5, -0.25]
)" + driven + R"(
[numerics]
dx = 0.05
sound_speed = 10.0
[[phase]]
name = "water"
rho0 = 1000.0
nu = 1e-3
[[phase]]
name = "sand"
rheology = "hbp"
rho0 = 1900.0
mu0 = 0.5
friction_angle = 30.0
[[fluid]]
phase = "water"
min = [0.0, 0.0]
max = [0.5, 0.5]
[[fluid]]
phase = "sand"
min = [0.5, 0.0]
max = [1.0, 0.5]
)";
  return parse_case(t, "side_by_side.toml");
}
}  // namespace

TEST(BodyForce, DrivesTheNamedPhasesOnly) {
  for (const std::string& list : {std::string("body_force_phases = [\"water\"]"), std::string()}) {
    Simulation sim(side_by_side(list));
    const Particles& p = sim.particles();
    std::size_t water = 0, sand = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!p.is_fluid(i)) continue;
      const bool driven = list.empty() || p.phase[i] == 0;
      const Vec want = driven ? Vec{{0.5, -0.25}} : Vec{};
      EXPECT_EQ(p.acc[i][0], want[0]) << "particle " << i << " of phase " << int(p.phase[i]);
      EXPECT_EQ(p.acc[i][1], want[1]) << "particle " << i << " of phase " << int(p.phase[i]);
      (p.phase[i] == 0 ? water : sand)++;
    }
    EXPECT_GT(water, 0u);
    EXPECT_GT(sand, 0u);
  }
}

TEST(BodyForce, UnknownOrRepeatedPhaseIsACaseError) {
  EXPECT_THROW(side_by_side("body_force_phases = [\"mud\"]"), CaseError);
  EXPECT_THROW(side_by_side("body_force_phases = [\"water\", \"water\"]"), CaseError);
  EXPECT_THROW(side_by_side("body_force_phases = []"), CaseError);
}
