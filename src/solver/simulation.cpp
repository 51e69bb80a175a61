#include "solver/simulation.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <sstream>

#include "core/balanced_loop.hpp"
#include "core/threads.hpp"
#include "solver/case_physics.hpp"
#include "solver/particle_inputs.hpp"
#include "solver/setup.hpp"

namespace sedsph {

namespace {
// The neighbour list's margin beyond the support, as a fraction of it (docs/PERFORMANCE.md):
// a larger one means longer lists, a smaller one more frequent rebuilds.
constexpr double kNeighbourSkin = 0.1;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

Simulation::Simulation(const Config& cfg) : cfg_(cfg), body_force_(cfg.body_force) {
  c0_ = resolve_sound_speed(cfg_);
  for (const auto& ph : cfg_.phases) eos_.emplace_back(ph.rho0, c0_);
  p_ = create_particles(cfg_, eos_);
  init(true);
}

Simulation::Simulation(const Config& cfg, Particles saved, const SolverResume& r)
    : cfg_(cfg),
      p_(std::move(saved)),
      time_(r.time),
      dt_(r.dt),
      steps_(r.step),
      limit_(r.limit),
      escaped_(r.escaped),
      initial_fluid_(r.initial_fluid),
      resume_list_(r.list_built_at) {
  body_force_ = cfg_.body_force;
  if (std::isfinite(r.current_force)) body_force_[0] = r.current_force;
  current_integral_ = r.current_integral;
  c0_ = resolve_sound_speed(cfg_);
  for (const auto& ph : cfg_.phases) eos_.emplace_back(ph.rho0, c0_);
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (p_.phase[i] >= cfg_.phases.size() || (p_.wall[i] > cfg_.walls.size()))
      throw std::runtime_error("the saved particles do not match the case's phases and walls");
  init(false);
}

// Shared set-up; a restart takes its counters from the checkpoint, so the rates evaluated here
// are exactly those the uninterrupted run had at the same state.
void Simulation::init(bool fresh) {
  neighbours_ =
      NeighbourList(cfg_.domain, cfg_.support(), kNeighbourSkin * cfg_.support(), cfg_.periodic_x);
  phases_ = phase_data(cfg_);
  wall_.h = cfg_.h();
  // eps(z) of the repulsive force: by default the still-water level is the top of the fluid
  // blocks and the still depth their height, as SPHysics sets them from h_SWL.
  double zmin = HUGE_VAL, zmax = -HUGE_VAL;
  for (const auto& b : cfg_.regions()) {
    if (b.hole) continue;
    zmin = std::min(zmin, b.min[1]);
    zmax = std::max(zmax, b.max[1]);
  }
  // Without gravity there is no still-water level: eps(z) = 1.
  wall_.swl = std::isnan(cfg_.swl) ? (cfg_.g() > 0 ? zmax : NAN) : cfg_.swl;
  wall_.still_depth = cfg_.still_depth > 0 ? cfg_.still_depth : zmax - zmin;
  wall_.c0 = c0_;
  wall_.eps_u_factor = cfg_.epsilon_u_factor;
  wall_.sphysics2d = cfg_.repulsion == RepulsionForm::SPHysics2D;
  wall_.g = cfg_.g();
  wall_.beta = cfg_.sound_coef / 10.0;
  sps_.dl = std::sqrt(2.0) * cfg_.dx / 2.0;
  // Pass 1 (velocity gradient, concentration) is needed for SPS and for any sediment phase.
  bool any_sediment = false;
  for (const auto& ph : cfg_.phases) any_sediment |= ph.is_sediment();
  // With numerics.velocity_gradient = "lagged" the force pass sums the gradient instead and each
  // evaluation uses the SPS stress of the one before it (water only), or with a sediment phase the
  // whole rheology of the one before it.
  const bool lagged = cfg_.velocity_gradient == GradientTiming::Lagged;
  fused_sps_ = cfg_.sps && lagged && !any_sediment;
  lagged_rheology_ = any_sediment && cfg_.velocity_gradient == GradientTiming::Lagged;
  need_gradient_ = ((cfg_.sps && !fused_sps_) || any_sediment) && !lagged_rheology_;
  lanes_force_ =
      cfg_.phases.size() == 1 && !any_sediment && !cfg_.periodic_x && !force_pass_extras();
  p_.keep_rheology_fields(cfg_.sps || any_sediment);
  lagged_sps_ = fused_sps_ || (lagged_rheology_ && cfg_.sps);
  p_.keep_lagged_sps(lagged_sps_);
  p_.keep_lagged_rheology(lagged_rheology_);
  p_.keep_viscous_guess(cfg_.viscous_update == ViscousUpdate::Implicit);
  p_.keep_position_correction(cfg_.xsph > 0 || cfg_.shifting > 0);
  p_.keep_background(any_sediment);  // (only sediment particles get one: src/solver/setup.cpp)
  pore_ = false;
  for (const auto& ph : phases_) pore_ |= ph.pore_pressure;
  p_.keep_pore_state(pore_);
  // the walls moved by a law: their normals are at the law's angle of the start (or restart) time
  wall_moves_.clear();
  normal_theta_.assign(cfg_.walls.size(), 0.0);
  for (std::size_t k = 0; k < cfg_.walls.size(); ++k)
    if (cfg_.walls[k].moving && cfg_.walls[k].motion != WallMotion::Constant) {
      wall_moves_.resize(cfg_.walls.size());
      wall_moves_[k].origin = wall_motion(cfg_.walls[k], 0.0).d;
      normal_theta_[k] = wall_motion(cfg_.walls[k], time_).theta;
    }
  wall_loads_ = std::any_of(cfg_.walls.begin(), cfg_.walls.end(),
                            [](const WallConfig& w) { return !w.name.empty(); });
  if (fresh && pore_)  // the initial packing, and no excess pore pressure
    for (std::size_t i = 0; i < p_.size(); ++i)
      if (p_.is_fluid(i) && phases_[p_.phase[i]].pore_pressure)
        p_.phi[i] = cfg_.phases[p_.phase[i]].volume_fraction;
  // the repulsive and extrapolated walls' force and no-slip terms, shifting's wall volumes, and
  // the artificial viscosity's normal on free-slip walls (physics/terms/walls.hpp)
  p_.keep_wall_geometry(cfg_.boundary != BoundaryMethod::Dynamic || cfg_.shifting > 0 ||
                        (cfg_.artificial_alpha > 0 && cfg_.any_free_slip_wall()));
  if (fresh)
    for (std::size_t i = 0; i < p_.size(); ++i) initial_fluid_ += p_.is_fluid(i);
  // (no update: the escapes removed, and the list built from scratch, or as a restart's
  // checkpoint saved it)
  neighbours_stale_ = true;
  if (!fresh && resume_list_.size() == p_.size()) rebuild_neighbours_at(resume_list_);
  resume_list_ = {};
  update_and_check([](std::size_t) {}, false);
  // a leapfrog checkpoint holds the last evaluation's predicted velocities and densities in vel0
  // and rho0: the rates are evaluated at them again, then the corrected state is put back
  const bool leapfrog_restart = !fresh && cfg_.integrator == Integrator::Leapfrog;
  auto swap_evaluated = [&](std::size_t i) {
    if (p_.kind[i] == Kind::Fluid) std::swap(p_.vel[i], p_.vel0[i]);
    if (p_.kind[i] == Kind::Fluid || cfg_.boundary == BoundaryMethod::Dynamic)
      std::swap(p_.rho[i], p_.rho0[i]);
  };
  if (leapfrog_restart) loop_.each(p_.size(), swap_evaluated);
  compute_rates();
  if (leapfrog_restart)
    loop_.each(p_.size(), [&](std::size_t i) {
      swap_evaluated(i);
      if (p_.kind[i] == Kind::Fluid || cfg_.boundary == BoundaryMethod::Dynamic)
        pressure_and_inputs(i);
    });
  if (fresh && lagged_rheology_) {
    // the first evaluation's lagged rheology: that of the start state itself
    loop_.each(p_.size(), [&](std::size_t i) { keep_lagged(i); });
    compute_rates();
  }
  if (fresh) dt_ = next_dt(bounds_, limit_);
}

void Simulation::set_lanes(bool on) {
  lanes_ = on;
  rebuild_neighbours();  // (without the lanes every particle needs its list)
}

void Simulation::rebuild_neighbours() {
  const auto t0 = std::chrono::steady_clock::now();
  auto sort = [&](const std::vector<std::uint32_t>& order) {
    p_.permute(order);  // neighbours close in memory
    wall_flag_.resize(p_.size());
    for (std::size_t i = 0; i < p_.size(); ++i) wall_flag_[i] = p_.kind[i] == Kind::Boundary;
  };
  // (the walls are both the passive particles and, when every pass runs in the lanes, the
  // listed ones)
  const bool lanes_only = lanes_ && lanes_force_ && !need_gradient_;
  // (cells ordered in z where the force pass can run in the lanes, which trim their ranges by
  // it; the list-mode cases keep the stable order, and their sums their order)
  neighbours_.set_ordered_cells(lanes_force_);
  // (tiles of a few cells where the force pass runs in the lanes: their water columns are a few
  // dozen cells wide early on, too few whole columns to share; the list-mode cases sweep whole
  // columns: tiles took 1.047x their time on Spinewine dx = 0.005, docs/DECISIONS.md, "tiles")
  neighbours_.set_tile_cells(lanes_force_ ? NeighbourList::kTileCells : 0);
  neighbours_.sort_and_build(p_.pos, sort, !serial_, &wall_flag_,
                             lanes_only ? &wall_flag_ : nullptr);
  list_built_at_ = p_.pos;
  neighbours_stale_ = false;
  ++timings_.list_builds;
  if (cfg_.viscous_update == ViscousUpdate::Implicit && !need_gradient_) size_rows_from_list();
  timings_.neighbours += seconds_since(t0);
}

void Simulation::size_rows_from_list() {
  const std::size_t n = p_.size();
  neighbour_count_.assign(n, 0);
  const auto& begin = neighbours_.list_begin();
  const auto& end = neighbours_.list_end();
  const auto& index = neighbours_.indices();
  std::uint32_t* count = neighbour_count_.data();
  loop_.each(n, [&](std::size_t i) {
    std::atomic_ref<std::uint32_t>(count[i]).fetch_add(end[i] - begin[i],
                                                       std::memory_order_relaxed);
    for (std::uint32_t k = begin[i]; k < end[i]; ++k)
      std::atomic_ref<std::uint32_t>(count[index[k]]).fetch_add(1, std::memory_order_relaxed);
  });
  size_rows();
}

// The implicit rows' offsets from the neighbour counts (fluid particles only).
void Simulation::size_rows() {
  const std::size_t n = p_.size();
  csr_.offset.resize(n + 1);
  csr_.offset[0] = 0;
  for (std::size_t i = 0; i < n; ++i)
    csr_.offset[i + 1] = csr_.offset[i] + (p_.kind[i] == Kind::Fluid ? neighbour_count_[i] : 0);
  csr_.used.assign(n, 0);
  csr_.col.resize(csr_.offset[n]);
  csr_.geo.resize(csr_.offset[n]);
}

// The list as a restart needs it: from the positions of its last build, in the particles'
// order of that build (saved so), without a new cell sort.
void Simulation::rebuild_neighbours_at(const std::vector<Vec>& built_at) {
  wall_flag_.resize(p_.size());
  for (std::size_t i = 0; i < p_.size(); ++i) wall_flag_[i] = p_.kind[i] == Kind::Boundary;
  const bool lanes_only = lanes_ && lanes_force_ && !need_gradient_;
  neighbours_.set_ordered_cells(lanes_force_);
  neighbours_.set_tile_cells(lanes_force_ ? NeighbourList::kTileCells : 0);
  neighbours_.build(built_at, !serial_, &wall_flag_, lanes_only ? &wall_flag_ : nullptr);
  list_built_at_ = built_at;
  neighbours_stale_ = false;
  if (cfg_.viscous_update == ViscousUpdate::Implicit && !need_gradient_) size_rows_from_list();
}

// Prescribed motion: wall particles move with their wall's velocity while it is active, or by
// their wall's law (solver/wall_motion.hpp), their normals turning with it.
[[gnu::always_inline]] inline void Simulation::move_boundary(std::size_t i, double t_from,
                                                             double t_to) {
  if (p_.kind[i] != Kind::Boundary || p_.wall[i] == 0) return;
  const WallConfig& w = cfg_.walls[p_.wall[i] - 1];
  if (!w.moving) return;
  if (w.motion == WallMotion::Constant) {
    const double a = std::clamp(t_from, w.start_time, w.stop_time);
    const double b = std::clamp(t_to, w.start_time, w.stop_time);
    p_.pos[i] = p_.pos0[i] + w.velocity * (b - a);
    const bool active = t_to >= w.start_time && t_to < w.stop_time;
    p_.vel[i] = active ? w.velocity : Vec{};
    return;
  }
  const WallMove& m = wall_moves_[p_.wall[i] - 1];
  const Vec r = rotated(p_.pos0[i] - (w.pivot + m.from.d), m.to.theta - m.from.theta);
  p_.pos[i] = w.pivot + m.to.d + r;
  p_.vel[i] = m.to.d_dot + Vec{{-r[1], r[0]}} * m.to.theta_dot;
  if (m.turn != 0 && p_.wall_geometry) p_.normal[i] = rotated(p_.normal[i], m.turn);
}

void Simulation::plan_walls(double t_from, double t_to) {
  if (wall_moves_.empty()) return;
  for (std::size_t k = 0; k < cfg_.walls.size(); ++k) {
    const WallConfig& w = cfg_.walls[k];
    if (!w.moving || w.motion == WallMotion::Constant) continue;
    WallMove& m = wall_moves_[k];
    m.from = wall_motion(w, t_from);
    m.to = wall_motion(w, t_to);
    m.from.d -= m.origin;
    m.to.d -= m.origin;
    m.turn = m.to.theta - normal_theta_[k];
    normal_theta_[k] = m.to.theta;
  }
}

// (the per-particle updates and checks inline: they run in update_and_check's loop)
// physics.target_velocity: a PI controller on the driven phases' mass-weighted mean x velocity U,
// F = F0 + 2 e/tau + (integral of e dt)/tau^2 with e = target - U: for dU/dt = F (no drag) the
// error decays as (1 + t/tau) e^(-t/tau), critically damped; at a steady state e = 0 and F
// balances the drag. Once a step, after the corrector (the end-of-step rates use the new F).
void Simulation::control_current(double dt) {
  const Particles& p = p_;
  double mu = 0, m = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i) && phases_[p.phase[i]].driven && !phases_[p.phase[i]].frozen) {
      mu += p.mass[i] * p.vel[i][0];
      m += p.mass[i];
    }
  if (!(m > 0)) return;
  const double e = cfg_.target_velocity - mu / m, tau = cfg_.controller_time;
  current_integral_ += e * dt;
  body_force_[0] = cfg_.body_force[0] + 2.0 * e / tau + current_integral_ / (tau * tau);
}

// Fluid particles outside the domain box are removed and counted (DualSPHysics's "excluded").
[[gnu::always_inline]] inline bool Simulation::escapes(std::size_t i) const {
  return p_.kind[i] == Kind::Fluid && !cfg_.domain.contains(p_.pos[i]);
}

[[gnu::always_inline]] inline bool Simulation::finite_state(std::size_t i) const {
  return std::isfinite(p_.pos[i][0]) && std::isfinite(p_.pos[i][1]) &&
         std::isfinite(p_.vel[i][0]) && std::isfinite(p_.vel[i][1]) && std::isfinite(p_.rho[i]);
}

[[gnu::always_inline]] inline bool Simulation::bad_state(std::size_t i) const {
  return p_.kind[i] == Kind::Fluid &&
         (!finite_state(i) ||
          std::fabs(p_.rho[i] / eos_[p_.phase[i]].rho0 - 1.0) > cfg_.density_band);
}

// update(i) for every particle, and in the same pass the checks of the state it leaves: the
// escapes (removed after the pass), with check_state the state check, and whether the
// neighbour list still holds; then the list rebuilt if need be. One parallel region instead of
// one per update and check: on a case of 10,000 particles a region's fork and join
// weigh as much as its loop (docs/DECISIONS.md, "fewer parallel regions").
template <class Update>
void Simulation::update_and_check(Update&& update, bool check_state) {
  const std::size_t n = p_.size();
  const bool check_list = !neighbours_stale_ && neighbours_.size() == n;
  std::atomic<std::size_t> escaping{0}, first_bad{n};
  std::atomic<bool> list_holds{check_list};
  loop_.ranges(n, [&](std::size_t b, std::size_t e) {
    std::size_t esc = 0, bad = n;
    bool holds = check_list;
    for (std::size_t i = b; i < e; ++i) {
      update(i);
      esc += escapes(i);
      if (check_state && bad == n && bad_state(i)) bad = i;  // (the first of its range)
      holds = holds && neighbours_.holds(i, p_.pos[i]);
    }
    if (esc) escaping.fetch_add(esc, std::memory_order_relaxed);
    if (bad < n) atomic_min(first_bad, bad);
    if (!holds) list_holds.store(false, std::memory_order_relaxed);
  });
  if (escaping.load()) {
    remove_flagged_escapes(escaping.load());
    if (check_state) validate_state();  // (the indices have moved)
  } else if (first_bad.load() < n) {
    report_bad_state(first_bad.load());
  }
  if (neighbours_stale_ || !list_holds.load()) rebuild_neighbours();
}

double Simulation::step() {
  switch (cfg_.integrator) {
    case Integrator::Leapfrog:
      return step_leapfrog();
    case Integrator::Verlet:
      return step_verlet();
    default:
      return step_symplectic();
  }
}

double Simulation::step_symplectic() {
  const auto t_step = std::chrono::steady_clock::now();
  const double before = timings_.neighbours + timings_.rates + timings_.viscous;
  Particles& p = p_;
  const double dt = dt_;
  const bool dbc = cfg_.boundary == BoundaryMethod::Dynamic;
  // The rates at t_n were evaluated at the end of the previous step (or in the constructor).
  TimeStepBounds b0 = bounds_;
  const bool implicit = cfg_.viscous_update == ViscousUpdate::Implicit;
  const double t0 = time_;
  auto start = [&](std::size_t i) __attribute__((always_inline)) {
    p.pos0[i] = p.pos[i];
    p.vel0[i] = p.vel[i];
    p.rho0[i] = p.rho[i];
    keep_lagged(i);  // the lagged SPS stress and rheology: the last evaluation's
    if (p.kind[i] == Kind::Fluid) p.vel[i] = p.vel0[i] + p.acc[i] * (0.5 * dt);
  };
  auto predict = [&](std::size_t i) __attribute__((always_inline)) {
    if (p.kind[i] == Kind::Fluid) {
      p.rho[i] = p.rho0[i] + 0.5 * dt * p.drho[i];
      p.pos[i] = p.pos0[i] + (p.vel0[i] + p.correction(i)) * (0.5 * dt);
      neighbours_.wrap(p.pos[i]);
    } else if (dbc) {
      p.rho[i] = std::max(p.rho0[i] + 0.5 * dt * p.drho[i], eos_[p.phase[i]].rho0);
    }
    move_boundary(i, t0, t0 + 0.5 * dt);
  };
  // first(i) for every particle, then then(i) with the checks (update_and_check); the implicit
  // update's solve runs between the two, else they are one pass
  auto stages = [&](auto&& first, auto&& then, auto&& solve, bool check_state) {
    if (implicit) {
      loop_.each(p.size(), first);
      solve();
      update_and_check(then, check_state);
    } else {
      update_and_check(
          [&](std::size_t i) __attribute__((always_inline)) {
            first(i);
            then(i);
          },
          check_state);
    }
  };
  // The half-step velocities get their viscous part too (with the start-of-step viscosities), so
  // that the half-step shear rates, and the viscosities from them, are those of a viscous flow.
  plan_walls(t0, t0 + 0.5 * dt);
  stages(
      start, predict, [&] { implicit_viscosity(0.5 * dt, 0); }, false);
  compute_rates();
  TimeStepBounds b1 = bounds_;
  auto kick = [&](std::size_t i) __attribute__((always_inline)) {
    if (p.kind[i] == Kind::Fluid) p.vel[i] = p.vel0[i] + p.acc[i] * dt;
    keep_lagged(i);
  };
  // numerics.xsph_stages = "predictor": SPHysics2D's full step moves the particles with their
  // velocities alone (its XSPH enters the half step only)
  const bool correction_in_corrector = cfg_.xsph_stages == XsphStages::Both;
  auto correct = [&](std::size_t i) __attribute__((always_inline)) {
    if (p.kind[i] == Kind::Fluid) {
      p.pos[i] = p.pos0[i] + (p.vel0[i] + p.vel[i]) * (0.5 * dt);
      if (correction_in_corrector) p.pos[i] += p.correction(i) * dt;
      neighbours_.wrap(p.pos[i]);
      const double eps = -p.drho[i] / p.rho[i] * dt;
      p.rho[i] = p.rho0[i] * (2.0 - eps) / (2.0 + eps);
    } else if (dbc) {
      const double eps = -p.drho[i] / p.rho[i] * dt;
      p.rho[i] = std::max(p.rho0[i] * (2.0 - eps) / (2.0 + eps), eos_[p.phase[i]].rho0);
    }
    move_boundary(i, t0, t0 + dt);
  };
  time_ += dt;  // (before the checks: their diagnostics name the step and time they reject)
  ++steps_;
  // The laminar term taken implicitly over the whole step, at the half-step configuration, with
  // implicit.picard re-evaluations of the viscosities from the solved velocities.
  plan_walls(t0, t0 + dt);
  stages(
      kick, correct, [&] { implicit_viscosity(dt, cfg_.implicit.picard); }, true);
  if (pore_) pore_pressure_step(dt);
  if (std::isfinite(cfg_.target_velocity)) control_current(dt);
  compute_rates();
  // SPHysics2D takes the smaller of the bounds found in the evaluations of the step.
  close_step(smallest(smallest(b0, b1), bounds_), t_step, before);
  return dt;
}

// Kick-drift-kick (MODEL.md M-52): half a kick with the rates at t_n, a drift over the whole step
// with the half-step velocity, one evaluation at t_n + dt with the velocities and densities
// predicted there by the old rates, the closing half kick with the new ones. That evaluation's
// inputs stay in vel0 and rho0, where a checkpoint keeps them: a restart evaluates the same state
// (so the pore pressure and the current's controller, which the evaluation reads, are updated
// before it, the controller from the predicted velocities).
double Simulation::step_leapfrog() {
  const auto t_step = std::chrono::steady_clock::now();
  const double before = timings_.neighbours + timings_.rates + timings_.viscous;
  Particles& p = p_;
  const double dt = dt_, t0 = time_;
  const bool dbc = cfg_.boundary == BoundaryMethod::Dynamic;
  const TimeStepBounds b0 = bounds_;
  time_ += dt;  // (before the checks: their diagnostics name the step and time they reject)
  ++steps_;
  plan_walls(t0, t0 + dt);
  update_and_check(
      [&](std::size_t i) __attribute__((always_inline)) {
        p.pos0[i] = p.pos[i];  // (moving walls are placed from it)
        keep_lagged(i);
        if (p.kind[i] == Kind::Fluid) {
          p.vel0[i] = p.vel[i] + p.acc[i] * (0.5 * dt);  // v(n+1/2)
          p.pos[i] += (p.vel0[i] + p.correction(i)) * dt;
          neighbours_.wrap(p.pos[i]);
          p.vel[i] = p.vel0[i] + p.acc[i] * (0.5 * dt);  // predicted v(n+1)
        }
        if (p.kind[i] == Kind::Fluid || dbc) {
          p.rho0[i] = floored(i, p.rho[i] + p.drho[i] * (0.5 * dt));  // rho(n+1/2)
          p.rho[i] = floored(i, p.rho0[i] + p.drho[i] * (0.5 * dt));  // predicted rho(n+1)
        }
        move_boundary(i, t0, t0 + dt);
      },
      true);
  if (pore_) pore_pressure_step(dt);
  if (std::isfinite(cfg_.target_velocity)) control_current(dt);
  compute_rates();
  // the closing half kick; the evaluation's inputs go to vel0 and rho0, for a restart
  update_and_check(
      [&](std::size_t i) __attribute__((always_inline)) { close_leapfrog(i, 0.5 * dt); }, true);
  close_step(smallest(b0, bounds_), t_step, before);
  return dt;
}

// The closing half kick of particle i (vel0, rho0: the half-step velocity and density in, the
// evaluation's predicted ones out) and its pressure from the corrected density.
[[gnu::always_inline]] inline void Simulation::close_leapfrog(std::size_t i, double half_dt) {
  Particles& p = p_;
  const bool dbc = cfg_.boundary == BoundaryMethod::Dynamic;
  if (p.kind[i] == Kind::Fluid) {
    const Vec predicted = p.vel[i];
    p.vel[i] = p.vel0[i] + p.acc[i] * half_dt;
    p.vel0[i] = predicted;
  }
  if (p.kind[i] == Kind::Fluid || dbc) {
    const double predicted = p.rho[i];
    p.rho[i] = floored(i, p.rho0[i] + p.drho[i] * half_dt);
    p.rho0[i] = predicted;
    pressure_and_inputs(i);
  }
}

// DualSPHysics's Verlet (MODEL.md M-53): from the rates at t_n, r += dt u + dt^2/2 du/dt,
// u(n+1) = u(n-1) + 2 dt du/dt and rho likewise (u(n-1), rho(n-1) in vel0, rho0: a checkpoint
// keeps them), every kVerletSteps-th step forward Euler from u(n) instead (it damps the two-step
// scheme's odd-even mode); then the rates at t_n + dt, at the state itself.
double Simulation::step_verlet() {
  constexpr long kVerletSteps = 40;  // DualSPHysics's VerletSteps
  const auto t_step = std::chrono::steady_clock::now();
  const double before = timings_.neighbours + timings_.rates + timings_.viscous;
  Particles& p = p_;
  const double dt = dt_, t0 = time_;
  const bool dbc = cfg_.boundary == BoundaryMethod::Dynamic;
  const TimeStepBounds b0 = bounds_;
  const bool euler = steps_ % kVerletSteps == 0;
  const double span = euler ? dt : 2.0 * dt;
  time_ += dt;
  ++steps_;
  plan_walls(t0, t0 + dt);
  update_and_check(
      [&](std::size_t i) __attribute__((always_inline)) {
        p.pos0[i] = p.pos[i];  // (moving walls are placed from it)
        keep_lagged(i);
        if (p.kind[i] == Kind::Fluid) {
          const Vec u = p.vel[i];
          p.pos[i] += (u + p.correction(i)) * dt + p.acc[i] * (0.5 * dt * dt);
          neighbours_.wrap(p.pos[i]);
          p.vel[i] = (euler ? u : p.vel0[i]) + p.acc[i] * span;
          p.vel0[i] = u;
        }
        if (p.kind[i] == Kind::Fluid || dbc) {
          const double rho = p.rho[i];
          p.rho[i] = floored(i, (euler ? rho : p.rho0[i]) + p.drho[i] * span);
          p.rho0[i] = rho;
        }
        move_boundary(i, t0, t0 + dt);
      },
      true);
  if (pore_) pore_pressure_step(dt);
  if (std::isfinite(cfg_.target_velocity)) control_current(dt);
  compute_rates();
  close_step(smallest(b0, bounds_), t_step, before);
  return dt;
}

// After a step's last evaluation: the next step from the smallest bounds of the step's
// evaluations, or the collapsed-step diagnostic.
void Simulation::close_step(const TimeStepBounds& bmin,
                            std::chrono::steady_clock::time_point t_step, double before) {
  Particles& p = p_;
  dt_ = next_dt(bmin, limit_);
  if (pore_dt_ < dt_) {
    dt_ = pore_dt_;
    limit_ = DtLimit::Darcy;
  }
  timings_.integration +=
      seconds_since(t_step) - (timings_.neighbours + timings_.rates + timings_.viscous - before);
  if (!(dt_ >= cfg_.dt_min)) {
    // Name the particle that sets the limiting bound (the force pass noted the Courant and
    // viscous ones; the force one is found only now: this is the failure path).
    std::size_t worst = limit_ == DtLimit::Courant ? courant_at_ : viscous_at_;
    if (limit_ == DtLimit::Force) {
      double worst_value = -1;
      for (std::size_t i = 0; i < p.size(); ++i)
        if (p.is_fluid(i) && norm(p.acc[i]) > worst_value) {
          worst_value = norm(p.acc[i]);
          worst = i;
        }
    }
    std::ostringstream os;
    os << "time step collapsed: dt = " << dt_ << " s < checks.dt_min = " << cfg_.dt_min
       << " s at step " << steps_ << ", t = " << time_ << " s (limited by the " << to_string(limit_)
       << " bound, set by particle " << p.id[worst] << " (phase "
       << cfg_.phases[p.phase[worst]].name << ") at (" << p.pos[worst][0] << ", " << p.pos[worst][1]
       << "), |u| = " << norm(p.vel[worst]) << ")";
    BlowUp e(os.str());
    e.particle = worst;
    throw e;
  }
}

// Fluid particles outside the domain box are removed and counted (DualSPHysics's "excluded").
void Simulation::remove_flagged_escapes(std::size_t count) {
  const std::size_t n = p_.size();
  std::vector<std::uint8_t> flag(n, 0);
  for (std::size_t i = 0; i < n; ++i) flag[i] = escapes(i);
  p_.remove_if_flagged(flag);
  neighbours_stale_ = true;
  escaped_ += count;
  if (initial_fluid_ && static_cast<double>(escaped_) > cfg_.max_escape_fraction * initial_fluid_) {
    std::ostringstream os;
    os << escaped_ << " fluid particles (" << 100.0 * escaped_ / initial_fluid_
       << " %) have left the domain by t = " << time_
       << " s, more than checks.max_escape_fraction = " << cfg_.max_escape_fraction;
    throw BlowUp(os.str());
  }
}

void Simulation::validate_state() const {
  const std::size_t n = p_.size();
  // the first bad particle in index order, whatever the threads (the diagnostic names it)
  std::atomic<std::size_t> first{n};
  loop_.ranges(n, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i)
      if (bad_state(i)) {
        atomic_min(first, i);
        return;
      }  // (the first of its range)
  });
  if (first.load() < n) report_bad_state(first.load());
}

void Simulation::report_bad_state(std::size_t i) const {
  const double r = p_.rho[i] / eos_[p_.phase[i]].rho0;
  const bool finite_i = finite_state(i);
  std::ostringstream os;
  os << (finite_i ? "density out of band" : "non-finite value") << " at step " << steps_
     << ", t = " << time_ << " s: particle " << p_.id[i] << " (phase "
     << cfg_.phases[p_.phase[i]].name << ") at (" << p_.pos[i][0] << ", " << p_.pos[i][1]
     << ") has rho = " << p_.rho[i] << " (rho/rho0 = " << r << "), |u| = " << norm(p_.vel[i]);
  if (finite_i) os << "; checks.density_band = " << cfg_.density_band;
  BlowUp e(os.str());
  e.particle = i;
  throw e;
}

Stats Simulation::stats() const {
  Stats s;
  s.mass_per_phase.assign(cfg_.phases.size(), 0.0);
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (p_.kind[i] != Kind::Fluid) {
      ++s.boundary;
      continue;
    }
    ++s.fluid;
    const double u2 = norm2(p_.vel[i]);
    s.kinetic_energy += 0.5 * p_.mass[i] * u2;
    s.max_speed = std::max(s.max_speed, std::sqrt(u2));
    s.mass_per_phase[p_.phase[i]] += p_.mass[i];
  }
  return s;
}

}  // namespace sedsph
