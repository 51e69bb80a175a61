// The one neighbour-loop primitive (STYLE.md §3). Every interaction is a functor with
//   Acc begin(i); void pair(i, j, r_ij, r2, Acc&); void end(i, Acc&)
// called for each ordered pair (i, j), j != i, |r_ij| < support, for every i with ia.wants(i). Each i owns its accumulator, so
// the threading strategy is only a policy of this loop: the physics never changes with it.
#pragma once
#include <cstdint>

#include "core/neighbour_grid.hpp"

namespace sedsph {

struct SerialPolicy {};
struct OpenMPPolicy {};

template <class Policy, class Interaction>
void for_each_pair(Policy, const NeighbourGrid& grid, const std::vector<Vec>& pos, const Interaction& ia) {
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
    for (std::uint32_t a = start[c]; a < start[c + 1]; ++a) {
      const std::uint32_t i = order[a];
      if (!ia.wants(i)) continue;
      const Vec xi = pos[i];
      auto acc = ia.begin(i);
      for (int r = 0; r < nr; ++r) {
        for (std::uint32_t b = lo[r]; b < hi[r]; ++b) {
          const std::uint32_t j = order[b];
          if (j == i) continue;
          const Vec rij = grid.separation(xi, pos[j]);
          const double r2 = norm2(rij);
          if (r2 < support2) ia.pair(i, j, rij, r2, acc);
        }
      }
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

// Same contract, O(N^2): the brute-force twin used by the tests (STYLE.md §5).
template <class Interaction>
void for_each_pair_brute_force(const NeighbourGrid& grid, const std::vector<Vec>& pos, const Interaction& ia) {
  const double support2 = grid.support() * grid.support();
  for (std::uint32_t i = 0; i < pos.size(); ++i) {
    if (!ia.wants(i)) continue;
    auto acc = ia.begin(i);
    for (std::uint32_t j = 0; j < pos.size(); ++j) {
      if (j == i) continue;
      const Vec rij = grid.separation(pos[i], pos[j]);
      const double r2 = norm2(rij);
      if (r2 < support2) ia.pair(i, j, rij, r2, acc);
    }
    ia.end(i, acc);
  }
}

}  // namespace sedsph
