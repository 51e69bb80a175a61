// The case keys of the arrays of tables [[phase]] and [[gauge]] (the geometry's:
// case_keys_geometry.cpp).
#include "io/case_key_makers.hpp"
#include "io/case_keys.hpp"

namespace sedsph::case_keys {

using namespace make;

namespace {

const Names<Rheology> kRheologyNames{{"newtonian", Rheology::Newtonian}, {"hbp", Rheology::HBP}};
const Names<YieldPressure> kYieldPressureNames{{"effective", YieldPressure::MinusBackground},
                                               {"total", YieldPressure::Total}};
const Names<Friction> kFrictionNames{
    {"mohr_coulomb", Friction::MohrCoulomb}, {"mu_i", Friction::MuI}, {"mu_iv", Friction::MuIv}};

using P = PhaseConfig;

const Table<PhaseConfig> kPhase = [] {
  auto t = array<P>("phase", true, " (one or more)");
  const auto hbp = [](const P& p) { return p.rheology == Rheology::HBP; };
  const std::string only_hbp = "with rheology = \"hbp\"";
  auto h = [&](Key<P> k) { return only_if<P>(std::move(k), hbp, only_hbp); };
  const auto mc = [](const P& p) {
    return p.rheology == Rheology::HBP && p.friction == Friction::MohrCoulomb;
  };
  const auto mu_i = [](const P& p) {
    return p.rheology == Rheology::HBP && p.friction == Friction::MuI;
  };
  auto with_mc = [&](Key<P> k) {
    return only_if<P>(std::move(k), mc, "with rheology = \"hbp\" and friction = \"mohr_coulomb\"");
  };
  auto with_mu_i = [&](Key<P> k) {
    return only_if<P>(std::move(k), mu_i, "with rheology = \"hbp\" and friction = \"mu_i\"");
  };
  const auto mu_iv = [](const P& p) {
    return p.rheology == Rheology::HBP && p.friction == Friction::MuIv;
  };
  auto with_mu_iv = [&](Key<P> k) {
    return only_if<P>(std::move(k), mu_iv, "with rheology = \"hbp\" and friction = \"mu_iv\"");
  };
  const auto pore = [mu_iv](const P& p) { return mu_iv(p) && p.pore_pressure; };
  auto with_pore = [&](Key<P> k) {
    return only_if<P>(std::move(k), pore, "with friction = \"mu_iv\" and pore_pressure = true");
  };
  const auto grains = [mu_i, pore](const P& p) { return mu_i(p) || pore(p); };
  t.keys = {
      string<P>("name", &P::name, std::nullopt, "unique name, used by `[[fluid]]`"),
      choice<P>("rheology", &P::rheology, kRheologyNames, Rheology::Newtonian,
                "Newtonian, or Herschel–Bulkley–Papanastasiou (sediment, MODEL.md §5)"),
      number<P>("rho0", &P::rho0, "kg/m³", std::nullopt, {0, 1e5, true},
                "reference density (particle mass ρ0·dx²)"),
      number<P>("nu", &P::nu, "m²/s", 1e-6, {0, 1e6}, "kinematic viscosity (Newtonian)"),
      h(number<P>("mu0", &P::mu0, "Pa·sⁿ", 0.0, {0, 1e9}, "HBP consistency")),
      h(number<P>("n", &P::n, "–", 1.0, {0, 5, true}, "HBP flow index")),
      h(number<P>("m", &P::m, "s", 100.0, {0, 1e9, true}, "Papanastasiou growth parameter")),
      h(choice<P>("friction", &P::friction, kFrictionNames, Friction::MohrCoulomb,
                  "the yield stress's friction: \"mohr_coulomb\", p' sin φ (MODEL.md §5, the "
                  "paper), or \"mu_i\", μ(I) p' with μ(I) = μs + (μ2 − μs)/(I0/I + 1) and the "
                  "inertial number I = |γ̇| d/sqrt(p'/ρs) (Jop, Forterre & Pouliquen 2006; beyond "
                  "the paper), regularised at small |γ̇| as the HBP yield part is (η = τ_y (1 − "
                  "e^(−m|γ̇|))/|γ̇|, at most eta_max), or \"mu_iv\", μ(I_v) p' with the viscous "
                  "number I_v = η_f|γ̇|/p' (Boyer, Guazzelli & Pouliquen 2011; "
                  "docs/MODEL_PORE_PRESSURE.md; beyond the paper)")),
      with_mc(number<P>("friction_angle", &P::phi_deg, "°", 0.0, {0, 89}, "Mohr–Coulomb φ")),
      with_mu_i(number<P>("mu_s", &P::mu_s, "–", 0.382, {0, 5},
                          "μ(I)'s static friction μs (glass beads: tan 20.9°, Jop et al. 2006)")),
      with_mu_i(number<P>("mu_2", &P::mu_2, "–", 0.644, {0, 5},
                          "μ(I)'s limit μ2 at large I (glass beads: tan 32.8°, Jop et al. 2006)")),
      with_mu_i(number<P>("i0", &P::i0, "–", 0.279, {0, 100, true},
                          "μ(I)'s I0 (glass beads: 0.279, Jop et al. 2006)")),
      with_mu_iv(number<P>("viscous_mu_1", &P::viscous_mu_1, "–", 0.32, {0, 5},
                           "μ(I_v)'s μ1 (Boyer et al. 2011: 0.32)")),
      with_mu_iv(number<P>("viscous_mu_2", &P::viscous_mu_2, "–", 0.7, {0, 5},
                           "μ(I_v)'s μ2 (Boyer et al. 2011: 0.7)")),
      with_mu_iv(number<P>("viscous_i0", &P::viscous_i0, "–", 0.005, {0, 100, true},
                           "μ(I_v)'s I0 (Boyer et al. 2011: 0.005)")),
      with_mu_iv(number<P>("phi_m", &P::phi_m, "–", 0.585, {0, 1, true},
                           "the jamming volume fraction φ_m of μ(I_v) and φ_eq = φ_m/(1 + √I_v) "
                           "(Boyer et al. 2011: 0.585)")),
      with_mu_iv(number<P>("liquid_viscosity", &P::liquid_viscosity, "Pa·s", std::nullopt,
                           {0, 1e3, true}, "the pore liquid's dynamic viscosity η_f in I_v")),
      with_mu_iv(boolean<P>("pore_pressure", &P::pore_pressure, false,
                            "each particle carries its volume fraction φ and excess pore pressure "
                            "p_e: dilatancy, Darcy diffusion and p' = P − P_background − p_e "
                            "(docs/MODEL_PORE_PRESSURE.md)")),
      with_pore(number<P>("volume_fraction", &P::volume_fraction, "–", std::nullopt, {0, 1, true},
                          "the initial volume fraction φ of the grains")),
      with_pore(number<P>("dilatancy_k", &P::dilatancy_k, "–", 1.0, {0, 100},
                          "K of tan ψ = K (φ − φ_eq) (Iverson & George 2014: 1)")),
      with_pore(number<P>("compressibility_a", &P::compressibility_a, "–", 0.01, {0, 10, true},
                          "a of the skeleton's compressibility α = a/(φ (p' + σ0)) (Iverson & "
                          "George 2014: 0.01–0.3)")),
      with_pore(number<P>("compressibility_sigma0", &P::compressibility_sigma0, "Pa", 1000.0,
                          {0, 1e9, true}, "σ0 of α (Iverson & George 2014: 1000 Pa)")),
      with_pore(number<P>("kozeny_constant", &P::kozeny, "–", 180.0, {0, 1e6, true},
                          "C of the Carman–Kozeny permeability k = d² (1 − φ)³/(C φ²)")),
      only_if<P>(number<P>("grain_diameter", &P::grain_diameter, "m", std::nullopt, {0, 1, true},
                           "grain diameter d in the inertial number and the permeability"),
                 grains, "with friction = \"mu_i\", or \"mu_iv\" and pore_pressure = true"),
      with_mu_i(number<P>("grain_density", &P::grain_density, "kg/m³", {}, {0, 1e5, true},
                          "the grains' density ρs in the inertial number",
                          {"rho0", [](const P& p, const Config&) { return p.rho0; }})),
      h(number<P>("cohesion", &P::cohesion, "Pa", 0.0, {0, 1e9}, "Mohr–Coulomb c")),
      h(number<P>("yield_stress", &P::tau_y, "Pa", 0.0, {0, 1e9},
                  "constant yield stress added to Mohr–Coulomb (Bingham fluids)")),
      h(number<P>("shear_rate_min", &P::shear_rate_min, "1/s", 1e-6, {0, 1e6, true},
                  "floor on |γ̇| in the HBP law")),
      h(number<P>("eta_max", &P::eta_max, "Pa·s", 1e30, {0, 1e30, true},
                  "cap on the effective viscosity")),
      h(choice<P>("yield_pressure", &P::yield_pressure, kYieldPressureNames,
                  YieldPressure::MinusBackground,
                  "p' in the yield stress: \"effective\" (P − P_background) or \"total\" (P)")),
      h(boolean<P>(
          "frozen", &P::frozen, false,
          "rigid phase (the fixed-bed limit): its particles never move, and the water sees "
          "them as a no-slip wall")),
  };
  return t;
}();

}  // namespace

const Table<PhaseConfig>& phase_table() { return kPhase; }
using G = GaugeConfig;
const Names<GaugeKind> kGaugeKindNames{{"point", GaugeKind::Point}, {"line", GaugeKind::Line}};

const Table<GaugeConfig> kGauge = [] {
  auto t = array<G>("gauge", false, " (zero or more): a measurement written to gauges/NAME.csv");
  const auto point = [](const G& g) { return g.kind == GaugeKind::Point; };
  const auto line = [](const G& g) { return g.kind == GaugeKind::Line; };
  t.keys = {
      string<G>("name", &G::name, std::nullopt,
                "unique; letters, digits, '_', '-', '.': the file gauges/NAME.csv"),
      choice<G>(
          "kind", &G::kind, kGaugeKindNames, GaugeKind::Point,
          "\"point\": pressure, u, w, density, Shepard-interpolated over the fluid "
          "neighbours (\"dry\" where their kernel sum is below min_kernel_sum); \"line\": on "
          "the vertical line x, the free-surface elevation and the top of each phase: the highest "
          "z where the kernel sum of the fluid (of the phase) reaches ½"),
      only_if<G>(vec<G>("at", &G::at, "m", std::nullopt, "the point (inside the [domain] box)"),
                 point, "with kind = \"point\""),
      only_if<G>(number<G>("x", &G::x, "m", std::nullopt, {-1e9, 1e9}, "the line's x"), line,
                 "with kind = \"line\""),
      number<G>("interval", &G::interval, "s", 0.0, {0, 1e9},
                "time between rows (0: run.series_interval)"),
      only_if<G>(number<G>("min_kernel_sum", &G::min_kernel_sum, "–", 0.5, {0, 1, true},
                           "\"dry\" below this kernel sum sum_j V_j W_j of the fluid: ½ in open "
                           "water; a point on a wall sees about ½ of a kernel, in a corner ¼"),
                 point, "with kind = \"point\""),
  };
  return t;
}();

const Table<GaugeConfig>& gauge_table() { return kGauge; }

}  // namespace sedsph::case_keys
