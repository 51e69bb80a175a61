// The pore-pressure feedback of a saturated granular phase as small pure functions
// (docs/MODEL_PORE_PRESSURE.md, equations PP-1 ... PP-8; an option beyond the paper).
#pragma once
#include <algorithm>
#include <cmath>

#include "physics/rheology.hpp"

namespace sedsph::pore {

// The viscous-regime laws of Boyer, Guazzelli & Pouliquen (2011, Phys. Rev. Lett. 107, 188301)
// and the dilatancy and compressibility of Iverson & George (2014, Proc. R. Soc. A 470).
struct Params {
  double mu_1 = 0.32, mu_2 = 0.7, i0 = 0.005;  // mu(I_v)'s friction part (Boyer et al. 2011)
  double phi_m = 0.585;                        // the jamming fraction of phi_eq (Boyer et al. 2011)
  double eta_f = 1e-3;                         // the pore liquid's dynamic viscosity (Pa s)
  double k_dil = 1.0;                          // tan psi = k_dil (phi - phi_eq) (PP-4)
  double a = 0.01;         // compressibility alpha = a/(phi (p' + sigma0)) (PP-6)
  double sigma0 = 1000.0;  // Pa
  double d = 0.0;          // grain diameter (m), in the permeability
  double kozeny = 180.0;   // Carman-Kozeny constant (PP-7)
};

// Below this effective pressure the grains carry no load: I_v takes it as its floor (PP-1).
constexpr double kEffectivePressureFloor = 1.0;  // Pa

// PP-1: the viscous number I_v = eta_f |gamma_dot| / p'.
inline double viscous_number(double shear, double p_eff, const Params& q) {
  return q.eta_f * shear / std::max(p_eff, kEffectivePressureFloor);
}

// PP-2: mu(I_v) = mu_1 + (mu_2 - mu_1)/(1 + I0/I_v) + I_v + 5/2 phi_m sqrt(I_v). The first two
// terms are mu(I)'s form (rheology::mu_of_i); I_v p' = eta_f |gamma_dot| is the liquid's own
// stress, which the HBP power part mu0 = eta_f, n = 1 carries (docs/MODEL_PORE_PRESSURE.md), so
// the friction here leaves it out.
inline double contact_friction(double iv, const Params& q) {
  const rheology::MuIParams m{q.mu_1, q.mu_2, q.i0, 0.0, 0.0};
  return rheology::mu_of_i(iv, m) + 2.5 * q.phi_m * std::sqrt(iv);
}

// PP-3: the volume fraction of steady shear at I_v, phi_eq = phi_m / (1 + sqrt(I_v)).
inline double phi_equilibrium(double iv, const Params& q) {
  return q.phi_m / (1.0 + std::sqrt(iv));
}

// PP-4: the dilatancy angle, tan psi = K (phi - phi_eq): > 0 (a dense packing dilates as it
// shears), < 0 (a loose one contracts).
inline double tan_dilatancy(double phi, double iv, const Params& q) {
  return q.k_dil * (phi - phi_equilibrium(iv, q));
}

// PP-5: the dilation rate of the skeleton, div u_s = |gamma_dot| tan psi; the grains' volume
// balance then gives d phi/dt = -phi |gamma_dot| tan psi.
inline double dilation_rate(double shear, double tan_psi) { return shear * tan_psi; }

// PP-6: the skeleton's compressibility alpha = a / (phi (p' + sigma0)) (1/Pa).
inline double compressibility(double phi, double p_eff, const Params& q) {
  return q.a / (phi * (std::max(p_eff, 0.0) + q.sigma0));
}

// PP-7: Carman-Kozeny, k = d^2 (1 - phi)^3 / (C phi^2) (m^2); the Darcy mobility k / eta_f.
inline double mobility(double phi, const Params& q) {
  const double f = std::clamp(phi, 1e-3, 0.999);
  return q.d * q.d * (1 - f) * (1 - f) * (1 - f) / (q.kozeny * f * f) / q.eta_f;
}

// PP-8 (a pair's share of div(kappa grad p_e) at i, Cleary & Monaghan 1999): V_j kappa_ij
// (p_i - p_j) r_ij . grad_i W / (r^2 + eta^2), with kappa_ij = 4 k_i k_j/(k_i + k_j) (2 k for
// equal mobilities); F = (dW/dr)/r as the pair loop gives it, so r . grad W = F r^2.
inline double darcy_pair(double Vj, double kappa_i, double kappa_j, double dp, double r2, double F,
                         double eta2) {
  const double s = kappa_i + kappa_j;
  const double kij = s > 0 ? 4.0 * kappa_i * kappa_j / s : 0.0;
  return Vj * kij * dp * F * r2 / (r2 + eta2);
}
// ... with a clear-liquid neighbour j: drained, p_j = 0, and kappa_j -> infinity in kappa_ij
// (4 k_i), which puts p_e = 0 at the bed's surface between the two rather than at j.
inline double darcy_pair_drained(double Vj, double kappa_i, double p_i, double r2, double F,
                                 double eta2) {
  return Vj * 4.0 * kappa_i * p_i * F * r2 / (r2 + eta2);
}

// PP-10, PP-11 over dt, explicitly: alpha dp_e/dt = div(kappa grad p_e) - div u_s and
// dphi/dt = -phi div u_s, at the shear rate `shear`, the effective pressure p_eff (with p_e in it)
// and darcy = div(kappa grad p_e) of the particle. Returns the new state and alpha.
struct State {
  double phi = 0, p_e = 0, alpha = 0;
};
inline State advance(double phi, double p_e, double shear, double p_eff, double darcy, double dt,
                     const Params& q) {
  const double iv = viscous_number(shear, p_eff, q);
  const double div_us = dilation_rate(shear, tan_dilatancy(phi, iv, q));
  const double alpha = compressibility(phi, p_eff, q);
  return {phi - dt * phi * div_us, p_e + dt * (darcy - div_us) / alpha, alpha};
}

}  // namespace sedsph::pore
