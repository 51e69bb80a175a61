// Builds the initial particle set from a configuration: fluid blocks on a square lattice, walls
// as polylines of boundary particles (with normals and extra layers), hydrostatic densities.
#pragma once
#include "core/particles.hpp"
#include "io/config.hpp"
#include "physics/eos.hpp"

namespace sedsph {

// Sound speed of the case: numerics.sound_speed, or sound_coef*sqrt(g*h_swl) (MODEL.md §9).
double resolve_sound_speed(const Config& cfg);

Particles create_particles(const Config& cfg, const std::vector<TaitEOS>& eos);

}  // namespace sedsph
