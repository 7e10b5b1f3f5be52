#include "budget.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "cli_common.h"
#include "grid.h"
#include "params_check.h"
#include "run.h"

namespace jamscale::cli {

double parse_duration(const std::string& s) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (...) {
    used = 0;
  }
  const std::string unit = s.substr(used);
  const double scale = unit == "s" ? 1 : unit == "m" ? 60 : unit == "h" ? 3600 : unit == "d" ? 86400 : -1;
  if (used == 0 || scale < 0 || !(v > 0)) reject("--budget", s, "a duration such as 90s, 10m, 2h or 1d");
  return v * scale;
}

// Scales a scene down until its estimated wall time fits the budget: shorter
// runs first, then a higher gdot floor, then smaller N, then fewer phi. With
// keep_rates, smaller N comes before the gdot floor: the small rates are what
// the paper's window (Sec. V (i)) and the critical exponents need, and N only
// sets how far finite-size effects reach. Returns the changes made, one per
// line.
std::string fit_budget(Scene& s, double budget, int jobs, bool keep_rates) {
  // The speed at the scene's middle point, measured again whenever N changes:
  // smaller systems cost less per particle (caches), by 1.5 to 2 times from
  // N = 4000 to 500 in 3D.
  const auto speed = [&] {
    const RunParams mid = s.point(s.points() / 2);
    return measure_throughput(mid, 500 * mid.gdot * mid.dt, std::clamp<long>(3'000'000 / mid.n, 200, 20000)).ns_per_particle_step;
  };
  double ns0 = speed();
  const double ns_start = ns0;
  auto cost = [&] {
    double c = 0, longest = 0;
    for (std::size_t k = 0; k < s.points(); ++k) {
      const double w = planned_steps(s, k) * s.base.n * ns0 * 1e-9;
      c += w;
      longest = std::max(longest, w);
    }
    return std::max(longest, c / std::max(1, jobs));
  };
  std::ostringstream changes;
  RunParams& p = s.base;
  // Each cut returns false when it has nothing left to cut.
  const auto shorten = [&] {
    const double min_strain = std::max(3.0 * p.discard_strain, 1.5);
    if (p.strain <= min_strain * 1.0001) return false;
    const double old = p.strain;
    p.strain = std::max(min_strain, 0.5 * p.strain);
    changes << "run.strain " << old << " -> " << p.strain << "\n";
    return true;
  };
  const auto raise_floor = [&] {
    if (s.gdot.size() <= 4) return false;  // keep enough rates for a collapse
    const auto it = std::min_element(s.gdot.begin(), s.gdot.end());
    changes << "grid.gdot: dropped " << *it << " (the smallest; floor now ";
    s.gdot.erase(it);
    changes << *std::min_element(s.gdot.begin(), s.gdot.end()) << ")\n";
    return true;
  };
  const auto halve_n = [&] {
    RunParams q = p;
    q.n = p.n / 2 - (p.n / 2) % static_cast<int>(species_diameters(p.dispersion).size());
    if (!check_box(q).empty() || q.n < 250) return false;
    const int old_n = p.n;
    p.n = q.n;
    ns0 = speed();
    changes << "system.n " << old_n << " -> " << q.n << " (" << format_number(std::round(ns0 * 10) / 10) << " ns/particle-step there)\n";
    return true;
  };
  const auto thin_phi = [&] {
    if (s.phi.size() < 12) return false;  // keep at least 6 values
    std::vector<double> kept;
    for (std::size_t i = 0; i < s.phi.size(); i += 2) kept.push_back(s.phi[i]);
    changes << "grid.phi: " << s.phi.size() << " -> " << kept.size() << " values (every other one)\n";
    s.phi = kept;
    return true;
  };
  const double start = cost();
  for (int round = 0; round < 64 && cost() > budget; ++round) {
    const bool cut = keep_rates ? (shorten() || halve_n() || raise_floor() || thin_phi())
                                : (shorten() || raise_floor() || halve_n() || thin_phi());
    if (!cut) {
      changes << "nothing more to reduce: the scan still needs about " << format_number(std::round(cost())) << " s\n";
      break;
    }
  }
  if (changes.tellp() == 0) return "";
  std::ostringstream head;
  head << "--budget " << format_number(budget) << " s: estimated " << format_number(std::round(start)) << " s at "
       << format_number(std::round(ns_start * 10) / 10) << " ns/particle-step -> " << format_number(std::round(cost())) << " s\n";
  return head.str() + changes.str();
}

}  // namespace jamscale::cli
