#include "analysis/observables.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/pair_loop.hpp"

namespace sedsph {

namespace {
// Each particle's fluid neighbours, counted from both sides of each pair: through the pair
// loop's lanes where it can (a lanes-only case builds lists for its walls only), else through the
// lists. The counts are kept as doubles (exact) and handed out as 16-bit values (saturating).
struct CountPass {
  const Particles& p;
  std::vector<std::uint16_t>& out;
  static constexpr bool kLanes = true;
  template <class S>
  struct AccT {
    S n = 0;
  };
  using Acc = AccT<double>;
  struct Side {
    std::size_t i;
    bool fluid;
  };
  struct Local {};
  using LaneLocal = Local;
  bool lanes() const { return true; }
  bool lanes_for(std::size_t i) const { return p.kind[i] == Kind::Fluid; }
  bool wants(std::size_t) const { return true; }
  Acc begin(std::size_t) const { return {}; }
  Side context(std::size_t i) const { return {i, p.kind[i] == Kind::Fluid}; }
  template <class A, class F>
  static void for_each_field(A& a, F&& f) {
    f(a.n);
  }
  const std::uint8_t* lane_view() const {
    return reinterpret_cast<const std::uint8_t*>(p.kind.data());
  }
  void pair_both(const Side& si, const Neighbour& nb, Acc& ai, Local&, Acc& aj) const {
    ai.n += p.kind[nb.j] == Kind::Fluid;
    aj.n += si.fluid;
  }
  void finish(const Side&, const Local&) const {}
  void merge(Local&, const LaneLocal&) const {}
  LaneMask pair_lanes(const std::uint8_t* kind, const Side& si, LaneNeighbour& nb, AccT<Lanes>& ai,
                      LaneLocal&, AccT<Lanes>& aj) const {
    stdx::where(nb.in && lanes_equal(kind, nb.k, nb.count, static_cast<std::uint8_t>(Kind::Fluid)),
                ai.n) += 1.0;
    if (si.fluid) stdx::where(nb.in, aj.n) += 1.0;
    return LaneMask(false);
  }
  void end(std::size_t i, Acc& a) const {
    out[i] = static_cast<std::uint16_t>(std::min(a.n, 65535.0));
  }
};
}  // namespace

std::vector<std::uint16_t> fluid_neighbour_counts(const Simulation& sim) {
  std::vector<std::uint16_t> out(sim.particles().size(), 0);
  for_each_pair(OpenMPPolicy{}, sim.neighbours(), sim.particles().pos, NoKernel{},
                CountPass{sim.particles(), out});
  return out;
}

ParticleFilter any_fluid() {
  return [](const Particles& p, std::size_t i) { return p.kind[i] == Kind::Fluid; };
}
ParticleFilter phase_is(int phase) {
  return [phase](const Particles& p, std::size_t i) {
    return p.kind[i] == Kind::Fluid && p.phase[i] == phase;
  };
}
ParticleFilter phase_slower_than(int phase, double speed) {
  return [phase, speed](const Particles& p, std::size_t i) {
    return p.kind[i] == Kind::Fluid && p.phase[i] == phase && norm(p.vel[i]) < speed;
  };
}

double front_position(const Simulation& sim, const ParticleFilter& f) {
  const auto counts = fluid_neighbour_counts(sim);
  const Particles& p = sim.particles();
  const double need = sim.config().front_threshold_neighbours;
  double xf = NAN;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (f(p, i) && counts[i] >= need && !(p.pos[i][0] <= xf)) xf = p.pos[i][0];
  return xf + 0.5 * sim.config().dx;
}

namespace {
// Bins of width dx aligned with the initial lattice (its columns at the bin centres), so that a
// lattice column never straddles two bins; NaN where empty.
Profile empty_profile(const Config& c) {
  Profile prof;
  prof.bin = c.dx;
  const double lattice = c.blocks.empty() ? c.domain.min[0] : c.blocks.front().min[0];
  prof.x0 = lattice - std::ceil((lattice - c.domain.min[0]) / c.dx) * c.dx;
  const auto nb = static_cast<std::size_t>(std::ceil((c.domain.max[0] - prof.x0) / c.dx));
  prof.top.assign(nb, NAN);
  return prof;
}
}  // namespace

Profile surface_profile(const Simulation& sim, const ParticleFilter& f) {
  return surface_profile(sim, f, fluid_neighbour_counts(sim));
}

Profile surface_profile(const Simulation& sim, const ParticleFilter& f,
                        const std::vector<std::uint16_t>& counts) {
  const Particles& p = sim.particles();
  const Config& c = sim.config();
  Profile prof = empty_profile(c);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!f(p, i) || counts[i] < c.front_threshold_neighbours) continue;
    const auto k = static_cast<std::size_t>((p.pos[i][0] - prof.x0) / prof.bin);
    if (k >= prof.top.size()) continue;
    const double z = p.pos[i][1] + 0.5 * c.dx;
    if (!(z <= prof.top[k])) prof.top[k] = z;
  }
  return prof;
}

Profile base_value_profile(const Simulation& sim, const ParticleFilter& f,
                           const std::vector<double>& value) {
  const Particles& p = sim.particles();
  Profile prof = empty_profile(sim.config());
  std::vector<double> lowest(prof.top.size(), HUGE_VAL);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!f(p, i)) continue;
    const auto k = static_cast<std::size_t>((p.pos[i][0] - prof.x0) / prof.bin);
    if (k >= prof.top.size() || !(p.pos[i][1] < lowest[k])) continue;
    lowest[k] = p.pos[i][1];
    prof.top[k] = value[i];
  }
  return prof;
}

Profile mean_value_profile(const Simulation& sim, const ParticleFilter& f,
                           const std::vector<double>& value) {
  const Particles& p = sim.particles();
  Profile prof = empty_profile(sim.config());
  std::vector<double> sum(prof.top.size(), 0.0);
  std::vector<std::size_t> count(prof.top.size(), 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!f(p, i)) continue;
    const auto k = static_cast<std::size_t>((p.pos[i][0] - prof.x0) / prof.bin);
    if (k >= prof.top.size()) continue;
    sum[k] += value[i];
    ++count[k];
  }
  for (std::size_t k = 0; k < prof.top.size(); ++k)
    if (count[k]) prof.top[k] = sum[k] / static_cast<double>(count[k]);
  return prof;
}

}  // namespace sedsph
