// The time-step bounds of MODEL.md §9 (P-27...P-30): what the force pass gathers for them (its
// per-thread totals), the bounds of one evaluation, and the step they give. The bounds are
// formed in Simulation::update_bounds and the step in Simulation::next_dt (time_step.cpp).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace sedsph {

// Which bound limited the time step (logged).
enum class DtLimit { Force, Courant, Viscous, Darcy };
const char* to_string(DtLimit l);

struct TimeStepBounds {
  double force = HUGE_VAL, courant = HUGE_VAL, viscous = HUGE_VAL;
};
// Each bound the smaller of two evaluations' (SPHysics2D takes the smallest of a step's).
inline TimeStepBounds smallest(const TimeStepBounds& a, const TimeStepBounds& b) {
  return {std::min(a.force, b.force), std::min(a.courant, b.courant),
          std::min(a.viscous, b.viscous)};
}

// One thread's share of a force pass's reductions over the fluid particles (own cache line).
struct alignas(64) ForceTotals {
  double sigma = 0;     // largest max_j |u_ij.r_ij|/(r^2+eta^2)
  double courant = -1;  // largest c_i + h sigma_i (sigma_i over the pairs that i sees first)
  double viscous = -1;  // largest pair kinematic viscosity nu_i (as sigma_i; -1: no fluid particle)
  std::size_t courant_at = 0, viscous_at = 0;  // the first particle (in index order) with each
  std::uint64_t pairs = 0;  // pairs evaluated, counted from each side that takes part
  void note_courant(double v, std::size_t i) {
    if (v > courant || (v == courant && i < courant_at)) {
      courant = v;
      courant_at = i;
    }
  }
  void note_viscous(double v, std::size_t i) {
    if (v > viscous || (v == viscous && i < viscous_at)) {
      viscous = v;
      viscous_at = i;
    }
  }
};

}  // namespace sedsph
