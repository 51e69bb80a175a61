// The position update's corrections (MODEL.md §9 and beyond the paper): XSPH, and Lind et al.'s
// (2012) shifting with its concentration gradient and free-surface detection.
#pragma once
#include "physics/terms/pair_state.hpp"

namespace sedsph {

// XSPH: sum_j m_j 2 W_ij (u_j - u_i)/(rho_i + rho_j), times numerics.xsph at the pass's end.
struct XsphTerm {
  double eps;  // numerics.xsph (0: only the shifting's correction)
  template <class St, class A, class L>
  [[gnu::always_inline]] void fluid(St& s, A& ai, L&, A& aj) const {
    if (eps > 0) {
      const auto x = s.uij * (2.0 * s.inv_rho_sum * s.nb.W);
      ai.xsph -= x * s.mj;  // (u_j - u_i) m_j 2 W/(rho_i + rho_j)
      aj.xsph += x * s.mi;
    }
  }
};

// Shifting: grad C_i = sum_j V_j (1 + 0.2 (W_ij/W(dx))^4) grad_i W_ij (the tensile term of
// Monaghan 2000 also pushes apart particles that clump on a lattice) and div r = -sum_j V_j
// r_ij . grad W (kDim inside the fluid); walls count as filled space.
struct ShiftingTerm {
  double inv_w_dx;  // 1/W(dx) (0: no shifting)
  double weight(double W) const {
    const double q = W * inv_w_dx, q2 = q * q;
    return 1.0 + 0.2 * q2 * q2;
  }
  template <class St, class A, class L>
  [[gnu::always_inline]] void fluid(St& s, A& ai, L&, A& aj) const {
    if (inv_w_dx > 0) {
      const double r2 = s.nb.r2, F = s.nb.F;
      const Vec g = s.nb.rij * (F * weight(s.nb.W));
      ai.shift.gradc += g * (s.mj * s.inv_rho_j);
      aj.shift.gradc -= g * (s.mi * s.inv_rho_i);  // grad_j W_ji = -grad_i W_ij
      ai.shift.divr -= r2 * F * s.mj * s.inv_rho_j;
      aj.shift.divr -= r2 * F * s.mi * s.inv_rho_i;
    }
  }
  template <class A, class L>
  [[gnu::always_inline]] void wall(const WallPair& w, A& a, L&) const {
    if (inv_w_dx > 0) {  // walls count in the concentration: no shift into them
      const double Vj = wall_volume(w.p, w.j);
      a.shift.gradc += w.nb.rij * (w.nb.F * weight(w.nb.W) * Vj);
      a.shift.divr -= w.nb.r2 * w.nb.F * Vj;
    }
  }
};

}  // namespace sedsph
