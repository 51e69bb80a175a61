// The density rates (MODEL.md §3): continuity (P-9 Grenier, P-6 classic) and density diffusion
// (Molteni & Colagrossi 2009; Fourtakas et al. 2019 without its hydrostatic part).
#pragma once
#include <vector>

#include "physics/eos.hpp"
#include "physics/pair_terms.hpp"
#include "physics/terms/pair_state.hpp"

namespace sedsph {

struct ContinuityTerm {
  bool grenier;  // numerics.continuity = "grenier"
  // drho_i/dt's term of neighbour j, from i's density and j's mass and 1/rho
  template <class S>
  [[gnu::always_inline]] S rate(auto rho_i, auto m_j, auto inv_rho_j, S ur, S F) const {
    return grenier ? S(pair::continuity_grenier(rho_i, m_j, inv_rho_j, ur, F))
                   : S(pair::continuity_classic(m_j, ur, F));
  }
  template <class St, class A, class L>
  [[gnu::always_inline]] void fluid(St& s, A& ai, L&, A& aj) const {
    ai.drho += rate(s.rhoi, s.mj, s.inv_rho_j, s.ur, s.nb.F);
    aj.drho += rate(s.rhoj, s.mi, s.inv_rho_i, s.ur, s.nb.F);  // u_ji . r_ji = u_ij . r_ij
  }
  // a fluid particle with a dynamic wall particle (the dynamic walls' class only)
  template <class A, class L>
  [[gnu::always_inline]] void wall(const WallPair& w, A& a, L&) const {
    a.drho += rate(w.p.rho[w.i], w.p.mass[w.j], w.in.inv_rho[w.j], w.ur, w.nb.F);
  }
  // a dynamic wall particle i: continuity from its fluid neighbours only
  template <class A>
  [[gnu::always_inline]] void boundary(const Particles& p, const PairInputs& in, std::size_t i,
                                       const Neighbour& nb, A& a) const {
    const std::size_t j = nb.j;
    if (p.kind[j] == Kind::Fluid)
      a.drho += rate(p.rho[i], p.mass[j], in.inv_rho[j], dot(p.vel[i] - p.vel[j], nb.rij), nb.F);
  }
};

// Density diffusion within a phase: delta h c0 2 V_j (rho_i - rho_j) (r.grad W)/(r^2 + eta^2).
template <bool ManyPhases>
struct DensityDiffusionTerm {
  bool on;         // numerics.density_diffusion is not "none"
  bool fourtakas;  // ... and is "fourtakas"
  double delta_h_c0;
  Vec gravity;                      // Fourtakas: the hydrostatic part rho0 g . r_ij
  TaitEOS eos0;                     // the phase of a one-phase case
  const std::vector<TaitEOS>* eos;  // the phases' EOS (ManyPhases)
  template <class St, class A, class L>
  [[gnu::always_inline]] void fluid(St& s, A& ai, L&, A& aj) const {
    using S = decltype(s.fr);
    if (!on || s.interface) return;
    S dij = s.rhoi - s.rhoj, dji = s.rhoj - s.rhoi;
    if (fourtakas) {  // not odd in r_ij: both sides
      const TaitEOS& e = ManyPhases ? (*eos)[s.si.phase] : eos0;
      const auto hydro =
          e.density_change_both(s.nb.keep(e.rho0 * dot(splat<S>(gravity), s.nb.rij)));
      dij -= hydro.plus;
      dji -= hydro.minus;
    }
    const S r2 = s.nb.r2, F = s.nb.F;
    ai.drho += pair::density_diffusion(delta_h_c0, s.mj * s.inv_rho_j, dij, r2, F, s.inv_r2e);
    aj.drho += pair::density_diffusion(delta_h_c0, s.mi * s.inv_rho_i, dji, r2, F, s.inv_r2e);
  }
};

}  // namespace sedsph
