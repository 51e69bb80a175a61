// The time-step bounds of one evaluation and the step they give (MODEL.md §9, P-27...P-30).
#include "solver/time_step.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "solver/simulation.hpp"

namespace sedsph {

const char* to_string(DtLimit l) {
  switch (l) {
    case DtLimit::Force:
      return "force";
    case DtLimit::Courant:
      return "courant";
    case DtLimit::Darcy:
      return "darcy";
    default:
      return "viscous";
  }
}

// The force bound sqrt(h/|f|max) (P-27), the Courant bound h/(c + h sigma) (P-28, P-29) and the
// viscous bound 0.125 h^2/nu (P-30), from the force pass's per-thread totals.
void Simulation::update_bounds() {
  const Particles& p = p_;
  const std::size_t n = p.size();
  ForceTotals all;  // the threads' slots merged (maxima, the first particle with each, pairs)
  for (const ForceTotals& t : force_totals_) {
    all.sigma = std::max(all.sigma, t.sigma);
    if (t.courant >= 0) all.note_courant(t.courant, t.courant_at);
    if (t.viscous >= 0) all.note_viscous(t.viscous, t.viscous_at);
    all.pairs += t.pairs;
  }
  courant_at_ = all.courant_at;
  viscous_at_ = all.viscous_at;
  std::atomic<double> fmax2_all{0.0}, cmax_all{0.0}, numax_all{std::max(0.0, all.viscous)};
  loop_.ranges(n, [&](std::size_t b, std::size_t e) {
    double f2 = 0, c = 0, nu = 0;
    for (std::size_t i = b; i < e; ++i) {
      if (p.kind[i] != Kind::Fluid) continue;
      f2 = std::max(f2, norm2(p.acc[i]));  // (one square root at the end: the same maximum)
      c = std::max(c, pair_in_.sound[i]);
      // the yield stress outside the laminar term is explicit: its viscosity bounds the step too
      if (!eta_yield_.empty()) nu = std::max(nu, (p.eta[i] + eta_yield_[i]) * pair_in_.inv_rho[i]);
    }
    atomic_max(fmax2_all, f2);
    atomic_max(cmax_all, c);
    atomic_max(numax_all, nu);
  });
  const double h = cfg_.h();
  const double fmax2 = fmax2_all.load(), cmax = cmax_all.load(), smax = all.sigma,
               numax = numax_all.load();
  const double fmax = std::sqrt(fmax2);
  bounds_.force = fmax > 0 ? std::sqrt(h / fmax) : HUGE_VAL;
  bounds_.courant = h / (cmax + h * smax);
  // The implicit update is stable at any step, but the viscosities it uses lag the velocities
  // (Picard): implicit.viscous_factor times the explicit bound keeps that lag small.
  const double visc_factor =
      cfg_.viscous_update == ViscousUpdate::Implicit ? cfg_.implicit.viscous_factor : 1.0;
  bounds_.viscous = numax > 0 && visc_factor > 0 ? visc_factor * 0.125 * h * h / numax : HUGE_VAL;
  // The pairs outside the implicit update's scope (between Newtonian phases, whose nu is a
  // constant of each phase) keep the explicit bound itself.
  if (cfg_.viscous_update == ViscousUpdate::Implicit &&
      cfg_.implicit.scope == ImplicitScope::Sediment)
    for (const PhaseData& ph : phases_)
      if (!ph.sediment && ph.nu > 0)
        bounds_.viscous = std::min(bounds_.viscous, 0.125 * h * h / ph.nu);
  timings_.pairs += all.pairs;
}

double Simulation::next_dt(const TimeStepBounds& b, DtLimit& limit) const {
  const double f = cfg_.cfl * b.force, c = cfg_.cfl * b.courant, v = b.viscous;
  double dt = f;
  limit = DtLimit::Force;
  if (c < dt) {
    dt = c;
    limit = DtLimit::Courant;
  }
  if (v < dt) {
    dt = v;
    limit = DtLimit::Viscous;
  }
  return dt;
}

}  // namespace sedsph
