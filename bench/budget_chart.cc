// What precision of phi_J a simulation budget buys: the point files of one
// scan are cut to shorter runs (the first fraction f of each production
// series) and thinner grids (every other gdot, every other phi), each
// sub-table is fitted (S, free exponents, error bars as `jamscale fit`
// gives them), and the error bar of phi_J is set against the CPU time the
// sub-table cost (each point's recorded wall time, scaled to the steps kept).
//
// Run: build/bench/budget_chart SCANDIR OUT.dat
// Columns: cpu_seconds phi_J err_phi_J y_gamma err_y_gamma fraction grid
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "collapse.h"
#include "point_file.h"
#include "statistics.h"

namespace fs = std::filesystem;
using namespace jamscale;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: budget_chart SCANDIR OUT.dat\n");
    return 2;
  }
  std::vector<PointRecord> points;
  for (const auto& e : fs::directory_iterator(fs::path(argv[1]) / "points"))
    if (e.path().extension() == ".h5") points.push_back(read_point_file(e.path().string()));
  if (points.empty()) {
    std::fprintf(stderr, "budget_chart: no point files under %s/points\n", argv[1]);
    return 1;
  }
  std::set<double> phis, gdots;
  for (const auto& p : points) {
    phis.insert(p.params.phi);
    gdots.insert(p.params.gdot);
  }
  auto rank = [](const std::set<double>& s, double v) {
    return static_cast<int>(std::distance(s.begin(), s.find(v)));
  };
  FILE* out = std::fopen(argv[2], "w");
  if (!out) {
    std::perror(argv[2]);
    return 1;
  }
  std::fprintf(out, "# cpu_seconds phi_J err_phi_J y_gamma err_y_gamma fraction grid  (%zu points from %s)\n",
               points.size(), argv[1]);
  const char* grids[] = {"all", "every other gdot", "every other phi"};
  for (int g = 0; g < 3; ++g) {
    for (const double f : {1.0 / 16, 1.0 / 8, 1.0 / 4, 1.0 / 2, 1.0}) {
      CollapseData d;
      d.observable = Observable::S;
      double cpu = 0.0;
      for (const auto& p : points) {
        if (g == 1 && rank(gdots, p.params.gdot) % 2 == 1) continue;
        if (g == 2 && rank(phis, p.params.phi) % 2 == 1) continue;
        const auto& r = p.result;
        std::vector<double> S;
        for (const auto& row : r.series)
          if (row.strain >= r.discarded_strain) S.push_back(row.S);
        const std::size_t keep = std::max<std::size_t>(64, static_cast<std::size_t>(f * S.size()));
        S.resize(std::min(keep, S.size()));
        const Estimate e = blocking_mean(S);
        const double kept_strain = r.discarded_strain + f * (r.strain - r.discarded_strain);
        cpu += r.wall_seconds * kept_strain / r.strain;
        d.phi.push_back(p.params.phi);
        d.gdot.push_back(p.params.gdot);
        d.value.push_back(e.value);
        d.err.push_back(e.err);
      }
      FitSpec spec;
      spec.bootstrap = 100;
      spec.threads = 2;
      try {
        const FitResult fit = fit_collapse({d}, spec);
        const FitParam* yg = fit.find("y_gamma");
        std::fprintf(out, "%.6g %.6g %.4g %.5g %.4g %.5g \"%s\"\n", cpu, fit.phi_J.value, fit.phi_J.err, yg->value,
                     yg->err, f, grids[g]);
      } catch (const FitError& e) {
        std::fprintf(stderr, "budget_chart: %s, f = %g: %s\n", grids[g], f, e.what());
      }
      std::fflush(out);
    }
  }
  std::fclose(out);
  return 0;
}
