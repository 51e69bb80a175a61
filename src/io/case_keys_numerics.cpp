// The case keys of [numerics], [implicit], [boundary], [checks] and [analysis].
#include "io/case_key_makers.hpp"
#include "io/case_keys.hpp"

namespace sedsph::case_keys {

using namespace make;

namespace {

const Names<GradientTiming> kGradientNames{{"current", GradientTiming::Current},
                                           {"lagged", GradientTiming::Lagged}};
const Names<DensityDiffusion> kDiffusionNames{{"none", DensityDiffusion::None},
                                              {"molteni", DensityDiffusion::MolteniColagrossi},
                                              {"fourtakas", DensityDiffusion::Fourtakas}};
const Names<XsphStages> kXsphStageNames{{"both", XsphStages::Both},
                                        {"predictor", XsphStages::Predictor}};
const Names<Integrator> kIntegratorNames{{"symplectic", Integrator::Symplectic},
                                         {"leapfrog", Integrator::Leapfrog},
                                         {"verlet", Integrator::Verlet}};
const Names<StartMass> kStartMassNames{{"rest", StartMass::Rest},
                                       {"compressed", StartMass::Compressed}};
const Names<ViscousUpdate> kViscousNames{{"explicit", ViscousUpdate::Explicit},
                                         {"implicit", ViscousUpdate::Implicit}};
const Names<YieldTerm> kYieldTermNames{{"pair_viscosity", YieldTerm::PairViscosity},
                                       {"stress_divergence", YieldTerm::StressDivergence}};
const Names<ImplicitScope> kScopeNames{{"all", ImplicitScope::All},
                                       {"sediment", ImplicitScope::Sediment}};
const Names<RepulsionForm> kRepulsionNames{{"guide", RepulsionForm::Guide},
                                           {"sphysics2d", RepulsionForm::SPHysics2D}};

using C = Config;

const Table<Config> kNumerics = [] {
  auto t = plain<Config>("numerics", true, "");
  t.keys = {
      number<C>("dx", &C::dx, "m", std::nullopt, {0, 1e6, true}, "initial particle spacing"),
      number<C>("h_factor", &C::h_factor, "–", 1.3, {0.9, 3}, "smoothing length h = h_factor·dx"),
      choice<C>("kernel", &C::kernel, kernel_names(), KernelType::CubicSpline,
                "the cubic spline (MODEL.md §2) or Wendland's C2 kernel"),
      number<C>("cfl", &C::cfl, "–", 0.2, {0, 1, true},
                "Courant number C_r of the time step (MODEL.md §9)"),
      number<C>("sound_speed", &C::sound_speed, "m/s", 0.0, {0, 1e6},
                "c0; 0 derives c0 = sound_coef·sqrt(g·h_swl)"),
      number<C>("sound_coef", &C::sound_coef, "–", 10.0, {0, 1e3, true}, "SPHysics's `coef`"),
      number<C>("h_swl", &C::h_swl, "m", 0.0, {0, 1e6},
                "still-water depth for c0; 0 takes the height spanned by the fluid blocks"),
      choice<C>("continuity", &C::continuity, continuity_names(), ContinuityForm::Grenier,
                "Grenier's (P-9) or the classic (P-6) continuity equation"),
      // Its default depends on the phases, which come later: io/case_file.cpp resolves it.
      choice<C>("pressure_gradient", &C::pressure_gradient, pressure_names(),
                PressureForm::Symmetric,
                "\"grenier\": −Σ m_j ((P_i+P_j)/(ρ_iρ_j) + R_ij)∇W, the energy-conjugate of "
                "Grenier's continuity (stable across the water–sand density jump); "
                "\"symmetric\": −Σ m_j (P_i/ρ_i² + P_j/ρ_j² + R_ij)∇W as printed for P-10 (with "
                "Grenier continuity it blows up at a density ratio of 1.9; single-phase, it is the "
                "paper's and the validated granular collapse's, docs/VALIDATION.md)",
                "\"grenier\" if the continuity is Grenier's and the phases differ in ρ0, else "
                "\"symmetric\""),
      boolean<C>("sps", &C::sps, false, "Smagorinsky SPS stress between water particles (P-8)"),
      choice<C>("velocity_gradient", &C::velocity_gradient, kGradientNames, GradientTiming::Current,
                "which velocity gradient an evaluation's rheology reads. \"current\": this "
                "evaluation's (a gradient pass before the force pass, as MODEL.md §4–§6 write "
                "it); \"lagged\": the force pass sums the gradient's symmetric part (and, with a "
                "sediment phase, the concentration's kernel sums) itself, and each evaluation "
                "takes the SPS stress, the shear rate (hence the HBP viscosity) and the "
                "concentration C of Owen's viscosity from the evaluation before it, half a time "
                "step old, as DualSPHysics does for the SPS stress; the Mohr–Coulomb yield stress "
                "still takes the current pressure. One neighbour pass fewer per evaluation (a "
                "speed-only approximation: see below). With a sediment phase it needs "
                "gradient_correction = false, yield_term = \"pair_viscosity\" and, with the "
                "implicit update, implicit.picard = 0 (each an error otherwise); a fresh start "
                "takes the start state's rheology as its first lagged one; the lagged fields are "
                "saved in checkpoints"),
      number<C>("artificial_viscosity", &C::artificial_alpha, "–", 0.0, {0, 10},
                "Monaghan α, added to the laminar term (0: off)"),
      choice<C>("density_diffusion", &C::diffusion, kDiffusionNames, DensityDiffusion::None,
                "none, Molteni & Colagrossi (2009) or Fourtakas et al. (2019)"),
      number<C>("density_diffusion_delta", &C::diffusion_delta, "–", 0.1, {0, 1},
                "δ of the density diffusion"),
      number<C>("xsph", &C::xsph, "–", 0.0, {0, 1}, "XSPH ε for the position update (0: off)"),
      choice<C>("xsph_stages", &C::xsph_stages, kXsphStageNames, XsphStages::Both,
                "where XSPH moves the particles: \"both\" half steps, or \"predictor\" only "
                "(SPHysics2D's symplectic step, whose full step moves them with their velocities "
                "alone)"),
      choice<C>(
          "integrator", &C::integrator, kIntegratorNames, Integrator::Symplectic,
          "\"symplectic\": MODEL.md §9's step, two rate evaluations (at the half step and the "
          "end); \"leapfrog\": kick-drift-kick, one evaluation a step at the drifted positions "
          "with the velocities and densities predicted to the step's end (second order; "
          "SWIFT's and GADGET's scheme; MODEL.md M-52); \"verlet\": DualSPHysics's, one evaluation "
          "a step, "
          "u(n+1) = u(n−1) + 2Δt u̇(n), every 40th step from u(n) (MODEL.md M-53). Both need "
          "numerics.viscous_update = "
          "\"explicit\" and, with XSPH, xsph_stages = \"both\" (XSPH then moves the drift). "
          "The pressure written is that of the corrected density"),
      boolean<C>("tensile_correction", &C::tensile_correction, false,
                 "Monaghan's (2000) tensile correction as SPHysics2D applies it with its cubic "
                 "spline and Wendland kernels: (R_i + R_j)(W/W(Δp))⁴ added to P_i/ρ_i² + "
                 "P_j/ρ_j², R = 0.01 P/ρ² for P > 0 and 0.2 |P|/ρ² otherwise, Δp = h/1.5 (cubic) "
                 "or h/2 (Wendland); fluid pairs only (MODEL.md M-18)"),
      number<C>("shifting", &C::shifting, "–", 0.0, {0, 10},
                "particle shifting coefficient A of Lind et al. (2012) (0: off): each step moves "
                "a fluid particle by −A h |u_i| Δt ∇C_i, with ∇C_i = Σ_j V_j (1 + 0.2 "
                "(W_ij/W(dx))⁴) ∇W_ij over fluid and wall neighbours (Monaghan's tensile term "
                "keeps particles of a lattice from clumping). It keeps a strongly sheared lattice "
                "from breaking up (the Bingham channel and a Poiseuille flow at 250 s⁻¹ break up "
                "at about 0.6 s without it; docs/VALIDATION.md). Zero on a regular lattice. A "
                "particle at a free surface, where ∇·r = −Σ_j V_j r_ij·∇W_ij falls below "
                "d − 0.5 (1.5 in 2-D; Lee et al. 2008), is not shifted (rather than pushed out of "
                "the fluid); the velocities and densities are not corrected for the shift (Lind's "
                "A: 1–6; 0.5 keeps those flows ordered)"),
      number<C>("interface_k", &C::interface_k, "–", 0.08, {0, 1},
                "K of the interface term R_ij (P-11)"),
      boolean<C>("hydrostatic_init", &C::hydrostatic_init, true,
                 "start from hydrostatic densities: each fluid particle at the weight of the "
                 "fluid above it in its column (the fluid within ±dx/2 in x), a sediment "
                 "particle's background pressure the water part of it; with `boundary.method = "
                 "\"dynamic\"` the boundary particles too, at the weight above them extended "
                 "hydrostatically below the fluid (the nearest column within 3 dx for the outer "
                 "layers of side walls), so that the fluid does not first fall into the walls"),
      choice<C>("start_mass", &C::start_mass, kStartMassNames, StartMass::Rest,
                "with the hydrostatic start, each fluid particle's mass: \"rest\" ρ0 dx² "
                "(MODEL.md §1), or \"compressed\" its start density times its lattice cell, ρ dx² "
                "(ρ s² for a dynamic wall particle of spacing s), the weight above it then summed "
                "from the compressed densities, so that its volume m/ρ is its cell: with the rest "
                "mass the density exceeds the particles' number density by the compression and a "
                "column at rest needs a pressure gradient steeper by about three times it (2–3 % "
                "in the hydrostatic tank, which uses \"compressed\"; docs/VALIDATION.md)"),
      boolean<C>("gradient_correction", &C::gradient_correction, false,
                 "renormalised velocity gradient (exact for linear fields); the paper uses the "
                 "plain one"),
      choice<C>("viscous_update", &C::viscous_update, kViscousNames, ViscousUpdate::Explicit,
                "\"explicit\": the laminar term (Morris, with the pair viscosities of MODEL.md "
                "§6) in the forces, Δt bounded by 0.125 h²/ν_max (MODEL.md §9); \"implicit\": the "
                "same term by backward Euler in both stages of the symplectic step (conjugate "
                "gradients, src/solver/implicit_viscosity.cpp; options in [implicit]), with no "
                "viscous Δt bound — for viscoplastic sediment, whose η up to η_max makes the "
                "explicit bound 10–30× smaller than the acoustic one"),
      choice<C>("yield_term", &C::yield_term, kYieldTermNames, YieldTerm::PairViscosity,
                "how the HBP yield part τ_y(1 − e^(−m|γ̇|)) of a sediment's stress enters the "
                "momentum equation. \"pair_viscosity\" (the paper): inside η of the laminar term, "
                "harmonic mean between sediment particles (P-19). \"stress_divergence\": as each "
                "sediment particle's stress τ = η_y γ̇_αβ (η_y the yield part of η), through Σ_j "
                "m_j (τ_i/ρ_i² + τ_j/ρ_j²)·L̄_ij∇W_ij between sediment particles and with τ_j = "
                "τ_i mirrored on no-slip walls, where L̄_ij = (L_i + L_j)/2 and L_i = M_i⁻¹ "
                "renormalises the kernel gradient (M_i = −Σ_j V_j r_ij ⊗ ∇W_ij over fluid and "
                "no-slip wall neighbours; the identity where M_i is near singular, at free "
                "surfaces): the flux of a uniform stress is then exact (the plain cubic spline "
                "carries 1.0105 of it on a lattice at h = 1.3 dx) and the term stays "
                "antisymmetric, so momentum is conserved exactly; the laminar term keeps the "
                "power-law part μ0|γ̇|^(n−1), which is also what the `viscosity` output then "
                "shows. Needs `viscous_update = \"explicit\"`; Δt is bounded by the full η. The "
                "Bingham channel uses it (docs/VALIDATION.md): the harmonic mean of particle "
                "viscosities underestimates the stress at a yield surface, where η changes by "
                "orders of magnitude across one kernel"),
  };
  t.retired = {
      {"sps_stress",
       "replaced by numerics.velocity_gradient (\"lagged\" lags the SPS stress, and with a "
       "sediment phase the whole rheology)"},
      {"implicit_tolerance", "moved to [implicit] as implicit.tolerance"},
      {"implicit_picard", "moved to [implicit] as implicit.picard"},
      {"implicit_viscous_factor", "moved to [implicit] as implicit.viscous_factor"},
      {"implicit_scope", "moved to [implicit] as implicit.scope"},
  };
  return t;
}();

using I = ImplicitConfig;

const Table<ImplicitConfig> kImplicit = [] {
  auto t = plain<ImplicitConfig>("implicit", false,
                                 ": the implicit viscous update (`numerics.viscous_update = "
                                 "\"implicit\"`)");
  t.keys = {
      number<I>("tolerance", &I::tolerance, "–", 1e-6, {1e-14, 1e-2},
                "relative residual at which the conjugate-gradient solve stops"),
      integer<I>("picard", &I::picard, 1, 0, 20,
                 "re-evaluations of the viscosities from the solved velocities in the full step; "
                 "without one the yield stress lags a step and decelerating sediment is "
                 "under-braked (the granular collapse keeps 1; 0 is a speed-only approximation: "
                 "see below)"),
      number<I>("viscous_factor", &I::viscous_factor, "–", 8.0, {0, 1e6},
                "Δt ≤ this × the explicit viscous bound 0.125 h²/ν_max (0: no bound). Not for "
                "stability: the viscosities lag the velocities they act on, and this keeps the "
                "lag a few explicit steps long (docs/VALIDATION.md)"),
      choice<I>("scope", &I::scope, kScopeNames, ImplicitScope::All,
                "which pairs the implicit update takes: \"all\", or \"sediment\": only the pairs "
                "with a sediment particle (sediment–sediment, water–sediment with Owen's "
                "viscosity, sediment–wall); the pairs between Newtonian phases and their walls "
                "keep the explicit laminar term, and Δt its explicit bound 0.125 h²/ν of those "
                "phases (for water, 5 s at h = 0.0065 m: never limiting), and the water leaves "
                "the solve (a speed-only approximation: see below)"),
  };
  return t;
}();

const Table<Config> kBoundary = [] {
  auto t = plain<Config>("boundary", false, "");
  t.keys = {
      choice<C>("method", &C::boundary, boundary_names(), BoundaryMethod::Repulsive,
                "\"repulsive\" (Monaghan–Kos/Rogers, MODEL.md §8, the paper's), \"dynamic\" "
                "(DBC, DualSPHysics's) or \"extrapolated\": the wall particles carry the fluid's "
                "pressure extrapolated hydrostatically, P_w = (Σ_f P_f W + (g+f)·Σ_f ρ_f r_wf "
                "W)/Σ_f W ≥ 0 (Adami, Hu & Adams 2012), and enter the pressure and continuity "
                "sums with their volume (the wall's continuity term may compress the fluid but "
                "never stretch it below its rest density: walls push, never pull), so the fluid "
                "next to a wall has full kernel support; no-slip as for the repulsive walls. Each "
                "wall's layers × spacing must reach the support behind its line, 2h − dx/2 "
                "(refused otherwise)"),
      optional_number<C>("still_water_level", &C::swl, "m",
                         std::numeric_limits<double>::quiet_NaN(), "top of the fluid blocks", {},
                         "z of the still-water level in ε(z); without gravity ε(z) = 1"),
      number<C>("still_depth", &C::still_depth, "m", 0.0, {0},
                "h0 in ε(z); 0 takes the height of the fluid blocks"),
      choice<C>("repulsion", &C::repulsion, kRepulsionNames, RepulsionForm::Guide,
                "the repulsive force's form: \"guide\", MODEL.md §8 as the SPHysics guide prints "
                "it (A = 0.01 c_i²/h; ε(z) from the fluid particle's depth), or \"sphysics2d\", as "
                "SPHysics2D's code has it: A = (0.01 c_i²/β² − c_i u⊥/β)/h while the particle "
                "recedes (u⊥ > 0), 0.01 c_i²/(β² h) otherwise (β = sound_coef/10); ε(z) = |1 − "
                "z_b/h0| + 0.02 + |u_b|²/(2 g h0) from the wall particle's height z_b above the "
                "still water's bottom (1 within 0.02 h0 of it; 0.02 + the head above the "
                "still-water level)"),
      number<C>("epsilon_u_factor", &C::epsilon_u_factor, "–", {}, {0, 1e3},
                "factor of u⊥ in ε(u⊥) (the guide's 20; SPHysics2D's code uses 40)",
                {"20 (\"guide\"), 40 (\"sphysics2d\")",
                 [](const Config& s, const Config&) {
                   return s.repulsion == RepulsionForm::SPHysics2D ? 40.0 : 20.0;
                 }}),
      number<C>("wall_viscosity", &C::wall_viscosity, "m²/s", 0.0, {0, 1e3},
                "SPHysics2D's wall viscosity of its repulsive walls (0: off): V_i ν_w (r·∇W)/(r² "
                "+ ι²) u_ij on the fluid particle, from the wall particles that carry the "
                "repulsive force (SPHysics2D's Case1: 1e-5; MODEL.md M-36)"),
      boolean<C>("no_slip", &C::no_slip, true, "default of `wall.no_slip`"),
      boolean<C>("wall_shear", &C::wall_shear, false,
                 "no-slip wall particles also enter the velocity gradient (with Morris's "
                 "extrapolated velocity), so the shear rate, HBP viscosity and SPS stress next to "
                 "a wall see the wall's shear; off as in SPHysics (the paper's code). Needed for "
                 "viscoplastic channel flow; changes the granular collapse (docs/VALIDATION.md). "
                 "Not with dynamic walls"),
  };
  t.retired = {{"refined_coefficient",
                "replaced by boundary.repulsion = \"sphysics2d\" (SPHysics2D's refined "
                "coefficient, applied while the particle recedes, with its eps(z) and eps(u))"}};
  return t;
}();

const Table<Config> kChecks = [] {
  auto t = plain<Config>("checks", false, "");
  t.keys = {
      number<C>("dt_min", &C::dt_min, "s", 1e-9, {0, 1}, "the run stops if Δt falls below this"),
      number<C>("density_band", &C::density_band, "–", 0.2, {0, 10, true},
                "the run stops if any fluid particle has |ρ/ρ0 − 1| above this"),
      number<C>("max_escape_fraction", &C::max_escape_fraction, "–", 0.01, {0, 1},
                "the run stops if more than this fraction of the fluid has left the domain"),
  };
  return t;
}();

const Table<Config> kAnalysis = [] {
  auto t = plain<Config>("analysis", false, "");
  t.keys = {
      number<C>("front_min_neighbours", &C::front_threshold_neighbours, "–", 3.0, {0, 100},
                "a particle counts for a front or a profile if it has this many fluid "
                "neighbours"),
      number<C>("bed_speed_threshold", &C::bed_speed_threshold, "m/s", 0.2, {0, 100},
                "sediment slower than this is \"motionless bed\" in the profiles"),
  };
  return t;
}();

}  // namespace

const Table<Config>& numerics_table() { return kNumerics; }
const Table<ImplicitConfig>& implicit_table() { return kImplicit; }
const Table<Config>& boundary_table() { return kBoundary; }
const Table<Config>& checks_table() { return kChecks; }
const Table<Config>& analysis_table() { return kAnalysis; }

}  // namespace sedsph::case_keys
