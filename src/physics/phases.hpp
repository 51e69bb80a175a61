// Per-phase constants and the pair quantities that more than one neighbour pass needs: the pair
// viscosity of MODEL.md §6 (force pass and implicit viscous solve) and Morris's no-slip wall
// extrapolation (gradient pass, force pass, implicit solve). One definition each, so the
// explicit and implicit viscous updates cannot drift apart.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/particles.hpp"
#include "physics/pore_pressure.hpp"
#include "physics/rheology.hpp"

namespace sedsph {

struct PhaseData {
  bool sediment = false, frozen = false;
  bool driven = true;  // physics.body_force acts on it (physics.body_force_phases)
  double rho0 = 1000, nu = 1e-6, sin_phi = 0, cos_phi = 1, cohesion = 0, tau_y = 0;
  bool yield_total = false;
  rheology::HBPParams hbp;
  bool mu_i = false;  // the friction of mu(I) instead of Mohr-Coulomb's sin(phi)
  rheology::MuIParams mu;
  bool mu_iv = false;          // ... or of mu(I_v) (docs/MODEL_PORE_PRESSURE.md)
  bool pore_pressure = false;  // each particle's phi and p_e (Particles::pore_state)
  pore::Params pore;
};

// Kinematic pair viscosity between fluid particles i and j (MODEL.md §6): water-water the mean
// of the phases' nu; sediment-sediment the harmonic mean of the effective viscosities over the
// mean density (P-19); water-sediment Owen's mixture viscosity at the pair's mean concentration
// (P-20, P-21), except against a frozen (rigid) bed, a no-slip boundary: there the water's own
// stress against a particle at rest, m_j 4 nu_ij/(rho_i + rho_j) = 2 nu_w m_j/rho_j as a wall
// particle's (DECISIONS.md, "fixed bed no-slip"). Symmetric in i and j.
[[gnu::always_inline]] inline double sediment_pair_viscosity(const Particles& p, std::size_t i,
                                                             std::size_t j) {
  return rheology::harmonic_mean(p.eta[i], p.eta[j]) / (0.5 * (p.rho[i] + p.rho[j]));
}
// conc: the concentrations the evaluation uses (p.conc, or the lagged ones: Simulation).
// (pi, pj: the phases of i and j, where the caller has them)
[[gnu::always_inline]] inline double pair_viscosity(const PhaseData& pi, const PhaseData& pj,
                                                    const Particles& p, const double* conc,
                                                    std::size_t i, std::size_t j) {
  if (pi.sediment && pj.sediment) return sediment_pair_viscosity(p, i, j);
  if (!pi.sediment && !pj.sediment) return 0.5 * (pi.nu + pj.nu);
  const PhaseData& w = pi.sediment ? pj : pi;
  const PhaseData& s = pi.sediment ? pi : pj;
  if (s.frozen) {
    const std::size_t b = pi.sediment ? i : j;
    return w.nu * 0.5 * (p.rho[i] + p.rho[j]) / p.rho[b];
  }
  return rheology::owen_mixture_nu(w.nu, 0.5 * (conc[i] + conc[j]), s.rho0, w.rho0);
}
[[gnu::always_inline]] inline double pair_viscosity(const std::vector<PhaseData>& phases,
                                                    const Particles& p, const double* conc,
                                                    std::size_t i, std::size_t j) {
  return pair_viscosity(phases[p.phase[i]], phases[p.phase[j]], p, conc, i, j);
}

// A sediment particle's effective pressure p' (MODEL.md §5): the total pressure (dry) or the part
// above the pore-water background, less the excess pore pressure where the phase carries one
// (PP-9 of docs/MODEL_PORE_PRESSURE.md).
inline double effective_pressure(const PhaseData& ph, const Particles& p, std::size_t i) {
  const double p_eff = ph.yield_total ? p.press[i] : p.press[i] - p.background_pressure(i);
  return ph.pore_pressure ? p_eff - p.p_excess[i] : p_eff;
}

// A sediment particle's yield stress (MODEL.md §5): Mohr-Coulomb (or mu(I), or mu(I_v) plus the
// dilatancy angle, at the shear rate `shear`) on p', plus the phase's constant yield stress.
inline double yield_stress(const PhaseData& ph, const Particles& p, std::size_t i, double shear) {
  const double p_eff = effective_pressure(ph, p, i);
  if (ph.mu_i) return rheology::mu_i_stress(shear, p_eff, ph.cohesion, ph.mu) + ph.tau_y;
  if (ph.mu_iv) {
    const double iv = pore::viscous_number(shear, p_eff, ph.pore);
    double mu = pore::contact_friction(iv, ph.pore);
    if (ph.pore_pressure) mu = std::max(0.0, mu + pore::tan_dilatancy(p.phi[i], iv, ph.pore));
    return mu * std::max(p_eff, 0.0) + ph.cohesion + ph.tau_y;
  }
  return rheology::mohr_coulomb(p_eff, ph.sin_phi, ph.cos_phi, ph.cohesion) + ph.tau_y;
}

constexpr double kMorrisBetaMax = 1.5;  // cap on d_wall/d_fluid, as Morris et al. (1997)

// Morris et al. (1997) no-slip: the wall particle j seen from fluid particle i carries
// u_w + (u_w - u_i) beta with beta = d_j/d_i, so that the velocity vanishes on the wall line.
inline double no_slip_ratio(const Particles& p, std::size_t j, const Vec& rij, double dx) {
  const double di = dot(rij, p.normal[j]) - p.wall_dist[j];
  const double dj = p.wall_dist[j];
  return di > 0 ? std::min(kMorrisBetaMax, dj / std::max(di, 0.5 * dx)) : kMorrisBetaMax;
}
inline Vec no_slip_velocity(const Particles& p, std::size_t i, std::size_t j, const Vec& rij,
                            double dx) {
  return p.vel[j] + (p.vel[j] - p.vel[i]) * no_slip_ratio(p, j, rij, dx);
}

}  // namespace sedsph
