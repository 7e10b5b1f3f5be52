// jamscale fit TABLE: phi_J, exponents and amplitudes by data collapse.
// jamscale compare TABLE: free vs mean-field vs Hatano, per gdot window.
#include <cmath>
#include <cstdio>
#include <memory>
#include <set>
#include <sstream>

#include "cli_common.h"
#include "window_stability.h"
#include "collapse.h"
#include "commands.h"
#include "fit_tools.h"
#include "table.h"

namespace jamscale::cli {

namespace {

std::string pm(const FitParam& p) {
  std::ostringstream os;
  if (!p.identifiable) return "not identifiable from these data";
  os.precision(6);
  os << p.value;
  if (p.fixed) return os.str() + " (fixed)";
  os.precision(2);
  os << " +- " << p.err << "  (cov " << p.err_cov << ", boot " << p.err_boot << ", sys " << p.err_sys;
  if (p.err_model > 0) os << ", model " << p.err_model;
  if (p.err_tension > 0) os << ", tension " << p.err_tension;
  if (p.err_window > 0) os << ", windows " << p.err_window;
  os << ")";
  return os.str();
}

void print_result(const FitResult& r, double delta) {
  std::printf("  mode %s: chi2/dof = %.3g (%zu points, %zu parameters), AIC %.4g\n", to_string(r.mode).c_str(),
              r.chi2_per_dof, r.n_points, r.n_params, r.aic);
  std::printf("    %-10s = %s\n", "phi_J", pm(r.phi_J).c_str());
  if (r.consistency) {
    std::printf("    phi_J of each observable alone:");
    for (const auto& s : r.consistency->single)
      if (s.identifiable)
        std::printf("  %s %.6g +- %.2g", to_string(s.observable).c_str(), s.phi_J, s.err);
      else
        std::printf("  %s not identifiable", to_string(s.observable).c_str());
    std::printf("\n");
  }
  if (r.alpha) std::printf("    %-10s = %s   [mean-field (Delta + 4)/2 = %.4g]\n", "alpha", pm(*r.alpha).c_str(), (delta + 4) / 2);
  if (r.correction_exponent)
    std::printf("    %-10s = %s   [exponent w of the correction to scaling]\n", "w", pm(*r.correction_exponent).c_str());
  for (const auto& f : r.fits) {
    const ExponentPair mf = mean_field(f.observable, delta);
    const auto ht = hatano(f.observable, delta);
    for (int k = 0; k < 4; ++k) {
      const FitParam& p = f.params[k];
      std::string extra;
      if (k < 2) {
        char buf[128];
        std::snprintf(buf, sizeof buf, "   [mean-field %.4g", k == 0 ? mf.a : mf.b);
        extra = buf;
        if (ht) {
          std::snprintf(buf, sizeof buf, ", Hatano %.3g", k == 0 ? ht->a : ht->b);
          extra += buf;
        }
        extra += "]";
      }
      const std::string name = r.fits.size() > 1 && k >= 2 ? p.name + "(" + to_string(f.observable) + ")" : p.name;
      std::printf("    %-10s = %s%s\n", name.c_str(), pm(p).c_str(), extra.c_str());
    }
    if (f.params.size() > 4) {
      const std::string name = r.fits.size() > 1 ? "correction(" + to_string(f.observable) + ")" : "correction";
      std::printf("    %-10s = %s   [amplitude c of c (r gdot)^w]\n", name.c_str(), pm(f.params[4]).c_str());
    }
  }
  for (const auto& n : r.notes) std::printf("    note: %s\n", n.c_str());
}

void print_window_test(const WindowTest& t) {
  if (!t.tested()) {
    std::printf("  window test: untested (the note above says why)\n");
    return;
  }
  std::printf("  window test (%s): each window's fit against the full one\n", t.stable ? "stable" : "NOT stable");
  std::printf("    %-24s", "window");
  for (const auto& sh : t.shifts) std::printf(" %-22s", sh.name.c_str());
  std::printf(" chi2/dof\n");
  for (const auto& w : t.windows) {
    char lim[64];
    if (w.upper)
      std::snprintf(lim, sizeof lim, "gdot <= %.3g", w.gdot_max);
    else
      std::snprintf(lim, sizeof lim, "gdot >= %.3g", w.gdot_min);
    std::printf("    %-24s", lim);
    for (const auto& sh : t.shifts) {
      const FitParam* p = w.fit.find(sh.name);
      char v[64] = "-";
      if (p && p->identifiable) std::snprintf(v, sizeof v, "%.5g +- %.2g", p->value, p->err);
      std::printf(" %-22s", v);
    }
    std::printf(" %.3g\n", w.fit.chi2_per_dof);
  }
  for (const auto& sh : t.shifts)
    std::printf("    %-10s largest move %.3g (%.2g combined errors): %s\n", sh.name.c_str(), sh.spread, sh.shift,
                sh.stable ? "stable" : "moves");
}

void run_fit(const FitOptions& o) {
  probe_writable("--json", o.json);
  const Table t = load_table(o.table);
  const FitRun run = compute_fit(o, t, o.table);
  const FitResult& r = run.result;
  std::printf("jamscale fit: %s, observable %s, Delta = %g\n", o.table.c_str(), o.observable.c_str(), run.delta);
  print_result(r, run.delta);
  for (std::size_t i = 0; i < run.data.size(); ++i) {
    const LocalExponent& le = run.local[i];
    if (le.values.empty()) continue;
    std::printf("    local %s at phi = %g (Eqs. (eq20)-(eq21), %zu gdot pairs): %.4g +- %.2g (%s)\n",
                exponent_names(run.data[i].observable).gamma, le.phi, le.values.size(), le.mean, le.two_sd,
                le.two_sd_propagated ? "2 standard errors of the one pair" : "2 sd");
  }
  if (run.window_test) print_window_test(*run.window_test);
  if (!run.scan.empty()) {
    std::printf("  window scan (free exponents against the upper gdot limit):\n");
    const ExponentNames nm = exponent_names(run.data[0].observable);
    for (const auto& w : run.scan)
      std::printf("    gdot <= %-9.3g phi_J %s\n      %s %s\n      %s %s\n", w.gdot_max, pm(w.fit.phi_J).c_str(), nm.phi,
                  pm(*w.fit.find(nm.phi)).c_str(), nm.gamma, pm(*w.fit.find(nm.gamma)).c_str());
  }
  if (!o.json.empty()) {
    write_json_atomic(o.json, run.json);
    std::printf("  written: %s\n", o.json.c_str());
  }
}

void run_compare(const FitOptions& o) {
  probe_writable("--json", o.json);
  const Table t = load_table(o.table);
  const double delta = table_delta(t, o.delta);
  const FitSpec given = make_spec(o, delta);  // every option checked before anything is printed
  const auto obs = observables_of(o.observable);
  if (obs.size() != 1) reject("--observable", o.observable, "T, S, P or omega (one observable)");
  const CollapseData d = load_observable(t, o.table, obs[0], o.relative_error);
  // The rates inside --gdot-min, --gdot-max: the halves are of those.
  std::set<double> rates;
  for (double g : d.gdot)
    if (in_gdot_window(g, given)) rates.insert(g);
  const std::vector<double> r(rates.begin(), rates.end());
  // Windows: all rates (of --gdot-min, --gdot-max), the smaller half, the
  // larger half (Sec. V (i)).
  struct Win {
    std::string name;
    double lo, hi;
  };
  std::vector<Win> wins{{"all rates", 0, INFINITY}};
  if (r.size() >= 4) {
    const double mid = r[r.size() / 2];
    wins.push_back({"gdot <= " + str(r[r.size() / 2 - 1]), 0, r[r.size() / 2 - 1]});
    wins.push_back({"gdot >= " + str(mid), mid, INFINITY});
  }
  nlohmann::json j;
  j["command"] = "compare";
  j["provenance"] = provenance();
  j["table"] = o.table;
  j["observable"] = to_string(obs[0]);
  j["delta"] = delta;
  std::printf("jamscale compare: %s, observable %s, Delta = %g\n", o.table.c_str(), to_string(obs[0]).c_str(), delta);
  const ExponentNames nm = exponent_names(obs[0]);
  for (const auto& w : wins) {
    std::printf("\n  window %s\n  %-11s %10s %10s %10s %14s %14s\n", w.name.c_str(), "mode", "chi2/dof", "AIC",
                "phi_J", (std::string("z_mf ") + nm.gamma).c_str(), (std::string("z_hat ") + nm.gamma).c_str());
    nlohmann::json jw{{"window", w.name}};
    double aic_mf = INFINITY, aic_h = INFINITY;
    double chi_mf = INFINITY, chi_h = INFINITY;
    for (const char* mode : {"free", "mean-field", "hatano"}) {
      FitOptions oo = o;
      oo.mode = mode;
      oo.gdot_min = std::max(o.gdot_min, w.lo);
      oo.gdot_max = std::min(o.gdot_max, w.hi);
      FitSpec spec = make_spec(oo, delta);
      try {
        const FitResult fr = fit_collapse({d}, spec);
        const auto pred = predictions(fr, delta);
        std::string zmf = "-", zh = "-";
        if (pred[nm.gamma].contains("z_mean_field")) zmf = str(std::round(100 * pred[nm.gamma]["z_mean_field"].get<double>()) / 100);
        if (pred[nm.gamma].contains("z_hatano")) zh = str(std::round(100 * pred[nm.gamma]["z_hatano"].get<double>()) / 100);
        std::printf("  %-11s %10.3g %10.4g %10.6g %14s %14s\n", mode, fr.chi2_per_dof, fr.aic, fr.phi_J.value, zmf.c_str(),
                    zh.c_str());
        jw[mode] = result_json(fr, delta);
        if (std::string(mode) == "mean-field") aic_mf = fr.aic, chi_mf = fr.chi2_per_dof;
        if (std::string(mode) == "hatano") aic_h = fr.aic, chi_h = fr.chi2_per_dof;
      } catch (const FitError& e) {
        std::printf("  %-11s %s\n", mode, e.what());
        jw[mode] = {{"error", e.what()}};
      }
    }
    const std::string verdict = compare_verdict(aic_mf, aic_h, chi_mf, chi_h);
    std::printf("  verdict: %s\n", verdict.c_str());
    jw["verdict"] = verdict;
    j["windows"].push_back(jw);
    if (&w == &wins.front() && !std::isfinite(aic_mf) && !std::isfinite(aic_h))
      throw InvalidValue(o.table + ": no verdict: neither fixed-exponent fit succeeded on all " +
                         std::to_string(d.size()) + " rows (too few points for the collapse?); no JSON written");
  }
  if (!o.json.empty()) write_json_atomic(o.json, j);
}

void add_fit_options(CLI::App* sub, FitOptions& o, bool with_mode) {
  sub->add_option("table", o.table, "Table: HDF5 from jamscale generate, or CSV with a header naming phi, gdot, the "
                                    "observable and <obs>_err ('#' lines are comments); a directory stands for its table.h5")
      ->required();
  sub->add_option("--observable", o.observable, with_mode ? "T, S, P, omega, or all (joint fit sharing phi_J), or a comma list of them fitted jointly (T,S,P)"
                            : "T, S, P or omega")
      ->capture_default_str();
  if (with_mode)
    sub->add_option("--mode", o.mode, "free: all exponents fitted; mean-field: Eq. (exponents) for --delta; hatano: "
                                      "Eqs. (exponents_Hatano_L/H)")
        ->capture_default_str();
  sub->add_option("--delta", o.delta, "Delta of the contact law (default: the table's metadata, else 1)");
  if (with_mode)
    sub->add_option("--fix", o.fix, "Fix a parameter: NAME=VALUE (phi_J, y_phi, y_gamma, x_phi, ..., A, rate_scale); repeatable");
  sub->add_option("--gdot-min", o.gdot_min, "Use only points with gdot >= this");
  sub->add_option("--gdot-max", o.gdot_max, "Use only points with gdot <= this");
  sub->add_option("--dphi-max", o.dphi_max, "Use only points with |phi - phi_J| <= this");
  sub->add_option("--bootstrap", o.bootstrap, "Parametric bootstrap replicas for the error bars (0: none)")->capture_default_str();
  sub->add_option("--knots", o.knots,
                  "Spline knots per master curve (0: chosen by the corrected Akaike criterion AICc among 5 to 28)")
      ->capture_default_str();
  sub->add_option("--corrections", o.corrections,
                  "Leading correction to scaling, X -> X (1 + c (r gdot)^w) with c per observable and w fitted: "
                  "auto (kept where it lowers AICc by more than 2), on or off")
      ->capture_default_str();
  sub->add_option("--search", o.search,
                  "With --knots 0: how many of the multi-start's next-best optima the knot scan also starts from "
                  "(each knot count keeps its best fit; 0: the best optimum only, about 1.6 times faster)")
      ->capture_default_str();
  sub->add_option("--relative-error", o.relative_error, "Error bars as this fraction of the value when the table has none");
  sub->add_option("--threads", o.threads, "Threads for the bootstrap (default: all cores)");
  sub->add_option("--json", o.json, "Write the results here");
}

}  // namespace

void add_fit(CLI::App& root) {
  auto o = std::make_shared<FitOptions>();
  CLI::App* sub = root.add_subcommand(
      "fit",
      "Fit phi_J, the critical exponents and the amplitudes A, rate_scale of Eqs. (T:scale)-(w:scale) by data\n"
      "collapse onto spline master curves (Ceres); error bars from the covariance, a parametric bootstrap and\n"
      "the spread over fitting windows. Exponent names as in the paper: S: y_phi, y_gamma; P: yp_phi, yp_gamma;\n"
      "T: x_phi, x_gamma; omega: z_phi, z_gamma.");
  add_fit_options(sub, *o, true);
  sub->add_flag("--scan", o->scan, "Also fit the free exponents for every upper gdot limit (window scan)");
  sub->add_flag("--window-test", o->window_test,
                "Refit with the upper gdot limit lowered and the lower one raised, one rate at a time: are phi_J and "
                "the exponents stable? A parameter that moves beyond its error bar gets the spread in it");
  sub->add_flag("--shared-alpha", o->shared_alpha,
                "With a joint fit (--observable all or a list): one ratio alpha = x_phi/x_gamma = y_phi/y_gamma = ... for all, Eq. (alpha)");
  sub->callback([o] { run_fit(*o); });

  auto c = std::make_shared<FitOptions>();
  c->bootstrap = 50;
  // The exponent sets compared as they are: a correction to scaling, nearly
  // degenerate with the exponents, could rescue the wrong set.
  c->corrections = "off";
  CLI::App* cmp = root.add_subcommand(
      "compare", "Fit free, mean-field and Hatano exponents on the same points, per gdot window, and say which describes the data.");
  add_fit_options(cmp, *c, false);
  cmp->callback([c] { run_compare(*c); });
}

}  // namespace jamscale::cli
