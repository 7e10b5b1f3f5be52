// Calibration of the fit's error bars: on synthetic tables from a known
// master curve with 2 % noise, how often does the 1-sigma interval contain the
// truth? Required: 60-76 % for phi_J over >= 100 tables.
// Run: build/bench/fit_calibration [tables] [bootstrap]
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "collapse.h"
#include "synthetic.h"

int main(int argc, char** argv) {
  using namespace jamscale;
  const int tables = argc > 1 ? std::atoi(argv[1]) : 100;
  const int bootstrap = argc > 2 ? std::atoi(argv[2]) : 200;
  const synthetic::Truth t;
  FitSpec s;
  s.bootstrap = bootstrap;
  s.threads = 2;
  const char* names[] = {"phi_J", "y_phi", "y_gamma"};
  const double truth[] = {t.phi_J, t.a, t.b};
  int cover[3] = {0, 0, 0}, cover_cov[3] = {0, 0, 0}, cover_boot[3] = {0, 0, 0};
  double pull2[3] = {0, 0, 0};
  for (int k = 0; k < tables; ++k) {
    const FitResult r = fit_collapse({synthetic::make_table(t, 0.02, 0.02, 10000 + k)}, s);
    for (int p = 0; p < 3; ++p) {
      const FitParam* q = r.find(names[p]);
      const double d = std::abs(q->value - truth[p]);
      cover[p] += d <= q->err;
      cover_cov[p] += d <= q->err_cov;
      cover_boot[p] += d <= q->err_boot;
      pull2[p] += d * d / (q->err * q->err);
    }
  }
  std::printf("fit_calibration: %d tables, 2 %% noise, %d bootstrap replicas, knots %d\n", tables, bootstrap, s.knots);
  std::printf("  %-8s %12s %12s %12s %14s\n", "param", "cover(err)", "cover(cov)", "cover(boot)", "rms pull(err)");
  for (int p = 0; p < 3; ++p)
    std::printf("  %-8s %11.1f%% %11.1f%% %11.1f%% %14.3f\n", names[p], 100.0 * cover[p] / tables,
                100.0 * cover_cov[p] / tables, 100.0 * cover_boot[p] / tables, std::sqrt(pull2[p] / tables));
  return 0;
}
