// The sums that the force pass gathers for the next evaluation when the velocity gradient is
// lagged (physics/velocity_gradient.hpp): the gradient's terms and the concentration's.
#pragma once
#include "physics/terms/pair_state.hpp"
#include "physics/velocity_gradient.hpp"

namespace sedsph {

struct LaggedGradientTerm {
  VelocityGradient vg;  // (a copy: its flags stay in registers)
  template <class St, class A, class L>
  [[gnu::always_inline]] void fluid(St& s, A& ai, L&, A& aj) const {
    using S = decltype(s.fr);
    vg.gradient_terms(s.si.volume, S(s.mj * s.inv_rho_j), s.uj - s.ui, s.nb.rij, s.nb.F, ai.grad,
                      aj.grad);
  }
  template <class A, class L>
  [[gnu::always_inline]] void wall(const WallPair& w, A& a, L&) const {
    vg.wall_pair(w.i, w.nb, a.grad);
  }
};

// C_i's kernel sums over the fluid neighbours (P-21)
struct ConcentrationTerm {
  template <class St, class A, class L>
  [[gnu::always_inline]] void fluid(St& s, A& ai, L&, A& aj) const {
    ConcSums::add_pair(s.nb.W, s.pi.sediment, s.pj.sediment, ai.conc, aj.conc);
  }
};

}  // namespace sedsph
