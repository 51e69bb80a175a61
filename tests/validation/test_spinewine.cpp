// Dam break over a movable bed (cases/spinewine_dambreak.toml) at the coarse dx = 0.02 m, to
// t = 1.25 s (issue #4, item 6), and its fixed-bed limit (item 3).
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "analysis/observables.hpp"
#include "validation/validation_util.hpp"

using namespace sedsph;

namespace {
constexpr double kDx = 0.02;
const std::vector<std::string> kCoarse = {"numerics.dx=0.02", "fluid.0.min=[0.01,0.01]",
                                          "fluid.0.max=[5.99,0.11]", "fluid.1.min=[0.01,0.11]",
                                          "fluid.1.max=[3.01,0.46]"};

std::vector<double> phase_mass(const Particles& p, std::size_t nphase) {
  std::vector<double> m(nphase, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i)) m[p.phase[i]] += p.mass[i];
  return m;
}
// Fluid particles outside the flume (walls at x = 0 and 6 m, floor at z = 0).
std::size_t outside_flume(const Particles& p) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i) && (p.pos[i][0] < 0.0 || p.pos[i][0] > 6.0 || p.pos[i][1] < 0.0)) ++n;
  return n;
}
}  // namespace

TEST(Spinewine, CoarseRunConservesMassKeepsSandUnderWaterAndStaysFinite) {
  Config cfg = validation::load("spinewine_dambreak.toml", kCoarse);
  Simulation sim(cfg);
  const auto m0 = phase_mass(sim.particles(), cfg.phases.size());
  std::size_t outside = 0;
  double worst_above = -HUGE_VAL, next_check = 0.05;
  validation::run_until(sim, cfg.end_time, [&](const Simulation& s) {  // step() throws on NaN
    outside += outside_flume(s.particles());
    if (s.time() < next_check) return;
    next_check += 0.05;
    // sand above the local water surface (wet bins only)
    const Profile water = surface_profile(s, phase_is(0));
    const Particles& p = s.particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!p.is_fluid(i) || p.phase[i] != 1) continue;
      const auto k = static_cast<std::size_t>((p.pos[i][0] - water.x0) / water.bin);
      if (k < water.top.size() && std::isfinite(water.top[k]))
        worst_above = std::max(worst_above, p.pos[i][1] - water.top[k]);
    }
  });
  const auto m1 = phase_mass(sim.particles(), cfg.phases.size());
  for (std::size_t k = 0; k < m0.size(); ++k)
    EXPECT_NEAR(m1[k], m0[k], 1e-12 * m0[k]) << cfg.phases[k].name;
  EXPECT_EQ(sim.escaped(), 0u);
  EXPECT_EQ(outside, 0u) << "particle-steps outside the flume";
  EXPECT_LE(worst_above, 2 * kDx) << "sand above the water surface";
  std::printf(
      "spinewine dx=%.3f to t=%.2f s: %ld steps, mass change water %.1e sand %.1e, "
      "highest sand above the water surface %+.4f m (limit 2 dx = %.3f m)\n",
      kDx, sim.time(), sim.step_count(), m1[0] / m0[0] - 1, m1[1] / m0[1] - 1, worst_above,
      2 * kDx);
}

// Fixed bed: the water surface against Ritter's frictionless shallow-water solution over the bed.
// Ritter is an upper bound for the front (no friction, no vertical acceleration); the surface
// must stay close to it (RSM <= 0.1; the paper's RSM against the experiment is 0.04-0.05).
TEST(Spinewine, FixedBedFollowsRitter) {
  auto over = kCoarse;
  over.push_back("phase.1.frozen=true");
  Config cfg = validation::load("spinewine_dambreak.toml", over);
  Simulation sim(cfg);
  const Particles& p0 = sim.particles();
  double z_bed = -1, z_water = -1;
  std::vector<std::pair<std::uint32_t, Vec>> sand0;
  for (std::size_t i = 0; i < p0.size(); ++i) {
    if (!p0.is_fluid(i)) continue;
    double& z = p0.phase[i] == 1 ? z_bed : z_water;
    z = std::max(z, p0.pos[i][1] + 0.5 * kDx);
    if (p0.phase[i] == 1) sand0.push_back({p0.id[i], p0.pos[i]});
  }
  const double h0 = z_water - z_bed, x0 = 3.0, c = std::sqrt(cfg.g() * h0);
  for (double t : {0.25, 0.5, 0.75, 1.0}) {
    validation::run_until(sim, t);
    const Profile w = surface_profile(sim, phase_is(0));
    double num = 0, den = 0, front = -HUGE_VAL;
    for (std::size_t k = 0; k < w.top.size(); ++k) {
      const double x = w.x(k);
      if (x < 0 || x > 6) continue;
      if (std::isfinite(w.top[k])) front = std::max(front, x + 0.5 * w.bin);
      const double xi = (x - x0) / sim.time();
      const double href = xi < -c      ? h0
                          : xi > 2 * c ? 0.0
                                       : 4.0 / (9.0 * cfg.g()) * std::pow(c - xi / 2, 2);
      if (href <= 0 || !std::isfinite(w.top[k])) continue;
      num += std::pow(w.top[k] - (z_bed + href), 2);
      den += std::pow(z_bed + href, 2);
    }
    const double rsm = std::sqrt(num / den), ritter_front = x0 + 2 * c * sim.time();
    std::printf(
        "fixed bed dx=%.3f t=%.2f s: RSM water surface vs Ritter %.4f, front %.3f m (Ritter %.3f "
        "m)\n",
        kDx, sim.time(), rsm, front, ritter_front);
    EXPECT_LE(rsm, 0.1) << "t = " << t;
    EXPECT_LE(front, ritter_front + 2 * kDx) << "t = " << t;
  }
  // frozen sand does not move at all
  const Particles& p = sim.particles();
  std::map<std::uint32_t, Vec> now;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i) && p.phase[i] == 1) now[p.id[i]] = p.pos[i];
  double moved = 0;
  for (const auto& [id, x] : sand0) moved = std::max(moved, norm(now.at(id) - x));
  EXPECT_EQ(moved, 0.0);
}
