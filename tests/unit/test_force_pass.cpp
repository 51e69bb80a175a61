// The force pass's pair classes and named terms (solver/force_pass.hpp, physics/terms/):
//  - the whole pass through the pair loop against the brute-force O(N^2) loop, on a random
//    two-phase set with each wall method;
//  - each fluid term's symmetric evaluation of a pair (i, j) against the two one-sided views of
//    it, (i, j) and (j, i) (as SWIFT's testSymmetry does);
//  - terms alone against their exact values on one pair.
#include <gtest/gtest.h>

#include <random>

#include "io/case_file.hpp"
#include "solver/force_pass.hpp"
#include "solver/simulation.hpp"

using namespace sedsph;

// The pass's terms are its class lists' terms, each once, in the order of first use.
static_assert(std::is_same_v<TermsOf<TermList<PressureTerm, XsphTerm>,
                                     TermList<XsphTerm, Absent<TensileTerm>, PressureTerm>>,
                             std::tuple<PressureTerm, XsphTerm, Absent<TensileTerm>>>);
static_assert(std::is_same_v<TermsOf<TermList<>, TermList<RadialForce>>, std::tuple<RadialForce>>);

namespace {

// Water beside sand in a walled tank, with the boundary and numerical options given.
Config two_phase_tank(const std::string& boundary, const std::string& numerics) {
  return parse_case(R"(
[run]
end_time = 1.0
output_interval = 0.1
[domain]
min = [-0.1, -0.1]
max = [0.7, 0.7]
[numerics]
dx = 0.02
sound_speed = 10.0
)" + numerics + R"(
[boundary]
)" + boundary + R"(
[[phase]]
name = "water"
rho0 = 1000.0
nu = 1e-3
[[phase]]
name = "sand"
rheology = "hbp"
rho0 = 1800.0
mu0 = 0.5
n = 1.0
m = 100.0
friction_angle = 30.0
[[fluid]]
phase = "water"
min = [0.01, 0.01]
max = [0.31, 0.41]
[[fluid]]
phase = "sand"
min = [0.31, 0.01]
max = [0.59, 0.21]
[[wall]]
points = [[0.0, 0.6], [0.0, 0.0], [0.6, 0.0], [0.6, 0.6]]
layers = 3
)",
                    "two_phase_tank.toml");
}

// Fluid particles moved off the lattice by up to 0.2 dx, random velocities and densities (1 %).
void randomise(Simulation& sim, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Particles& p = sim.particles();
  const double dx = sim.config().dx;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != Kind::Fluid) continue;
    p.pos[i] += Vec{{0.2 * dx * u(gen), 0.2 * dx * u(gen)}};
    p.vel[i] = Vec{{0.5 * u(gen), 0.5 * u(gen)}};
    p.rho[i] *= 1.0 + 0.01 * u(gen);
  }
  sim.rebuild_neighbours();
}

// The pair loop (lists, threads) against the brute-force loop: every rate to 1e-12 of the
// largest pair term that enters it (a pressure term's bound m 2 |P/rho^2|max |grad W|max, and
// a continuity term's m |u_ij|max |grad W|max).
void check_against_brute_force(const Config& cfg) {
  Simulation loop(cfg);
  randomise(loop, 11);
  Simulation brute = loop;
  brute.set_brute_force(true);
  loop.compute_rates();
  brute.compute_rates();
  const Particles& a = loop.particles();
  const Particles& b = brute.particles();
  double m = 0, prho2 = 0, umax = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    m = std::max(m, a.mass[i]);
    prho2 = std::max(prho2, std::fabs(a.press[i]) / (a.rho[i] * a.rho[i]));
    umax = std::max(umax, norm(a.vel[i]));
  }
  const double grad = with_kernel(cfg.kernel, cfg.h(), [&](const auto& k) {
    double g = 0;
    for (int s = 1; s < 200; ++s) {
      const double r = s * k.support() / 200.0;
      g = std::max(g, std::fabs(k.grad_factor(r)) * r);
    }
    return g;
  });
  const double force_term = m * 2.0 * prho2 * grad, density_term = m * 2.0 * umax * grad;
  ASSERT_GT(force_term, 1.0);
  int fluid = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.id[i], b.id[i]);
    EXPECT_NEAR(a.acc[i][0], b.acc[i][0], 1e-12 * force_term) << "particle " << i;
    EXPECT_NEAR(a.acc[i][1], b.acc[i][1], 1e-12 * force_term) << "particle " << i;
    EXPECT_NEAR(a.drho[i], b.drho[i], 1e-12 * density_term) << "particle " << i;
    if (a.position_correction) {
      EXPECT_NEAR(a.pos_correction[i][0], b.pos_correction[i][0], 1e-12 * umax);
      EXPECT_NEAR(a.pos_correction[i][1], b.pos_correction[i][1], 1e-12 * umax);
    }
    fluid += a.kind[i] == Kind::Fluid;
  }
  EXPECT_GT(fluid, 400);
  EXPECT_EQ(loop.bounds().courant, brute.bounds().courant);
  EXPECT_EQ(loop.bounds().viscous, brute.bounds().viscous);
}

}  // namespace

TEST(ForcePass, RepulsiveWallsEqualBruteForce) {
  check_against_brute_force(two_phase_tank("method = \"repulsive\"", "xsph = 0.5"));
}
TEST(ForcePass, SPHysics2DRepulsiveWallsEqualBruteForce) {
  check_against_brute_force(
      two_phase_tank("method = \"repulsive\"\nrepulsion = \"sphysics2d\"\nwall_viscosity = 1e-5",
                     "tensile_correction = true\nxsph = 0.5"));
}
TEST(ForcePass, DynamicWallsEqualBruteForce) {
  check_against_brute_force(two_phase_tank(
      "method = \"dynamic\"", "artificial_viscosity = 0.05\ndensity_diffusion = \"molteni\""));
}
TEST(ForcePass, ExtrapolatedWallsWithShiftingEqualBruteForce) {
  check_against_brute_force(two_phase_tank("method = \"extrapolated\"",
                                           "shifting = 0.5\nvelocity_gradient = \"lagged\""));
}

namespace {
// A particle as the pair classes read it (ForcePass::Side and JAt, by value).
struct TestSide {
  std::size_t i = 0;
  std::uint8_t phase = 0;
  double mass, rho, inv_rho, p_rho2, sound, press;
  Vec vel;
  double volume = 0, tensile = 0;
};
struct TestJ {
  const TestSide& s;
  std::size_t j = s.i;
  double mass() const { return s.mass; }
  double rho() const { return s.rho; }
  double inv_rho() const { return 1.0 / s.rho; }
  double p_rho2() const { return s.p_rho2; }
  double press() const { return s.press; }
  double sound() const { return s.sound; }
  const Vec& vel() const { return s.vel; }
  double tensile() const { return s.tensile; }
};
struct TestAcc {
  Vec a;
  double drho = 0;
  Vec xsph;
};
struct TestLocal {
  double sigma = 0, nu = 0;
};
TestSide particle(std::size_t i, double m, double rho, double P, Vec u) {
  return {i, 0, m, rho, 1.0 / rho, P / (rho * rho), 20.0, P, u, m / rho, 0.01 * P / (rho * rho)};
}
PhaseData water() {
  PhaseData w;
  w.nu = 1e-3;
  return w;
}

// The fluid-fluid class's fold (ForcePass::fluid_terms) over the given terms for i seen with j.
template <class... T>
void evaluate(const TestSide& i, const TestSide& j, const Neighbour& nb, TestAcc& ai, TestAcc& aj,
              const T&... terms) {
  const PhaseData w = water();
  const TestJ jd{j};
  FluidPair<double, TestSide, TestJ, Neighbour> s{.si = i,
                                                  .jd = jd,
                                                  .nb = nb,
                                                  .pi = w,
                                                  .pj = w,
                                                  .interface = false,
                                                  .ui = i.vel,
                                                  .uj = j.vel,
                                                  .uij = i.vel - j.vel,
                                                  .ur = dot(i.vel - j.vel, nb.rij),
                                                  .inv_r2e = 1.0 / (nb.r2 + 1e-6),
                                                  .mi = i.mass,
                                                  .rhoi = i.rho,
                                                  .inv_rho_i = i.inv_rho,
                                                  .mj = j.mass,
                                                  .rhoj = j.rho,
                                                  .inv_rho_j = 1.0 / j.rho,
                                                  .inv_rho_ij = i.inv_rho / j.rho,
                                                  .inv_rho_sum = 1.0 / (i.rho + j.rho)};
  TestLocal li;
  (terms.fluid(s, ai, li, aj), ...);
  ai.a += s.f * s.mj;
  aj.a -= s.f * s.mi;
}

Neighbour pair_geometry(const Vec& rij, double h) {
  const CubicSplineKernel k{h};
  const double r = norm(rij);
  return {1, rij, r * r, r, k.grad_factor(r), k.W(r)};
}
}  // namespace

// The symmetric evaluation of (i, j) gives j what the evaluation of (j, i) gives its i, term by
// term, to round-off (1e-14 of the side's largest sum).
TEST(ForcePassTerms, SymmetricEvaluationEqualsTheTwoOneSidedOnes) {
  const double h = 0.013;
  const TestSide i = particle(0, 0.4, 1003.0, 420.0, Vec{{0.3, -0.1}});
  const TestSide j = particle(1, 0.4, 997.0, -35.0, Vec{{-0.2, 0.25}});
  const Neighbour ij = pair_geometry(Vec{{0.011, -0.006}}, h);
  const Neighbour ji = seen_from_j(ij, 0);
  const TensileTerm tensile{1.0 / CubicSplineKernel{h}.W(h / 1.5)};
  const ArtificialViscosityTerm artificial{0.1, h};
  const ContinuityTerm continuity{true};
  const DensityDiffusionTerm<false> diffusion{
      true, false, 0.1 * h * 20.0, Vec{{0.0, -9.81}}, TaitEOS(1000.0, 20.0), nullptr};
  const XsphTerm xsph{0.5};
  const LaminarTerm<PhaseMix::OneNewtonian, false> laminar{nullptr, nullptr, nullptr, false,
                                                           false,   nullptr, 0.01};
  for (const bool grenier : {false, true}) {
    const PressureTerm pressure{grenier};
    TestAcc a_ij_i, a_ij_j, a_ji_j, a_ji_i;
    evaluate(i, j, ij, a_ij_i, a_ij_j, tensile, pressure, laminar, artificial, RadialForce{},
             continuity, diffusion, xsph);
    evaluate(j, i, ji, a_ji_j, a_ji_i, tensile, pressure, laminar, artificial, RadialForce{},
             continuity, diffusion, xsph);
    for (const auto& [sym, one] : {std::pair{&a_ij_i, &a_ji_i}, std::pair{&a_ij_j, &a_ji_j}}) {
      const double scale = std::max(norm(one->a), 1e-300);
      EXPECT_NEAR(sym->a[0], one->a[0], 1e-14 * scale);
      EXPECT_NEAR(sym->a[1], one->a[1], 1e-14 * scale);
      EXPECT_NEAR(sym->drho, one->drho, 1e-14 * std::fabs(one->drho));
      EXPECT_NEAR(sym->xsph[0], one->xsph[0], 1e-14 * norm(one->xsph));
      EXPECT_NEAR(sym->xsph[1], one->xsph[1], 1e-14 * norm(one->xsph));
    }
    // the pressure, laminar and artificial terms are antisymmetric: momentum is exact
    EXPECT_NEAR(a_ij_i.a[0] * i.mass + a_ij_j.a[0] * j.mass, 0.0, 1e-15 * norm(a_ij_i.a));
    EXPECT_NEAR(a_ij_i.a[1] * i.mass + a_ij_j.a[1] * j.mass, 0.0, 1e-15 * norm(a_ij_i.a));
  }
}

// Each term alone on one pair, against its formula written out.
TEST(ForcePassTerms, EachTermAloneGivesItsExactValueOnAPair) {
  const double h = 0.013;
  const TestSide i = particle(0, 0.4, 1003.0, 420.0, Vec{{0.3, -0.1}});
  const TestSide j = particle(1, 0.35, 997.0, -35.0, Vec{{-0.2, 0.25}});
  const Neighbour nb = pair_geometry(Vec{{0.011, -0.006}}, h);
  const Vec uij = i.vel - j.vel;
  const double ur = dot(uij, nb.rij), F = nb.F;
  {  // pressure (P-10): a_i = -m_j (P_i/rho_i^2 + P_j/rho_j^2) grad W
    TestAcc ai, aj;
    evaluate(i, j, nb, ai, aj, PressureTerm{false}, RadialForce{});
    const double c = -j.mass * (i.p_rho2 + j.p_rho2) * F;
    EXPECT_NEAR(ai.a[0], c * nb.rij[0], 1e-15 * std::fabs(c * nb.r));
    EXPECT_NEAR(ai.a[1], c * nb.rij[1], 1e-15 * std::fabs(c * nb.r));
  }
  {  // Grenier's: -m_j (P_i + P_j)/(rho_i rho_j) grad W
    TestAcc ai, aj;
    evaluate(i, j, nb, ai, aj, PressureTerm{true}, RadialForce{});
    const double c = -j.mass * (i.press + j.press) / (i.rho * j.rho) * F;
    EXPECT_NEAR(ai.a[0], c * nb.rij[0], 1e-14 * std::fabs(c * nb.r));
  }
  {  // continuity (P-9, Grenier): rho_i m_j/rho_j u_ij . grad W; classic (P-6): m_j u_ij . grad W
    TestAcc ai, aj, bi, bj;
    evaluate(i, j, nb, ai, aj, ContinuityTerm{true});
    evaluate(i, j, nb, bi, bj, ContinuityTerm{false});
    EXPECT_NEAR(ai.drho, i.rho * j.mass / j.rho * ur * F, 1e-14 * std::fabs(ai.drho));
    EXPECT_NEAR(aj.drho, j.rho * i.mass / i.rho * ur * F, 1e-14 * std::fabs(aj.drho));
    EXPECT_NEAR(bi.drho, j.mass * ur * F, 1e-14 * std::fabs(bi.drho));
  }
  {  // XSPH: eps-free sum m_j 2 W (u_j - u_i)/(rho_i + rho_j)
    TestAcc ai, aj;
    evaluate(i, j, nb, ai, aj, XsphTerm{1.0});
    const double c = j.mass * 2.0 * nb.W / (i.rho + j.rho);
    EXPECT_NEAR(ai.xsph[0], -c * uij[0], 1e-15 * std::fabs(c));
    EXPECT_NEAR(ai.xsph[1], -c * uij[1], 1e-15 * std::fabs(c));
  }
  {  // artificial viscosity, for an approaching pair (u_ij . r_ij < 0)
    const TestSide a = particle(0, 0.4, 1003.0, 420.0, Vec{{-0.3, 0.1}});
    const TestSide b = particle(1, 0.35, 997.0, -35.0, Vec{{0.2, -0.25}});
    const double ur_ab = dot(a.vel - b.vel, nb.rij);
    ASSERT_LT(ur_ab, 0.0);
    TestAcc ai, aj;
    evaluate(a, b, nb, ai, aj, ArtificialViscosityTerm{0.1, h}, RadialForce{});
    const double mu = h * ur_ab / (nb.r2 + 1e-6);
    const double Pi = -0.1 * 20.0 * mu / (0.5 * (a.rho + b.rho));
    const double c = -b.mass * Pi * F;
    EXPECT_NEAR(ai.a[0], c * nb.rij[0], 1e-14 * std::fabs(c * nb.r));
    EXPECT_NEAR(ai.a[1], c * nb.rij[1], 1e-14 * std::fabs(c * nb.r));
  }
}
