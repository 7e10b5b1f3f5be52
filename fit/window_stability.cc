#include "window_stability.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

namespace jamscale {

namespace {

// A parameter is stable while every window stays within this many combined
// errors of the full fit. Each parameter is compared in six or more nested,
// correlated windows: at 2 a correct collapse was flagged in about one table
// of three (exact scaling, 0.5 % noise: phi_J 2.8 errors off in one window).
constexpr double kStableShift = 3.0;

// phi_J and every observable's two exponents, by name.
std::vector<std::string> tested_names(const FitResult& r) {
  std::vector<std::string> names;
  if (!r.phi_J.fixed) names.push_back("phi_J");
  for (const auto& f : r.fits)
    for (int k = 0; k < 2; ++k)
      if (!f.params[k].fixed) names.push_back(f.params[k].name);
  return names;
}

FitParam* find_mutable(FitResult& r, const std::string& name) { return const_cast<FitParam*>(r.find(name)); }

}  // namespace

WindowTest window_test(const std::vector<CollapseData>& data, const FitSpec& spec, const FitResult& full) {
  WindowTest t;
  std::set<double> all;
  for (const auto& d : data)
    for (double g : d.gdot)
      if (in_gdot_window(g, spec)) all.insert(g);
  const std::vector<double> rates(all.begin(), all.end());
  FitSpec s = spec;
  s.bootstrap = 0;
  s.windows = false;
  s.consistency = false;
  s.knots = full.knots;
  s.corrections = full.correction_exponent ? Corrections::on : Corrections::off;
  const std::size_t keep = 4;
  for (int side = 0; side < 2; ++side)
    for (std::size_t drop = 1; rates.size() >= keep + drop; ++drop) {
      FitSpec w = s;
      if (side == 0)
        w.gdot_max = rates[rates.size() - 1 - drop] * (1 + 1e-9);
      else
        w.gdot_min = rates[drop] * (1 - 1e-9);
      try {
        t.windows.push_back({w.gdot_min, w.gdot_max, side == 0, fit_collapse(data, w)});
      } catch (const FitError& e) {
        t.notes.push_back(std::string("a window could not be fitted: ") + e.what());
      }
    }
  if (t.windows.empty()) {
    t.stable = false;
    t.notes.push_back("no narrower window could be fitted (" + std::to_string(rates.size()) +
                      " rates in the window; each window keeps at least " + std::to_string(keep) +
                      " and needs more points than the fit has parameters): stability untested");
    return t;
  }
  for (const auto& name : tested_names(full)) {
    const FitParam* p = full.find(name);
    if (!p || !p->identifiable) continue;
    WindowShift sh{name, p->value, p->err};
    // Like with like: the windows are fitted with covariance errors only, so
    // the full fit's covariance error (not its total, which holds bootstrap,
    // windows and tension parts) is the one to subtract.
    const double full_cov = p->err_cov > 0 ? p->err_cov : p->err;
    for (const auto& w : t.windows) {
      const FitParam* q = w.fit.find(name);
      if (!q || !q->identifiable) continue;
      const double d = std::abs(q->value - p->value);
      // A nested window's error contains the full fit's: the difference has
      // the variance err_w^2 - err_full^2 (at least a tenth of err_w^2).
      const double qe = q->err_cov > 0 ? q->err_cov : q->err;
      const double e = std::sqrt(std::max(qe * qe - full_cov * full_cov, 0.1 * qe * qe));
      sh.spread = std::max(sh.spread, d);
      sh.shift = std::max(sh.shift, d / e);
    }
    sh.stable = sh.shift <= kStableShift;
    t.stable = t.stable && sh.stable;
    t.shifts.push_back(sh);
  }
  return t;
}

void include_window_spread(FitResult& full, const WindowTest& test) {
  for (const auto& sh : test.shifts) {
    FitParam* p = find_mutable(full, sh.name);
    if (!p || sh.stable || sh.spread <= p->err) continue;
    p->err_window = sh.spread;
    p->err = sh.spread;
  }
  std::string moved;
  for (const auto& sh : test.shifts)
    if (!sh.stable) moved += (moved.empty() ? "" : ", ") + sh.name;
  char buf[240];
  if (!test.tested())
    std::snprintf(buf, sizeof buf, "window test: not made: %s", test.notes.back().c_str());
  else if (moved.empty())
    std::snprintf(buf, sizeof buf, "window test: phi_J and the exponents stay within 3 combined errors in all %zu windows",
                  test.windows.size());
  else
    std::snprintf(buf, sizeof buf,
                  "window test: %s move beyond 3 combined errors across the %zu windows; their error bars include the "
                  "spread",
                  moved.c_str(), test.windows.size());
  full.notes.push_back(buf);
}

}  // namespace jamscale
