// Micro-benchmarks (Google Benchmark): neighbour-grid rebuild, one rate evaluation (density and
// force loops), one whole symplectic step, on the dam-break case at dx = L/40.
#include <benchmark/benchmark.h>
#include <omp.h>

#include "io/case_file.hpp"
#include "solver/simulation.hpp"

using namespace sedsph;

namespace {
Simulation& dambreak() {
  static Simulation sim(load_case(std::string(SEDSPH_CASES_DIR) + "/dambreak_koshizuka.toml",
                                  {"numerics.dx=0.00365", "fluid.0.min=[0.001825,0.001825]",
                                   "fluid.0.max=[0.147825,0.293825]"}));
  return sim;
}
void counters(benchmark::State& st, const Simulation& sim) {
  const double n = static_cast<double>(sim.particles().size());
  st.counters["particles"] = n;
  st.counters["threads"] = omp_get_max_threads();
  st.counters["ns_per_particle"] = benchmark::Counter(n * st.iterations(), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
}  // namespace

static void BM_NeighbourRebuild(benchmark::State& st) {
  Simulation& sim = dambreak();
  for (auto _ : st) sim.sort_and_bin();
  counters(st, sim);
}
BENCHMARK(BM_NeighbourRebuild)->Unit(benchmark::kMicrosecond);

static void BM_RateEvaluation(benchmark::State& st) {
  Simulation& sim = dambreak();
  for (auto _ : st) sim.compute_rates(sim.time());
  counters(st, sim);
}
BENCHMARK(BM_RateEvaluation)->Unit(benchmark::kMicrosecond);

static void BM_SymplecticStep(benchmark::State& st) {
  Simulation& sim = dambreak();
  for (auto _ : st) sim.step();
  counters(st, sim);
}
BENCHMARK(BM_SymplecticStep)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
