// The neighbour-list pair loop visits exactly the pairs of the O(N^2) brute force (STYLE.md §5),
// also after the particles have moved, as long as the list says it is valid.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>

#include "core/kernel.hpp"
#include "core/pair_loop.hpp"

using namespace sedsph;

namespace {
struct Collect {
  std::vector<std::set<std::uint32_t>>& out;
  struct Acc {
    std::set<std::uint32_t> s;
  };
  bool wants(std::size_t) const { return true; }
  Acc begin(std::size_t) const { return {}; }
  void pair(std::size_t, const Neighbour& nb, Acc& a) const { a.s.insert(nb.j); }
  void end(std::size_t i, Acc& a) const { out[i] = a.s; }
};
// The same through the lists (a symmetric pass: each pair once, into both sides).
struct CollectBoth {
  std::vector<std::set<std::uint32_t>>& out;
  struct Acc {
    std::set<std::uint32_t> s;
  };
  bool wants(std::size_t) const { return true; }
  Acc begin(std::size_t) const { return {}; }
  void pair_both(std::size_t i, const Neighbour& nb, Acc& ai, Acc& aj) const {
    ai.s.insert(nb.j);
    aj.s.insert(static_cast<std::uint32_t>(i));
  }
  void end(std::size_t i, Acc& a) const { out[i] = a.s; }
};

std::vector<Vec> random_set(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(0.0, 1.0), uz(0.0, 0.5);
  std::vector<Vec> pos(3000);
  for (auto& p : pos) p = Vec{{ux(rng), uz(rng)}};
  return pos;
}

const Box kBox{Vec{{0.0, 0.0}}, Vec{{1.0, 0.5}}};

// The list is built on positions sorted by cell, as the solver keeps them.
void sort_and_build(NeighbourList& list, std::vector<Vec>& pos, bool parallel,
                    const std::vector<std::uint8_t>* passive = nullptr) {
  const auto order = list.sort_order(pos);
  std::vector<Vec> sorted(pos.size());
  for (std::size_t i = 0; i < pos.size(); ++i) sorted[i] = pos[order[i]];
  pos.swap(sorted);
  list.build(pos, parallel, passive);
}

// The list's pairs (a symmetric pass) and the cells' (a one-sided one, which gathers) against
// the brute force's for the same positions.
void expect_brute_force_pairs(const NeighbourList& list, const std::vector<Vec>& pos,
                              bool periodic) {
  std::vector<std::set<std::uint32_t>> fast(pos.size()), gathered(pos.size()), brute(pos.size());
  for_each_pair(OpenMPPolicy{}, list, pos, CollectBoth{fast});
  for_each_pair(OpenMPPolicy{}, list, pos, Collect{gathered});
  for_each_pair_brute_force(list, pos, Collect{brute});
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < pos.size(); ++i) {
    EXPECT_EQ(fast[i], brute[i]) << "particle " << i;
    EXPECT_EQ(gathered[i], brute[i]) << "particle " << i;
    pairs += brute[i].size();
  }
  EXPECT_GT(pairs, pos.size() * 10);  // the test is not vacuous
  if (periodic) {                     // some pairs must cross the periodic seam
    bool seam = false;
    for (std::size_t i = 0; i < pos.size() && !seam; ++i)
      for (auto j : brute[i]) seam |= std::fabs(pos[i][0] - pos[j][0]) > 0.5;
    EXPECT_TRUE(seam);
  }
}

void compare(bool periodic) {
  auto pos = random_set(42);
  NeighbourList list(kBox, 0.05, 0.005, periodic);
  sort_and_build(list, pos, true);
  EXPECT_TRUE(list.valid(pos));
  expect_brute_force_pairs(list, pos, periodic);
}

// Every particle moved by just under skin/2 in a random direction: the list is still valid and
// still gives exactly the brute-force pairs of the new positions (pairs entered and left).
void moved(bool periodic) {
  auto pos = random_set(3);
  const double skin = 0.01;
  NeighbourList list(kBox, 0.05, skin, periodic);
  sort_and_build(list, pos, false);
  std::vector<std::set<std::uint32_t>> before(pos.size()), after(pos.size());
  for_each_pair_brute_force(list, pos, Collect{before});
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * std::numbers::pi);
  for (auto& x : pos) {
    const double a = angle(rng);
    x += Vec{{0.499 * skin * std::cos(a), 0.499 * skin * std::sin(a)}};
    list.wrap(x);
  }
  ASSERT_TRUE(list.valid(pos));
  expect_brute_force_pairs(list, pos, periodic);
  for_each_pair_brute_force(list, pos, Collect{after});
  EXPECT_NE(before, after);  // the motion changed who is a neighbour of whom
  for (std::size_t i = 0; i < pos.size(); ++i)
    ASSERT_TRUE(list.holds(i, pos[i])) << "particle " << i;
  pos[17][1] += 0.502 * skin;  // one particle beyond skin/2: no longer valid
  EXPECT_FALSE(list.valid(pos));
  for (std::size_t i = 0; i < pos.size(); ++i)
    EXPECT_EQ(list.holds(i, pos[i]), i != 17) << "particle " << i;
  pos.pop_back();  // another set of particles: not valid either
  EXPECT_FALSE(list.valid(pos));
}
// A symmetric interaction (each pair once, both sides written): per particle the kernel sum
// weighted by the neighbour's x, sum_j W x_j, and the kernel-gradient sum, sum_j F r_ij
// (antisymmetric: -F r_ij for j). WithContext: i's x comes from the per-particle context
// (core/pair_loop.hpp), which must then be i's own.
template <bool WithContext>
struct KernelSums {
  const std::vector<Vec>& pos;
  std::vector<double>& w;
  std::vector<Vec>& g;
  struct Acc {
    double w = 0;
    Vec g;
  };
  struct Side {
    std::size_t i;
    double x;
  };
  bool wants(std::size_t) const { return true; }
  Acc begin(std::size_t) const { return {}; }
  Side context(std::size_t i) const requires WithContext { return {i, pos[i][0]}; }
  void pair_both(const Side& si, const Neighbour& nb, Acc& ai, Acc& aj) const requires WithContext {
    ai.w += nb.W * pos[nb.j][0];
    aj.w += nb.W * si.x;
    ai.g += nb.rij * nb.F;
    aj.g -= nb.rij * nb.F;
  }
  void pair_both(std::size_t i, const Neighbour& nb, Acc& ai, Acc& aj) const
      requires(!WithContext) {
    ai.w += nb.W * pos[nb.j][0];
    aj.w += nb.W * pos[i][0];
    ai.g += nb.rij * nb.F;
    aj.g -= nb.rij * nb.F;
  }
  void end(std::size_t i, Acc& a) const {
    w[i] = a.w;
    g[i] = a.g;
  }
};

struct Sums {
  std::vector<double> w;
  std::vector<Vec> g;
};
template <bool WithContext = false>
Sums kernel_sums(const NeighbourList& list, const std::vector<Vec>& pos, bool brute) {
  Sums s{std::vector<double>(pos.size()), std::vector<Vec>(pos.size())};
  const CubicSplineKernel kernel(0.025);  // support 0.05
  const KernelSums<WithContext> sums{pos, s.w, s.g};
  if (brute)
    for_each_pair_brute_force(list, pos, kernel, sums);
  else
    for_each_pair(OpenMPPolicy{}, list, pos, kernel, sums);
  return s;
}

// One thread's sums equal the brute force's to round-off (sums in another order), and two
// threads' to the bit.
void expect_sums(const Sums& one, const Sums& two, const Sums& brute) {
  double wmax = 0, gmax = 0;
  for (std::size_t i = 0; i < brute.w.size(); ++i) {
    wmax = std::max(wmax, brute.w[i]);
    gmax = std::max(gmax, norm(brute.g[i]));
  }
  for (std::size_t i = 0; i < brute.w.size(); ++i) {
    EXPECT_NEAR(one.w[i], brute.w[i], 1e-12 * wmax) << "particle " << i;
    EXPECT_NEAR(one.g[i][0], brute.g[i][0], 1e-12 * gmax) << "particle " << i;
    EXPECT_NEAR(one.g[i][1], brute.g[i][1], 1e-12 * gmax) << "particle " << i;
    EXPECT_EQ(one.w[i], two.w[i]);
    EXPECT_EQ(one.g[i][0], two.g[i][0]);
    EXPECT_EQ(one.g[i][1], two.g[i][1]);
  }
  EXPECT_GT(wmax, 100.0);  // not vacuous: the sums have many terms of size ~ 1/h^2
}
}  // namespace

// The symmetric path (pair_both) against the brute force, and the same bits on 1 and 2 threads:
// the colouring fixes the order of every sum; an interaction with a per-particle context gives
// the bits of the one without.
TEST(NeighbourList, SymmetricInteractionEqualsBruteForceAndIgnoresThreads) {
  for (bool periodic : {false, true})
    for (int tiles :
         {0,
          NeighbourList::kTileCells}) {  // whole stripes, and tiles (NeighbourList::set_tile_cells)
      auto pos = random_set(5);
      NeighbourList list(kBox, 0.05, 0.005, periodic);
      list.set_tile_cells(tiles);
      sort_and_build(list, pos, true);
      const Sums brute = kernel_sums(list, pos, true);
      const int threads = omp_get_max_threads();
      omp_set_num_threads(1);
      const Sums one = kernel_sums(list, pos, false);
      omp_set_num_threads(2);
      const Sums two = kernel_sums(list, pos, false);
      const Sums with_context = kernel_sums<true>(list, pos, false);  // (on 2 threads)
      const Sums brute_context = kernel_sums<true>(list, pos, true);
      omp_set_num_threads(threads);
      for (std::size_t i = 0; i < pos.size(); ++i) {  // the same operations: the same bits
        EXPECT_EQ(with_context.w[i], two.w[i]);
        EXPECT_EQ(with_context.g[i][0], two.g[i][0]);
        EXPECT_EQ(brute_context.w[i], brute.w[i]);
      }
      expect_sums(one, two, brute);
    }
}

namespace {
// KernelSums in the pair loop's lanes mode (core/pair_loop.hpp): every seventh particle goes
// through its list (lanes_for) and the lanes of every fifth j are left to pair_both, so that all
// three routes take part. lanes_calls (if set) counts the blocks that the lanes computed.
struct LaneSums {
  const std::vector<Vec>& pos;
  std::vector<double>& w;
  std::vector<Vec>& g;
  long* lanes_calls;
  static constexpr bool kLanes = true;
  template <class S>
  struct AccT {
    S w = 0;
    VecT<kDim, S> g;
  };
  using Acc = AccT<double>;
  struct Side {
    std::size_t i;
    double x;
  };
  struct Local {};
  using LaneLocal = Local;
  bool lanes() const { return true; }
  bool lanes_for(std::size_t i) const { return i % 7 != 3; }
  bool wants(std::size_t) const { return true; }
  Acc begin(std::size_t) const { return {}; }
  Side context(std::size_t i) const { return {i, pos[i][0]}; }
  template <class A, class F>
  static void for_each_field(A& a, F&& f) {
    f(a.w);
    f(a.g[0]);
    f(a.g[1]);
  }
  const Vec* lane_view() const { return pos.data(); }
  void pair_both(const Side& si, const Neighbour& nb, Acc& ai, Local&, Acc& aj) const {
    ai.w += nb.W * pos[nb.j][0];
    aj.w += nb.W * si.x;
    ai.g += nb.rij * nb.F;
    aj.g -= nb.rij * nb.F;
  }
  void finish(const Side&, const Local&) const {}
  void merge(Local&, const LaneLocal&) const {}
  LaneMask pair_lanes(const Vec* view, const Side& si, LaneNeighbour& nb, AccT<Lanes>& ai,
                      LaneLocal&, AccT<Lanes>& aj) const {
    if (lanes_calls) ++*lanes_calls;  // (counted on 1 thread only)
    const LaneMask left =
        nb.in && Lanes([&](int l) {
                   return static_cast<double>((nb.k + static_cast<std::size_t>(l)) % 5);
                 }) == 0.0;
    nb.in = nb.in && !left;
    nb.F = nb.keep(nb.F);
    nb.W = nb.keep(nb.W);
    const Lanes xj = load_vec_lanes(view, nb.k, nb.count)[0];
    ai.w += nb.W * xj;
    aj.w += nb.W * si.x;
    ai.g += nb.rij * nb.F;
    aj.g -= nb.rij * nb.F;
    return left;
  }
  void end(std::size_t i, Acc& a) const {
    w[i] = a.w;
    g[i] = a.g;
  }
};
}  // namespace

namespace {
// A copy of a list, rebuilt with lists for the particles i % every == which only.
NeighbourList partial(const NeighbourList& full, const std::vector<Vec>& pos, std::size_t every,
                      std::size_t which) {
  NeighbourList part = full;
  std::vector<std::uint8_t> listed(pos.size());
  for (std::size_t i = 0; i < pos.size(); ++i) listed[i] = i % every == which;
  part.build(pos, true, nullptr, &listed);
  return part;
}
}  // namespace

// The lanes mode visits the pairs of the brute force, also after the particles have moved within
// the list's validity (the cells of the build still hold every pair), and gives the same bits on
// 1 and 2 threads; with cells ordered along their columns too, where it trims its ranges to the
// band of z that i can reach at the build (the motion below goes up to that band's margin).
TEST(NeighbourList, LanesModeEqualsBruteForceAndIgnoresThreads) {
  long blocks[2] = {0, 0};  // the lanes' blocks on one thread, without and with ordered cells
  for (bool ordered : {false, true}) {
    auto pos = random_set(11);
    NeighbourList list(kBox, 0.05, 0.005, false);
    list.set_ordered_cells(ordered);
    list.set_tile_cells(ordered ? NeighbourList::kTileCells : 0);  // (as the solver pairs them)
    sort_and_build(list, pos, true);
    // and one with lists for the particles outside the lanes only (a lanes-only pass's walls)
    const NeighbourList part = partial(list, pos, 7, 3);
    ASSERT_FALSE(part.complete());
    std::mt19937 rng(12);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (auto& x : pos) {  // |displacement| < skin/2
      const double a = std::numbers::pi * u(rng), d = 0.49 * 0.005 * std::fabs(u(rng));
      x += Vec{{d * std::cos(a), d * std::sin(a)}};
      x[0] = std::clamp(x[0], 0.0, 1.0);
      x[1] = std::clamp(x[1], 0.0, 0.5);
    }
    ASSERT_TRUE(list.valid(pos));
    const CubicSplineKernel kernel(0.025);
    const Sums brute = kernel_sums(list, pos, true);
    auto lanes = [&](int threads, long* calls, const NeighbourList& with) {
      Sums s{std::vector<double>(pos.size()), std::vector<Vec>(pos.size())};
      const int before = omp_get_max_threads();
      omp_set_num_threads(threads);
      for_each_pair(OpenMPPolicy{}, with, pos, kernel, LaneSums{pos, s.w, s.g, calls});
      omp_set_num_threads(before);
      return s;
    };
    long& calls = blocks[ordered];
    const Sums one = lanes(1, &calls, list), two = lanes(2, nullptr, list);
    EXPECT_GT(calls, 1000);  // the lanes did run
    expect_sums(one, two, brute);
    ASSERT_TRUE(part.valid(pos));
    expect_sums(lanes(1, nullptr, part), lanes(2, nullptr, part), brute);
  }
  // The trimmed ranges hold fewer blocks with a lane in the support: on a random set, whose
  // particles are not in z order within a cell, they are z-sorted and gathered into fewer blocks.
  EXPECT_LT(blocks[1], blocks[0]);
}

// A list built for some particles only: those have their full lists, the others none, and a
// pass that needs every list refuses it.
TEST(NeighbourList, PartialListsHoldTheListedParticlesOnly) {
  auto pos = random_set(8);
  NeighbourList full(kBox, 0.05, 0.005, false);
  sort_and_build(full, pos, true);
  const NeighbourList part = partial(full, pos, 3, 0);
  EXPECT_TRUE(full.complete());
  EXPECT_FALSE(part.complete());
  std::size_t entries = 0;
  for (std::size_t i = 0; i < pos.size(); ++i) {
    EXPECT_EQ(part.has_list(i), i % 3 == 0);
    const auto* f = full.indices().data();
    const auto* q = part.indices().data();
    const std::vector<std::uint32_t> a(f + full.list_begin()[i], f + full.list_end()[i]);
    const std::vector<std::uint32_t> b(q + part.list_begin()[i], q + part.list_end()[i]);
    if (i % 3 == 0)
      EXPECT_EQ(a, b) << "particle " << i;
    else
      EXPECT_TRUE(b.empty()) << "particle " << i;
    entries += b.size();
  }
  EXPECT_GT(entries, 1000u);
  const CubicSplineKernel kernel(0.025);
  Sums s{std::vector<double>(pos.size()), std::vector<Vec>(pos.size())};
  EXPECT_THROW(for_each_pair(OpenMPPolicy{}, part, pos, kernel, KernelSums<false>{pos, s.w, s.g}),
               std::logic_error);
}

// With passive particles (walls), their pairs with each other are left out, no other pair.
TEST(NeighbourList, LeavesOutPairsOfTwoPassiveParticles) {
  auto pos = random_set(9);
  NeighbourList list(kBox, 0.05, 0.005, false);
  sort_and_build(list, pos, true);  // sorted first: the flags below belong to the sorted order
  std::vector<std::uint8_t> passive(pos.size());
  for (std::size_t i = 0; i < pos.size(); ++i) passive[i] = pos[i][0] < 0.3;
  list.build(pos, true, &passive);
  std::vector<std::set<std::uint32_t>> fast(pos.size()), brute(pos.size());
  for_each_pair(OpenMPPolicy{}, list, pos, CollectBoth{fast});
  for_each_pair_brute_force(list, pos, Collect{brute});
  std::size_t left_out = 0;
  for (std::size_t i = 0; i < pos.size(); ++i) {
    std::set<std::uint32_t> expected;
    for (auto j : brute[i]) {
      if (passive[i] && passive[j])
        ++left_out;
      else
        expected.insert(j);
    }
    EXPECT_EQ(fast[i], expected) << "particle " << i;
  }
  EXPECT_GT(left_out, 1000u);
}

TEST(NeighbourList, EqualsBruteForceOnRandomSet) { compare(false); }
TEST(NeighbourList, EqualsBruteForceOnPeriodicSet) { compare(true); }
TEST(NeighbourList, ExactWhileValidAfterMotion) { moved(false); }
TEST(NeighbourList, ExactWhileValidAfterMotionPeriodic) { moved(true); }

// The list keeps its build positions in single precision. Far from the origin (x near 1000 m,
// where a float's spacing is 6e-5 m, a tenth of this skin's half) the validity test must still
// refuse any particle that has really moved more than skin/2, also when the rounding of its
// stored position hides part of the motion, and accept small motions.
TEST(NeighbourList, ValidityAllowsForSinglePrecisionBuildPositions) {
  const Box box{Vec{{1000.0, 0.0}}, Vec{{1001.0, 1.0}}};
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.1, 0.9);
  std::vector<Vec> pos;
  for (int k = 0; k < 200; ++k) pos.push_back(Vec{{1000.0 + u(rng), u(rng)}});
  const double skin = 1e-3;
  NeighbourList list(box, 0.05, skin, false);
  sort_and_build(list, pos, false);
  ASSERT_TRUE(list.valid(pos));
  std::vector<Vec> small = pos;
  for (auto& x : small) x[0] += 0.05 * skin;
  EXPECT_TRUE(list.valid(small));
  int hidden = 0;  // moves that a comparison with the rounded position would have let through
  for (std::size_t i = 0; i < pos.size(); ++i) {
    const double stored = static_cast<float>(pos[i][0]);
    // towards the stored copy's side: |new - stored| < |new - exact|
    const double d = (stored < pos[i][0] ? -1.0 : 1.0) * 0.5 * skin * 1.001;
    std::vector<Vec> moved = pos;
    moved[i][0] += d;
    hidden += std::fabs(moved[i][0] - stored) <= 0.5 * skin;
    EXPECT_FALSE(list.valid(moved)) << "particle " << i;
  }
  EXPECT_GT(hidden, 0);  // the test is not vacuous: rounding does hide part of some motions
}

// The pair loop's tiles (NeighbourList::tile_starts) split the particles, and two tiles of one
// colour never reach one particle, through the lists or through the lanes' cells (the rest of a
// cell, the one above it, three of the next column): so two threads never write to one. A tall
// box gives several tiles per column, and with all tiles in one colour some particles would be
// reached twice (the colouring is needed, the check not vacuous). Whole stripes too.
TEST(NeighbourList, TilesOfOneColourNeverReachOneParticle) {
  for (bool periodic : {false, true})
    for (int tile_cells : {NeighbourList::kTileCells, 0}) {
      std::mt19937 rng(13);
      std::uniform_real_distribution<double> ux(0.0, 0.6), uz(0.0, 2.0);
      std::vector<Vec> pos(6000);
      for (auto& p : pos) p = Vec{{ux(rng), uz(rng)}};
      const Box box{Vec{{0.0, 0.0}}, Vec{{0.6, 2.0}}};
      NeighbourList list(box, 0.05, 0.005, periodic);
      list.set_tile_cells(tile_cells);
      sort_and_build(list, pos, true);
      const NeighbourGrid& grid = list.grid();
      const auto& start = grid.cell_start();
      const auto& tile = list.tile_starts();
      const auto& cells = list.tile_cells();
      const std::size_t tiles = tile.size() - 1;
      ASSERT_EQ(cells.size(), tile.size());
      ASSERT_EQ(tile.front(), 0u);
      ASSERT_EQ(tile.back(), pos.size());
      std::vector<int> colour_of(tiles, -1);
      for (int c = 0; c < kColours; ++c)
        for (const std::uint32_t t : list.colour_tiles(c)) {
          ASSERT_LT(t, tiles);
          EXPECT_EQ(colour_of[t], -1) << "tile " << t << " in two colours";
          colour_of[t] = c;
        }
      std::size_t coloured = 0;
      for (std::size_t t = 0; t < tiles; ++t) {
        EXPECT_EQ(tile[t], start[cells[t]]);
        EXPECT_LE(tile[t], tile[t + 1]);
        EXPECT_EQ(colour_of[t] >= 0, tile[t] < tile[t + 1])
            << "tile " << t << ": coloured iff it holds particles";
        coloured += colour_of[t] >= 0;
      }
      // (about 10 columns of 36 cells; with periodic x, 36 rows, whose tiles are whole rows)
      EXPECT_GT(coloured, periodic ? 30u : tile_cells ? 40u : 9u);
      // the particles tile t writes to
      auto reached = [&](std::size_t t) {
        std::vector<std::uint32_t> r;
        for (std::uint32_t i = tile[t]; i < tile[t + 1]; ++i) {
          r.push_back(i);
          for (std::uint32_t k = list.list_begin()[i]; k < list.list_end()[i]; ++k)
            r.push_back(list.indices()[k]);
        }
        if (!periodic)  // (the lanes run on columns only)
          for (std::uint32_t c = cells[t]; c < cells[t + 1]; ++c) {
            const int cx = grid.cell_x(static_cast<int>(c)), cz = grid.cell_z(static_cast<int>(c));
            auto add_cell = [&](int x, int z) {
              if (x >= grid.cells_x() || z < 0 || z >= grid.cells_z()) return;
              const int d = grid.cell_index(x, z);
              for (std::uint32_t j = start[d]; j < start[d + 1]; ++j) r.push_back(j);
            };
            add_cell(cx, cz + 1);
            for (int dz = -1; dz <= 1; ++dz) add_cell(cx + 1, cz + dz);
          }
        return r;
      };
      std::size_t uncoloured_clashes = 0;
      std::vector<long> by_any(pos.size(), -1);
      for (int c = 0; c < kColours; ++c) {
        std::vector<long> by(pos.size(), -1);
        for (const std::uint32_t t : list.colour_tiles(c))
          for (const std::uint32_t j : reached(t)) {
            EXPECT_TRUE(by[j] == -1 || by[j] == static_cast<long>(t))
                << "particle " << j << " reached by tiles " << by[j] << " and " << t
                << " of colour " << c;
            by[j] = t;
            if (by_any[j] != -1 && by_any[j] != static_cast<long>(t)) ++uncoloured_clashes;
            by_any[j] = t;
          }
      }
      EXPECT_GT(uncoloured_clashes, 100u) << "periodic " << periodic << ", tiles of " << tile_cells;
    }
}

// With ordered cells each cell's particles come in increasing z (the column's axis), so that a
// column's consecutive cells are one z-sorted range; the order is still a permutation.
TEST(NeighbourGrid, OrderedCellsAreSortedAlongTheColumn) {
  const auto pos = random_set(9);
  NeighbourGrid grid(kBox, 0.1, false);
  grid.set_ordered_cells(true);
  EXPECT_FALSE(grid.ordered_cells());  // (what the last build did: the lanes trim only after it)
  const auto order = grid.build(pos);
  EXPECT_TRUE(grid.ordered_cells());
  const auto& start = grid.cell_start();
  int steps_up = 0;
  for (int cx = 0; cx < grid.cells_x(); ++cx)
    for (std::uint32_t k = start[grid.cell_index(cx, 0)] + 1;
         k < start[grid.cell_index(cx, grid.cells_z() - 1) + 1]; ++k) {
      EXPECT_LE(pos[order[k - 1]][1], pos[order[k]][1]) << "column " << cx << ", entry " << k;
      steps_up += pos[order[k - 1]][1] < pos[order[k]][1];
    }
  EXPECT_GT(steps_up, 1500);  // not vacuous
  auto sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) EXPECT_EQ(sorted[i], i);
}

TEST(NeighbourGrid, SortedOrderIsAPermutation) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec> pos(500);
  for (auto& p : pos) p = Vec{{u(rng), u(rng)}};
  NeighbourGrid grid(Box{Vec{{0.0, 0.0}}, Vec{{1.0, 1.0}}}, 0.1, false);
  auto order = grid.build(pos);
  std::sort(order.begin(), order.end());
  for (std::size_t i = 0; i < order.size(); ++i) EXPECT_EQ(order[i], i);
}
