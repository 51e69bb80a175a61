#include "core/neighbour_list.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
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

void NeighbourList::build(const std::vector<Vec>& pos, bool parallel,
                          const std::vector<std::uint8_t>* passive,
                          const std::vector<std::uint8_t>* listed) {
  const auto& order = grid_.build(pos);
  for (std::size_t k = 0; k < pos.size(); ++k)
    if (order[k] != k)
      throw std::logic_error(
          "NeighbourList::build: the positions are not sorted by cell (sort_order)");
  build_lists(pos, parallel, passive, listed);
}

void NeighbourList::build_lists(const std::vector<Vec>& pos, bool parallel,
                                const std::vector<std::uint8_t>* passive,
                                const std::vector<std::uint8_t>* listed) {
  const std::size_t n = pos.size();
  if (passive && passive->size() != n)
    throw std::logic_error("NeighbourList::build: passive flags of another size");
  if (listed && listed->size() != n)
    throw std::logic_error("NeighbourList::build: listed flags of another size");
  if (listed)
    listed_ = *listed;
  else
    std::vector<std::uint8_t>().swap(listed_);
  const std::uint8_t* lst = listed ? listed_.data() : nullptr;
  // Half list (j > i) in one sweep over chunks of cells: a thread writes a chunk's lists to its
  // small staging buffer, claims that many entries of the shared array and copies them there.
  // Chunks land in the order they finish, so each particle keeps where its list begins and ends;
  // each list holds the same entries in the same order whatever the threads. If the array is
  // short (the first build, or the lists grew), the sweep still counts every entry, and is
  // repeated once with an array of the total and 1/16 to spare: no buffer of all the lists is
  // ever held next to the array.
  // The distance test is branch-free (about half the candidates pass, unpredictably): every
  // candidate is written and the end of the list advances only for those that pass.
  const int ncell = grid_.cells_x() * grid_.cells_z();
  const int nchunk = (ncell + kCellsPerChunk - 1) / kCellsPerChunk;
  const auto& start = grid_.cell_start();
  const double radius2 = grid_.support() * grid_.support();
  const std::uint8_t* pas = passive ? passive->data() : nullptr;
  const int nthreads = parallel ? omp_get_max_threads() : 1;
  if (static_cast<int>(stage_.size()) < nthreads) stage_.resize(nthreads);
  begin_.resize(n);
  end_.resize(n);
  // The chunks are dealt as the pair loop deals its stripes (core/stripe_dealer.hpp): each
  // thread a contiguous run of about equal particles, the rest taken from the others' backs. A
  // shared counter of chunks would be claimed by both cores in turn, and their adjacent chunks'
  // begin and end share cache lines.
  chunk_start_.resize(static_cast<std::size_t>(nchunk) + 1);
  for (int k = 0; k <= nchunk; ++k) chunk_start_[k] = start[std::min(ncell, k * kCellsPerChunk)];
  for (;;) {
    std::atomic<std::size_t> cursor{0};
    const std::size_t capacity = index_.size();
    std::uint32_t longest = 0;
    dealer_.deal(chunk_start_, 0, 1, nthreads);
#pragma omp parallel num_threads(nthreads) if (parallel) reduction(max : longest)
    {
      std::vector<std::uint32_t>& buf = stage_[omp_get_thread_num()];
      dealer_.sweep([&](int k) {
        std::size_t used = 0;
        const int c_begin = k * kCellsPerChunk, c_end = std::min(ncell, (k + 1) * kCellsPerChunk);
        for (int c = c_begin; c < c_end; ++c) {
          if (start[c] == start[c + 1]) continue;  // (air)
          int cells[9];
          int nr = -1;  // (the cells to search, found at the cell's first listed particle)
          std::size_t candidates = 0;
          for (std::uint32_t i = start[c]; i < start[c + 1]; ++i) {
            if (lst && !lst[i]) {  // no list
              begin_[i] = end_[i] = static_cast<std::uint32_t>(used);
              continue;
            }
            if (nr < 0) {
              nr = forward_cells(grid_, c, cells);
              for (int r = 0; r < nr; ++r) candidates += start[cells[r] + 1] - start[cells[r]];
            }
            if (buf.size() < used + candidates)
              buf.resize(std::max(used + candidates, buf.size() + buf.size() / 4));
            std::uint32_t* out = buf.data() + used;
            std::size_t m = 0;
            const Vec xi = pos[i];
            const bool pi = pas && pas[i];
            for (int r = 0; r < nr; ++r)
              for (std::uint32_t j = cells[r] == c ? i + 1 : start[cells[r]];
                   j < start[cells[r] + 1]; ++j) {
                out[m] = j;
                const bool near = norm2(grid_.separation(xi, pos[j])) < radius2;
                m += static_cast<std::size_t>(near &
                                              !(pi && pas[j]));  // no pair of two passive particles
              }
            begin_[i] = static_cast<std::uint32_t>(used);
            used += m;
            end_[i] = static_cast<std::uint32_t>(used);
            longest = std::max(longest, static_cast<std::uint32_t>(m));
          }
        }
        // A chunk without entries claims nothing (its begin = end = 0): the claims are atomic
        // adds on one word that both cores want, and with the walls alone listed (the lanes'
        // cases) most chunks have none.
        if (used == 0) return;
        const std::size_t base = cursor.fetch_add(used, std::memory_order_relaxed);
        if (base + used > capacity) return;  // counted only: the sweep is repeated
        std::copy(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(used),
                  index_.begin() + static_cast<std::ptrdiff_t>(base));
        for (std::uint32_t i = start[c_begin]; i < start[c_end]; ++i) {
          begin_[i] += static_cast<std::uint32_t>(base);
          end_[i] += static_cast<std::uint32_t>(base);
        }
      });
    }
    const std::size_t total = cursor.load();
    if (total > std::numeric_limits<std::uint32_t>::max())
      throw std::runtime_error("NeighbourList::build: more than 2^32 neighbour entries");
    longest_ = longest;
    if (total <= capacity) break;
    // a fresh array (the old entries are not needed: free them first rather than copy them)
    std::vector<std::uint32_t>().swap(index_);
    index_.resize(total + total / 16);
  }
  // Stripes as particle ranges (the particles are in cell order).
  const int ns = grid_.stripes(), per = grid_.cells_per_stripe();
  stripe_start_.resize(ns + 1);
  for (int s = 0; s <= ns; ++s) stripe_start_[s] = start[static_cast<std::size_t>(s) * per];
  // Tiles (the pair loop's grains) and their colours.
  const int tile = grid_.stripe_axis() == 1 && tile_cells_ > 0 ? std::min(tile_cells_, per) : per;
  const int tiles_per_stripe = (per + tile - 1) / tile;
  tile_cell_.resize(static_cast<std::size_t>(ns) * tiles_per_stripe + 1);
  tile_start_.resize(tile_cell_.size());
  for (auto& c : colour_tiles_) c.clear();
  for (int s = 0; s < ns; ++s)
    for (int b = 0; b < tiles_per_stripe; ++b) {
      const std::size_t t = static_cast<std::size_t>(s) * tiles_per_stripe + b;
      tile_cell_[t] = static_cast<std::uint32_t>(s * per + b * tile);
      tile_start_[t] = start[tile_cell_[t]];
    }
  tile_cell_.back() = static_cast<std::uint32_t>(ns * per);
  tile_start_.back() = start[tile_cell_.back()];
  for (int s = 0; s < ns; ++s)
    for (int b = 0; b < tiles_per_stripe; ++b) {
      const std::size_t t = static_cast<std::size_t>(s) * tiles_per_stripe + b;
      if (tile_start_[t] < tile_start_[t + 1])
        colour_tiles_[static_cast<std::size_t>(2 * (s % 2) + b % 2)].push_back(
            static_cast<std::uint32_t>(t));
    }
  // Rounded to float, each coordinate moves by at most 2^-24 of its magnitude: the stored
  // position is within sqrt(kDim) 2^-24 max|x| of the exact one (doubled for margin).
  built_at_.resize(n);
  std::atomic<double> largest_at{0.0};
  loop_.ranges(n, [&](std::size_t b, std::size_t e) {
    double m = 0;
    for (std::size_t i = b; i < e; ++i)
      for (int k = 0; k < kDim; ++k) {
        built_at_[i][k] = static_cast<float>(pos[i][k]);
        m = std::max(m, std::fabs(pos[i][k]));
      }
    atomic_max(largest_at, m);
  });
  const double largest = largest_at.load();
  const double built_err = 2.0 * std::sqrt(static_cast<double>(kDim)) * largest * 0x1p-24;
  // displacement from the stored position <= skin/2 - its rounding bound: the exact displacement
  // is then <= skin/2 (none holds if the rounding takes the whole margin)
  const double limit = 0.5 * skin_ - built_err;
  hold_limit2_ = limit > 0 ? limit * limit : -1.0;
}

bool NeighbourList::valid(const std::vector<Vec>& pos) const {
  if (pos.size() != built_at_.size()) return false;
  for (std::size_t i = 0; i < pos.size(); ++i)
    if (!holds(i, pos[i])) return false;
  return true;
}

}  // namespace sedsph
