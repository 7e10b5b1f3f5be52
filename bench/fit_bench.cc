// Speed of the collapse fit (Google Benchmark): one fit of 100 points, and
// 200 bootstrap replicas on 2 threads. Run: build/bench/fit_bench
#include <benchmark/benchmark.h>

#include "collapse.h"
#include "synthetic.h"

namespace {

jamscale::CollapseData hundred_points() {
  jamscale::synthetic::Truth t;
  // 0.79 .. 0.92 in 14 steps x 7 rates = 98 points, plus two: 100.
  auto d = jamscale::synthetic::make_table(t, 0.02, 0.02, 3, 0.79, 0.92);
  d.phi.resize(100, 0.85), d.gdot.resize(100, 1e-4), d.value.resize(100, d.value.back()), d.err.resize(100, d.err.back());
  d.value[98] = jamscale::synthetic::true_value(t, 0.85, 1e-4), d.err[98] = 0.02 * d.value[98];
  d.value[99] = d.value[98], d.err[99] = d.err[98];
  return d;
}

void BM_fit_100_points(benchmark::State& state) {
  const auto d = hundred_points();
  jamscale::FitSpec s;
  s.bootstrap = 0;
  s.windows = true;
  for (auto _ : state) benchmark::DoNotOptimize(jamscale::fit_collapse({d}, s));
  state.counters["points"] = static_cast<double>(d.size());
}

void BM_fit_with_200_bootstrap_2_threads(benchmark::State& state) {
  const auto d = hundred_points();
  jamscale::FitSpec s;
  s.bootstrap = 200;
  s.threads = 2;
  for (auto _ : state) benchmark::DoNotOptimize(jamscale::fit_collapse({d}, s));
}

}  // namespace

BENCHMARK(BM_fit_100_points)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_fit_with_200_bootstrap_2_threads)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

BENCHMARK_MAIN();
