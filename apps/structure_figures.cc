#include "structure_figures.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "grid.h"
#include "point_file.h"

namespace jamscale::cli {

namespace {

std::string fmt(double x) {
  std::ostringstream os;
  os.precision(4);
  os << x;
  return os.str();
}

}  // namespace

Analysis structure_analysis(const std::string& dir, const Scene& scene, double phi_J) {
  Analysis a;
  a.kind = "structure";
  a.title = "Pair correlation g(r) and structure factor S(k) (Figs. gr_all, sk_all, gr_ga)";
  std::vector<PointRecord> recs;
  for (std::size_t k = 0; k < scene.points(); ++k) {
    const std::string path = point_path(dir, k);
    if (!std::filesystem::exists(path)) continue;  // not run
    try {
      PointRecord r = read_point_file(path);
      if (r.result.pair_correlation && r.result.pair_correlation->g.size() > 1) recs.push_back(std::move(r));
    } catch (const PointFileError& e) {  // named in the report, not dropped silently
      a.skipped.push_back(std::string(e.what()) + ": left out of g(r) and S(k)");
    }
  }
  if (recs.empty()) {
    a.skipped.push_back("no point with g(r) (give the scene a [structure] table)");
    return a;
  }
  std::set<double> phis, rates;
  for (const auto& r : recs) phis.insert(r.params.phi), rates.insert(r.params.gdot);
  auto nearest = [&](double target) {
    double best = *phis.begin();
    for (double p : phis)
      if (std::abs(p - target) < std::abs(best - target)) best = p;
    return best;
  };
  // At most about kShownBins bins per curve: every m-th bin with its own error
  // bar, and the highest bin always (fine bins for g0 run to 55000, whose error
  // bars merge into a band). The analyses use every bin.
  constexpr std::size_t kShownBins = 400;
  std::size_t thinned_to = 1;
  auto curve_g = [&](const PointRecord& r, const std::string& label) {
    const auto& g = *r.result.pair_correlation;
    const std::size_t m = (g.r.size() + kShownBins - 1) / kShownBins;
    thinned_to = std::max(thinned_to, m);
    std::size_t peak = 0;
    for (std::size_t i = 0; i < g.g.size(); ++i)
      if (g.g[i].value > g.g[peak].value) peak = i;
    Curve c{label};
    for (std::size_t i = 0; i < g.r.size(); ++i) {
      if (i % m != 0 && i != peak) continue;
      c.x.push_back(g.r[i]);
      c.y.push_back(g.g[i].value);
      c.err.push_back(std::isfinite(g.g[i].err) ? g.g[i].err : 0.0);
    }
    return c;
  };
  const double phi_c = nearest(phi_J);
  // g on a log scale: with bins fine enough for g0 the contact peak is hundreds of times the rest.
  AnalysisFigure ga{"gr_ga", "g(r) at phi = " + fmt(phi_c) + " (nearest phi_J) for each gdot (Fig. gr_ga)", "r / sigma_0", "g(r)",
                    false, true};
  for (const auto& r : recs)
    if (r.params.phi == phi_c) ga.curves.push_back(curve_g(r, "gdot = " + fmt(r.params.gdot)));
  if (thinned_to > 1)
    ga.caption += "; 1 bin in " + std::to_string(thinned_to) + " shown, and the highest";
  a.figures.push_back(ga);

  AnalysisFigure all{"gr_all", "g(r) at phi nearest phi_J - 0.01, phi_J, phi_J + 0.01 for the largest and smallest gdot (Fig. gr_all)",
                     "r / sigma_0", "g(r)", false, true};
  AnalysisFigure sk{"sk_all", "S(k) from g(r) by the Hankel transform with J_{D/2-1} (sim/run/pair_correlation.h), same points as gr_all "
                              "(Fig. sk_all); the transform is cut at r_max, so k below 2 pi / r_max rings",
                    "k sigma_0", "S(k)", false, false};
  thinned_to = 1;
  const std::set<double> chosen_rates{*rates.begin(), *rates.rbegin()};
  std::set<double> chosen_phi{nearest(phi_J - 0.01), phi_c, nearest(phi_J + 0.01)};
  for (const auto& r : recs) {
    if (!chosen_phi.count(r.params.phi) || !chosen_rates.count(r.params.gdot)) continue;
    const std::string label = "phi = " + fmt(r.params.phi) + ", gdot = " + fmt(r.params.gdot);
    all.curves.push_back(curve_g(r, label));
    const auto& g = *r.result.pair_correlation;
    if (g.r_min > 0.0) continue;  // S(k) needs g(r) from r = 0
    std::vector<double> ks;
    const double k_lo = 2 * M_PI / g.r_max, k_hi = std::min(20.0, M_PI / g.dr);
    for (double k = k_lo; k <= k_hi; k += 0.05) ks.push_back(k);
    Curve c{label};
    const auto s = structure_factor(g, ks);
    for (std::size_t i = 0; i < ks.size(); ++i)
      c.x.push_back(ks[i]), c.y.push_back(s[i].value), c.err.push_back(std::isfinite(s[i].err) ? s[i].err : 0.0);
    sk.curves.push_back(c);
  }
  if (thinned_to > 1)
    all.caption += "; 1 bin in " + std::to_string(thinned_to) + " shown, and the highest";
  a.figures.push_back(all);
  if (!sk.curves.empty())
    a.figures.push_back(sk);
  else
    a.skipped.push_back("Fig. sk_all: S(k) needs g(r) from r = 0, and structure.r_min > 0");

  // Z from g(r), Eq. (Z:eq), against the counted Z: the largest difference
  // in units of the counted Z's error.
  double worst = 0;
  std::size_t compared = 0;
  if (scene.base.dispersion != Dispersion::mono) {
    a.skipped.push_back("Z from g(r), Eq. (Z:eq), is compared with the counted Z only in monodisperse systems (one contact distance)");
    return a;
  }
  std::string cut;
  for (const auto& r : recs) {
    if (!(r.result.Z.err > 0)) continue;
    const auto& g = *r.result.pair_correlation;
    if (misses_pairs_below_r_min(g)) {  // overlaps beyond 1 - r_min are not binned
      cut += (cut.empty() ? "" : ", ") + std::string("(phi ") + fmt(r.params.phi) + ", gdot " + fmt(r.params.gdot) + ")";
      continue;
    }
    const double z = (contact_number_from_g(g, 1.0) - r.result.Z.value) / r.result.Z.err;
    worst = std::max(worst, std::abs(z));
    ++compared;
  }
  if (!cut.empty())
    a.skipped.push_back("Z from g(r) on points with pairs in the first bin, at r_min = " + fmt(scene.base.gr_r_min) +
                        " (overlaps larger than 1 - r_min are not binned there; a smaller structure.r_min covers them): " + cut);
  if (compared) {
    a.values["Z_from_g_max_z"] = worst;
    a.findings.push_back("Z from g(r), Eq. (Z:eq) with sigma_0 = 1, against the counted Z on " + std::to_string(compared) +
                         " points: the largest difference is " + fmt(worst) + " standard errors of the counted Z "
                         "(one contact distance, sigma_0 = 1, in a monodisperse system)");
  }
  return a;
}

}  // namespace jamscale::cli
