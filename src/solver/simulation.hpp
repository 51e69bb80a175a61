// The time-stepping solver: rates of change from the SPH sums (rates.cpp and the passes it
// calls) and the symplectic integrator with a variable time step (MODEL.md §9).
#pragma once
#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/balanced_loop.hpp"
#include "core/neighbour_list.hpp"
#include "core/particles.hpp"
#include "io/config.hpp"
#include "physics/boundary_force.hpp"
#include "physics/eos.hpp"
#include "physics/pair_data.hpp"
#include "physics/phases.hpp"
#include "physics/sps.hpp"
#include "solver/time_step.hpp"
#include "solver/wall_motion.hpp"

namespace sedsph {

// A run that cannot go on: NaN, density out of band, time step collapse, mass escape.
struct BlowUp : std::runtime_error {
  using std::runtime_error::runtime_error;
  std::size_t particle = 0;
};

struct Stats {
  double kinetic_energy = 0, max_speed = 0;
  std::vector<double> mass_per_phase;
  std::size_t fluid = 0, boundary = 0;
};

// Counters a restarted run continues from (with the particles of a checkpoint).
struct SolverResume {
  double time = 0, dt = 0;
  long step = 0;
  std::size_t escaped = 0, initial_fluid = 0;
  DtLimit limit = DtLimit::Courant;
  // The positions at the neighbour list's last build (empty: build afresh): the list is rebuilt
  // from them exactly as it was, so the run continues bit for bit from any step.
  std::vector<Vec> list_built_at;
  // the current's controller: its integral of the error and its body force's x
  double current_integral = 0, current_force = NAN;
};

// Where the time of the steps goes (for the benchmarks and the run log).
struct StepTimings {
  double neighbours = 0;    // s: validity checks, cell sorts and neighbour-list rebuilds
  long list_builds = 0;     // neighbour-list rebuilds (each with a cell sort)
  double rates = 0;         // s: the neighbour passes (gradient, wall pressure, forces)
  double integration = 0;   // s: the rest of step(): updates, moving walls, checks
  std::uint64_t pairs = 0;  // fluid-particle pair interactions summed over all force passes
  long evaluations = 0;     // rate evaluations
  double viscous = 0;       // s: implicit viscous solves (assembly and conjugate gradients)
  long viscous_solves = 0, viscous_iterations = 0;
  long viscous_unconverged = 0;  // solves that hit the iteration cap
};

class Simulation {
 public:
  explicit Simulation(const Config& cfg);
  // Continue from a saved state (restart).
  Simulation(const Config& cfg, Particles saved, const SolverResume& resume);

  // One step of size dt() with the case's integrator; returns the step taken.
  double step();
  // Evaluate the rates at the current state (public for the tests and benchmarks).
  void compute_rates();
  // Backward-Euler laminar viscosity over dt on the current velocities, with `picard`
  // re-evaluations of the viscosities (implicit_viscosity.cpp; needs compute_rates() first). The
  // first guess: u* plus the last solve's viscous acceleration times dt.
  void implicit_viscosity(double dt, int picard);

  double time() const { return time_; }
  double dt() const { return dt_; }
  long step_count() const { return steps_; }
  DtLimit dt_limit() const { return limit_; }
  std::size_t escaped() const { return escaped_; }
  // The body force of the driven phases (physics.body_force, its x set by the current's
  // controller where physics.target_velocity is given) and that controller's integral.
  const Vec& body_force() const { return body_force_; }
  double current_integral() const { return current_integral_; }
  // With a named wall: per boundary particle j and fluid phase k, [j * phases + k] the force the
  // fluid of phase k exerted on j in the last evaluation (ForceSetup::wall_force); else empty.
  const std::vector<Vec>& wall_force() const { return wall_force_; }
  std::size_t initial_fluid() const { return initial_fluid_; }
  const Config& config() const { return cfg_; }
  Particles& particles() { return p_; }
  const Particles& particles() const { return p_; }
  const NeighbourList& neighbours() const { return neighbours_; }
  const std::vector<TaitEOS>& eos() const { return eos_; }
  double sound_speed() const { return c0_; }
  Stats stats() const;
  // Use the serial loop policy instead of OpenMP (tests compare the two).
  void set_serial(bool s) { serial_ = s; }
  // Run the force pass over every pair by brute force, O(N^2) (the tests check the pair loop
  // and the pair classes against it).
  void set_brute_force(bool b) { brute_force_ = b; }
  // Let the force pass run its fluid pairs in SIMD lanes where it can (the default), or only
  // through the neighbour lists (tests compare the two; core/pair_loop.hpp).
  void set_lanes(bool on);
  // Sort particles by cell and rebuild the neighbour list now (the steps rebuild it only when it
  // is no longer valid for the positions).
  void rebuild_neighbours();
  void rebuild_neighbours_at(const std::vector<Vec>& built_at);
  // Rebuild the neighbour list and evaluate the rates again: what a run does before it writes a
  // checkpoint, so that a restart (which starts from a fresh list) continues bit for bit.
  // The positions at the neighbour list's last build (what a checkpoint needs to rebuild it).
  const std::vector<Vec>& list_built_at() const { return list_built_at_; }

  // Per-evaluation time-step bounds (MODEL.md §9), from the last compute_rates().
  TimeStepBounds bounds() const { return bounds_; }
  const StepTimings& timings() const { return timings_; }

 private:
  void init(bool fresh);
  double step_symplectic();
  double step_leapfrog();
  double step_verlet();
  void close_leapfrog(std::size_t i, double half_dt);
  // A density update of particle i: a dynamic wall particle's never falls below its rho0.
  double floored(std::size_t i, double rho) const {
    return p_.kind[i] == Kind::Fluid ? rho : std::max(rho, eos_[p_.phase[i]].rho0);
  }
  void close_step(const TimeStepBounds& bmin, std::chrono::steady_clock::time_point t_step,
                  double before);
  // The state check: the first fluid particle with a non-finite value or a density out of
  // checks.density_band, reported as a BlowUp.
  bool finite_state(std::size_t i) const;
  bool bad_state(std::size_t i) const;
  void validate_state() const;
  [[noreturn]] void report_bad_state(std::size_t i) const;
  // A wall particle moved to t_to from its place at t_from (pos0): a constant velocity as
  // before, the other motions by the rigid transform planned for the update (plan_walls).
  void move_boundary(std::size_t i, double t_from, double t_to);
  void plan_walls(double t_from, double t_to);
  struct WallMove {
    Vec origin;  // the law's displacement at t = 0 (where the case file places the wall)
    RigidState from, to;
    double turn = 0;  // the rotation the normals still need to reach `to`
  };
  std::vector<WallMove> wall_moves_;  // per [[wall]]
  std::vector<double> normal_theta_;  // the angle each wall's normals are at
  // Fluid particles outside the domain: removed and counted (checks.max_escape_fraction).
  bool escapes(std::size_t i) const;
  void remove_flagged_escapes(std::size_t count);
  template <class Update>
  void update_and_check(Update&& update, bool check_state);
  // The step from the bounds (time_step.cpp), and the limiting one.
  double next_dt(const TimeStepBounds& b, DtLimit& limit) const;
  // The bounds of this evaluation from the force pass's totals and the particles' accelerations
  // and sound speeds (time_step.cpp).
  void update_bounds();
  // Pass 1 of compute_rates: shear rate, viscosity, yield stress, SPS stress, concentration.
  // With neighbours set, also counts each particle's neighbours into it.
  // With lagged_rheology_, the viscosity and yield stress from the lagged shear rates instead.
  void update_rheology(std::uint32_t* neighbours = nullptr);
  // update_rheology's values for particle i where pass 1 does not set them.
  void rheology_outside_pass1(std::size_t i);
  // Particle i's pressure (EOS) and its inputs of the force pass (pair_in_).
  void pressure_and_inputs(std::size_t i);
  void solve_viscous(double dt, const std::vector<PhaseData>& phases);
  // The excess pore pressure and volume fraction of the pore-pressure phases over dt
  // (pore_pressure.cpp), and the Darcy bound on the next step (pore_dt_).
  void pore_pressure_step(double dt);
  // The force pass of the case's variant (force_pass.cpp); stress_in: the SPS stress it reads.
  void run_force_pass(const std::vector<SymTensor>& stress_in);

  Config cfg_;
  Particles p_;
  NeighbourList neighbours_;
  bool neighbours_stale_ = true;         // particles removed since the last build
  std::vector<std::uint8_t> wall_flag_;  // boundary particles: no pass needs a wall-wall pair
  std::vector<TaitEOS> eos_;
  RepulsiveWall wall_;
  SPSModel sps_;
  double c0_ = 0, time_ = 0, dt_ = 0;
  long steps_ = 0;
  DtLimit limit_ = DtLimit::Courant;
  Vec body_force_{};
  double current_integral_ = 0;  // the controller's integral of target - mean velocity (m)
  // The current's controller over the step just taken (simulation.cpp).
  void control_current(double dt);
  bool pore_ = false;                            // a phase with the pore-pressure feedback
  double pore_dt_ = HUGE_VAL;                    // its Darcy bound on the step
  std::vector<double> pore_kappa_, pore_darcy_;  // its mobilities and div(kappa grad p_e)
  std::size_t escaped_ = 0, initial_fluid_ = 0;
  std::vector<Vec> resume_list_;    // a restart's saved list positions, until init() uses them
  std::vector<Vec> list_built_at_;  // the positions at the list's last build (checkpoints)
  bool serial_ = false;
  bool brute_force_ = false;
  mutable BalancedLoop loop_;  // the per-particle loops' sharing (validate_state() is const)
  bool lanes_ = true;
  // The force pass can run in the pair loop's lanes (a one-phase water case without the implicit
  // update, shifting, extrapolated walls or periodic x). If no gradient pass runs either, every
  // pass does, and only the wall particles need their neighbour lists.
  bool lanes_force_ = false;
  // The force pass carries the implicit update's rows, shifting's sums or the extrapolated walls'
  // continuity (its Extras: no lanes).
  bool force_pass_extras() const {
    return cfg_.viscous_update == ViscousUpdate::Implicit ||
           cfg_.boundary == BoundaryMethod::Extrapolated || cfg_.shifting > 0;
  }
  bool need_gradient_ = false;  // pass 1 runs (SPS of the current evaluation, or sediment)
  bool fused_sps_ = false;      // the force pass sums the gradient for the lagged SPS stress
  // numerics.velocity_gradient = "lagged" with a sediment phase: the force pass sums the gradient
  // and the concentration, and each evaluation's rheology is that of the evaluation before it
  bool lagged_rheology_ = false;
  bool lagged_sps_ = false;  // the force pass reads the lagged SPS stress (either of the two above)
  // The fields that the next evaluation reads as lagged: this evaluation's (at the step's start
  // and after its half step).
  void keep_lagged(std::size_t i) {
    if (lagged_sps_) p_.sps_lagged[i] = p_.stress[i];
    if (lagged_rheology_) {
      p_.shear_lagged[i] = p_.shear_rate[i];
      p_.conc_lagged[i] = p_.conc[i];
    }
  }
  // The implicit rows' capacity from the neighbour list (when no gradient pass counts the
  // neighbours): at each rebuild, every listed pair.
  void size_rows_from_list();
  void size_rows();
  TimeStepBounds bounds_;
  StepTimings timings_;
  std::vector<PhaseData> phases_;  // per-phase constants, from cfg_ once
  PairInputs pair_in_;
  // The force pass's maxima and pair count, one slot per thread (no per-particle arrays); the
  // particles that set the Courant and viscous bounds, for the collapsed-step diagnostic.
  std::vector<ForceTotals> force_totals_;
  std::vector<Vec> wall_force_;
  bool wall_loads_ = false;  // a case with a named wall
  std::size_t courant_at_ = 0, viscous_at_ = 0;
  std::vector<double>
      eta_yield_;  // numerics.yield_term = "stress_divergence": the yield part of eta
  std::vector<SymTensor> yield_L_;  // ... and the renormalisation of its divergence
  // implicit viscous solve: neighbour counts, unknown mask, rows, conjugate-gradient vectors
  std::vector<std::uint32_t> neighbour_count_;
  std::vector<std::uint8_t> unknown_;
  std::vector<std::uint32_t> rows_;  // the unknowns' indices
  ViscousCSR csr_;
  std::vector<Vec> ustar_, cg_x_, cg_r_, cg_z_, cg_d_, cg_q_;
};

}  // namespace sedsph
