// Repulsive boundary particles: Monaghan & Kos (1999) as extended by Rogers et al. (2008) and
// implemented in SPHysics (MODEL.md §8). Force per unit mass on a fluid particle from one wall
// particle: f = n R(psi) P(xi) eps(z, u_perp).
#pragma once
#include <cmath>
#include <numbers>

#include "core/vec.hpp"

namespace sedsph {

// Two forms (boundary.repulsion): "guide", MODEL.md §8 as the SPHysics guide prints it, and
// "sphysics2d", as SPHysics2D's code has it (monaghanBC_2D.f; docs/VALIDATION.md, "Repulsive
// walls"): A refined only while the particle recedes, eps(z) from the wall particle's height
// plus its dynamic head, and (with the pass's wall viscosity) the factor 40 of eps(u_perp).
struct RepulsiveWall {
  double h = 0;
  double swl = NAN;        // still-water level; NaN -> eps(z) = 1
  double still_depth = 0;  // h0 in eps(z)
  double c0 = 0;
  double g = 0;              // |gravity|, for the wall particle's dynamic head (sphysics2d)
  double eps_u_factor = 20;  // 20 in the SPHysics guide, 40 in SPHysics2D's code
  bool sphysics2d = false;
  double beta = 1;  // coef/10

  // psi: normal distance, xi: tangential offset, u_perp: (u_i - u_wall).n (> 0: receding),
  // c_i: the fluid particle's sound speed, z: its height, db: wall particle spacing;
  // z_wall, wall_speed2: the wall particle's height and |u_wall|^2 (sphysics2d's eps(z)).
  double magnitude(double psi, double xi, double u_perp, double c_i, double z, double db,
                   double z_wall = 0, double wall_speed2 = 0) const {
    const double q = psi / (2.0 * h);
    if (!(psi > 0.0) || q >= 1.0 || std::fabs(xi) >= db) return 0.0;
    double A = 0.01 * c_i * c_i / h;  // the guide's
    if (sphysics2d) {
      const double A0 = 0.01 * c_i * c_i / (beta * beta);
      A = u_perp > 0 ? (A0 - c_i * u_perp / beta) / h : A0 / h;
    }
    const double R = A * (1.0 - q) / std::sqrt(q);
    const double P = 0.5 * (1.0 + std::cos(std::numbers::pi * std::fabs(xi) / db));
    const double ez = sphysics2d ? epsilon_z_sphysics2d(z, z_wall, wall_speed2) : epsilon_z(z);
    return R * P * (ez + epsilon_u(u_perp));
  }

  // The guide's eps(z): 0.02 above the still-water level, |z/h0| + 0.02 down to h0 below it (z
  // from that level, the fluid particle's), 1 deeper.
  double epsilon_z(double z) const {
    if (std::isnan(swl) || !(still_depth > 0)) return 1.0;
    const double zr = z - swl;
    if (zr >= 0) return 0.02;
    if (zr >= -still_depth) return std::fabs(zr / still_depth) + 0.02;
    return 1.0;
  }

  // SPHysics2D's: |1 - z_wall/h_SWL| (z_wall from the bottom of the still water) plus the wall
  // particle's dynamic head |u_wall|^2/(2 g h_SWL) and 0.02; 1 near the bottom; 0.02 plus the
  // head for a fluid particle above the still-water level.
  double epsilon_z_sphysics2d(double z, double z_wall, double wall_speed2) const {
    if (std::isnan(swl) || !(still_depth > 0)) return 1.0;
    const double ez = std::fabs(1.0 - (z_wall - (swl - still_depth)) / still_depth);
    const double head = g > 0 ? wall_speed2 / (2.0 * g * still_depth) : 0.0;
    if (ez > 1.0 - 0.02) return 1.0;
    if (z > swl) return 0.02 + head;
    return 0.02 + ez + head;
  }

  // 0 while receding; |eps_u_factor u_perp|/c0 while approaching, at most 1.
  double epsilon_u(double u_perp) const {
    if (!(u_perp < 0)) return 0.0;
    const double a = std::fabs(eps_u_factor * u_perp);
    return a < c0 ? a / c0 : 1.0;
  }
};

}  // namespace sedsph
