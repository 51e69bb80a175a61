// The one neighbour-loop primitive (STYLE.md §3). Every interaction is a functor with
//   Acc begin(i); void pair(i, const Neighbour& nb, Acc&); void end(i, Acc&)
// called for each ordered pair (i, nb.j), j != i, |r_ij| < support, for every i with ia.wants(i);
// the pairs come from a NeighbourList that is valid for the positions.
// Each i owns its accumulator, so the threading strategy is only a policy of this loop: the
// physics never changes with it.
#pragma once
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "core/neighbour_list.hpp"

namespace sedsph {

struct SerialPolicy {};
struct OpenMPPolicy {};

// One neighbour j of i: r_ij = r_i - r_j (minimum image), r2 = |r_ij|^2, r = |r_ij|, and, when the
// loop is given a kernel, F = (dW/dr)/r (grad_i W_ij = F r_ij) and W = W(r); else F = W = 0.
struct Neighbour {
  std::uint32_t j;
  Vec rij;
  double r2, r, F, W;
};

// No kernel: the loop fills only the geometry.
struct NoKernel {
  double W(double) const { return 0.0; }
  double grad_factor(double) const { return 0.0; }
};

template <class Policy, class Kernel, class Interaction>
void for_each_pair(Policy, const NeighbourList& list, const std::vector<Vec>& pos, const Kernel& kernel,
                   const Interaction& ia) {
  if (list.size() != pos.size()) throw std::logic_error("for_each_pair: the neighbour list is stale");
  const double support2 = list.support() * list.support();
  const std::uint32_t* off = list.offsets().data();
  const std::uint32_t* idx = list.indices().data();
  const std::size_t longest = list.longest();

  // Three sweeps per i: the list entries are tested against the support without a branch
  // (about a third fall outside it) and only the index of an accepted one is kept; then r_ij,
  // r, F and W of the accepted ones are computed, once for the interaction's terms; then the
  // interaction runs on them, in the list's order (docs/PERFORMANCE.md).
  auto do_particle = [&](std::uint32_t i) {
    thread_local std::vector<Neighbour> nb;
    thread_local std::vector<std::uint32_t> cand;  // the test writes 4 bytes per entry
    if (nb.size() < longest) { nb.resize(longest); cand.resize(longest); }
    const Vec xi = pos[i];
    std::size_t k = 0;
    for (std::uint32_t b = off[i]; b < off[i + 1]; ++b) {
      const std::uint32_t j = idx[b];
      const double r2 = norm2(list.separation(xi, pos[j]));
      cand[k] = j;
      k += static_cast<std::size_t>(r2 < support2);
    }
    Neighbour* n = nb.data();
    for (std::size_t q = 0; q < k; ++q) {
      const std::uint32_t j = cand[q];
      n[q].j = j;
      n[q].rij = list.separation(xi, pos[j]);
      n[q].r2 = norm2(n[q].rij);
      const double r = std::sqrt(n[q].r2);
      n[q].r = r;
      n[q].F = kernel.grad_factor(r);
      n[q].W = kernel.W(r);
    }
    auto acc = ia.begin(i);
    for (std::size_t q = 0; q < k; ++q) ia.pair(i, n[q], acc);
    ia.end(i, acc);
  };

  const auto count = static_cast<std::uint32_t>(pos.size());
  if constexpr (std::is_same_v<Policy, OpenMPPolicy>) {
#pragma omp parallel for schedule(dynamic, 64)
    for (std::uint32_t i = 0; i < count; ++i)
      if (ia.wants(i)) do_particle(i);
  } else {
    for (std::uint32_t i = 0; i < count; ++i)
      if (ia.wants(i)) do_particle(i);
  }
}

template <class Policy, class Interaction>
void for_each_pair(Policy policy, const NeighbourList& list, const std::vector<Vec>& pos, const Interaction& ia) {
  for_each_pair(policy, list, pos, NoKernel{}, ia);
}

// Same contract, O(N^2): the brute-force twin used by the tests (STYLE.md §5).
template <class Kernel, class Interaction>
void for_each_pair_brute_force(const NeighbourList& list, const std::vector<Vec>& pos, const Kernel& kernel,
                               const Interaction& ia) {
  const double support2 = list.support() * list.support();
  for (std::uint32_t i = 0; i < pos.size(); ++i) {
    if (!ia.wants(i)) continue;
    auto acc = ia.begin(i);
    for (std::uint32_t j = 0; j < pos.size(); ++j) {
      if (j == i) continue;
      const Vec rij = list.separation(pos[i], pos[j]);
      const double r2 = norm2(rij);
      if (!(r2 < support2)) continue;
      const double r = std::sqrt(r2);
      ia.pair(i, Neighbour{j, rij, r2, r, kernel.grad_factor(r), kernel.W(r)}, acc);
    }
    ia.end(i, acc);
  }
}

template <class Interaction>
void for_each_pair_brute_force(const NeighbourList& list, const std::vector<Vec>& pos, const Interaction& ia) {
  for_each_pair_brute_force(list, pos, NoKernel{}, ia);
}

}  // namespace sedsph
