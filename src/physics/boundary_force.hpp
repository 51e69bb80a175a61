// Repulsive boundary particles: Monaghan & Kos (1999) as extended by Rogers et al. (2008) and
// implemented in SPHysics (MODEL.md §8). Force per unit mass on a fluid particle from one wall
// particle: f = n R(psi) P(xi) eps(z, u_perp).
#pragma once
#include <cmath>
#include <numbers>

#include "core/vec.hpp"

namespace sedsph {

struct RepulsiveWall {
  double h = 0;
  double swl = NAN;        // still-water level; NaN -> eps(z) = 1
  double still_depth = 0;  // h0 in eps(z)
  double c0 = 0;
  double eps_u_factor = 20;  // 20 in the SPHysics guide, 40 in SPHysics2D's code
  bool refined = false;      // SPHysics2D's A = (0.01 c^2/beta^2 - c u_perp/beta)/h
  double beta = 1;           // coef/10

  // psi: normal distance, xi: tangential offset, u_perp: (u_i - u_wall).n,
  // c_i: the fluid particle's sound speed, z: its height, db: wall particle spacing.
  double magnitude(double psi, double xi, double u_perp, double c_i, double z, double db) const {
    const double q = psi / (2.0 * h);
    if (!(psi > 0.0) || q >= 1.0 || std::fabs(xi) >= db) return 0.0;
    const double A = refined ? (0.01 * c_i * c_i / (beta * beta) - c_i * u_perp / beta) / h
                             : 0.01 * c_i * c_i / h;
    const double R = A * (1.0 - q) / std::sqrt(q);
    const double P = 0.5 * (1.0 + std::cos(std::numbers::pi * std::fabs(xi) / db));
    return R * P * epsilon(z, u_perp);
  }

  double epsilon(double z, double u_perp) const {
    double ez = 1.0;
    if (!std::isnan(swl) && still_depth > 0) {
      const double zr = z - swl;  // measured from the still-water level
      if (zr >= 0)
        ez = 0.02;
      else if (zr >= -still_depth)
        ez = std::fabs(zr / still_depth) + 0.02;
      else
        ez = 1.0;
    }
    double eu = 0.0;
    if (u_perp < 0) {  // approaching the wall
      const double a = std::fabs(eps_u_factor * u_perp);
      eu = a < c0 ? a / c0 : 1.0;
    }
    return ez + eu;
  }
};

}  // namespace sedsph
