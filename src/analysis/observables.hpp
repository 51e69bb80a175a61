// Observables measured on a particle state: front position, free-surface and bed profiles.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "solver/simulation.hpp"

namespace sedsph {

// Number of fluid neighbours within the kernel support of every particle (at most 65535).
std::vector<std::uint16_t> fluid_neighbour_counts(const Simulation& sim);

// Which particles count for a profile or a front (a phase, a speed threshold, ...).
using ParticleFilter = std::function<bool(const Particles&, std::size_t)>;
ParticleFilter any_fluid();
ParticleFilter phase_is(int phase);
ParticleFilter phase_slower_than(int phase, double speed);

// Largest x of a selected particle with at least min_neighbours fluid neighbours (isolated
// splashes ignored), plus dx/2: the leading edge of the mass. NaN when none is selected.
double front_position(const Simulation& sim, const ParticleFilter& f);

struct Profile {
  double x0 = 0, bin = 0;
  std::vector<double> top;  // top of the selected mass per bin (NaN where empty)
  double at(std::size_t k) const { return top[k]; }
  double x(std::size_t k) const { return x0 + (k + 0.5) * bin; }
};
// Top of the selected mass on bins of width dx (z of the highest non-isolated particle + dx/2).
Profile surface_profile(const Simulation& sim, const ParticleFilter& f);
// ... with the fluid neighbour counts given (several profiles of one state share them)
Profile surface_profile(const Simulation& sim, const ParticleFilter& f,
                        const std::vector<std::uint16_t>& counts);
// Per bin, the value of the selected mass's lowest particle, or the mean over its particles.
Profile base_value_profile(const Simulation& sim, const ParticleFilter& f,
                           const std::vector<double>& value);
Profile mean_value_profile(const Simulation& sim, const ParticleFilter& f,
                           const std::vector<double>& value);

}  // namespace sedsph
