// The pore-pressure feedback's operators (docs/MODEL_PORE_PRESSURE.md): mu(I_v) and phi_eq in
// their limits, the dilatancy at a constant shear rate against its exact solution, and the
// Darcy diffusion of the excess pore pressure against Terzaghi's 1-D consolidation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "io/case_file.hpp"
#include "physics/pore_pressure.hpp"
#include "solver/case_physics.hpp"
#include "solver/simulation.hpp"

using namespace sedsph;
using namespace sedsph::pore;

TEST(PorePressure, MuIvLimits) {
  const Params q;
  // I_v -> 0: the static friction mu_1; at I_v = I0 half way to mu_2 (plus the sqrt(I_v) term)
  EXPECT_DOUBLE_EQ(contact_friction(0.0, q), q.mu_1);
  EXPECT_NEAR(contact_friction(q.i0, q) - 2.5 * q.phi_m * std::sqrt(q.i0), 0.5 * (q.mu_1 + q.mu_2),
              1e-15);
  EXPECT_NEAR(contact_friction(1e8, q) - 2.5 * q.phi_m * 1e4, q.mu_2, 1e-9);
  // the same form as mu(I) (shared code): mu_1 + (mu_2 - mu_1) I/(I0 + I)
  for (double iv : {1e-4, 1e-2, 0.3})
    EXPECT_NEAR(contact_friction(iv, q),
                q.mu_1 + (q.mu_2 - q.mu_1) * iv / (q.i0 + iv) + 2.5 * q.phi_m * std::sqrt(iv),
                1e-15);
  // phi_eq: phi_m at rest, half of it at I_v = 1, decreasing
  EXPECT_DOUBLE_EQ(phi_equilibrium(0.0, q), q.phi_m);
  EXPECT_DOUBLE_EQ(phi_equilibrium(1.0, q), 0.5 * q.phi_m);
  EXPECT_GT(phi_equilibrium(1e-3, q), phi_equilibrium(1e-2, q));
  // I_v = eta_f |gamma_dot| / p', with p' floored
  EXPECT_DOUBLE_EQ(viscous_number(2.0, 100.0, q), q.eta_f * 2.0 / 100.0);
  EXPECT_DOUBLE_EQ(viscous_number(2.0, -5.0, q), q.eta_f * 2.0 / kEffectivePressureFloor);
  // a dense packing dilates, a loose one contracts
  EXPECT_GT(tan_dilatancy(0.60, 1e-4, q), 0.0);
  EXPECT_LT(tan_dilatancy(0.55, 1e-4, q), 0.0);
}

// Drained (p_e held at 0) at a constant shear rate and p', I_v and phi_eq are constant and
// dphi/dt = -K gdot phi (phi - phi_eq): a logistic law, phi(t) = phi_eq/(1 + (phi_eq/phi0 - 1)
// exp(-K gdot phi_eq t)). The explicit update is first order in dt.
TEST(PorePressure, DilatancyAtConstantShearRate) {
  const Params q;
  const double shear = 5.0, p_eff = 200.0, t_end = 2.0;
  const double phi_eq = phi_equilibrium(viscous_number(shear, p_eff, q), q);
  double err_prev = 0;
  for (int n : {200, 400, 800}) {
    const double dt = t_end / n;
    for (double phi0 : {0.60, 0.55}) {
      double phi = phi0;
      for (int k = 0; k < n; ++k) phi = advance(phi, 0.0, shear, p_eff, 0.0, dt, q).phi;
      const double exact =
          phi_eq / (1 + (phi_eq / phi0 - 1) * std::exp(-q.k_dil * shear * phi_eq * t_end));
      const double err = std::fabs(phi - exact);
      EXPECT_LT(err, 2e-4 * 200.0 / n) << "n = " << n << ", phi0 = " << phi0;
      if (phi0 == 0.60 && n > 200) {
        EXPECT_LT(err, 0.6 * err_prev);  // first order
      }
      if (phi0 == 0.60) err_prev = err;
    }
  }
  // undrained (no Darcy flux): the skeleton's dilation is all taken by p_e, alpha dp_e/dt = -div
  // u_s
  const State s = advance(0.60, 0.0, shear, p_eff, 0.0, 1e-3, q);
  const double div_us = shear * tan_dilatancy(0.60, viscous_number(shear, p_eff, q), q);
  EXPECT_NEAR(s.p_e, -1e-3 * div_us / compressibility(0.60, p_eff, q), 1e-12);
}

namespace {
// A bed of pore-pressure particles of height H under a liquid layer, weightless and at rest:
// p_e diffuses with c_v = kappa/alpha, drained at the top (the liquid), impermeable at the
// bottom (no neighbours below): Terzaghi's consolidation.
Config terzaghi_case(double dx) {
  const double H = 0.2;
  std::string t = R"(
[run]
end_time = 1.0
output_interval = 1.0
[domain]
min = [-0.1, -0.1]
max = [0.3, 0.4]
[physics]
gravity = [0.0, 0.0]
[numerics]
sound_speed = 2.0
dx = )" + std::to_string(dx) +
                  R"(
[[phase]]
name = "liquid"
rho0 = 1000.0
nu = 1e-3
[[phase]]
name = "bed"
rheology = "hbp"
rho0 = 1000.0
friction = "mu_iv"
liquid_viscosity = 1e-3
mu0 = 1e-3
pore_pressure = true
volume_fraction = 0.6
grain_diameter = 1e-3
compressibility_a = 1e-4
compressibility_sigma0 = 1.0
[[fluid]]
phase = "bed"
min = [0.0, 0.0]
max = [0.1, )" + std::to_string(H) +
                  R"(]
[[fluid]]
phase = "liquid"
min = [0.0, )" + std::to_string(H) +
                  R"(]
max = [0.1, 0.26]
)";
  return parse_case(t, "terzaghi.toml");
}
// Terzaghi's excess pore pressure at depth z' below the drained top, from p0 everywhere.
double terzaghi(double zp, double H, double Tv, double p0) {
  double s = 0;
  for (int m = 0; m < 200; ++m) {
    const double M = std::numbers::pi * (2 * m + 1) / 2;
    s += 2 / M * std::sin(M * zp / H) * std::exp(-M * M * Tv);
  }
  return p0 * s;
}
// The largest |p_e - Terzaghi| / p0 over the bed's middle column at T_v = 0.05, 0.2 and 0.5.
double terzaghi_error(double dx) {
  Simulation sim(terzaghi_case(dx));
  Particles& p = sim.particles();
  const double H = 0.2, p0 = 100.0;
  const Params q = phase_data(sim.config())[1].pore;  // a copy: the vector is a temporary
  // p' = -p_e < 0 (weightless): alpha = a/(phi sigma0), a constant
  const double cv = mobility(0.6, q) / compressibility(0.6, 0.0, q);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i) && p.phase[i] == 1) p.p_excess[i] = p0;
  double worst = 0;
  for (double Tv : {0.05, 0.2, 0.5}) {
    while (sim.time() * cv / (H * H) < Tv) sim.step();
    const double Tnow = sim.time() * cv / (H * H);
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!p.is_fluid(i) || p.phase[i] != 1 || std::fabs(p.pos[i][0] - 0.05) > 0.6 * dx) continue;
      worst =
          std::max(worst, std::fabs(p.p_excess[i] - terzaghi(H - p.pos[i][1], H, Tnow, p0)) / p0);
    }
  }
  return worst;
}
}  // namespace

// The Darcy pass and the explicit update together: the error against the exact solution falls
// with dx (the drained top and the impermeable bottom lie half a spacing beyond the last rows).
TEST(PorePressure, DarcyDiffusionIsTerzaghiConsolidation) {
  const double coarse = terzaghi_error(0.02), fine = terzaghi_error(0.01);
  std::printf("Terzaghi error: %.4f at H/10, %.4f at H/20\n", coarse, fine);  // (VALIDATION.md)
  EXPECT_LT(fine, 0.03);
  EXPECT_LT(fine, 0.75 * coarse);
}
