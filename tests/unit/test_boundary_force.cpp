// The repulsive wall force (physics/boundary_force.hpp) and the tensile correction
// (physics/pair_terms.hpp) against their formulas evaluated by hand at chosen points.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "physics/boundary_force.hpp"
#include "physics/pair_terms.hpp"

using namespace sedsph;

namespace {
RepulsiveWall wall(bool sphysics2d) {
  RepulsiveWall w;
  w.h = 0.026;
  w.swl = 2.0;
  w.still_depth = 2.0;  // the still water from z = 0 to 2 m
  w.c0 = 44.29;
  w.g = 9.81;
  w.eps_u_factor = sphysics2d ? 40 : 20;
  w.sphysics2d = sphysics2d;
  w.beta = 1.0;
  return w;
}
}  // namespace

TEST(RepulsiveWall, GuideFormIsMonaghanKosWithTheFluidParticlesDepth) {
  const RepulsiveWall w = wall(false);
  const double psi = 0.01, xi = 0.005, c = 44.0, z = 0.5, db = 0.02, u = -0.3;
  const double q = psi / (2 * w.h);
  const double R = 0.01 * c * c / w.h * (1 - q) / std::sqrt(q);
  const double P = 0.5 * (1 + std::cos(std::numbers::pi * xi / db));
  const double eps = std::fabs((z - 2.0) / 2.0) + 0.02 + 20 * 0.3 / 44.29;
  EXPECT_NEAR(w.magnitude(psi, xi, u, c, z, db), R * P * eps, 1e-12 * R);
  EXPECT_EQ(w.magnitude(-psi, xi, u, c, z, db), 0.0);       // behind the wall
  EXPECT_EQ(w.magnitude(2.1 * w.h, xi, u, c, z, db), 0.0);  // beyond 2h
  EXPECT_EQ(w.magnitude(psi, db, u, c, z, db), 0.0);        // beside the next wall particle
}

TEST(RepulsiveWall, SPHysics2DFormRefinesAOnlyWhileRecedingAndTakesTheWallParticlesHeight) {
  const RepulsiveWall w = wall(true);
  const double psi = 0.012, c = 44.0, z = 0.52, zw = 0.5, db = 0.02;
  const double q = psi / (2 * w.h), shape = (1 - q) / std::sqrt(q);
  const double ez = std::fabs(1.0 - zw / 2.0) + 0.02;  // SPHysics2D: |1 - z_b/h_SWL| + 0.02
  // receding (u_perp > 0): A = (0.01 c^2 - c u_perp)/h, eps(u) = 0
  const double up = 0.2;
  EXPECT_NEAR(w.magnitude(psi, 0.0, up, c, z, db, zw), (0.01 * c * c - c * up) / w.h * shape * ez,
              1e-12 * c * c / w.h);
  // approaching: the plain A, eps(u) = 40 |u_perp| / c0
  const double ua = -0.2;
  EXPECT_NEAR(w.magnitude(psi, 0.0, ua, c, z, db, zw),
              0.01 * c * c / w.h * shape * (ez + 40 * 0.2 / 44.29), 1e-12 * c * c / w.h);
  // near the bottom (|1 - z_b/h_SWL| > 0.98) eps(z) = 1; above the still water 0.02 + the head
  EXPECT_NEAR(w.epsilon_z_sphysics2d(0.03, 0.02, 0.0), 1.0, 1e-15);
  EXPECT_NEAR(w.epsilon_z_sphysics2d(2.1, 1.9, 0.5), 0.02 + 0.5 / (2 * 9.81 * 2.0), 1e-15);
}

TEST(TensileCorrection, CoefficientsAndTermAsMonaghan2000) {
  EXPECT_DOUBLE_EQ(pair::tensile_coefficient(3.0), 0.03);        // P > 0: 0.01 P/rho^2
  EXPECT_DOUBLE_EQ(pair::tensile_coefficient(-3.0), 0.6);        // P < 0: 0.2 |P|/rho^2
  EXPECT_DOUBLE_EQ(pair::tensile_term(0.5, 0.5), 0.5 * 0.0625);  // (R_i + R_j) f^4
  EXPECT_DOUBLE_EQ(pair::tensile_spacing(KernelType::CubicSpline), 1.0 / 1.5);
}
