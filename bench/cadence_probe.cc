// How sparsely a state point can be measured: one run measuring every
// `--sample-every` steps (default 10) keeps every measurement; thinning its
// series by k gives exactly the series a run measuring every 10 k steps would
// have taken (a measuring step moves the grains as a plain one does,
// tests/cadence_test.cc). For each k this prints the means and standard
// errors of T, S and P and their statistical inefficiency in steps, so that
// the cadence rule (sim/run/cadence.h) can be checked against the measured
// correlation times.
//
//   cadence_probe PHI GDOT N STRAIN [DISCARD]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "run.h"
#include "statistics.h"

using namespace jamscale;

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: cadence_probe PHI GDOT N STRAIN [DISCARD]\n");
    return 2;
  }
  RunParams p;
  p.dim = 2;
  p.dispersion = Dispersion::poly;
  p.phi = std::atof(argv[1]);
  p.gdot = std::atof(argv[2]);
  p.n = std::atoi(argv[3]);
  p.strain = std::atof(argv[4]);
  p.discard_strain = argc > 5 ? std::atof(argv[5]) : 1.0;
  p.sample_every = 10;
  p.seed = 11;
  p.series_rows = std::size_t(1) << 26;  // every measurement
  const RunResult r = run_state_point(p);
  std::size_t first = 0;
  while (first < r.series.size() && r.series[first].strain < r.discarded_strain) ++first;
  std::printf("# phi %g gdot %g N %d strain %g discarded %g, %zu measurements used, %.0f s\n", p.phi, p.gdot, p.n,
              r.strain, r.discarded_strain, r.series.size() - first, r.wall_seconds);
  std::printf("# %8s %6s %12s %9s %10s %12s %9s %10s %12s %9s %10s\n", "every", "rows", "T", "T_rel", "gT_steps",
              "S", "S_rel", "gS_steps", "P", "P_rel", "gP_steps");
  for (long k : {1L, 2L, 5L, 10L, 20L, 50L, 100L, 200L, 500L, 1000L, 2000L, 5000L}) {
    std::vector<double> T, S, P;
    for (std::size_t i = first; i < r.series.size(); i += k) {
      T.push_back(r.series[i].T);
      S.push_back(r.series[i].S);
      P.push_back(r.series[i].P);
    }
    if (T.size() < 256) break;
    std::printf("  %8ld %6zu", k * p.sample_every, T.size());
    for (const auto* x : {&T, &S, &P}) {
      const Estimate e = blocking_mean(*x);
      const double g = statistical_inefficiency(*x) * k * p.sample_every;
      std::printf(" %12.5g %9.4f %10.4g", e.value, e.err / std::abs(e.value), g);
    }
    std::printf("\n");
  }
}
