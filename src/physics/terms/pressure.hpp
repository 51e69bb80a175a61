// The pressure terms of a fluid pair (MODEL.md §4): the interface term R_ij (P-11), Monaghan's
// tensile correction, and the pressure gradient (P-10, printed or Grenier's form) that both
// enter.
#pragma once
#include "physics/pair_terms.hpp"
#include "physics/terms/pair_state.hpp"

namespace sedsph {

// R_ij between particles of different phases (P-11); a one-phase case has none.
struct InterfaceTerm {
  double k;  // physics.interface_k
  template <class St, class A, class L>
  [[gnu::always_inline]] void fluid(St& s, A&, L&, A&) const {
    if (s.interface)
      s.R = pair::interface_term(k, s.pi.rho0, s.pj.rho0, s.si.press, s.jd.press(), s.inv_rho_ij);
  }
};

// numerics.tensile_correction: (R_i + R_j) (W_ij/W(dp))^4 added to R_ij.
struct TensileTerm {
  double inv_w_dp;  // 1/W(dp) (0: off)
  template <class St, class A, class L>
  [[gnu::always_inline]] void fluid(St& s, A&, L&, A&) const {
    if (inv_w_dp > 0) s.R += pair::tensile_term(s.si.tensile + s.jd.tensile(), s.nb.W * inv_w_dp);
  }
};

// -(P_i/rho_i^2 + P_j/rho_j^2 + R_ij) grad W, or Grenier's (P_i + P_j)/(rho_i rho_j): the radial
// factor, per unit neighbour mass (the same for both sides).
struct PressureTerm {
  bool grenier;  // numerics.pressure_gradient = "grenier"
  template <class St, class A, class L>
  [[gnu::always_inline]] void fluid(St& s, A&, L&, A&) const {
    s.fr = grenier ? pair::pressure_factor_grenier(1.0, s.si.press, s.jd.press(), s.inv_rho_ij, s.R,
                                                   s.nb.F)
                   : pair::pressure_factor(1.0, s.si.p_rho2, s.jd.p_rho2(), s.R, s.nb.F);
  }
};

}  // namespace sedsph
