// The cell-list pair loop visits exactly the pairs of the O(N^2) brute force (STYLE.md §5).
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "core/pair_loop.hpp"

using namespace sedsph;

namespace {
struct Collect {
  std::vector<std::set<std::uint32_t>>& out;
  struct Acc { std::set<std::uint32_t> s; };
  bool wants(std::size_t) const { return true; }
  Acc begin(std::size_t) const { return {}; }
  void pair(std::size_t, const Neighbour& nb, Acc& a) const { a.s.insert(nb.j); }
  void end(std::size_t i, Acc& a) const { out[i] = a.s; }
};

void compare(bool periodic) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> ux(0.0, 1.0), uz(0.0, 0.5);
  std::vector<Vec> pos(3000);
  for (auto& p : pos) p = Vec{{ux(rng), uz(rng)}};
  Box box{Vec{{0.0, 0.0}}, Vec{{1.0, 0.5}}};
  NeighbourGrid grid(box, 0.05, periodic);
  grid.build(pos);
  std::vector<std::set<std::uint32_t>> fast(pos.size()), brute(pos.size());
  for_each_pair(OpenMPPolicy{}, grid, pos, Collect{fast});
  for_each_pair_brute_force(grid, pos, Collect{brute});
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < pos.size(); ++i) {
    EXPECT_EQ(fast[i], brute[i]) << "particle " << i;
    pairs += brute[i].size();
  }
  EXPECT_GT(pairs, pos.size() * 10);  // the test is not vacuous
  if (periodic) {  // some pairs must cross the periodic seam
    bool seam = false;
    for (std::size_t i = 0; i < pos.size() && !seam; ++i)
      for (auto j : brute[i]) seam |= std::fabs(pos[i][0] - pos[j][0]) > 0.5;
    EXPECT_TRUE(seam);
  }
}
}  // namespace

TEST(NeighbourGrid, EqualsBruteForceOnRandomSet) { compare(false); }
TEST(NeighbourGrid, EqualsBruteForceOnPeriodicSet) { compare(true); }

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
