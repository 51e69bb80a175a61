// Backward-Euler update of the laminar viscous term (numerics.viscous_update = "implicit").
//
// The explicit term is stable only for dt < 0.125 h^2/nu_max (MODEL.md §9). A yielded-or-not
// viscoplastic bed has nu up to eta_max/rho (0.5 m^2/s for the sand), which makes that bound 10-20
// times smaller than the acoustic one. Here the Morris term of MODEL.md §4 with the pair
// viscosities of §6, frozen at the half step (Picard-lagged in eta), is taken implicitly:
//   m_i u_i + dt sum_j w_ij (u_i - u_j) = m_i u*_i,   w_ij = -m_i m_j 4 nu_ij r.gradW /
//   ((rho_i+rho_j)(r^2+eta^2)),
// with u* the velocity after the explicit forces. w_ij = w_ji (nu_ij is symmetric), so the
// system is symmetric positive definite and conserves momentum; it is solved by conjugate
// gradients with a Jacobi preconditioner. Walls, frozen sediment and moving gates are known
// velocities (Morris's no-slip extrapolation for the walls) and go to the diagonal and the
// right-hand side. The steady states are those of the explicit scheme; the splitting is first
// order in time for the viscous part. The force pass stores each row's neighbours and weights,
// so a solve (and each Picard re-assembly) needs no neighbour search. Stable at any dt; the
// time step stays within implicit.viscous_factor explicit viscous bounds because the
// viscosities lag the velocities (docs/VALIDATION.md, granular collapse).
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "physics/phases.hpp"
#include "solver/simulation.hpp"

namespace sedsph {

// Each product-sum of the solve is written as fused (std::fma, one rounding) or not (a * b + c):
// this file is compiled with -ffp-contract=off (CMakeLists.txt), so the compiler fuses nothing
// of its own and the results do not hang on how it inlines the loops (DECISIONS.md, "the
// implicit solve's own loops").
inline void add_product(Vec& a, const Vec& x, double w) {  // a += x w, fused
  for (int c = 0; c < kDim; ++c) a[c] = std::fma(x[c], w, a[c]);
}

void Simulation::implicit_viscosity(double dt, int picard) {
  const auto t_start = std::chrono::steady_clock::now();
  const std::size_t n = p_.size();
  const auto& phases = phases_;
  // The unknowns: fluid particles not frozen, and with implicit.scope = "sediment" only
  // those with a pair in the scope (a row without one is u = u*: the rest of the water).
  const bool all = cfg_.implicit.scope == ImplicitScope::All;
  unknown_.assign(n, 0);
  rows_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    unknown_[i] =
        p_.kind[i] == Kind::Fluid && !phases[p_.phase[i]].frozen && (all || csr_.used[i] > 0);
    if (unknown_[i]) rows_.push_back(static_cast<std::uint32_t>(i));
  }
  ustar_ = p_.vel;
  if (picard > 0 &&
      csr_.with_nu)  // (the rows' weights include the viscosities they would re-evaluate)
    throw std::logic_error(
        "implicit_viscosity: Picard re-evaluations with rows built for implicit.picard = "
        "0");
  // The first guess: u* plus the last solve's viscous acceleration over this dt (the half step's
  // solve for the whole step's, the previous step's whole one for the half step's: the same
  // operator to first order in dt). The solve converges to the same tolerance from it.
  Particles& p = p_;
  const bool guess = p.viscous_guess;  // (kept by every implicit case: Simulation::init)
  if (guess) {
    loop_.each(rows_.size(),
               [&](std::size_t r) { add_product(p.vel[rows_[r]], p.viscous_rate[rows_[r]], dt); });
  }
  // Picard: the viscosities of the solved velocities, and the system (right-hand side u*) again.
  for (int k = 0; k <= picard; ++k) {
    if (k > 0) update_rheology();
    solve_viscous(dt, phases);
  }
  if (guess) {
    const double inv_dt = 1.0 / dt;
    loop_.each(n, [&](std::size_t i) {
      p.viscous_rate[i] = unknown_[i] ? (p.vel[i] - ustar_[i]) * inv_dt : Vec{};
    });
  }
  timings_.viscous +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
}

// One linear solve with the current viscosities; the current velocities are the first guess.
// The rows' neighbours and geometric weights come from the last force pass (same positions).
void Simulation::solve_viscous(double dt, const std::vector<PhaseData>& phases) {
  Particles& p = p_;
  const std::size_t n = p.size();
  ViscousCSR& A = csr_;
  const std::vector<std::uint32_t>& rows = rows_;
  const std::size_t nr = rows.size();
  const double* conc = (lagged_rheology_ ? p.conc_lagged : p.conc).data();
  A.val.resize(A.geo.size());
  A.diag.resize(n);
  A.rhs.resize(n);
  constexpr int D = kDim;
  double sums[D + 1] = {};  // |b|^2 of each component, and the masses' squares
  loop_.sums(nr, sums, [&](std::size_t rb, std::size_t re, double* bb) {
    for (std::size_t r = rb; r < re; ++r) {
      const std::size_t i = rows[r];
      double diag = p.mass[i];
      Vec rhs = ustar_[i] * p.mass[i];
      const double nu_i = p.eta[i] / p.rho[i];  // a wall's pair viscosity: the fluid's own
      for (std::size_t k = A.offset[i], e = A.offset[i] + A.used[i]; k < e; ++k) {
        const std::size_t j = A.col[k];
        const bool fj = p.kind[j] == Kind::Fluid;
        // (rounded to the entry's precision before the diagonal takes it: a pair of unknowns then
        // enters both rows' diagonals and off-diagonals with one value, and exchanges momentum
        // exactly)
        const double nu = A.with_nu ? 1.0 : (fj ? pair_viscosity(phases, p, conc, i, j) : nu_i);
        const double w = static_cast<float>(dt * nu * A.geo[k]);
        diag += w;
        if (unknown_[j]) {
          A.val[k] = w;
        } else {  // known velocity: wall (Morris's extrapolation is in geo) or frozen sediment
          A.val[k] = 0;
          add_product(rhs, p.vel[j], w);
        }
      }
      A.diag[i] = diag;
      A.rhs[i] = rhs;
      for (int c = 0; c < D; ++c) bb[c] = std::fma(rhs[c], rhs[c], bb[c]);
      bb[D] = std::fma(p.mass[i], p.mass[i], bb[D]);
    }
  });
  const double* bb = sums;
  const double mm = sums[D];

  // Preconditioned conjugate gradients, one per velocity component, sharing the products, over the
  // unknowns' rows. The vectors that the products gather (x, d) are 0 at the known velocities.
  cg_x_.resize(n);
  cg_d_.resize(n);
  cg_r_.resize(n);
  cg_z_.resize(n);
  cg_q_.resize(n);
  loop_.each(n, [&](std::size_t i) {
    cg_x_[i] = unknown_[i] ? p.vel[i] : Vec{};  // the first guess (Simulation::implicit_viscosity)
    cg_d_[i] = Vec{};
  });
  // (A x)_i of row i
  auto product = [&](const std::vector<Vec>& x, std::size_t i) {
    Vec s = x[i] * A.diag[i];
    for (std::size_t k = A.offset[i], e = A.offset[i] + A.used[i]; k < e; ++k)
      s -= x[A.col[k]] * A.val[k];
    return s;
  };
  // Converged when |r| <= tol |b|, or below the round-off of a velocity of 1e-12 c0 (still fluid).
  const double floor = 1e-12 * c0_ * std::sqrt(mm);
  double target[D];
  for (int c = 0; c < D; ++c) target[c] = cfg_.implicit.tolerance * std::sqrt(bb[c]) + floor;
  double rzr[2 * D] = {};  // r.z and r.r of each component
  loop_.sums(nr, rzr, [&](std::size_t rb, std::size_t re, double* s) {
    for (std::size_t r = rb; r < re; ++r) {
      const std::size_t i = rows[r];
      cg_r_[i] = A.rhs[i] - product(cg_x_, i);
      cg_z_[i] = cg_r_[i] * (1.0 / A.diag[i]);
      cg_d_[i] = cg_z_[i];  // (the products of this loop gather x, not d)
      for (int c = 0; c < D; ++c) {
        s[c] = std::fma(cg_r_[i][c], cg_z_[i][c], s[c]);
        s[D + c] = std::fma(cg_r_[i][c], cg_r_[i][c], s[D + c]);
      }
    }
  });
  double rz[D], rr[D];
  for (int c = 0; c < D; ++c) rz[c] = rzr[c], rr[c] = rzr[D + c];
  constexpr int kMaxIterations = 1000;
  int it = 0;
  bool done[D];
  for (int c = 0; c < D; ++c) done[c] = std::sqrt(rr[c]) <= target[c];
  auto all_done = [&] {
    for (int c = 0; c < D; ++c)
      if (!done[c]) return false;
    return true;
  };
  while (!all_done() && it < kMaxIterations) {
    ++it;
    double dq[D] = {};
    loop_.sums(nr, dq, [&](std::size_t rb, std::size_t re, double* s) {
      for (std::size_t r = rb; r < re; ++r) {
        const std::size_t i = rows[r];
        cg_q_[i] = product(cg_d_, i);
        for (int c = 0; c < D; ++c) s[c] += cg_d_[i][c] * cg_q_[i][c];
      }
    });
    double alpha[D];
    for (int c = 0; c < D; ++c) alpha[c] = done[c] || dq[c] <= 0 ? 0.0 : rz[c] / dq[c];
    double rzr_new[2 * D] = {};
    loop_.sums(nr, rzr_new, [&](std::size_t rb, std::size_t re, double* s) {
      for (std::size_t r = rb; r < re; ++r) {
        const std::size_t i = rows[r];
        for (int c = 0; c < D; ++c) {
          cg_x_[i][c] = std::fma(alpha[c], cg_d_[i][c], cg_x_[i][c]);
          cg_r_[i][c] = std::fma(-alpha[c], cg_q_[i][c], cg_r_[i][c]);
          cg_z_[i][c] = cg_r_[i][c] / A.diag[i];
          s[c] += cg_r_[i][c] * cg_z_[i][c];
          s[D + c] += cg_r_[i][c] * cg_r_[i][c];
        }
      }
    });
    const double* rz_new = rzr_new;
    const double* rr_new = rzr_new + D;
    double beta[D];
    for (int c = 0; c < D; ++c) {
      if (std::sqrt(rr_new[c]) <= target[c] || dq[c] <= 0) done[c] = true;
      beta[c] = rz[c] > 0 ? rz_new[c] / rz[c] : 0.0;
      rz[c] = rz_new[c];
    }
    loop_.each(nr, [&](std::size_t r) {
      for (int c = 0; c < D; ++c)
        cg_d_[rows[r]][c] = std::fma(beta[c], cg_d_[rows[r]][c], cg_z_[rows[r]][c]);
    });
  }
  loop_.each(nr, [&](std::size_t r) { p.vel[rows[r]] = cg_x_[rows[r]]; });
  timings_.viscous_iterations += it;
  ++timings_.viscous_solves;
  if (!all_done()) ++timings_.viscous_unconverged;
}

}  // namespace sedsph
