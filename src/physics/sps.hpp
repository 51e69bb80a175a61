// Sub-particle-scale (Smagorinsky) stress as implemented in SPHysics2D (MODEL.md §4, P-8).
// Returns tau/rho from the velocity gradient G (G.xz = du/dz, G.zx = dw/dx).
#pragma once
#include "core/vec.hpp"

namespace sedsph {

struct SPSModel {
  double dl = 0;  // Delta l = sqrt(dx^2 + dz^2)/2
  double cs = 0.12, ci = 0.0066;

  SymTensor stress_over_rho(const Tensor2& G) const {
    const double shear = G.xz + G.zx;
    const double s2 = 2.0 * (G.xx * G.xx + G.zz * G.zz) + shear * shear;
    const double nut = (cs * dl) * (cs * dl) * std::sqrt(s2);
    const double div = G.xx + G.zz;
    const double bl = (2.0 / 3.0) * ci * dl * dl;
    SymTensor t;
    t.xx = 2.0 * nut * G.xx - (2.0 / 3.0) * nut * div - bl * s2;
    t.zz = 2.0 * nut * G.zz - (2.0 / 3.0) * nut * div - bl * s2;
    t.xz = nut * shear;
    return t;
  }
};

}  // namespace sedsph
