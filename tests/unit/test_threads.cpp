// The default thread count honours a container's CPU quota (core/threads.hpp).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <mutex>
#include <numeric>
#include <random>
#include <thread>

#include "core/balanced_loop.hpp"
#include "core/particles.hpp"
#include "core/stripe_dealer.hpp"
#include "core/threads.hpp"

using namespace sedsph;

namespace {
// Holds thread 0 in its first item until the other threads have done `others` items: a slow
// thread made deterministic (a sleep would race the scheduler on a loaded machine). The 10 s cap
// only ends a wait that a dealer which does not hand work on would make endless; the assertion
// after the loop then fails.
void hold_until(const std::atomic<std::size_t>& done, std::size_t others) {
  const auto cap = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (done.load() < others && std::chrono::steady_clock::now() < cap) std::this_thread::yield();
}
}  // namespace

TEST(Threads, CgroupV2QuotaIsQuotaOverPeriod) {
  EXPECT_DOUBLE_EQ(cpu_quota_from_cgroup_v2("200000 100000").value(), 2.0);
  EXPECT_DOUBLE_EQ(cpu_quota_from_cgroup_v2("150000 100000\n").value(), 1.5);
  EXPECT_FALSE(cpu_quota_from_cgroup_v2("max 100000").has_value());
  EXPECT_FALSE(cpu_quota_from_cgroup_v2("").has_value());
  EXPECT_FALSE(cpu_quota_from_cgroup_v2("12x 100000").has_value());
  EXPECT_FALSE(cpu_quota_from_cgroup_v2("200000 0").has_value());
}

TEST(Threads, CgroupV1QuotaMinusOneMeansNone) {
  EXPECT_DOUBLE_EQ(cpu_quota_from_cgroup_v1(400000, 100000).value(), 4.0);
  EXPECT_FALSE(cpu_quota_from_cgroup_v1(-1, 100000).has_value());
}

TEST(Threads, ExplicitRequestWins) {
  const ThreadChoice c = choose_threads(3);
  EXPECT_EQ(c.threads, 3);
  EXPECT_EQ(c.reason, "--threads");
}

TEST(Threads, DefaultIsAtLeastOne) {
  EXPECT_GE(choose_threads(0).threads, 1);
  EXPECT_GE(choose_threads(0, false).threads, 1);
}

TEST(Threads, RunnableProcessesFromProcStat) {
  EXPECT_EQ(procs_running_from_stat("cpu  1 2 3\nctxt 9\nprocs_running 3\nprocs_blocked 0\n"), 3);
  EXPECT_FALSE(procs_running_from_stat("cpu  1 2 3\nprocs_blocked 0\n").has_value());
  EXPECT_FALSE(procs_running_from_stat("procs_running x\n").has_value());
}

// The particle permutation runs one field per task on the threads above kParallelLoopMin
// particles: on 2 threads it must give every field the same order as the permutation says.
TEST(Threads, ParallelPermutationOfEveryField) {
  const std::size_t n = 2 * sedsph::kParallelLoopMin + 7;
  sedsph::Particles p;
  for (std::size_t i = 0; i < n; ++i)
    p.push(sedsph::Vec{{double(i), -double(i)}}, sedsph::Vec{{0.5 * i, 1.0}}, 1000.0 + i, 1.0 + i,
           i % 3 ? sedsph::Kind::Fluid : sedsph::Kind::Boundary, static_cast<std::uint8_t>(i % 5));
  for (std::size_t i = 0; i < n; ++i) p.sps_lagged[i] = {double(i), 2.0 * i, 3.0 * i};
  // one long cycle (multiplication modulo n), then a shuffle (cycles of every length, fixed points)
  std::vector<std::uint32_t> stride(n), shuffled(n);
  for (std::size_t i = 0; i < n; ++i)
    stride[i] = static_cast<std::uint32_t>((i * 7919) % n);  // n is not a multiple of 7919
  std::iota(shuffled.begin(), shuffled.end(), 0u);
  std::shuffle(shuffled.begin() + 10, shuffled.end(), std::mt19937(42));
  for (const auto& perm : {stride, shuffled}) {
    const sedsph::Particles before = p;
    const int threads = omp_get_max_threads();
    omp_set_num_threads(2);
    p.permute(perm);
    omp_set_num_threads(threads);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t k = perm[i];
      ASSERT_EQ(p.id[i], before.id[k]);
      ASSERT_EQ(p.pos[i][0], before.pos[k][0]);
      ASSERT_EQ(p.vel[i][0], before.vel[k][0]);
      ASSERT_EQ(p.rho[i], before.rho[k]);
      ASSERT_EQ(p.mass[i], before.mass[k]);
      ASSERT_EQ(p.kind[i], before.kind[k]);
      ASSERT_EQ(p.phase[i], before.phase[k]);
      ASSERT_EQ(p.sps_lagged[i].xz, before.sps_lagged[k].xz);
    }
  }
}

// The stripe dealer (core/stripe_dealer.hpp) hands every stripe of a colour to exactly one
// thread, whatever the team: as many threads as dealt, fewer (the missing ones' shares are
// taken by the others), and one thread much slower than the rest (the others take its share).
TEST(Threads, StripeDealerSweepsEveryStripeOnce) {
  std::vector<std::uint32_t> start{0};
  std::mt19937 rng(3);
  for (int s = 0; s < 41; ++s) start.push_back(start.back() + rng() % 50);  // empty stripes too
  for (int first : {0, 1})
    for (int team : {1, 2, 3}) {
      sedsph::StripeDealer dealer;
      dealer.deal(start, first, 2, 3);
      std::vector<int> swept(start.size() - 1, 0), by(start.size() - 1, -1);
      std::size_t of_colour = 0;
      for (std::size_t s = 0; s + 1 < start.size(); ++s)
        of_colour += static_cast<int>(s) % 2 == first;
      std::atomic<std::size_t> done{0};
#pragma omp parallel num_threads(team)
      {
        bool held = false;
        dealer.sweep([&](int s) {
          if (omp_get_thread_num() == 0 && team > 1 &&
              !held) {  // thread 0 stalls in its first stripe
            held = true;
            hold_until(done, of_colour - 1);
          }
#pragma omp atomic
          ++swept[s];
          by[s] = omp_get_thread_num();
          ++done;
        });
      }
      int slow = 0;
      for (std::size_t s = 0; s < swept.size(); ++s) {
        EXPECT_EQ(swept[s], static_cast<int>(s) % 2 == first ? 1 : 0)
            << "stripe " << s << ", team of " << team;
        slow += by[s] == 0;
      }
      if (team >
          1) {  // (its share is a third of the stripes: it sweeps one or two, the others the rest)
        EXPECT_LE(slow, 2) << "the slow thread swept " << slow << " stripes, team of " << team;
      }
    }
}

// The balanced per-particle loop visits every index exactly once, whatever the threads and the
// size (below and above kParallelLoopMin, a partial last block), and a slow thread's blocks are
// taken by the others; its range reductions give the exact minimum and maximum.
TEST(Threads, BalancedLoopVisitsEveryParticleOnce) {
  const int saved = omp_get_max_threads();
  for (int team : {1, 2, 3})
    for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{1000},
                          sedsph::kParallelLoopMin, std::size_t{20011}}) {
      omp_set_num_threads(team);
      sedsph::BalancedLoop loop;
      std::vector<int> seen(n, 0);
      std::vector<int> by(n, -1);
      std::atomic<std::size_t> done{0};
      loop.each(n, [&](std::size_t i) {
        // thread 0 stalls in its first block until the others have done all but a block or two
        if (i == 0 && omp_get_thread_num() == 0 && team > 1 && n >= sedsph::kParallelLoopMin)
          hold_until(done, n - 2 * sedsph::BalancedLoop::kBlock);
#pragma omp atomic
        ++seen[i];
        by[i] = omp_get_thread_num();
        ++done;
      });
      for (std::size_t i = 0; i < n; ++i)
        ASSERT_EQ(seen[i], 1) << "index " << i << " of " << n << ", team of " << team;
      if (team > 1 && n > 5 * sedsph::BalancedLoop::kBlock) {
        // thread 0 stalled in its first block: the others took the rest of its part (without the
        // taking, with 2 threads it would run its whole half)
        const auto slow = static_cast<std::size_t>(std::count(by.begin(), by.end(), 0));
        EXPECT_LT(slow, n / static_cast<std::size_t>(team)) << "n = " << n << ", team of " << team;
      }
      std::atomic<std::size_t> lo{n};
      std::atomic<double> hi{-1.0};
      loop.ranges(n, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i)
          if (i % 997 == 5) {
            sedsph::atomic_min(lo, i);
            break;
          }
        if (e > b) sedsph::atomic_max(hi, static_cast<double>(e - 1));
      });
      EXPECT_EQ(lo.load(), n > 5 ? std::size_t{5} : n);
      if (team > 1 && n >= sedsph::kParallelLoopMin) {
        // the blocks: at most kBlock particles, as many for every thread, equal to a particle (so
        // that no thread's share is larger than another's by more than a block's rounding)
        std::vector<std::size_t> sizes;
        std::mutex m;
        loop.ranges(n, [&](std::size_t b, std::size_t e) {
          std::lock_guard<std::mutex> g(m);
          sizes.push_back(e - b);
        });
        const auto [smallest, largest] = std::minmax_element(sizes.begin(), sizes.end());
        EXPECT_LE(*largest, sedsph::BalancedLoop::kBlock) << "n = " << n;
        EXPECT_LE(*largest - *smallest, 1u) << "n = " << n << ", team of " << team;
        EXPECT_EQ(sizes.size() % static_cast<std::size_t>(team), 0u)
            << "n = " << n << ", team of " << team;
      }
      EXPECT_EQ(hi.load(), n ? static_cast<double>(n - 1) : -1.0);
    }
  omp_set_num_threads(saved);
}

// BalancedLoop::sums adds each block's own sums into the result in block order: the same bits
// whichever thread ran which block (OpenMP's reductions add in the threads' arrival order), and
// on one thread the plain sum in index order.
TEST(Threads, BalancedLoopSumsAddTheBlocksInOrder) {
  const int saved = omp_get_max_threads();
  for (int team : {1, 2, 3})
    for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{1000},
                          sedsph::kParallelLoopMin, std::size_t{20011}}) {
      omp_set_num_threads(team);
      sedsph::BalancedLoop loop;
      auto x = [](std::size_t i) { return 1.0 / static_cast<double>(i + 1); };  // (inexact sums)
      // the expected value: the blocks' sums, each in index order, added in block order
      std::size_t blocks = 1;
      if (team > 1 && n >= sedsph::kParallelLoopMin) {
        const std::size_t t = static_cast<std::size_t>(team), b = sedsph::BalancedLoop::kBlock;
        blocks = t * ((n + t * b - 1) / (t * b));
      }
      double expected[2] = {0.5, 0.0};
      for (std::size_t k = 0; k < blocks; ++k) {
        double s[2] = {};
        for (std::size_t i = k * n / blocks; i < (k + 1) * n / blocks; ++i) {
          s[0] += x(i);
          s[1] += x(i) * x(i);
        }
        expected[0] += s[0];
        expected[1] += s[1];
      }
      for (int repeat = 0; repeat < 3; ++repeat) {
        std::atomic<std::size_t> done{0};
        double out[2] = {0.5, 0.0};
        loop.sums(n, out, [&](std::size_t b, std::size_t e, double* s) {
          // thread 0 stalls in its first block on the first pass: the others take its blocks
          if (repeat == 0 && b == 0 && omp_get_thread_num() == 0 && team > 1 &&
              n >= sedsph::kParallelLoopMin)
            hold_until(done, n - 2 * sedsph::BalancedLoop::kBlock);
          for (std::size_t i = b; i < e; ++i) {
            s[0] += x(i);
            s[1] += x(i) * x(i);
          }
          done += e - b;
        });
        EXPECT_EQ(out[0], expected[0]) << "n = " << n << ", team of " << team;
        EXPECT_EQ(out[1], expected[1]) << "n = " << n << ", team of " << team;
      }
    }
  omp_set_num_threads(saved);
}
