#include "core/neighbour_list.hpp"

#include <algorithm>
#include <stdexcept>

#include <omp.h>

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
// The cells to search for the pairs (i, j > i) of the particles of cell c: the particles are
// sorted by cell, so j > i lies in c or in a neighbouring cell of higher index (about half of the
// 3x3 block). Returns their number; cells[] gets their indices.
int forward_cells(const NeighbourGrid& grid, int c, int cells[9]) {
  const int nx = grid.cells_x(), nz = grid.cells_z();
  const auto& start = grid.cell_start();
  const int cx = grid.cell_x(c), cz = grid.cell_z(c);
  int nr = 0;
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
  return nr;
}

constexpr int kCellsPerChunk = 16;  // the sweep's unit of work
}  // namespace

void NeighbourList::build(const std::vector<Vec>& pos, bool parallel, const std::vector<std::uint8_t>* passive) {
  const auto& order = grid_.build(pos);
  for (std::size_t k = 0; k < pos.size(); ++k)
    if (order[k] != k) throw std::logic_error("NeighbourList::build: the positions are not sorted by cell (sort_order)");
  build_lists(pos, parallel, passive);
}

void NeighbourList::build_lists(const std::vector<Vec>& pos, bool parallel, const std::vector<std::uint8_t>* passive) {
  const std::size_t n = pos.size();
  if (passive && passive->size() != n) throw std::logic_error("NeighbourList::build: passive flags of another size");
  // Half list (j > i) in one sweep: each thread appends the lists of its chunks of cells to its
  // own buffer (a chunk's particles are one contiguous range, so are its lists), then the chunks
  // are copied into place. Each list holds the same entries in the same order whatever the threads.
  // The distance test is branch-free (about half the candidates pass, unpredictably): every
  // candidate is written and the end of the list advances only for those that pass.
  const int ncell = grid_.cells_x() * grid_.cells_z();
  const int nchunk = (ncell + kCellsPerChunk - 1) / kCellsPerChunk;
  const auto& start = grid_.cell_start();
  const double radius2 = grid_.support() * grid_.support();
  const std::uint8_t* pas = passive ? passive->data() : nullptr;
  const int nthreads = parallel ? omp_get_max_threads() : 1;
  if (static_cast<int>(buffer_.size()) < nthreads) buffer_.resize(nthreads);
  chunk_.resize(nchunk);
  offset_.assign(n + 1, 0);
#pragma omp parallel num_threads(nthreads) if (parallel)
  {
    const int t = omp_get_thread_num();
    std::vector<std::uint32_t>& buf = buffer_[t];
    std::size_t used = 0;
    // sized for this thread's share of the previous build's lists; grown by a quarter when short
    const std::size_t share = index_.size() / static_cast<std::size_t>(nthreads) + 1024;
#pragma omp for schedule(dynamic, 1)
    for (int k = 0; k < nchunk; ++k) {
      const std::size_t begin = used;
      const int c_end = std::min(ncell, (k + 1) * kCellsPerChunk);
      for (int c = k * kCellsPerChunk; c < c_end; ++c) {
        int cells[9];
        const int nr = forward_cells(grid_, c, cells);
        std::size_t candidates = 0;
        for (int r = 0; r < nr; ++r) candidates += start[cells[r] + 1] - start[cells[r]];
        for (std::uint32_t i = start[c]; i < start[c + 1]; ++i) {
          if (buf.size() < used + candidates)
            buf.resize(std::max({used + candidates, share, buf.size() + buf.size() / 4}));
          std::uint32_t* out = buf.data() + used;
          std::size_t m = 0;
          const Vec xi = pos[i];
          const bool pi = pas && pas[i];
          for (int r = 0; r < nr; ++r)
            for (std::uint32_t j = cells[r] == c ? i + 1 : start[cells[r]]; j < start[cells[r] + 1]; ++j) {
              out[m] = j;
              const bool near = norm2(grid_.separation(xi, pos[j])) < radius2;
              m += static_cast<std::size_t>(near & !(pi && pas[j]));  // no pair of two passive particles
            }
          used += m;
          offset_[i + 1] = static_cast<std::uint32_t>(m);
        }
      }
      chunk_[k] = {t, begin, used};
    }
  }
  longest_ = 0;
  for (std::size_t i = 0; i < n; ++i) {
    longest_ = std::max(longest_, offset_[i + 1]);
    offset_[i + 1] += offset_[i];
  }
  if (index_.capacity() < offset_[n]) {
    // a fresh array with 1/16 to spare: the old entries are overwritten below, so free them
    // first (a growing resize would copy them and hold both arrays, up to twice the need)
    std::vector<std::uint32_t>().swap(index_);
    index_.reserve(offset_[n] + offset_[n] / 16);
  }
  index_.resize(offset_[n]);
#pragma omp parallel for schedule(static) num_threads(nthreads) if (parallel)
  for (int k = 0; k < nchunk; ++k) {
    const Chunk& ch = chunk_[k];
    const std::uint32_t first = start[static_cast<std::size_t>(k) * kCellsPerChunk];
    std::copy(buffer_[ch.thread].begin() + static_cast<std::ptrdiff_t>(ch.begin),
              buffer_[ch.thread].begin() + static_cast<std::ptrdiff_t>(ch.end), index_.begin() + offset_[first]);
  }
  // Stripes as particle ranges (the particles are in cell order).
  const int ns = grid_.stripes(), per = grid_.cells_per_stripe();
  stripe_start_.resize(ns + 1);
  for (int s = 0; s <= ns; ++s) stripe_start_[s] = start[static_cast<std::size_t>(s) * per];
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
