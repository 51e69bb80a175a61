// The per-particle data the force pass's named terms (physics/terms/) read and write besides the
// particle arrays: the inputs formed once per particle, and the implicit viscous update's rows.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/vec.hpp"

namespace sedsph {

// The neighbours of the implicit viscous system (implicit_viscosity.cpp), written by the force
// pass: for fluid particle i, entries offset[i] .. offset[i] + used[i] hold the neighbour j and
// the laminar weight without nu (geo; with with_nu, times nu_ij), and after assembly the matrix
// entry dt nu_ij geo (val, 0 for a known velocity); diag and rhs per particle.
// The weights are single precision: the force pass's stores to its neighbours' rows are about a
// tenth of its time, and their size is what costs (docs/PERFORMANCE.md). Both rows of a pair
// hold the same rounded weight, so the system stays symmetric positive definite; the rounding
// (6e-8 relative) is a viscosity change far below the solve's tolerance (1e-6) and the
// viscosities' own uncertainty. diag and rhs, and the solve's vectors, stay double.
struct ViscousCSR {
  bool with_nu = false;  // geo already carries the pair viscosity nu_ij (no Picard re-evaluation)
  std::vector<std::size_t> offset;
  std::vector<std::uint32_t> used, col;
  std::vector<float> geo, val;
  std::vector<double> diag;
  std::vector<Vec> rhs;
};

// Per-particle quantities of one rate evaluation that every pair of the force pass needs:
// computed once per particle, so the pair function multiplies instead of dividing.
struct PairInputs {
  std::vector<double> inv_rho;  // 1/rho
  std::vector<double> p_rho2;   // P/rho^2
  std::vector<double> sound;    // c(rho)
  // The SPS stress / rho the force pass reads, one array per component, for the pair loop's
  // lanes (which then load kLanes particles' values with one load each; sized only then).
  std::vector<double> stress_xx, stress_xz, stress_zz;
  // numerics.tensile_correction: R_i = 0.01 P/rho^2 (P > 0) or 0.2 |P|/rho^2 (sized only then)
  std::vector<double> tensile;
  void resize(std::size_t n) {
    inv_rho.resize(n);
    p_rho2.resize(n);
    sound.resize(n);
  }
};

}  // namespace sedsph
