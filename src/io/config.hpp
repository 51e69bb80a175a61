// The resolved configuration of a run: every option with its default already applied.
// Options are resolved here once (STYLE.md §9); docs/CASEFILE.md documents every key.
#pragma once
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "core/kernel.hpp"
#include "core/neighbour_grid.hpp"

namespace sedsph {

enum class ContinuityForm { Grenier, Classic };
// Pressure term of the momentum equation: Grenier's (P_i+P_j)/(rho_i rho_j), the partner of his
// continuity form, or the symmetric P_i/rho_i^2 + P_j/rho_j^2 printed as the paper's P-10.
enum class PressureForm { Grenier, Symmetric };
// Which viscous pairs the implicit update takes: all, or only those with a sediment particle (the
// pairs between Newtonian phases, and their walls, then stay explicit with their own bound on dt).
enum class ImplicitScope { All, Sediment };
enum class ViscousUpdate { Explicit, Implicit };
enum class RepulsionForm { Guide, SPHysics2D };
enum class XsphStages { Both, Predictor };
// The time integrator: the two-evaluation symplectic step of MODEL.md §9 (the paper's), or a
// kick-drift-kick leapfrog with one rate evaluation per step, or DualSPHysics's Verlet, also one
// (both beyond the paper).
enum class Integrator { Symplectic, Leapfrog, Verlet };
enum class BoundaryMethod { Repulsive, Dynamic, Extrapolated };
enum class DensityDiffusion { None, MolteniColagrossi, Fourtakas };
enum class Rheology { Newtonian, HBP };
enum class YieldPressure { Total, MinusBackground };
// The sediment's friction: Mohr-Coulomb's constant sin(phi) (MODEL.md §5, the paper), or the
// rate-dependent mu(I) of dense granular flow (Jop, Forterre & Pouliquen 2006; beyond the paper),
// or its viscous-regime sibling mu(I_v) (Boyer, Guazzelli & Pouliquen 2011; beyond the paper).
enum class Friction { MohrCoulomb, MuI, MuIv };
// Which velocity gradient the rheology of an evaluation reads (the SPS stress, the shear rate of
// the HBP viscosity, the concentration C): this evaluation's (a gradient pass before the force
// pass), or the one before it, half a time step old (summed in the force pass itself; the yield
// stress still takes the current pressure).
enum class GradientTiming { Current, Lagged };
// How the HBP yield part tau_y (1 - exp(-m|g|)) of the sediment's stress enters the momentum
// equation: inside the pair viscosity of the laminar term (the paper: harmonic mean, P-19), or as
// the divergence of each particle's yield stress, m_j (tau_i/rho_i^2 + tau_j/rho_j^2) . grad W,
// the power-law part staying in the laminar term (docs/VALIDATION.md, the Bingham channel).
enum class YieldTerm { PairViscosity, StressDivergence };
enum class StartMass { Rest, Compressed };  // m = rho0 dx^dim (MODEL.md §1), or the start density's

// [implicit]: the implicit viscous update (numerics.viscous_update = "implicit").
struct ImplicitConfig {
  double tolerance = 1e-6;    // relative residual of the conjugate-gradient solve
  int picard = 1;             // re-evaluations of the viscosity from the solved velocities
  double viscous_factor = 8;  // dt <= this x the explicit viscous bound (0 -> no bound)
  ImplicitScope scope = ImplicitScope::All;
};

struct PhaseConfig {
  std::string name;
  Rheology rheology = Rheology::Newtonian;
  double rho0 = 1000.0;  // kg/m^3
  double nu = 1e-6;      // m^2/s, Newtonian kinematic viscosity (and HBP's pair with water)
  // HBP (MODEL.md §5)
  double mu0 = 0.0;       // Pa s^n, consistency
  double n = 1.0;         // flow index
  double m = 100.0;       // s, Papanastasiou growth parameter
  double phi_deg = 0.0;   // internal friction angle
  double cohesion = 0.0;  // Pa
  double tau_y = 0.0;     // Pa, constant yield stress added to Mohr-Coulomb (Bingham tests)
  Friction friction = Friction::MohrCoulomb;
  double mu_s = 0.382, mu_2 = 0.644, i0 = 0.279;  // mu(I): tan 20.9, tan 32.8 deg, Jop et al. 2006
  double grain_diameter = 0.0;                    // m (mu(I)'s inertial number)
  double grain_density = 0.0;                     // kg/m^3 (0 -> rho0)
  // mu(I_v) and phi_eq(I_v) (docs/MODEL_PORE_PRESSURE.md): Boyer et al. 2011's values
  double viscous_mu_1 = 0.32, viscous_mu_2 = 0.7, viscous_i0 = 0.005, phi_m = 0.585;
  double liquid_viscosity = 0.0;  // Pa s, the pore liquid's eta_f in I_v
  // The pore-pressure feedback (docs/MODEL_PORE_PRESSURE.md): each particle's volume fraction and
  // excess pore pressure
  bool pore_pressure = false;
  double volume_fraction = 0.0;                                      // the initial phi
  double dilatancy_k = 1.0;                                          // tan psi = K (phi - phi_eq)
  double compressibility_a = 0.01, compressibility_sigma0 = 1000.0;  // alpha = a/(phi (p' + s0))
  double kozeny = 180.0;                                             // Carman-Kozeny constant
  double shear_rate_min = 1e-6;                                      // 1/s, floor on |gamma_dot|
  double eta_max = 1e30;                                             // Pa s, viscosity cap
  YieldPressure yield_pressure = YieldPressure::MinusBackground;
  bool frozen = false;  // rigid phase (fixed-bed limit; no-slip for the water)
  bool is_sediment() const { return rheology == Rheology::HBP; }
};

// A block's lattice: "square" (spacing dx, at the cells' centres), or "staggered", SPHysics2D's
// BCC start: rows s/2 apart from min_z + s/2, s = sqrt(2) dx, alternately at min_x + s/2 + i s
// and min_x + i s, up to max (inclusive): the same particle density 1/dx^2.
enum class Lattice { Square, Staggered };

// A gauge (`[[gauge]]`): at a point, the kernel-interpolated pressure, velocity and density; on a
// vertical line, the free surface and the top of each phase. Written to gauges/NAME.csv.
enum class GaugeKind { Point, Line };
struct GaugeConfig {
  std::string name;
  GaugeKind kind = GaugeKind::Point;
  Vec at{};                     // point
  double x = NAN;               // line: the vertical line x = this
  double interval = 0;          // s (0: run.series_interval)
  double min_kernel_sum = 0.5;  // point: "dry" below this fluid kernel sum
};

// A fluid region (`[[fluid]]`, or a side of a `[[bed]]`): a box on its own lattice (particles at
// min + (i + 1/2) dx), or a polygon, a disc or the region below or above a bed profile on the
// case's lattice ((i + 1/2) dx from x = z = 0). A region removes the particles of the regions
// before it that it contains (a hole only removes them); boxes must not overlap each other.
enum class Shape { Box, Polygon, Circle, BelowProfile, AboveProfile };
struct BlockConfig {
  Shape shape = Shape::Box;
  bool hole = false;
  std::string phase;
  int phase_index = 0;
  Vec min, max, velocity;   // a box's corners; another shape's bounding box (set by the reader)
  std::vector<Vec> points;  // polygon, or the bed profile (x increasing)
  Vec centre;               // circle
  double radius = 0;
  double limit = 0;  // a bed's bottom (below) or its water's level (above)
  Lattice lattice = Lattice::Square;
  int line = 0;  // source line, for diagnostics
};

// A bed (`[[bed]]`) from a profile z(x): `phase` from `bottom` up to the profile, `above_phase`
// from the profile up to `level`; filled before the [[fluid]] regions, which override it.
struct BedConfig {
  std::string phase, above_phase;
  int phase_index = 0, above_index = 0;  // (set by the reader)
  std::vector<Vec> profile;
  double bottom = 0, level = NAN;
  Vec velocity;
  int line = 0;
};

// How a wall moves (solver/wall_motion.hpp): at a constant velocity (or not at all), as a piston
// or a flap wave maker, as a gate opening with an acceleration, or by a time series.
enum class WallMotion { Constant, Piston, Flap, Gate, Series };
struct WallConfig {
  std::string name;         // a named wall's loads go to forces.csv ("": none)
  Vec moment_about;         // the point of its moment
  std::vector<Vec> points;  // (a circle's, clockwise, when centre and radius are given)
  Vec centre;
  double radius = 0;  // > 0: a circle (closed, the fluid outside)
  int layers = 1;
  double spacing = 0;  // 0 -> dx
  WallMotion motion = WallMotion::Constant;
  Vec velocity;                                   // motion = "constant": its velocity
  double stroke = 0, period = 0, ramp_time = 0;   // piston (full stroke) and flap
  int wave_order = 1;                             // piston: 2 adds Madsen's second harmonic
  double depth = 0;                               // piston, wave_order = 2: the still water depth
  double angle = 0;                               // flap: amplitude (degrees, anticlockwise)
  Vec pivot;                                      // flap, series: the centre of rotation
  Vec direction{{1.0, 0.0}};                      // piston, gate (unit)
  double acceleration = 0, max_speed = HUGE_VAL;  // gate
  std::vector<std::array<double, 4>> series;      // series: t, x, z, angle (degrees)
  double start_time = 0, stop_time = std::numeric_limits<double>::infinity();
  bool moving = false;
  bool closed = false;
  bool no_slip = true;  // in the viscous sum (a gate is usually frictionless: false)
  int line = 0;
};

struct Config {
  std::string source_file;
  std::string name = "case";
  // [run]
  double end_time = 1.0, output_interval = 0.1, series_interval = 0;  // 0 -> output_interval/10
  double stop_kinetic_fraction = 0;  // stop when KE < this x its peak (0 -> off)
  double checkpoint_interval =
      1.0;  // s simulated between checkpoints (case default 10 x output_interval)
  std::size_t max_particles = 20'000'000;
  // [domain]
  Box domain{};
  bool periodic_x = false;
  // [physics]
  Vec gravity{{0.0, -9.81}};
  Vec body_force{};  // extra acceleration on fluid particles (m/s^2)
  std::vector<GaugeConfig> gauges;
  std::vector<std::string> body_force_phases;  // the phases it acts on (empty: every one)
  // A current's target: the mean x velocity of the driven phases that a controller adjusts
  // body_force's x to (NaN: none), and the controller's time (s).
  double target_velocity = NAN, controller_time = 0.1;
  // [numerics]
  double dx = 0.01, h_factor = 1.3;
  KernelType kernel = KernelType::CubicSpline;
  double cfl = 0.2;
  double sound_speed = 0;  // m/s; 0 -> sound_coef*sqrt(g*h_swl)
  double sound_coef = 10;
  double h_swl = 0;  // m; 0 -> tallest fluid block
  ContinuityForm continuity = ContinuityForm::Grenier;
  PressureForm pressure_gradient =
      PressureForm::Symmetric;  // case default: Grenier at a density jump
  bool sps = false;
  GradientTiming velocity_gradient = GradientTiming::Current;
  YieldTerm yield_term = YieldTerm::PairViscosity;
  double artificial_alpha = 0;  // Monaghan artificial viscosity; 0 -> off
  DensityDiffusion diffusion = DensityDiffusion::None;
  double diffusion_delta = 0.1;
  double xsph = 0;                            // XSPH epsilon; 0 -> off
  XsphStages xsph_stages = XsphStages::Both;  // XSPH in both half steps, or the predictor only
  Integrator integrator = Integrator::Symplectic;
  bool tensile_correction = false;  // Monaghan's tensile correction as SPHysics2D has it
  double shifting = 0;              // particle shifting coefficient A (Lind et al. 2012); 0 -> off
  double interface_k = 0.08;        // R_ij (P-11)
  bool hydrostatic_init = true;
  StartMass start_mass = StartMass::Rest;  // with the hydrostatic start: rho0 dx^dim or rho dx^dim
  bool gradient_correction = false;        // renormalised velocity gradient (Bonet & Lok 1999)
  ViscousUpdate viscous_update =
      ViscousUpdate::Explicit;  // implicit: backward-Euler laminar term, no viscous dt bound
  // [implicit]
  ImplicitConfig implicit;
  // [boundary]
  BoundaryMethod boundary = BoundaryMethod::Repulsive;
  double swl =
      std::numeric_limits<double>::quiet_NaN();  // still-water level for eps(z); NaN -> eps(z)=1
  double still_depth = 0;
  RepulsionForm repulsion = RepulsionForm::Guide;  // MODEL.md §8 as printed, or SPHysics2D's code
  double epsilon_u_factor = 20;                    // the guide's 20 (SPHysics2D's code: 40)
  double wall_viscosity = 0;  // SPHysics2D's visc_wall on repulsive walls (m^2/s; 0: none)
  bool no_slip = true;        // boundary particles in the viscous sum (Morris extrapolation)
  bool wall_shear = false;  // no-slip walls also enter the velocity gradient (shear rate at walls)
  // [checks]
  double dt_min = 1e-9;
  double density_band = 0.2;  // |rho/rho0 - 1| above this stops the run
  double max_escape_fraction = 0.01;
  // [analysis]
  double front_threshold_neighbours = 3;  // a front particle needs this many fluid neighbours
  double bed_speed_threshold = 0.2;       // m/s, motionless sediment

  std::vector<PhaseConfig> phases;
  std::vector<BlockConfig> blocks;  // [[fluid]]
  std::vector<BedConfig> beds;
  std::vector<WallConfig> walls;

  double h() const { return h_factor * dx; }
  double support() const { return 2.0 * h(); }
  // a wall with no_slip = false (the artificial viscosity's free-slip form, MODEL.md M-38a)
  bool any_free_slip_wall() const {
    for (const auto& w : walls)
      if (!w.no_slip) return true;
    return false;
  }
  double g() const { return norm(gravity); }
  // Every fluid region in the order they are filled: each bed's (below, then above), then the
  // [[fluid]] regions.
  std::vector<BlockConfig> regions() const;
};

}  // namespace sedsph
