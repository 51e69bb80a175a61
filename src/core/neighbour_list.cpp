#include "core/neighbour_list.hpp"

#include <algorithm>
#include <stdexcept>

#include "core/threads.hpp"

namespace sedsph {

NeighbourList::NeighbourList(const Box& domain, double support, double skin, bool periodic_x)
    : support_(support), skin_(std::max(0.0, skin)) {
  if (periodic_x) {
    const double third = (domain.max[0] - domain.min[0]) / 3.0;
    skin_ = std::max(0.0, std::min(skin_, third - support));
  }
  grid_ = NeighbourGrid(domain, support + skin_, periodic_x);
}

namespace {
// f(i, j) for every pair with j > i closer than the grid's cell support, in cell order of j.
// The particles are sorted by cell, so j > i lies in i's cell or in a neighbouring cell of
// higher index: only those (about half of the 3x3 block) are searched.
template <class F>
void sweep_forward(const NeighbourGrid& grid, const std::vector<Vec>& pos, bool parallel, F&& f) {
  const int nx = grid.cells_x(), nz = grid.cells_z();
  const double radius2 = grid.support() * grid.support();
  const auto& start = grid.cell_start();
#pragma omp parallel for schedule(dynamic, 16) if (parallel)
  for (int c = 0; c < nx * nz; ++c) {
    const int cx = grid.cell_x(c), cz = grid.cell_z(c);
    int cells[9], nr = 0;
    for (int dz = -1; dz <= 1; ++dz) {
      const int z = cz + dz;
      if (z < 0 || z >= nz) continue;
      for (int dx = -1; dx <= 1; ++dx) {
        int x = cx + dx;
        if (x < 0 || x >= nx) {
          if (!grid.periodic_x()) continue;
          x = (x + nx) % nx;
        }
        const int nc = grid.cell_index(x, z);
        if (nc >= c && start[nc] < start[nc + 1]) cells[nr++] = nc;
      }
    }
    for (std::uint32_t i = start[c]; i < start[c + 1]; ++i) {
      const Vec xi = pos[i];
      for (int r = 0; r < nr; ++r)
        for (std::uint32_t j = cells[r] == c ? i + 1 : start[cells[r]]; j < start[cells[r] + 1]; ++j)
          if (norm2(grid.separation(xi, pos[j])) < radius2) f(i, j);
    }
  }
}
}  // namespace

void NeighbourList::build(const std::vector<Vec>& pos, bool parallel, const std::vector<std::uint8_t>* passive) {
  const std::size_t n = pos.size();
  const auto& order = grid_.build(pos);
  for (std::size_t k = 0; k < n; ++k)
    if (order[k] != k) throw std::logic_error("NeighbourList::build: the positions are not sorted by cell (sort_order)");
  if (passive && passive->size() != n) throw std::logic_error("NeighbourList::build: passive flags of another size");
  auto keep = [&](std::uint32_t i, std::uint32_t j) { return !(passive && (*passive)[i] && (*passive)[j]); };
  // Half list: j > i only. Two sweeps, count then fill: each list lands at the same place
  // whatever the threads.
  offset_.assign(n + 1, 0);
  sweep_forward(grid_, pos, parallel, [&](std::uint32_t i, std::uint32_t j) { offset_[i + 1] += keep(i, j); });
  longest_ = 0;
  for (std::size_t i = 0; i < n; ++i) {
    longest_ = std::max(longest_, offset_[i + 1]);
    offset_[i + 1] += offset_[i];
  }
  index_.resize(offset_[n]);
  std::vector<std::uint32_t> fill(offset_.begin(), offset_.end() - 1);
  sweep_forward(grid_, pos, parallel, [&](std::uint32_t i, std::uint32_t j) {
    if (keep(i, j)) index_[fill[i]++] = j;
  });
  // Stripes as particle ranges (the particles are in cell order).
  const int ns = grid_.stripes(), per = grid_.cells_per_stripe();
  stripe_start_.resize(ns + 1);
  for (int s = 0; s <= ns; ++s) stripe_start_[s] = grid_.cell_start()[static_cast<std::size_t>(s) * per];
  built_at_ = pos;
}

bool NeighbourList::valid(const std::vector<Vec>& pos) const {
  if (pos.size() != built_at_.size()) return false;
  const double limit2 = 0.25 * skin_ * skin_;
  const std::size_t n = pos.size();
  bool ok = true;
#pragma omp parallel for reduction(&& : ok) schedule(static) if (n >= kParallelLoopMin)
  for (std::size_t i = 0; i < n; ++i) ok = ok && norm2(grid_.separation(pos[i], built_at_[i])) <= limit2;  // NaN: false
  return ok;
}

}  // namespace sedsph
