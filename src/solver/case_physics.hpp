// The physics objects a case's configuration makes: each phase's constants (physics/phases.hpp)
// and the velocity gradient's operator (physics/velocity_gradient.hpp).
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

#include "io/config.hpp"
#include "physics/phases.hpp"
#include "physics/velocity_gradient.hpp"

namespace sedsph {

inline std::vector<PhaseData> phase_data(const Config& cfg) {
  std::vector<PhaseData> out;
  for (const auto& p : cfg.phases) {
    PhaseData d;
    d.sediment = p.is_sediment();
    d.frozen = p.frozen;
    d.driven = cfg.body_force_phases.empty() ||
               std::find(cfg.body_force_phases.begin(), cfg.body_force_phases.end(), p.name) !=
                   cfg.body_force_phases.end();
    d.rho0 = p.rho0;
    d.nu = p.nu;
    const double phi = p.phi_deg * M_PI / 180.0;
    d.sin_phi = std::sin(phi);
    d.cos_phi = std::cos(phi);
    d.cohesion = p.cohesion;
    d.tau_y = p.tau_y;
    d.yield_total = p.yield_pressure == YieldPressure::Total;
    d.hbp = {p.mu0, p.n, p.m, p.shear_rate_min, p.eta_max};
    d.mu_i = p.friction == Friction::MuI;
    d.mu = {p.mu_s, p.mu_2, p.i0, p.grain_diameter, p.grain_density};
    d.mu_iv = p.friction == Friction::MuIv;
    d.pore_pressure = d.mu_iv && p.pore_pressure;
    d.pore = {p.viscous_mu_1,     p.viscous_mu_2, p.viscous_i0,        p.phi_m,
              p.liquid_viscosity, p.dilatancy_k,  p.compressibility_a, p.compressibility_sigma0,
              p.grain_diameter,   p.kozeny};
    out.push_back(d);
  }
  return out;
}

inline VelocityGradient velocity_gradient(const Config& cfg, const Particles& p,
                                          const std::vector<PhaseData>& phases) {
  return {p, phases, cfg.gradient_correction,
          cfg.wall_shear && cfg.boundary != BoundaryMethod::Dynamic, cfg.dx};
}

}  // namespace sedsph
