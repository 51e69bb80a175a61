// Cell-linked list with particles sorted by cell and cell-start offsets (STYLE.md §4).
// Cells are at least one kernel support wide, so a particle's neighbours lie in the 3x3 block
// of cells around its own. Optional periodicity along x (minimum-image separation).
// Cells are numbered along stripes: columns of cells (x = const), or rows (z = const) when x is
// periodic, so that the neighbours later in the sorted order lie in the same or the next stripe
// (the pair loop's colouring, core/pair_loop.hpp, relies on it).
#pragma once
#include <cstdint>
#include <vector>

#include "core/balanced_loop.hpp"
#include "core/vec.hpp"

namespace sedsph {

struct Box {
  Vec min, max;
  bool contains(const Vec& x) const {
    for (int k = 0; k < kDim; ++k)
      if (!(x[k] >= min[k] && x[k] <= max[k])) return false;  // NaN-safe
    return true;
  }
};

class NeighbourGrid {
 public:
  NeighbourGrid() = default;
  NeighbourGrid(const Box& domain, double support, bool periodic_x);

  // Bin particles by cell. Returns the permutation that sorts them by cell (new i <- old perm[i]).
  // Every position must lie inside the domain box (escapees are removed before this is called).
  const std::vector<std::uint32_t>& build(const std::vector<Vec>& pos);
  // Whether build() also orders each cell's particles by their coordinate along the stripe (z in
  // a column). A stripe's consecutive cells are then one range sorted along it, which the pair
  // loop's lanes trim to the band that i can reach (core/pair_loop.hpp). Off, a cell keeps the
  // previous order (a stable sort): the list-mode cases' sums keep their order.
  void set_ordered_cells(bool on) { ordered_ = on; }
  // Whether the last build ordered its cells (what the order of the particles now is).
  bool ordered_cells() const { return built_ordered_; }
  // The axis along the stripes (1 = z for columns, 0 = x for rows).
  int stripe_axis() const { return rows_ ? 0 : 1; }

  // Minimum-image separation r_i - r_j.
  Vec separation(const Vec& xi, const Vec& xj) const {
    Vec r = xi - xj;
    if (periodic_x_) r[0] -= period_ * std::nearbyint(r[0] * inv_period_);
    return r;
  }
  // Wrap a position back into the periodic interval along x.
  void wrap(Vec& x) const {
    if (periodic_x_) x[0] -= period_ * std::floor((x[0] - domain_.min[0]) * inv_period_);
  }

  int cells_x() const { return nx_; }
  int cells_z() const { return nz_; }
  int cell_index(int cx, int cz) const { return rows_ ? cz * nx_ + cx : cx * nz_ + cz; }
  int cell_x(int c) const { return rows_ ? c % nx_ : c / nz_; }
  int cell_z(int c) const { return rows_ ? c / nx_ : c % nz_; }
  // Stripe s holds cells [s * cells_per_stripe(), (s + 1) * cells_per_stripe()).
  int stripes() const { return rows_ ? nz_ : nx_; }
  int cells_per_stripe() const { return rows_ ? nx_ : nz_; }
  double support() const { return support_; }
  bool periodic_x() const { return periodic_x_; }
  const Box& domain() const { return domain_; }
  // Particles of cell c are order()[cell_start()[c] .. cell_start()[c+1]).
  const std::vector<std::uint32_t>& order() const { return order_; }
  const std::vector<std::uint32_t>& cell_start() const { return cell_start_; }
  int cell_of(const Vec& x) const;

 private:
  Box domain_{};
  double support_ = 0, cell_size_x_ = 0, cell_size_z_ = 0, period_ = 0, inv_period_ = 0;
  bool periodic_x_ = false;
  bool rows_ = false;  // stripes are rows (periodic x) or columns
  bool ordered_ = false, built_ordered_ = false;
  int nx_ = 0, nz_ = 0;
  std::vector<std::uint32_t> order_, cell_start_, cell_of_particle_, fill_;
  BalancedLoop loop_;  // build()'s loops over the particles and the cells
};

}  // namespace sedsph
