// Pair terms of the momentum and continuity equations, each a pure function of one pair
// (STYLE.md §2). r_ij = r_i - r_j, u_ij = u_i - u_j, F = (dW/dr)/r so grad_i W_ij = F r_ij.
// The terms that the pair loop's lanes evaluate take any arithmetic type: double, or SIMD lanes
// of doubles (core/lanes.hpp), one pair per lane.
#pragma once
#include <algorithm>
#include <cmath>

#include "core/kernel.hpp"
#include "core/lanes.hpp"

namespace sedsph::pair {

// Pressure (P-10): -m_j (P_i/rho_i^2 + P_j/rho_j^2 + R_ij) grad_i W_ij, as a scalar factor of r_ij.
inline auto pressure_factor(auto mj, auto pi_rho2, auto pj_rho2, auto R, auto F) {
  return -mj * (pi_rho2 + pj_rho2 + R) * F;
}

// Grenier et al. (2009): -m_j ((P_i + P_j)/(rho_i rho_j) + R_ij) grad_i W_ij, the pressure term
// whose energy-conjugate is the continuity form rho_i sum V_j u_ij.grad W (stable across a density
// jump). inv_rho_ij = 1/(rho_i rho_j).
inline auto pressure_factor_grenier(auto mj, auto Pi, auto Pj, auto inv_rho_ij, auto R, auto F) {
  return -mj * ((Pi + Pj) * inv_rho_ij + R) * F;
}

// Interface term R_ij (P-11): K (rho_d - rho_l)/(rho_d + rho_l) |(P_i + P_j)/(rho_i rho_j)|.
// inv_rho_ij = 1/(rho_i rho_j).
inline double interface_term(double K, double rho0_a, double rho0_b, double Pi, double Pj,
                             double inv_rho_ij) {
  const double hi = std::max(rho0_a, rho0_b), lo = std::min(rho0_a, rho0_b);
  return K * (hi - lo) / (hi + lo) * std::fabs((Pi + Pj) * inv_rho_ij);
}

// Morris et al. (1997) laminar viscosity (P-10): m_j 4 nu_ij (r_ij . grad
// W)/((rho_i+rho_j)(r^2+eta^2)) u_ij, returned as the scalar factor of u_ij. inv_r2e = 1/(r^2 +
// eta^2) and inv_rho_sum = 1/(rho_i + rho_j), shared by the pair's terms (a division costs several
// multiplications).
inline auto laminar_factor(auto mj, auto nu_ij, auto inv_rho_sum, auto r2, auto F, auto inv_r2e) {
  return mj * 4.0 * nu_ij * (r2 * F) * inv_r2e * inv_rho_sum;
}

// Monaghan's (2000) tensile correction, as SPHysics2D codes it for its cubic spline and Wendland
// kernels (MODEL.md M-18): (R_i + R_j) f^4 added to P_i/rho_i^2 + P_j/rho_j^2, with
// f = W_ij/W(dp) and R_i = 0.01 P_i/rho_i^2 for P_i > 0, 0.2 |P_i|/rho_i^2 otherwise.
inline double tensile_coefficient(double p_rho2) {
  return p_rho2 > 0 ? 0.01 * p_rho2 : 0.2 * std::fabs(p_rho2);
}
inline auto tensile_term(auto R_sum, auto f) {
  const auto f2 = f * f;
  return R_sum * (f2 * f2);
}
// The spacing dp of W(dp), in units of h: SPHysics2D's h/1.5 for the cubic spline, 0.5 h for the
// Wendland kernel.
inline double tensile_spacing(KernelType k) {
  return k == KernelType::WendlandC2 ? 0.5 : 1.0 / 1.5;
}

// SPHysics2D's wall viscosity of its repulsive walls (celij_BC_Monaghan_2D.f; MODEL.md M-36):
// V_i nu_w (r_ij . grad W)/(r^2 + eta^2) u_ij on the fluid particle, the factor of u_ij.
inline double wall_viscosity_factor(double Vi, double nu_w, double r2, double F, double inv_r2e) {
  return Vi * nu_w * r2 * F * inv_r2e;
}

// Monaghan (1992) artificial viscosity: -m_j Pi_ij grad W, Pi_ij = -alpha c_ij mu_ij / rho_ij,
// mu_ij = h u_ij.r_ij/(r^2 + eta^2), for approaching pairs only; scalar factor of r_ij.
// inv_rho_ij = 1/rho_ij (the pair's mean density). Branch-free (min instead of a test): about
// half the pairs approach, unpredictably.
inline auto artificial_factor(auto mj, auto alpha, auto h, auto cij, auto inv_rho_ij, auto ur,
                              auto F, auto inv_r2e) {
  const auto mu = h * vmin(ur, decltype(ur)(0.0)) * inv_r2e;
  return mj * alpha * cij * mu * inv_rho_ij * F;  // -m_j * (-alpha c mu / rho) * F
}

// Continuity: Grenier (P-9) rho_i (m_j/rho_j) u_ij.grad W, or classic (P-6) m_j u_ij.grad W.
inline auto continuity_grenier(auto rhoi, auto mj, auto inv_rhoj, auto ur, auto F) {
  return rhoi * (mj * inv_rhoj) * ur * F;
}
inline auto continuity_classic(auto mj, auto ur, auto F) { return mj * ur * F; }

// Density diffusion (Molteni & Colagrossi 2009), a Brookshaw Laplacian of rho:
//   delta h c0 * 2 V_j (rho_i - rho_j) (r_ij.grad W)/(r^2 + eta^2).
// For the Fourtakas et al. (2019) variant drho_ij is rho_i - rho_j minus its hydrostatic part.
inline auto density_diffusion(auto delta_h_c0, auto Vj, auto drho_ij, auto r2, auto F,
                              auto inv_r2e) {
  return delta_h_c0 * Vj * 2.0 * drho_ij * (r2 * F) * inv_r2e;
}

}  // namespace sedsph::pair
