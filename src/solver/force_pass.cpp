// The force pass of one evaluation: its variant chosen once from the case (the phase mix, the
// lagged gradient's sums, the options' sums), set up by name, and run over every pair.
#include "solver/force_pass.hpp"

#include "solver/case_physics.hpp"
#include "solver/simulation.hpp"

namespace sedsph {

// Each term of the pass from the set-up, by name (an absent term, and RadialForce, are empty).
template <PhaseMix Mix, FusedSums Fused, bool Extras, bool Xsph>
template <class T>
T ForcePass<Mix, Fused, Extras, Xsph>::make(const ForceSetup& s) {
  const Config& c = s.cfg;
  if constexpr (std::is_same_v<T, LaggedGradientTerm>)
    return {s.vg};
  else if constexpr (std::is_same_v<T, InterfaceTerm>)
    return {c.interface_k};
  else if constexpr (std::is_same_v<T, TensileTerm>)
    return {s.inv_w_dp};
  else if constexpr (std::is_same_v<T, PressureTerm>)
    return {c.pressure_gradient == PressureForm::Grenier};
  else if constexpr (std::is_same_v<T, Laminar>)
    return {&s.p,
            &s.phases,
            s.conc_in,
            c.viscous_update == ViscousUpdate::Implicit,
            c.implicit.scope == ImplicitScope::All,
            s.csr,
            c.dx};
  else if constexpr (std::is_same_v<T, ArtificialViscosityTerm>)
    return {c.artificial_alpha, s.h};
  else if constexpr (std::is_same_v<T, ParticleStressTerm>)
    return {c.sps, s.yield_divergence, s.stress_in.data(), s.yield_L};
  else if constexpr (std::is_same_v<T, ContinuityTerm>)
    return {c.continuity == ContinuityForm::Grenier};
  else if constexpr (std::is_same_v<T, DensityDiffusionTerm<kMany>>)
    return {c.diffusion != DensityDiffusion::None,
            c.diffusion == DensityDiffusion::Fourtakas,
            s.delta_h_c0,
            c.gravity,
            s.eos[0],
            &s.eos};
  else if constexpr (std::is_same_v<T, ShiftingTerm>)
    return {s.inv_w_dx};
  else if constexpr (std::is_same_v<T, XsphTerm>)
    return {c.xsph};
  else if constexpr (std::is_same_v<T, RepulsiveForceTerm>)
    return {s.wall};
  else if constexpr (std::is_same_v<T, WallViscosityTerm>)
    return {c.wall_viscosity};
  else if constexpr (std::is_same_v<T, ExtrapolatedPressureTerm> ||
                     std::is_same_v<T, DynamicPressureTerm>)
    return {c.artificial_alpha, s.h, c.any_free_slip_wall()};
  else
    return T{};  // Absent, RadialForce
}

void Simulation::run_force_pass(const std::vector<SymTensor>& stress_in) {
  Particles& p = p_;
  const double h = cfg_.h();
  const bool implicit = cfg_.viscous_update == ViscousUpdate::Implicit;
  with_kernel(cfg_.kernel, h, [&](const auto& kernel) {
    const ForceSetup setup{
        .p = p,
        .phases = phases_,
        .cfg = cfg_,
        .wall = wall_,
        .eos = eos_,
        .in = pair_in_,
        .totals = force_totals_,
        .h = h,
        .iota2 = 0.01 * h * h,  // (MODEL.md §4: iota^2 = 0.01 h^2)
        .delta_h_c0 = cfg_.diffusion_delta * h * c0_,
        .body_force = body_force_,
        .csr = implicit ? &csr_ : nullptr,
        .stress_in = stress_in,
        .conc_in = p.rheology_fields ? (lagged_rheology_ ? p.conc_lagged : p.conc).data() : nullptr,
        .vg = velocity_gradient(cfg_, p, phases_),
        .sps_model = sps_,
        .yield_divergence = !eta_yield_.empty(),
        .yield_L = yield_L_.data(),
        .inv_w_dx = cfg_.shifting > 0 ? 1.0 / kernel.W(cfg_.dx) : 0.0,
        .inv_w_dp =
            cfg_.tensile_correction ? 1.0 / kernel.W(pair::tensile_spacing(cfg_.kernel) * h) : 0.0,
        .lanes = lanes_,
        .wall_force = wall_loads_ ? wall_force_.data() : nullptr};
    auto run = [&](auto mix, auto fused, auto extras, auto xsph) {
      const ForcePass<decltype(mix)::value, decltype(fused)::value, decltype(extras)::value,
                      decltype(xsph)::value>
          f(setup, p);
      if (brute_force_)
        for_each_pair_brute_force(neighbours_, p.pos, kernel, f);
      else
        for_each_pair(serial_, neighbours_, p.pos, kernel, f);
    };
    // (shifting's sums and the tensile correction's W are in the XSPH variant)
    const bool extras = force_pass_extras();
    const bool xsph = cfg_.xsph > 0 || cfg_.shifting > 0 || cfg_.tensile_correction;
    auto with_options = [&](auto mix, auto fused) {
      if (extras && xsph)
        run(mix, fused, std::true_type{}, std::true_type{});
      else if (extras)
        run(mix, fused, std::true_type{}, std::false_type{});
      else if (xsph)
        run(mix, fused, std::false_type{}, std::true_type{});
      else
        run(mix, fused, std::false_type{}, std::false_type{});
    };
    using One = std::integral_constant<PhaseMix, PhaseMix::OneNewtonian>;
    using OneHBP = std::integral_constant<PhaseMix, PhaseMix::OneHBP>;
    using Many = std::integral_constant<PhaseMix, PhaseMix::Many>;
    using NotFused = std::integral_constant<FusedSums, FusedSums::None>;
    using StrainConc = std::integral_constant<FusedSums, FusedSums::StrainConc>;
    auto fused_or_not = [&](auto mix) {
      if (!fused_sps_)
        with_options(mix, NotFused{});
      else if (cfg_.gradient_correction)
        with_options(mix, std::integral_constant<FusedSums, FusedSums::Gradient>{});
      else
        with_options(mix, std::integral_constant<FusedSums, FusedSums::Strain>{});
    };
    if (phases_.size() == 1 && phases_[0].sediment) {
      if (lagged_rheology_)
        with_options(OneHBP{}, StrainConc{});
      else
        with_options(OneHBP{}, NotFused{});
    } else if (phases_.size() == 1) {
      fused_or_not(One{});  // (water: lagged_rheology_ needs a sediment phase)
    } else if (lagged_rheology_) {
      with_options(Many{}, StrainConc{});
    } else {
      fused_or_not(Many{});
    }
  });
}

}  // namespace sedsph
