// A rate evaluation (MODEL.md §3-§9), in the order its passes read each other's results:
//   per particle   pressure (EOS) and the force pass's inputs       solver/particle_inputs.hpp
//   gradient pass  shear rate, viscosity, yield and SPS stress, C   solver/gradient_pass.cpp
//   wall pressure  the extrapolated walls' pressure                 solver/wall_pressure.hpp
//   force pass     momentum, continuity, walls, options' sums       solver/force_pass.*
//   bounds         the time-step bounds                             solver/time_step.*
#include <omp.h>

#include <algorithm>
#include <chrono>

#include "core/pair_loop.hpp"
#include "solver/particle_inputs.hpp"
#include "solver/simulation.hpp"
#include "solver/wall_pressure.hpp"

namespace sedsph {

void Simulation::compute_rates() {
  const auto t_start = std::chrono::steady_clock::now();
  Particles& p = p_;
  const std::size_t n = p.size();
  // pressure from the EOS, and the per-particle inputs of the force pass
  pair_in_.resize(n);
  if (cfg_.tensile_correction) pair_in_.tensile.resize(n);
  // (the lanes read the SPS stress by component)
  const bool sps_components = lanes_ && lanes_force_ && cfg_.sps;
  const std::vector<SymTensor>& stress_in = lagged_sps_ ? p.sps_lagged : p.stress;
  if (sps_components) {
    pair_in_.stress_xx.resize(n);
    pair_in_.stress_xz.resize(n);
    pair_in_.stress_zz.resize(n);
  }
  auto copy_sps = [&](std::size_t i) {
    pair_in_.stress_xx[i] = stress_in[i].xx;
    pair_in_.stress_xz[i] = stress_in[i].xz;
    pair_in_.stress_zz[i] = stress_in[i].zz;
  };
  if (!need_gradient_) {
    // Without pass 1 the per-particle inputs are one loop (one parallel region instead of three:
    // docs/DECISIONS.md, "fewer parallel regions").
    loop_.each(n, [&](std::size_t i) {
      pressure_and_inputs(i);
      rheology_outside_pass1(i);
      if (sps_components) copy_sps(i);
    });
  } else {
    loop_.each(n, [&](std::size_t i) { pressure_and_inputs(i); });
  }
  force_totals_.assign(static_cast<std::size_t>(std::max(1, omp_get_max_threads())), ForceTotals{});
  const bool implicit = cfg_.viscous_update == ViscousUpdate::Implicit;
  // the implicit rows sized by the gradient pass's neighbour counts (else at each list build)
  const bool count_here = implicit && need_gradient_;
  if (count_here) neighbour_count_.assign(n, 0);
  if (cfg_.yield_term == YieldTerm::StressDivergence) {
    eta_yield_.assign(n, 0.0);
    yield_L_.assign(n, SymTensor{1.0, 0.0, 1.0});
  }
  if (need_gradient_) {
    update_rheology(count_here ? neighbour_count_.data() : nullptr);
    if (sps_components) loop_.each(n, copy_sps);
  }
  if (cfg_.boundary == BoundaryMethod::Extrapolated) {
    with_kernel(cfg_.kernel, cfg_.h(), [&](const auto& kernel) {
      const WallPressurePass w{p, cfg_.gravity, cfg_.gravity + body_force_, phases_, p};
      for_each_pair(serial_, neighbours_, p.pos, kernel, w);
    });
  }
  if (implicit) {  // rows of the implicit viscous system
    if (count_here) size_rows();
    // Without Picard re-evaluations every solve uses this evaluation's viscosities: the rows
    // then carry nu_ij geo, and the assembly computes no pair viscosity.
    csr_.with_nu = cfg_.implicit.picard == 0;
  }
  if (wall_loads_) wall_force_.assign(n * cfg_.phases.size(), Vec{});
  run_force_pass(stress_in);
  update_bounds();
  ++timings_.evaluations;
  timings_.rates +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
}

}  // namespace sedsph
