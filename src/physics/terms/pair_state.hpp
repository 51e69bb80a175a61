// What the force pass's named terms (this folder) share: the state of one fluid-fluid pair and of
// one fluid-wall pair, formed once by the pair classes (solver/force_pass.hpp), and the
// placeholder of a term that a case does not use.
//
// A term is a small type with its own constants and up to three functions, each called by the
// pair classes in the order of their term lists (so the sums keep one order):
//   fluid(s, ai, li, aj)   a fluid-fluid pair, both sides (s: FluidPair, S = double or lanes);
//   wall(w, a, l)          fluid particle w.i with wall particle w.j (w: WallPair);
//   boundary(i, j, nb, a)  a dynamic wall particle i with fluid particle j (continuity).
#pragma once
#include <cmath>
#include <cstddef>
#include <tuple>
#include <type_traits>

#include "core/pair_loop.hpp"
#include "core/particles.hpp"
#include "physics/pair_data.hpp"
#include "physics/phases.hpp"

namespace sedsph {

// The phases of a case, resolved once per run: the force pass is compiled for each (one source),
// so that a single-phase case's pair function has no per-pair phase lookups, interface test or
// mixed-pair viscosity.
enum class PhaseMix { OneNewtonian, OneHBP, Many };

// The velocity gradient's sums that the force pass carries for the next evaluation (the lagged
// SPS stress and rheology, numerics.velocity_gradient = "lagged"): none; the
// symmetric part; the gradient and its moment (renormalised); the symmetric part and the
// concentration's sums (a sediment phase).
enum class FusedSums { None, Strain, Gradient, StrainConc };

// The shared factors of one fluid-fluid pair (i: si, the side the loop sweeps; j: jd, one
// neighbour or kLanes of them), the pressure factor R_ij and the radial force per unit
// neighbour mass that the terms build, and the particle stresses' part of the force.
template <class S, class Side, class J, class N>
struct FluidPair {
  const Side& si;
  const J& jd;
  const N& nb;
  const PhaseData& pi;
  const PhaseData& pj;
  bool interface;  // different phases (the interface term; no density diffusion across it)
  VecT<kDim, S> ui, uj, uij;
  S ur, inv_r2e;  // u_ij . r_ij and 1/(r^2 + eta^2)
  double mi, rhoi, inv_rho_i;
  S mj, rhoj, inv_rho_j, inv_rho_ij, inv_rho_sum;  // 1/(rho_i rho_j), 1/(rho_i + rho_j)
  S R = 0.0;   // added to the pressure's P_i/rho_i^2 + P_j/rho_j^2 (interface, tensile)
  S fr = 0.0;  // the radial force per unit neighbour mass: factor of r_ij (pressure, artificial)
  VecT<kDim, S> f{};  // the force per unit neighbour mass: f = fr r_ij (RadialForce), + stresses
};

// The step of the fluid terms' list that forms the force f = fr r_ij from the radial factor: the
// terms before it add to fr, the ones after it (the particle stresses) to f.
struct RadialForce {
  template <class St, class A, class L>
  [[gnu::always_inline]] void fluid(St& s, A&, L&, A&) const {
    s.f = s.nb.rij * s.fr;
  }
  template <class... A>
  void wall(A&&...) const {}
};

// A fluid particle i with a wall particle j (one-sided: only i's sums). Mirror: the wall method
// extrapolates the no-slip velocity (Morris et al. 1997; not the dynamic walls).
struct WallPair {
  const Particles& p;
  const PairInputs& in;
  std::size_t i, j;
  const Neighbour& nb;
  const PhaseData& ph_i;
  Vec uij;
  double ur, inv_r2e;
  bool mirror;
};

// A wall particle's volume: its wall's spacing to the dimension (the pressure-extrapolated walls
// and the shifting's concentration count walls as filled space).
inline double wall_volume(const Particles& p, std::size_t j) {
  return kDim == 2 ? p.spacing[j] * p.spacing[j] : std::pow(p.spacing[j], kDim);
}

// A term the case does not use: every function does nothing (T: the term it stands for, so
// that each placeholder is a type of its own in the pass's list).
template <class T>
struct Absent {
  template <class... A>
  void fluid(A&&...) const {}
  template <class... A>
  void wall(A&&...) const {}
  template <class... A>
  void boundary(A&&...) const {}
};
template <bool On, class T>
using TermIf = std::conditional_t<On, T, Absent<T>>;

// A class's term list, and the terms of several classes, each once in the order of first use:
// the pass holds one of each (TermsOf<FluidTerms, WallTerms...> = std::tuple<...>).
template <class... T>
struct TermList {};
template <class Tuple, class... Lists>
struct TermUnion {
  using type = Tuple;
};
template <class... U, class T, class... Rest, class... Lists>
struct TermUnion<std::tuple<U...>, TermList<T, Rest...>, Lists...> {
  using With =
      std::conditional_t<(std::is_same_v<U, T> || ...), std::tuple<U...>, std::tuple<U..., T>>;
  using type = typename TermUnion<With, TermList<Rest...>, Lists...>::type;
};
template <class... U, class... Lists>
struct TermUnion<std::tuple<U...>, TermList<>, Lists...> {
  using type = typename TermUnion<std::tuple<U...>, Lists...>::type;
};
template <class... Lists>
using TermsOf = typename TermUnion<std::tuple<>, Lists...>::type;

}  // namespace sedsph
