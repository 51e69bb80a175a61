// The one neighbour-loop primitive (STYLE.md §3). Every interaction is a functor with
//   Acc begin(i); void pair(i, const Neighbour& nb, Acc&); void end(i, Acc&)
// called for each ordered pair (i, nb.j), j != i, |r_ij| < support, for every i with ia.wants(i).
// Each i owns its accumulator, so the threading strategy is only a policy of this loop: the
// physics never changes with it.
#pragma once
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "core/neighbour_grid.hpp"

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
void for_each_pair(Policy, const NeighbourGrid& grid, const std::vector<Vec>& pos, const Kernel& kernel,
                   const Interaction& ia) {
  const int nx = grid.cells_x(), nz = grid.cells_z();
  const bool periodic = grid.periodic_x();
  const double support2 = grid.support() * grid.support();
  const auto& order = grid.order();
  const auto& start = grid.cell_start();

  auto do_cell = [&](int c) {
    const int cx = c % nx, cz = c / nx;
    // The (up to) 9 neighbouring cell ranges, computed once per cell.
    std::uint32_t lo[9], hi[9];
    int nr = 0;
    for (int dz = -1; dz <= 1; ++dz) {
      const int z = cz + dz;
      if (z < 0 || z >= nz) continue;
      for (int dx = -1; dx <= 1; ++dx) {
        int x = cx + dx;
        if (x < 0 || x >= nx) {
          if (!periodic) continue;
          x = (x + nx) % nx;
        }
        const int nc = z * nx + x;
        if (start[nc] == start[nc + 1]) continue;
        lo[nr] = start[nc]; hi[nr] = start[nc + 1]; ++nr;
      }
    }
    std::size_t candidates = 0;
    for (int r = 0; r < nr; ++r) candidates += hi[r] - lo[r];
    // Three sweeps per i: the candidates are tested without a branch on the distance (two thirds
    // of a 3x3 stencil's candidates are rejected) and only the index of an accepted one is kept;
    // then r_ij, r, F and W of the accepted ones are computed, once for the interaction's terms;
    // then the interaction runs on them, in the candidates' order (docs/PERFORMANCE.md).
    thread_local std::vector<Neighbour> nb;
    thread_local std::vector<std::uint32_t> cand;  // the sweep writes 4 bytes per candidate
    if (nb.size() < candidates) { nb.resize(candidates); cand.resize(candidates); }
    for (std::uint32_t a = start[c]; a < start[c + 1]; ++a) {
      const std::uint32_t i = order[a];
      if (!ia.wants(i)) continue;
      const Vec xi = pos[i];
      std::size_t k = 0;
      for (int r = 0; r < nr; ++r) {
        for (std::uint32_t b = lo[r]; b < hi[r]; ++b) {
          const std::uint32_t j = order[b];
          const double r2 = norm2(grid.separation(xi, pos[j]));
          cand[k] = j;
          k += static_cast<std::size_t>((r2 < support2) & (j != i));
        }
      }
      Neighbour* n = nb.data();
      for (std::size_t q = 0; q < k; ++q) {
        const std::uint32_t j = cand[q];
        n[q].j = j;
        n[q].rij = grid.separation(xi, pos[j]);
        n[q].r2 = norm2(n[q].rij);
        const double r = std::sqrt(n[q].r2);
        n[q].r = r;
        n[q].F = kernel.grad_factor(r);
        n[q].W = kernel.W(r);
      }
      auto acc = ia.begin(i);
      for (std::size_t q = 0; q < k; ++q) ia.pair(i, n[q], acc);
      ia.end(i, acc);
    }
  };

  const int ncell = nx * nz;
  if constexpr (std::is_same_v<Policy, OpenMPPolicy>) {
#pragma omp parallel for schedule(dynamic, 16)
    for (int c = 0; c < ncell; ++c) do_cell(c);
  } else {
    for (int c = 0; c < ncell; ++c) do_cell(c);
  }
}

template <class Policy, class Interaction>
void for_each_pair(Policy policy, const NeighbourGrid& grid, const std::vector<Vec>& pos, const Interaction& ia) {
  for_each_pair(policy, grid, pos, NoKernel{}, ia);
}

// Same contract, O(N^2): the brute-force twin used by the tests (STYLE.md §5).
template <class Kernel, class Interaction>
void for_each_pair_brute_force(const NeighbourGrid& grid, const std::vector<Vec>& pos, const Kernel& kernel,
                               const Interaction& ia) {
  const double support2 = grid.support() * grid.support();
  for (std::uint32_t i = 0; i < pos.size(); ++i) {
    if (!ia.wants(i)) continue;
    auto acc = ia.begin(i);
    for (std::uint32_t j = 0; j < pos.size(); ++j) {
      if (j == i) continue;
      const Vec rij = grid.separation(pos[i], pos[j]);
      const double r2 = norm2(rij);
      if (!(r2 < support2)) continue;
      const double r = std::sqrt(r2);
      ia.pair(i, Neighbour{j, rij, r2, r, kernel.grad_factor(r), kernel.W(r)}, acc);
    }
    ia.end(i, acc);
  }
}

template <class Interaction>
void for_each_pair_brute_force(const NeighbourGrid& grid, const std::vector<Vec>& pos, const Interaction& ia) {
  for_each_pair_brute_force(grid, pos, NoKernel{}, ia);
}

}  // namespace sedsph
