// ns per particle-step of the production loop in steady shear, one thread.
// Run: build/bench/sim_bench   (the counter ns_per_particle_step is the figure)
#include <benchmark/benchmark.h>

#include "run.h"

namespace {

jamscale::RunParams base(int dim, jamscale::Dispersion disp, double phi, int n) {
  jamscale::RunParams p;
  p.dim = dim;
  p.dispersion = disp;
  p.phi = phi;
  p.gdot = 1e-4;
  p.dt = 0.2;
  p.n = n;
  return p;
}

void run_case(benchmark::State& state, const jamscale::RunParams& p) {
  double ns = 0.0;
  long iterations = 0;
  for (auto _ : state) {
    const auto t = jamscale::measure_throughput(p, 1.0, 20000);
    state.SetIterationTime(t.seconds);
    ns += t.ns_per_particle_step;
    ++iterations;
  }
  state.counters["ns_per_particle_step"] = ns / static_cast<double>(iterations);
}

void BM_2D_poly_N2000(benchmark::State& s) { run_case(s, base(2, jamscale::Dispersion::poly, 0.84, 2000)); }
void BM_2D_poly_N8000(benchmark::State& s) { run_case(s, base(2, jamscale::Dispersion::poly, 0.84, 8000)); }
void BM_3D_mono_N2000(benchmark::State& s) { run_case(s, base(3, jamscale::Dispersion::mono, 0.64, 2000)); }

}  // namespace

BENCHMARK(BM_2D_poly_N2000)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_2D_poly_N8000)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_3D_mono_N2000)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
