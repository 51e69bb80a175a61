// The pore-pressure feedback of a saturated granular phase (docs/MODEL_PORE_PRESSURE.md): once a
// step, each such particle's excess pore pressure diffuses by Darcy's law and is driven by the
// skeleton's dilation, and its volume fraction follows the dilation (PP-5, PP-10, PP-11).
#include <algorithm>
#include <atomic>
#include <cmath>

#include "core/balanced_loop.hpp"
#include "core/pair_loop.hpp"
#include "physics/phases.hpp"
#include "solver/simulation.hpp"

namespace sedsph {

namespace {

// div(kappa grad p_e) at each pore-pressure particle (PP-8): between two of them the Cleary-
// Monaghan pair term; a liquid neighbour is drained (p_e = 0 at the bed's surface);
// walls, dry sediment and other phases take no flux (impermeable).
struct DarcyPass {
  const Particles& p;
  const std::vector<PhaseData>& phases;
  const std::vector<double>& kappa;  // each pore particle's mobility k/eta_f
  double eta2;                       // 0.01 h^2
  std::vector<double>& out;

  bool wants(std::size_t i) const {
    return p.kind[i] == Kind::Fluid && phases[p.phase[i]].pore_pressure;
  }
  double begin(std::size_t) const { return 0.0; }
  void pair(std::size_t i, const Neighbour& nb, double& a) const {
    const std::size_t j = nb.j;
    if (p.kind[j] != Kind::Fluid) return;
    const PhaseData& pj = phases[p.phase[j]];
    const double Vj = p.mass[j] / p.rho[j];
    if (pj.pore_pressure)
      a += pore::darcy_pair(Vj, kappa[i], kappa[j], p.p_excess[i] - p.p_excess[j], nb.r2, nb.F,
                            eta2);
    else if (!pj.sediment)
      a += pore::darcy_pair_drained(Vj, kappa[i], p.p_excess[i], nb.r2, nb.F, eta2);
  }
  void end(std::size_t i, double& a) const { out[i] = a; }
};

}  // namespace

void Simulation::pore_pressure_step(double dt) {
  Particles& p = p_;
  const std::size_t n = p.size();
  auto is_pore = [&](std::size_t i) {
    return p.kind[i] == Kind::Fluid && phases_[p.phase[i]].pore_pressure;
  };
  pore_kappa_.resize(n);
  pore_darcy_.resize(n);
  loop_.each(n, [&](std::size_t i) {
    pore_kappa_[i] = is_pore(i) ? pore::mobility(p.phi[i], phases_[p.phase[i]].pore) : 0.0;
  });
  const double h = cfg_.h();
  with_kernel(cfg_.kernel, h, [&](const auto& kernel) {
    const DarcyPass d{p, phases_, pore_kappa_, 0.01 * h * h, pore_darcy_};
    for_each_pair(serial_, neighbours_, p.pos, kernel, d);
  });
  // PP-10, PP-11: explicit over the step; the shear rate and pressure are the half step's.
  std::atomic<double> ratio{HUGE_VAL};  // the smallest alpha/kappa (the Darcy bound)
  loop_.ranges(n, [&](std::size_t b, std::size_t e) {
    double r = HUGE_VAL;
    for (std::size_t i = b; i < e; ++i) {
      if (!is_pore(i)) continue;
      const PhaseData& ph = phases_[p.phase[i]];
      const pore::State s =
          pore::advance(p.phi[i], p.p_excess[i], p.shear_rate[i], effective_pressure(ph, p, i),
                        pore_darcy_[i], dt, ph.pore);
      p.phi[i] = s.phi;
      p.p_excess[i] = s.p_e;
      if (pore_kappa_[i] > 0) r = std::min(r, s.alpha / pore_kappa_[i]);
    }
    atomic_min(ratio, r);
  });
  // explicit diffusion of D = kappa/alpha: the viscous bound's form (P-30)
  pore_dt_ = 0.125 * h * h * ratio.load();
}

}  // namespace sedsph
