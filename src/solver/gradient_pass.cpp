// Pass 1 of a rate evaluation: the velocity gradient of every fluid particle, and from it its
// shear rate, HBP viscosity, yield stress, SPS stress and sediment concentration (MODEL.md §4-§6).
#include "core/pair_loop.hpp"
#include "physics/rheology.hpp"
#include "physics/velocity_gradient.hpp"
#include "solver/case_physics.hpp"
#include "solver/particle_inputs.hpp"
#include "solver/simulation.hpp"

namespace sedsph {

namespace {

template <bool Moments>  // the renormalisation or the yield stress's moment
                         // (numerics.gradient_correction, yield_term)
struct GradientPass {
  VelocityGradient vg;
  const SPSModel& sps;
  bool use_sps;
  Particles& out;
  std::uint32_t*
      neighbours;  // if set: the number of neighbours of each i (sizes the implicit solve's rows)
  double* eta_yield;  // numerics.yield_term = "stress_divergence": each i's yield part of eta (else
                      // null)
  SymTensor* yield_L;  // ... and the renormalisation of its divergence, My^-1 (else null)

  using Acc = GradientSumsT<Moments>;
  bool wants(std::size_t i) const { return vg.p.kind[i] == Kind::Fluid; }
  Acc begin(std::size_t) const { return {}; }
  // Each pair once (core/pair_loop.hpp): between fluid particles both sides' sums; with a
  // boundary particle the one-sided term for the fluid side.
  [[gnu::always_inline]] void pair_both(std::size_t i, const Neighbour& nb, Acc& ai,
                                        Acc& aj) const {
    const std::size_t j = nb.j;
    const bool fi = vg.p.kind[i] == Kind::Fluid, fj = vg.p.kind[j] == Kind::Fluid;
    if (fi && fj) return vg.fluid_pair(i, nb, ai, aj);
    if (fi) vg.wall_pair(i, nb, ai);
    if (fj) vg.wall_pair(j, seen_from_j(nb, static_cast<std::uint32_t>(i)), aj);
  }
  void end(std::size_t i, Acc& a) const {
    const Particles& p = vg.p;
    if (neighbours) neighbours[i] = a.count;
    const PhaseData& ph = vg.phases[p.phase[i]];
    const Tensor2 G = vg.gradient(a);
    out.conc[i] = a.conc.value(ph.sediment);
    const double shear = rheology::shear_rate(G);
    out.shear_rate[i] = shear;
    if (ph.sediment) {
      const double ty = yield_stress(ph, out, i, shear);
      out.tau_y[i] = ty;
      const double eta = rheology::hbp_viscosity(shear, ty, ph.hbp);
      if (eta_yield) {
        // The yield part as the particle's stress tau = eta_y gdot_ab (P-13; over rho, as the
        // SPS stress, whose slot a sediment particle does not use); the laminar term keeps the
        // power-law part.
        const double eta_p = rheology::hbp_power_viscosity(shear, ph.hbp);
        const double eta_y = std::max(0.0, eta - eta_p);
        const double s = eta_y / p.rho[i];
        out.eta[i] = eta_p;
        eta_yield[i] = eta_y;
        if constexpr (Moments) yield_L[i] = renormalisation(a.My);
        out.stress[i] = {2.0 * G.xx * s, (G.xz + G.zx) * s, 2.0 * G.zz * s};
      } else {
        out.eta[i] = eta;
        out.stress[i] = {};
      }
    } else {  // (eta_yield is zeroed for every particle before the pass)
      out.tau_y[i] = 0;
      out.eta[i] = ph.nu * p.rho[i];
      out.stress[i] = use_sps ? sps.stress_over_rho(G) : SymTensor{};
    }
  }
};

}  // namespace

// Pass 1: shear rates, viscosities, yield stresses, SPS stresses and concentrations from the
// current velocities and pressures.
void Simulation::update_rheology(std::uint32_t* neighbours) {
  Particles& p = p_;
  const std::size_t n = p.size();
  if (need_gradient_) {
    with_kernel(cfg_.kernel, cfg_.h(), [&](const auto& kernel) {
      VelocityGradient vg = velocity_gradient(cfg_, p, phases_);
      vg.yield_moment = !eta_yield_.empty();
      auto run = [&](auto moments) {
        GradientPass<decltype(moments)::value> g{vg,
                                                 sps_,
                                                 cfg_.sps,
                                                 p,
                                                 neighbours,
                                                 eta_yield_.empty() ? nullptr : eta_yield_.data(),
                                                 yield_L_.empty() ? nullptr : yield_L_.data()};
        for_each_pair(serial_, neighbours_, p.pos, kernel, g);
      };
      if (vg.correct || vg.yield_moment)
        run(std::true_type{});
      else
        run(std::false_type{});
    });
  }
  loop_.each(n, [&](std::size_t i) { rheology_outside_pass1(i); });
}

}  // namespace sedsph
