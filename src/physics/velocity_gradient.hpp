// The velocity gradient and the sediment concentration (MODEL.md §5, P-15, P-16, P-21): their
// kernel sums and the operator that forms them, shared by the gradient pass
// (solver/gradient_pass.cpp) and by the force pass that carries the lagged gradient.
#pragma once
#include <cstdint>
#include <type_traits>
#include <vector>

#include "core/pair_loop.hpp"
#include "core/particles.hpp"
#include "physics/phases.hpp"

namespace sedsph {

// The kernel sums of the sediment concentration C_i = sum_sed W_ij / sum_fluid W_ij over the fluid
// neighbours (P-21); C = 1 (sediment) or 0 (water) for a particle without any.
struct ConcSums {
  double wsum = 0, wsed = 0;
  // a fluid pair's terms for both sides, with the phases of i and j
  static void add_pair(double W, bool sediment_i, bool sediment_j, ConcSums& ai, ConcSums& aj) {
    ai.wsum += W;
    aj.wsum += W;
    if (sediment_j) ai.wsed += W;
    if (sediment_i) aj.wsed += W;
  }
  double value(bool sediment) const { return wsum > 0 ? wsed / wsum : (sediment ? 1.0 : 0.0); }
};

// Sums of the velocity gradient (MODEL.md §5): G_i = sum V_j (u_j - u_i) (x) grad_i W, the
// renormalisation moment M, the kernel sums of the concentration C (P-21) and the neighbour count.
// Shared by the gradient pass and by the force pass when it carries the lagged SPS stress.
// The moments (M, My) only in the pass of a case that reads them (Moments): without them the
// accumulator that each pair's second side writes to is half the size.
template <int>
struct NoMoment {};
template <bool Moments>
struct GradientSumsT {
  Tensor2 G;
  [[no_unique_address]] std::conditional_t<Moments, SymTensor, NoMoment<0>> M;
  [[no_unique_address]] std::conditional_t<Moments, SymTensor, NoMoment<1>> My;
  ConcSums conc;
  std::uint32_t count = 0;
};
template <class S>
inline constexpr bool kIsGradientSums = false;
template <bool M>
inline constexpr bool kIsGradientSums<GradientSumsT<M>> = true;
// whether a sums type carries the renormalisation moment M (the force pass's do, for the lagged
// SPS)
template <class S>
inline constexpr bool kHasMoment = true;
template <>
inline constexpr bool kHasMoment<GradientSumsT<false>> = false;
// The force pass's share for the lagged SPS stress (water only): the gradient and its moment,
// when the gradient is renormalised; without that, the three sums of its symmetric part are all
// that the SPS stress and the shear rate read (D.xz = G.xz + G.zx: one sum fewer, and no moment).
template <class S = double>
struct GradientOnlySumsT {
  Tensor2T<S> G;
  SymTensorT<S> M;
};
template <class S = double>
struct StrainSumsT {
  SymTensorT<S> D;
};

// The renormalisation L = M^-1 of a kernel moment M = -sum V_j r_ij (x) grad W (the identity where
// M is near singular: at free surfaces).
inline SymTensor renormalisation(const SymTensor& M) {
  const double det = M.xx * M.zz - M.xz * M.xz;
  if (!(std::fabs(det) > 0.1)) return {1.0, 0.0, 1.0};
  return {M.zz / det, -M.xz / det, M.xx / det};
}

struct VelocityGradient {
  const Particles& p;
  const std::vector<PhaseData>& phases;
  bool correct;     // renormalise with M = -sum V_j r_ij (x) grad W (exact for linear fields)
  bool wall_shear;  // no-slip wall particles enter the gradient
  double dx;
  bool yield_moment =
      false;  // numerics.yield_term = "stress_divergence": also My, over fluid and no-slip walls

  // A pair of fluid particles, both sides' sums from the pair's shared terms: for j the same
  // u_j - u_i and r_ij (both signs flip), with V_i. Counts and concentration sums only into
  // GradientSums (not into the force pass's sums for the lagged SPS stress).
  template <bool M>
  [[gnu::always_inline]] void fluid_pair(std::size_t i, const Neighbour& nb, GradientSumsT<M>& ai,
                                         GradientSumsT<M>& aj) const {
    fluid_pair(i, p.mass[i] / p.rho[i], p.vel[i], nb, ai, aj);
  }
  // ... with i's volume m_i/rho_i and velocity given (read once per particle by the caller)
  template <class Sums>
  [[gnu::always_inline]] void fluid_pair(std::size_t i, double Vi, const Vec& ui,
                                         const Neighbour& nb, Sums& ai, Sums& aj) const {
    const std::size_t j = nb.j;
    const Vec& rij = nb.rij;
    const double F = nb.F;
    const double Vj = p.mass[j] / p.rho[j];
    gradient_terms(Vi, Vj, p.vel[j] - ui, rij, F, ai, aj);
    if constexpr (kIsGradientSums<Sums>) {
      if constexpr (kHasMoment<Sums>)
        if (yield_moment) {
          add_moment(ai.My, rij, F * Vj);
          add_moment(aj.My, rij, F * Vi);
        }
      ++ai.count;
      ++aj.count;
      // the concentration C counts fluid neighbours only
      ConcSums::add_pair(nb.W, phases[p.phase[i]].sediment, phases[p.phase[j]].sediment, ai.conc,
                         aj.conc);
    }
  }
  // The gradient's and the moment's terms of a fluid pair for both sides (S = double, or the pair
  // loop's lanes): du = u_j - u_i.
  template <class S, class Sums>
  [[gnu::always_inline]] void gradient_terms(double Vi, const S& Vj, const VecT<kDim, S>& du,
                                             const VecT<kDim, S>& rij, const S& F, Sums& ai,
                                             Sums& aj) const {
    if constexpr (std::is_same_v<Sums, StrainSumsT<S>>) {
      const SymTensorT<S> d = strain_term(du, rij, F);
      add(ai.D, d, Vj);
      add(aj.D, d, Vi);
    } else {
      const Tensor2T<S> g = gradient_term(du, rij, F);
      add(ai.G, g, Vj);
      add(aj.G, g, Vi);
      if constexpr (kHasMoment<Sums>)
        if (correct) {
          add_moment(ai.M, rij, F * Vj);
          add_moment(aj.M, rij, F * Vi);
        }
    }
  }
  // Fluid i, boundary j: counted; with boundary.wall_shear, no-slip walls shear the fluid: they
  // enter with Morris's extrapolated velocity (and the volume of the viscous sum). Off by
  // default, as in SPHysics.
  template <class Sums>
  void wall_pair(std::size_t i, const Neighbour& nb, Sums& a) const {
    const std::size_t j = nb.j;
    if constexpr (kIsGradientSums<Sums>) {
      ++a.count;
      // the yield stress's mirror on no-slip walls makes them part of its divergence's moment
      if constexpr (kHasMoment<Sums>)
        if (yield_moment && p.no_slip[j]) add_moment(a.My, nb.rij, nb.F * p.mass[j] / p.rho[j]);
    }
    if (!(p.no_slip[j] && wall_shear)) return;
    const Vec& rij = nb.rij;
    const double F = nb.F;
    const double V = p.mass[j] / p.rho[j];
    const Vec du = no_slip_velocity(p, i, j, rij, dx) - p.vel[i];
    if constexpr (std::is_same_v<Sums, StrainSumsT<>>) {
      add(a.D, strain_term(du, rij, F), V);
    } else {
      add(a.G, gradient_term(du, rij, F), V);
      if constexpr (kHasMoment<Sums>)
        if (correct) add_moment(a.M, rij, F * V);
    }
  }
  // The gradient: G, or G M^-1 where the inverse exists (not near free surfaces).
  template <class Sums>
  Tensor2 gradient(const Sums& a) const {
    if constexpr (!kHasMoment<Sums>) {
      return a.G;  // (a pass without M is one without the correction)
    } else {
      if (!correct) return a.G;
      const SymTensor L = renormalisation(a.M);
      const Tensor2& G = a.G;
      return {G.xx * L.xx + G.xz * L.xz, G.xx * L.xz + G.xz * L.zz, G.zx * L.xx + G.zz * L.xz,
              G.zx * L.xz + G.zz * L.zz};
    }
  }
  // From the strain sums (no renormalisation): a tensor with the gradient's xx, zz and xz + zx
  // (in its xz), which is all that the SPS stress and the shear rate read.
  Tensor2 gradient(const StrainSumsT<>& a) const { return {a.D.xx, a.D.xz, 0.0, a.D.zz}; }

  // (u_j - u_i) (x) r_ij F; enters times V.
  template <class S>
  static Tensor2T<S> gradient_term(const VecT<kDim, S>& du, const VecT<kDim, S>& rij, const S& F) {
    return {du[0] * rij[0] * F, du[0] * rij[1] * F, du[1] * rij[0] * F, du[1] * rij[1] * F};
  }
  // its symmetric part: xx, zz and xz + zx
  template <class S>
  static SymTensorT<S> strain_term(const VecT<kDim, S>& du, const VecT<kDim, S>& rij, const S& F) {
    return {du[0] * rij[0] * F, (du[0] * rij[1] + du[1] * rij[0]) * F, du[1] * rij[1] * F};
  }
  template <class S>
  static void add(Tensor2T<S>& t, const Tensor2T<S>& d, const auto& s) {
    t.xx += d.xx * s;
    t.xz += d.xz * s;
    t.zx += d.zx * s;
    t.zz += d.zz * s;
  }
  template <class S>
  static void add(SymTensorT<S>& t, const SymTensorT<S>& d, const auto& s) {
    t.xx += d.xx * s;
    t.xz += d.xz * s;
    t.zz += d.zz * s;
  }
  // a kernel moment's term -r_ij (x) r_ij F V (symmetric), with FV = F V
  template <class S>
  static void add_moment(SymTensorT<S>& t, const VecT<kDim, S>& rij, const S& FV) {
    t.xx -= rij[0] * rij[0] * FV;
    t.xz -= rij[0] * rij[1] * FV;
    t.zz -= rij[1] * rij[1] * FV;
  }
};

}  // namespace sedsph
