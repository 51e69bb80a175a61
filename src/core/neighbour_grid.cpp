#include "core/neighbour_grid.hpp"

#include <algorithm>
#include <stdexcept>

#include "core/threads.hpp"

namespace sedsph {

NeighbourGrid::NeighbourGrid(const Box& domain, double support, bool periodic_x)
    : domain_(domain), support_(support), periodic_x_(periodic_x), rows_(periodic_x) {
  const double lx = domain.max[0] - domain.min[0], lz = domain.max[1] - domain.min[1];
  nx_ = std::max(1, static_cast<int>(std::floor(lx / support)));
  nz_ = std::max(1, static_cast<int>(std::floor(lz / support)));
  cell_size_x_ = lx / nx_;  // >= support
  cell_size_z_ = lz / nz_;
  if (periodic_x_) {
    if (nx_ < 3)
      throw std::invalid_argument("periodic x needs a domain at least 3 kernel supports wide");
    period_ = lx;
    inv_period_ = 1.0 / lx;
  }
  cell_start_.assign(static_cast<std::size_t>(nx_) * nz_ + 1, 0);
}

int NeighbourGrid::cell_of(const Vec& x) const {
  int cx = static_cast<int>((x[0] - domain_.min[0]) / cell_size_x_);
  int cz = static_cast<int>((x[1] - domain_.min[1]) / cell_size_z_);
  cx = std::clamp(cx, 0, nx_ - 1);
  cz = std::clamp(cz, 0, nz_ - 1);
  return cell_index(cx, cz);
}

const std::vector<std::uint32_t>& NeighbourGrid::build(const std::vector<Vec>& pos) {
  const std::size_t n = pos.size();
  const std::size_t ncell = static_cast<std::size_t>(nx_) * nz_;
  cell_of_particle_.resize(n);
  // (the cells in parallel; the counting sort's passes over them are cheap next to it, and serial)
  loop_.each(n, [&](std::size_t i) {
    cell_of_particle_[i] = static_cast<std::uint32_t>(cell_of(pos[i]));
  });
  std::fill(cell_start_.begin(), cell_start_.end(), 0u);
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of_particle_[i] + 1];
  for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  // Counting sort, stable: keeps the previous order within a cell.
  order_.resize(n);
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    order_[fill_[cell_of_particle_[i]]++] = static_cast<std::uint32_t>(i);
  built_ordered_ = ordered_;
  if (ordered_) {
    // Insertion sort of each cell along the stripe: the previous build left it nearly sorted
    // (particles move a fraction of a cell between builds), so this is close to one pass. The
    // cells are independent: shared in chunks (their fill varies, the air's are empty).
    const int axis = stripe_axis();
    std::uint32_t* o = order_.data();
    const std::uint32_t* start = cell_start_.data();
    loop_.each(ncell, [&](std::size_t c) {
      for (std::uint32_t k = start[c] + 1; k < start[c + 1]; ++k) {
        const std::uint32_t v = o[k];
        const double x = pos[v][axis];
        std::uint32_t m = k;
        for (; m > start[c] && pos[o[m - 1]][axis] > x; --m) o[m] = o[m - 1];
        o[m] = v;
      }
    });
  }
  return order_;
}

}  // namespace sedsph
