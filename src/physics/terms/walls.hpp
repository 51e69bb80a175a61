// The wall terms of the three boundary methods (MODEL.md §8): the repulsive force of the wall
// line and SPHysics2D's wall viscosity (repulsive walls), the extrapolated walls' pressure and
// continuity (Adami, Hu & Adams 2012), the dynamic walls' pressure (Crespo et al. 2007).
#pragma once
#include "physics/boundary_force.hpp"
#include "physics/pair_terms.hpp"
#include "physics/terms/pair_state.hpp"

namespace sedsph {

// f = n R(psi) P(xi) eps(z, u_perp) from the wall line's own particles (layer 0), in the guide's
// or SPHysics2D's form (boundary.repulsion).
struct RepulsiveForceTerm {
  RepulsiveWall force;  // (physics/boundary_force.hpp)
  template <class A, class L>
  [[gnu::always_inline]] void wall(const WallPair& w, A& a, L&) const {
    const Particles& p = w.p;
    const std::size_t i = w.i, j = w.j;
    if (p.layer[j] != 0) return;
    const Vec& n = p.normal[j];
    const Vec t{{n[1], -n[0]}};
    const double psi = dot(w.nb.rij, n), xi = dot(w.nb.rij, t);
    const double uperp = dot(w.uij, n);
    const double c = w.in.sound[i];
    a.a += n * (force.sphysics2d ? force.magnitude(psi, xi, uperp, c, p.pos[i][1], p.spacing[j],
                                                   p.pos[j][1], dot(p.vel[j], p.vel[j]))
                                 : force.magnitude(psi, xi, uperp, c, p.pos[i][1], p.spacing[j]));
  }
};

// SPHysics2D's wall viscosity V_i nu_w (r.grad W)/(r^2 + eta^2) u_ij from the same particles.
struct WallViscosityTerm {
  double nu_w;  // boundary.wall_viscosity (0: off)
  template <class A, class L>
  [[gnu::always_inline]] void wall(const WallPair& w, A& a, L&) const {
    if (nu_w > 0 && w.p.layer[w.j] == 0)
      a.a += w.uij * pair::wall_viscosity_factor(w.p.mass[w.i] * w.in.inv_rho[w.i], nu_w, w.nb.r2,
                                                 w.nb.F, w.inv_r2e);
  }
};

// u_ij . r_ij as the artificial viscosity sees a wall pair: on a free-slip wall only the normal
// parts, ((u_i - u_w) . n)(r_ij . n), so that the wall takes no tangential stress (MODEL.md M-38a).
// any_free_slip: whether the case has a free-slip wall (else no wall's flag is read).
[[gnu::always_inline]] inline double wall_approach(const WallPair& w, bool any_free_slip) {
  if (!any_free_slip || w.p.no_slip[w.j]) return w.ur;
  const Vec& n = w.p.normal[w.j];
  return dot(w.uij, n) * dot(w.nb.rij, n);
}

// Extrapolated walls carry the pressure extrapolated from the fluid (solver/wall_pressure.hpp)
// and the fluid's own density (a mirror), so the pressure term of both forms reduces to
// -V_j (P_i + P_j)/rho_i grad W: the near-wall fluid gets full kernel support; and continuity
// with the moving wall, kept apart (ForcePass::end: walls never stretch the fluid).
struct ExtrapolatedPressureTerm {
  double alpha, h;
  bool any_free_slip;
  template <class A, class L>
  [[gnu::always_inline]] void wall(const WallPair& w, A& a, L&) const {
    const Particles& p = w.p;
    const std::size_t i = w.i, j = w.j;
    const double Vj = wall_volume(p, j), F = w.nb.F;
    double fr = -Vj * (p.press[i] + p.press[j]) * w.in.inv_rho[i] * F;
    if (alpha > 0)
      fr += pair::artificial_factor(Vj * p.rho[i], alpha, h, w.in.sound[i], w.in.inv_rho[i],
                                    wall_approach(w, any_free_slip), F, w.inv_r2e);
    a.a += w.nb.rij * fr;
    a.x.drho_wall += p.rho[i] * Vj * w.ur * F;
  }
};

// Dynamic boundary particles push like fluid particles: the pressure term and the artificial
// viscosity with the wall particle's own pressure (continuity: ContinuityTerm).
struct DynamicPressureTerm {
  double alpha, h;
  bool any_free_slip;
  template <class A, class L>
  void wall(const WallPair& w, A& a, L&) const {
    const Particles& p = w.p;
    const std::size_t i = w.i, j = w.j;
    const double F = w.nb.F;
    double fr = pair::pressure_factor(p.mass[j], w.in.p_rho2[i], w.in.p_rho2[j], 0.0, F);
    if (alpha > 0) {
      const double cij = 0.5 * (w.in.sound[i] + w.in.sound[j]);
      fr += pair::artificial_factor(p.mass[j], alpha, h, cij, 2.0 / (p.rho[i] + p.rho[j]),
                                    wall_approach(w, any_free_slip), F, w.inv_r2e);
    }
    a.a += w.nb.rij * fr;
  }
};

}  // namespace sedsph
