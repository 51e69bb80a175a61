// Micro-benchmarks (Google Benchmark): the cell sort and neighbour-list rebuild, the pair loop's
// own cost (the list walk with a counting interaction, with and without the kernel values), one
// rate evaluation (density and force loops), one whole symplectic step, on the dam-break case at dx
// = L/40 with the repulsive walls and no density diffusion (a fixed set-up, so that figures
// stay comparable; the shipped case has other walls); and the machine's own ceilings for the
// roofline of docs/PERFORMANCE.md: double-precision FMA throughput in the pair loop's lanes and
// the memory bandwidth of a triad over arrays far larger than the caches, per thread count.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <vector>

#include "core/kernel.hpp"
#include "core/lanes.hpp"
#include "core/pair_loop.hpp"
#include "io/case_file.hpp"
#include "solver/simulation.hpp"

using namespace sedsph;

namespace {
Simulation& dambreak() {
  static Simulation sim(load_case(
      std::string(SEDSPH_CASES_DIR) + "/dambreak_koshizuka.toml",
      {"numerics.dx=0.00365", "fluid.0.min=[0.001825,0.001825]", "fluid.0.max=[0.147825,0.293825]",
       "boundary.method=\"repulsive\"", "numerics.density_diffusion=\"none\""}));
  return sim;
}
void counters(benchmark::State& st, const Simulation& sim) {
  const double n = static_cast<double>(sim.particles().size());
  st.counters["particles"] = n;
  st.counters["threads"] = omp_get_max_threads();
  st.counters["ns_per_particle"] = benchmark::Counter(
      n * st.iterations(), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
}  // namespace

static void BM_NeighbourRebuild(benchmark::State& st) {
  Simulation& sim = dambreak();
  for (auto _ : st) sim.rebuild_neighbours();
  counters(st, sim);
}
BENCHMARK(BM_NeighbourRebuild)->Unit(benchmark::kMicrosecond);

// The pair loop with an interaction that only counts: what every pass pays before its physics.
struct CountNeighbours {
  std::vector<std::uint32_t>& out;
  struct Acc {
    std::uint32_t n = 0;
    double w = 0;
  };
  bool wants(std::size_t) const { return true; }
  Acc begin(std::size_t) const { return {}; }
  void pair(std::size_t, const Neighbour& nb, Acc& a) const {
    ++a.n;
    a.w += nb.W;
  }
  void end(std::size_t i, Acc& a) const { out[i] = a.n + (a.w > 1e300); }
};

static void BM_PairSweepGeometry(benchmark::State& st) {
  Simulation& sim = dambreak();
  std::vector<std::uint32_t> count(sim.particles().size());
  for (auto _ : st)
    for_each_pair(OpenMPPolicy{}, sim.neighbours(), sim.particles().pos, CountNeighbours{count});
  benchmark::DoNotOptimize(count.data());
  counters(st, sim);
}
BENCHMARK(BM_PairSweepGeometry)->Unit(benchmark::kMicrosecond);

static void BM_PairSweepKernel(benchmark::State& st) {
  Simulation& sim = dambreak();
  std::vector<std::uint32_t> count(sim.particles().size());
  const CubicSplineKernel kernel(sim.config().h());
  for (auto _ : st)
    for_each_pair(OpenMPPolicy{}, sim.neighbours(), sim.particles().pos, kernel,
                  CountNeighbours{count});
  benchmark::DoNotOptimize(count.data());
  counters(st, sim);
}
BENCHMARK(BM_PairSweepKernel)->Unit(benchmark::kMicrosecond);

static void BM_RateEvaluation(benchmark::State& st) {
  Simulation& sim = dambreak();
  for (auto _ : st) sim.compute_rates();
  counters(st, sim);
}
BENCHMARK(BM_RateEvaluation)->Unit(benchmark::kMicrosecond);

static void BM_SymplecticStep(benchmark::State& st) {
  Simulation& sim = dambreak();
  for (auto _ : st) sim.step();
  counters(st, sim);
}
BENCHMARK(BM_SymplecticStep)->Unit(benchmark::kMicrosecond);

// Peak FMA throughput: 12 independent chains of a*x + b in Lanes per thread (more chains than an
// FMA's latency times its issue rate), 2 flops per lane each.
static void BM_PeakFma(benchmark::State& st) {
  const int threads = static_cast<int>(st.range(0));
  constexpr int kChains = 12, kRounds = 1 << 16;
  for (auto _ : st) {
#pragma omp parallel num_threads(threads)
    {
      Lanes acc[kChains];
      for (int c = 0; c < kChains; ++c) acc[c] = Lanes(1.0 + 1e-3 * c);
      const Lanes a(0.999999), b(1e-7);
      for (int r = 0; r < kRounds; ++r)
        for (int c = 0; c < kChains; ++c) acc[c] = acc[c] * a + b;
      double sum = 0;
      for (int c = 0; c < kChains; ++c) sum += stdx::reduce(acc[c]);
      benchmark::DoNotOptimize(sum);
    }
  }
  st.counters["flops"] = benchmark::Counter(2.0 * kLanes * kChains * kRounds * threads,
                                            benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_PeakFma)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

// Memory bandwidth: a = b + s c over three arrays of 32 MB (beyond the last-level cache), counted
// as 24 bytes per element (the write-allocate read of a not counted, as STREAM does).
static void BM_TriadBandwidth(benchmark::State& st) {
  const int threads = static_cast<int>(st.range(0));
  const std::size_t n = std::size_t{4} << 20;
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  for (auto _ : st) {
#pragma omp parallel for num_threads(threads) schedule(static)
    for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + 0.5 * c[i];
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
  st.counters["bytes"] = benchmark::Counter(24.0 * static_cast<double>(n),
                                            benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_TriadBandwidth)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
