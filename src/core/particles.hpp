// Struct-of-arrays particle storage (STYLE.md §1). Hot state used by the interaction loops is
// kept apart from the derived per-step fields and the integrator's scratch copies.
#pragma once
#include <cstdint>
#include <vector>

#include "core/vec.hpp"

namespace sedsph {

enum class Kind : std::uint8_t { Fluid = 0, Boundary = 1 };

struct Particles {
  // --- state (saved in checkpoints, permuted when particles are sorted by cell) ---
  std::vector<Vec> pos, vel;
  std::vector<double> rho, mass;
  std::vector<double> p_background;  // Tait background pressure per particle (MODEL.md §7): a state
                                     // field only while background (a case with sediment; else 0)
  std::vector<Kind> kind;
  std::vector<std::uint8_t> phase;  // fluid: phase index; boundary: index of its fluid-facing phase
  std::vector<std::uint8_t> layer;  // boundary: 0 on the wall line (repulsive source), 1.. outward
  std::vector<std::uint8_t> no_slip;  // boundary: takes part in the viscous sum
  std::vector<std::uint16_t> wall;    // boundary: its [[wall]]'s index + 1 where the wall moves or
                                      // is named (0: neither)
  std::vector<std::uint32_t> id;      // stable identity across sorting
  // The wall geometry of a boundary particle: state fields only while wall_geometry (the
  // repulsive and pressure-extrapolated walls, and shifting, read them; dynamic boundary
  // particles need them only at set-up); empty otherwise.
  std::vector<Vec> normal;        // boundary: unit normal pointing into the fluid
  std::vector<double> wall_dist;  // boundary: distance behind the wall line (layer * spacing)
  std::vector<double> spacing;    // boundary: spacing of its wall (Delta b)
  // integrator start-of-step copies
  std::vector<Vec> pos0, vel0;
  std::vector<double> rho0;
  // SPS stress / rho that the next evaluation uses when it is lagged (numerics.velocity_gradient):
  // a state field only while lagged_sps (such a case); empty otherwise.
  std::vector<SymTensor> sps_lagged;
  // The shear rate and concentration that the next evaluation's rheology uses when it is lagged
  // (numerics.velocity_gradient with a sediment phase): state fields only while lagged_rheology.
  std::vector<double> shear_lagged, conc_lagged;
  // The last implicit solve's viscous acceleration (its velocity change over its dt): the next
  // solve's first guess is u* plus it times that solve's dt. A state field only while
  // viscous_guess (a case with the implicit update), so that a restart continues bit for bit.
  std::vector<Vec> viscous_rate;
  // A pore-pressure phase's volume fraction and excess pore pressure (docs/MODEL_PORE_PRESSURE.md;
  // 0 for other particles): state fields only while pore_state (a case with such a phase).
  std::vector<double> phi, p_excess;
  bool lagged_sps = true;
  bool lagged_rheology = true;
  bool viscous_guess = true;
  bool background = true;
  bool wall_geometry = true;
  bool pore_state = false;  // (off unless a case asks: Simulation::init)

  // --- derived per evaluation ---
  std::vector<double> press;        // from the EOS
  std::vector<Vec> acc;             // du/dt
  std::vector<double> drho;         // drho/dt
  std::vector<Vec> pos_correction;  // the position update's correction (XSPH, shifting): sized
                                    // only while position_correction (a case with either)
  std::vector<double> eta;          // effective dynamic viscosity (Pa s)
  // The velocity-gradient fields: sized only while rheology_fields (a case with SPS or a sediment
  // phase); empty otherwise (their values would all be 0: the outputs write 0).
  std::vector<double> shear_rate;  // |gamma_dot| (P-16)
  std::vector<double> tau_y;       // yield stress (Pa)
  std::vector<double> conc;        // sediment concentration C (P-21)
  // A particle's stress / rho in the momentum equation: the SPS stress (MODEL.md §4) of water,
  // the yield stress of sediment with numerics.yield_term = "stress_divergence".
  std::vector<SymTensor> stress;
  bool rheology_fields = true;
  bool position_correction = true;

  std::size_t size() const { return pos.size(); }
  bool is_fluid(std::size_t i) const { return kind[i] == Kind::Fluid; }

  void resize(std::size_t n);
  // Capacity for n particles in every field, so that push() does not grow the arrays
  // geometrically (up to twice the particles' memory, and a copy at each growth).
  void reserve(std::size_t n);
  // Drop spare capacity (when the estimate that reserve() was given was too high).
  void shrink_to_fit();
  // Size (keep = true) or drop and free the velocity-gradient fields.
  void keep_rheology_fields(bool keep);
  // Size (keep = true, zero for new entries) or drop and free the lagged SPS stress.
  void keep_lagged_sps(bool keep);
  // ... the lagged shear rate and concentration
  void keep_lagged_rheology(bool keep);
  // ... the implicit solve's first guess
  void keep_viscous_guess(bool keep);
  // ... the background pressures (dropped only where all are 0: water-only cases)
  void keep_background(bool keep);
  // ... the position correction (zero for every particle without it)
  void keep_position_correction(bool keep);
  // ... the wall geometry (normal, wall distance, spacing)
  void keep_wall_geometry(bool keep);
  // ... the volume fraction and excess pore pressure
  void keep_pore_state(bool keep);
  Vec correction(std::size_t i) const { return position_correction ? pos_correction[i] : Vec{}; }
  double background_pressure(std::size_t i) const { return background ? p_background[i] : 0.0; }
  // Append one particle (state only; derived fields are sized by resize()).
  void push(const Vec& x, const Vec& u, double rho_, double m, Kind k, std::uint8_t ph);
  // Reorder every state field by perm (new index i takes old index perm[i]).
  void permute(const std::vector<std::uint32_t>& perm);
  // Remove particles whose flag is set; returns the number removed.
  std::size_t remove_if_flagged(const std::vector<std::uint8_t>& flag);
};

// Visit every state field (the fields sorted, compacted and saved in checkpoints), in one fixed
// order (the background pressure, the wall geometry and the lagged fields only where they
// are kept); works on const and non-const particles.
template <class P, class F>
void for_each_state_field(P& p, F&& f) {
  f(p.pos);
  f(p.vel);
  f(p.rho);
  f(p.mass);
  if (p.background) f(p.p_background);
  f(p.kind);
  f(p.phase);
  f(p.layer);
  f(p.no_slip);
  f(p.wall);
  f(p.id);
  if (p.wall_geometry) {
    f(p.normal);
    f(p.wall_dist);
    f(p.spacing);
  }
  f(p.pos0);
  f(p.vel0);
  f(p.rho0);
  if (p.lagged_sps) f(p.sps_lagged);
  if (p.lagged_rheology) {
    f(p.shear_lagged);
    f(p.conc_lagged);
  }
  if (p.viscous_guess) f(p.viscous_rate);
  if (p.pore_state) {
    f(p.phi);
    f(p.p_excess);
  }
}

}  // namespace sedsph
