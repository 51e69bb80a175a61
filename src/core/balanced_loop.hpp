// The short per-particle loops (the integration's updates, the equation of state, the time-step
// bounds, the checks) with the pair loop's sharing (core/stripe_dealer.hpp): the particles cut
// into blocks, each thread starting on the blocks of its schedule(static) part, so that it
// touches the data its core already holds, and taking blocks from the back of another thread's
// part once its own are done. With schedule(static) a loop lasts as long as the slower core's
// half, and on this project's VM one vCPU runs up to 1.4x slower than the other at times; with
// equal cores the two schedules cost the same (docs/DECISIONS.md, "balanced loops").
// Which thread runs a block never changes a result: each block's particles are independent.
#pragma once
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/stripe_dealer.hpp"
#include "core/threads.hpp"

namespace sedsph {

// a ← max(a, v) and a ← min(a, v), for the loops' reductions (one per range, not per particle)
template <class T>
void atomic_max(std::atomic<T>& a, T v) {
  for (T cur = a.load(std::memory_order_relaxed);
       v > cur && !a.compare_exchange_weak(cur, v, std::memory_order_relaxed);) {
  }
}
template <class T>
void atomic_min(std::atomic<T>& a, T v) {
  for (T cur = a.load(std::memory_order_relaxed);
       v < cur && !a.compare_exchange_weak(cur, v, std::memory_order_relaxed);) {
  }
}

class BalancedLoop {
 public:
  // body(begin, end) for the ranges of [0, n), in parallel from kParallelLoopMin particles on
  // (one call with the whole range below it, or with one thread). Not reentrant: one loop at a
  // time per object.
  template <class Body>
  void ranges(std::size_t n, Body&& body) {
    const int threads = omp_get_max_threads();
    if (n < kParallelLoopMin || threads <= 1) {
      if (n) body(std::size_t{0}, n);
      return;
    }
    plan(n, threads);
#pragma omp parallel num_threads(threads)
    dealer_.sweep([&](int k) { body(std::size_t{start_[k]}, std::size_t{start_[k + 1]}); });
  }
  // body(i) for every i in [0, n).
  template <class Body>
  void each(std::size_t n, Body&& body) {
    ranges(n, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) body(i);
    });
  }

  // body(begin, end, sums) for the ranges of [0, n), each range adding into its own K sums (zero
  // at its start); then the ranges' sums added to out[] in range order, so that which thread ran
  // which range never changes a result (OpenMP's reductions add in the threads' arrival order).
  template <std::size_t K, class Body>
  void sums(std::size_t n, double (&out)[K], Body&& body) {
    const int threads = omp_get_max_threads();
    if (n < kParallelLoopMin || threads <= 1) {
      double s[K] = {};
      if (n) body(std::size_t{0}, n, s);
      for (std::size_t c = 0; c < K; ++c) out[c] += s[c];
      return;
    }
    const std::size_t blocks = plan(n, threads);
    partial_.assign(blocks * K, 0.0);
#pragma omp parallel num_threads(threads)
    dealer_.sweep([&](int k) {  // (a block's sums on its thread's stack: no cache line shared)
      double s[K] = {};
      body(std::size_t{start_[k]}, std::size_t{start_[k + 1]}, s);
      std::copy(s, s + K, &partial_[k * K]);
    });
    for (std::size_t k = 0; k < blocks; ++k)
      for (std::size_t c = 0; c < K; ++c) out[c] += partial_[k * K + c];
  }

  // particles per block: some ten microseconds of work, so that the last block taken leaves the
  // other thread a short wait, and a claim (one atomic on the thread's own cache line) is cheap
  static constexpr std::size_t kBlock = 2048;

 private:
  // blocks of at most kBlock particles, as many for each thread and of equal sizes (blocks of
  // 2048 and a partial last one gave one thread 6,144 of a 10,471-particle case, the other 4,327),
  // dealt to the threads; returns their number
  std::size_t plan(std::size_t n, int threads) {
    const std::size_t t = static_cast<std::size_t>(threads);
    const std::size_t blocks = t * ((n + t * kBlock - 1) / (t * kBlock));
    start_.resize(blocks + 1);
    for (std::size_t k = 0; k <= blocks; ++k)
      start_[k] = static_cast<std::uint32_t>(k * n / blocks);
    dealer_.deal(start_, 0, 1, threads);
    return blocks;
  }

  std::vector<std::uint32_t> start_;
  std::vector<double> partial_;  // the ranges' sums (sums())
  StripeDealer dealer_;
};

}  // namespace sedsph
