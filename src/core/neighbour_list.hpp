// Verlet neighbour list, halved: for each particle i, the particles j > i within support + skin
// of it, found through the cell grid (each unordered pair once). The pair loop filters the list by
// the support at every evaluation, so the list stays exact while no particle has moved more than
// skin/2 since it was built: a rebuild (and the cell sort that goes with it) is needed every few
// steps instead of at every evaluation, and each evaluation tests about a third of the candidates
// of a 3x3 cell stencil.
#pragma once
#include <array>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "core/balanced_loop.hpp"
#include "core/neighbour_grid.hpp"
#include "core/pair_workspace.hpp"
#include "core/stripe_dealer.hpp"

namespace sedsph {

class NeighbourList {
 public:
  NeighbourList() = default;
  // skin: the list's margin beyond the support (m). With periodic x it is reduced, if need be,
  // so that the grid keeps the three cells across the period that the minimum image needs.
  NeighbourList(const Box& domain, double support, double skin, bool periodic_x);

  // The permutation that sorts pos by cell (new i <- old perm[i]); apply it, then build().
  const std::vector<std::uint32_t>& sort_order(const std::vector<Vec>& pos) {
    return grid_.build(pos);
  }
  // Lists for these positions, which must be sorted by cell (sort_order applied). Pairs of two
  // passive particles (walls: no pass needs a wall-wall pair) are left out. With listed, only the
  // particles flagged in it get their lists (the others' are empty, and has_list says so): for
  // passes that sweep the rest in the pair loop's lanes (core/pair_loop.hpp).
  void build(const std::vector<Vec>& pos, bool parallel,
             const std::vector<std::uint8_t>* passive = nullptr,
             const std::vector<std::uint8_t>* listed = nullptr);
  // True while the list is exact for pos: same particles, each within skin/2 of its position
  // at the build (two particles then approach each other by at most the skin). (Serial: the
  // steps check holds() in their own pass, Simulation::update_and_check.)
  bool valid(const std::vector<Vec>& pos) const;
  // valid() one particle at a time, for a loop that moves the particles and checks each one as
  // it moves it: the list is valid for pos if size() == pos.size() and holds(i, pos[i]) for all i.
  bool holds(std::size_t i, const Vec& x) const {
    Vec b;
    for (int k = 0; k < kDim; ++k) b[k] = built_at_[i][k];
    return norm2(grid_.separation(x, b)) <= hold_limit2_;  // NaN: false
  }
  // sort_order, apply, build in one: apply(order) must permute pos (and whatever goes with it)
  // by the order; the cells binned for the order are then used for the lists (binned once).
  // passive is read after apply.
  template <class Apply>
  void sort_and_build(const std::vector<Vec>& pos, Apply&& apply, bool parallel,
                      const std::vector<std::uint8_t>* passive = nullptr,
                      const std::vector<std::uint8_t>* listed = nullptr) {
    apply(grid_.build(pos));
    build_lists(pos, parallel, passive, listed);
  }

  std::size_t size() const { return built_at_.size(); }
  double support() const { return support_; }
  double skin() const { return skin_; }
  // Particle i's list is indices()[list_begin()[i] .. list_end()[i]): j > i, in cell order.
  const std::vector<std::uint32_t>& list_begin() const { return begin_; }
  const std::vector<std::uint32_t>& list_end() const { return end_; }
  const std::vector<std::uint32_t>& indices() const { return index_; }
  std::uint32_t longest() const { return longest_; }
  // Whether every particle has its list (not built with listed), and whether particle i has.
  bool complete() const { return listed_.empty(); }
  bool has_list(std::size_t i) const { return listed_.empty() || listed_[i]; }
  // Stripe s (a column of cells, a row with periodic x) holds the particles
  // [stripe_starts()[s], stripe_starts()[s+1]); a list entry j of a particle of stripe s lies in
  // stripe s or s + 1.
  const std::vector<std::uint32_t>& stripe_starts() const { return stripe_start_; }
  // The pair loop's grains: tile t holds the cells [tile_cells()[t], tile_cells()[t+1]) and the
  // particles [tile_starts()[t], tile_starts()[t+1]): set_tile_cells() cells of one column (a
  // whole row with periodic x). A tile's list entries lie in its own cells, the cell above it and
  // the next column's cells from one below it to one above it, so two tiles of one colour (the
  // parities of their column and of their place in it) never reach one particle: tiles of at
  // least 2 cells keep the tiles two apart in a column disjoint. colour_tiles(c): the tiles of
  // colour c (0..3) that hold particles, in order. With tiles of kTileCells instead of whole
  // columns, a water column a few dozen cells wide still gives the threads a few hundred grains
  // per colour to share.
  static constexpr int kTileCells = 8;
  // From the next build: tiles of `cells` cells (at least 2), or whole stripes (0; the default):
  // colours 1 and 3 are then empty, and the sweep goes even stripes, then odd ones.
  void set_tile_cells(int cells) {
    if (cells != 0 && cells < 2)
      throw std::invalid_argument("NeighbourList::set_tile_cells: a tile needs 2 cells or more");
    tile_cells_ = cells;
  }
  const std::vector<std::uint32_t>& tile_cells() const { return tile_cell_; }
  const std::vector<std::uint32_t>& tile_starts() const { return tile_start_; }
  const std::vector<std::uint32_t>& colour_tiles(int c) const {
    return colour_tiles_[static_cast<std::size_t>(c)];
  }
  // The cells of the build: the particles are in their order (cell_start ranges). While the list
  // is valid, every pair within the support lies in the 3x3 cells around i's build cell (cells
  // are support + skin wide, and each particle is within skin/2 of its build position).
  const NeighbourGrid& grid() const { return grid_; }
  // Order each cell along its stripe at every build (NeighbourGrid::set_ordered_cells).
  void set_ordered_cells(bool on) { grid_.set_ordered_cells(on); }
  // The positions at the build as stored (within skin/2 of the current ones while the list is
  // valid; with ordered cells, a stripe's coordinate along it never decreases from one particle
  // to the next within a stripe).
  const std::vector<std::array<float, kDim>>& built_at() const { return built_at_; }
  Vec separation(const Vec& xi, const Vec& xj) const { return grid_.separation(xi, xj); }
  void wrap(Vec& x) const { grid_.wrap(x); }
  const Box& domain() const { return grid_.domain(); }

  // The pair loop's buffers for the passes over this list (core/pair_workspace.hpp).
  PairWorkspace& workspace() const { return workspace_; }

 private:
  // The lists for positions sorted by the grid's last binning.
  void build_lists(const std::vector<Vec>& pos, bool parallel,
                   const std::vector<std::uint8_t>* passive,
                   const std::vector<std::uint8_t>* listed);

  NeighbourGrid grid_;  // cells at least support + skin wide
  double support_ = 0, skin_ = 0;
  std::vector<std::uint32_t> begin_, end_, index_;
  std::uint32_t longest_ = 0;
  std::vector<std::uint8_t> listed_;  // the particles with lists (empty: all)
  std::vector<std::uint32_t> stripe_start_{0, 0};
  std::vector<std::uint32_t> tile_cell_{0, 0}, tile_start_{0, 0};
  std::array<std::vector<std::uint32_t>, 4> colour_tiles_;
  int tile_cells_ = 0;  // (0: whole stripes)
  // The positions at the build, in single precision (half the memory; holds() allows for the
  // rounding).
  std::vector<std::array<float, kDim>> built_at_;
  double hold_limit2_ = -1;  // holds()'s bound on the squared displacement (-1: none holds)
  // build(): each thread's staging buffer for the lists of one chunk of cells
  std::vector<std::vector<std::uint32_t>> stage_;
  std::vector<std::uint32_t> chunk_start_;  // the chunks' first particles, and the end
  StripeDealer dealer_;
  BalancedLoop loop_;                // the build positions' loop
  mutable PairWorkspace workspace_;  // (workspace())
};

}  // namespace sedsph
