// How the pair loop (core/pair_loop.hpp) shares the stripes of one colour among its threads (its
// tiles: NeighbourList::tile_starts; a "stripe" here is any range of particles dealt).
// Each thread has a share: the stripes whose middle particle lies in its part of a
// schedule(static) loop over the particles, so that it sweeps mostly the particles whose
// per-particle loops it runs (the passes' begin and end, the inputs, the integration) and their
// data stay in its core's cache. It sweeps its share from the front; when that is done it takes
// stripes from the back of the others' shares, so that a slower core (another tenant on the
// host, an interrupt) does less instead of holding everyone at the barrier. Which thread sweeps
// a stripe never changes a result: a stripe's sums have a fixed order, and the colours keep
// two threads from writing to one particle.
#pragma once
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

namespace sedsph {

class StripeDealer {
 public:
  StripeDealer() = default;
  // A deal lives within one parallel region: a copy starts without one (its owner is copyable).
  StripeDealer(const StripeDealer&) {}
  StripeDealer& operator=(const StripeDealer&) { return *this; }
  // Before the parallel region, by one thread: the shares of the stripes s = first, first + step,
  // ... < stripes (stripe_start: their first particles, and the end) among `threads` threads.
  void deal(const std::vector<std::uint32_t>& stripe_start, int first, int step, int threads) {
    const int ns = static_cast<int>(stripe_start.size()) - 1;
    items_ = nullptr;
    first_ = first;
    step_ = step;
    deal_count(stripe_start,
               static_cast<std::uint32_t>(ns > first ? (ns - first + step - 1) / step : 0),
               threads);
  }
  // The same for the stripes listed in items (ascending; the vector must outlive the sweep).
  void deal(const std::vector<std::uint32_t>& stripe_start, const std::vector<std::uint32_t>& items,
            int threads) {
    items_ = items.data();
    deal_count(stripe_start, static_cast<std::uint32_t>(items.size()), threads);
  }
  // Inside the region, by every thread: sweep(s) for the stripes it gets. The caller puts a
  // barrier after it (the next colour, or the pass's end, must wait for every stripe).
  template <class Sweep>
  void sweep(Sweep&& sweep_stripe) {
    const int me = omp_get_thread_num();
    // One call of sweep_stripe for both ways of getting a stripe: inlined at two call sites, the
    // compiler may contract a stripe's arithmetic into FMAs differently in each, and the result
    // would then depend on which thread swept it (docs/DECISIONS.md, "one call site").
    for (int s; (s = next(me)) >= 0;) sweep_stripe(s);
  }

 private:
  // The next stripe for thread me: the front of its own share, else the back of another's; -1
  // when every share is empty.
  int next(int me) {
    if (me < threads_) {
      std::atomic<std::uint64_t>& own = share_[me].v;
      for (std::uint64_t v = own.load(std::memory_order_relaxed);;) {
        const std::uint32_t front = low(v), back = high(v);
        if (front >= back) break;
        if (own.compare_exchange_weak(v, pack(front + 1, back), std::memory_order_relaxed))
          return stripe(front);
      }
    }
    for (int k = 1; k <= threads_; ++k) {  // the others' shares, from their back
      const int other = (me + k) % threads_;
      if (other == me) continue;
      std::atomic<std::uint64_t>& theirs = share_[other].v;
      for (std::uint64_t v = theirs.load(std::memory_order_relaxed);;) {
        const std::uint32_t front = low(v), back = high(v);
        if (front >= back) break;
        if (theirs.compare_exchange_weak(v, pack(front, back - 1), std::memory_order_relaxed))
          return stripe(back - 1);
      }
    }
    return -1;
  }
  // the shares of the stripes stripe(0 .. count)
  void deal_count(const std::vector<std::uint32_t>& stripe_start, std::uint32_t count,
                  int threads) {
    if (threads > capacity_) {
      share_ = std::make_unique<Share[]>(static_cast<std::size_t>(threads));
      capacity_ = threads;
    }
    threads_ = threads;
    const std::uint64_t n = stripe_start.back();
    const std::uint64_t part = std::max<std::uint64_t>(
        1, (n + static_cast<std::uint64_t>(threads) - 1) / static_cast<std::uint64_t>(threads));
    // (the owner of a stripe never decreases along the stripes: each share is one range of q)
    std::uint32_t q = 0;
    for (int t = 0; t < threads; ++t) {
      const std::uint32_t front = q;
      while (q < count) {
        const int s = stripe(q);
        const std::uint64_t middle = (std::uint64_t{stripe_start[s]} + stripe_start[s + 1]) / 2;
        if (std::min<std::uint64_t>(middle / part, static_cast<std::uint64_t>(threads - 1)) !=
            static_cast<std::uint64_t>(t))
          break;
        ++q;
      }
      share_[t].v.store(pack(front, q), std::memory_order_relaxed);
    }
  }
  static std::uint64_t pack(std::uint32_t front, std::uint32_t back) {
    return front | (std::uint64_t{back} << 32);
  }
  static std::uint32_t low(std::uint64_t v) { return static_cast<std::uint32_t>(v); }
  static std::uint32_t high(std::uint64_t v) { return static_cast<std::uint32_t>(v >> 32); }
  int stripe(std::uint32_t q) const {
    return items_ ? static_cast<int>(items_[q]) : first_ + static_cast<int>(q) * step_;
  }

  const std::uint32_t* items_ = nullptr;  // the stripes dealt, if listed; else first + q step
  int first_ = 0, step_ = 1, threads_ = 0, capacity_ = 0;
  // per thread: the positions q of its share still to sweep, [front, back), packed in one word
  // (stripe(q)); one cache line each, so that a thread's own claims do not take the
  // line from the other cores
  struct alignas(64) Share {
    std::atomic<std::uint64_t> v{0};
  };
  std::unique_ptr<Share[]> share_;
};

}  // namespace sedsph
