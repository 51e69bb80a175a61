// The wall particles' pressure of the pressure-extrapolated walls (boundary.method =
// "extrapolated"): a pass over the wall particles before the force pass.
#pragma once
#include <algorithm>

#include "core/pair_loop.hpp"
#include "core/particles.hpp"
#include "physics/phases.hpp"

namespace sedsph {

// Pressure of the wall particles for the extrapolated boundary (Adami, Hu & Adams 2012):
// P_w = (sum_f P_f W_wf + (g + f_body) . sum_f rho_f r_wf W_wf) / sum_f W_wf, the fluid's pressure
// carried hydrostatically to the wall particle (f_body only for the phases it drives); clamped at
// zero so walls never pull on the fluid.
struct WallPressurePass {
  const Particles& p;
  Vec g, f;  // gravity, and gravity plus the body force
  const std::vector<PhaseData>& phases;
  Particles& out;

  struct Acc {
    double w = 0, pw = 0;
    Vec rw, rw_undriven;  // (the sums of the phases with and without the body force)
  };
  bool wants(std::size_t i) const { return p.kind[i] == Kind::Boundary; }
  Acc begin(std::size_t) const { return {}; }
  void pair(std::size_t, const Neighbour& nb, Acc& a) const {
    const std::size_t j = nb.j;
    if (p.kind[j] != Kind::Fluid) return;
    const double W = nb.W;
    a.w += W;
    a.pw += out.press[j] * W;
    (phases[p.phase[j]].driven ? a.rw : a.rw_undriven) += nb.rij * (p.rho[j] * W);
  }
  void end(std::size_t i, Acc& a) const {
    out.press[i] =
        a.w > 0 ? std::max(0.0, (a.pw + dot(f, a.rw) + dot(g, a.rw_undriven)) / a.w) : 0.0;
  }
};

}  // namespace sedsph
