// jamscale fit TABLE: phi_J, exponents and amplitudes by data collapse.
// jamscale compare TABLE: free vs mean-field vs Hatano, per gdot window.
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <memory>
#include <set>
#include <sstream>
#include <thread>

#include "cli_common.h"
#include "window_stability.h"
#include "collapse.h"
#include "commands.h"
#include "fit_tools.h"
#include "table.h"

namespace jamscale::cli {

namespace {

struct FitOptions {
  std::string table;
  std::string observable = "S";
  std::string mode = "free";
  double delta = NAN;
  std::vector<std::string> fix;
  double gdot_min = 0, gdot_max = INFINITY, dphi_max = INFINITY;
  int bootstrap = 200;
  int knots = 0;
  std::string corrections = "auto";
  bool window_test = false;
  bool scan = false;
  bool shared_alpha = false;
  double relative_error = 0;
  std::string json;
  int threads = 0;
};

}  // namespace

// Columns of one observable, checked row by row.
CollapseData load_observable(const Table& t, const std::string& path, Observable obs, double relative_error) {
  const std::string name = to_string(obs);
  for (const char* c : {"phi", "gdot"})
    if (!t.has(c)) throw InvalidValue(path + ": no column '" + c + "' (the header must name phi, gdot and the observable)");
  if (!t.has(name)) throw InvalidValue(path + ": no column '" + name + "' for --observable " + name);
  const bool has_err = t.has(name + "_err");
  if (!has_err && !(relative_error > 0))
    throw InvalidValue(path + ": no column '" + name + "_err'; give error bars or --relative-error X");
  CollapseData d;
  d.observable = obs;
  const auto& phi = t.column("phi");
  const auto& gdot = t.column("gdot");
  const auto& x = t.column(name);
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const std::string row = "row " + std::to_string(r + 1);
    auto check = [&](double v, const std::string& col, bool positive) {
      if (!std::isfinite(v)) throw InvalidValue(path + ": " + row + ": " + col + " is not finite (" + str(v) + ")");
      if (positive && !(v > 0)) throw InvalidValue(path + ": " + row + ": " + col + " = " + str(v) + " must be > 0");
    };
    check(phi[r], "phi", true);
    check(gdot[r], "gdot", true);
    check(x[r], name, true);
    const double e = has_err ? t.column(name + "_err")[r] : relative_error * x[r];
    check(e, name + "_err", true);
    if (!(phi[r] < 1)) throw InvalidValue(path + ": " + row + ": phi = " + str(phi[r]) + " must be < 1");
    d.phi.push_back(phi[r]);
    d.gdot.push_back(gdot[r]);
    d.value.push_back(x[r]);
    d.err.push_back(e);
  }
  if (d.size() == 0) throw InvalidValue(path + ": the table has no rows");
  return d;
}

Table load_table(const std::string& path) {
  // A scan directory (or a shipped table's folder) stands for its table.
  if (std::filesystem::is_directory(path)) {
    for (const char* f : {"/table.h5", "/table.csv"})
      if (std::filesystem::exists(path + f)) return load_table(path + f);
    throw InvalidValue(path + ": a directory without table.h5 or table.csv");
  }
  try {
    return read_table(path);
  } catch (const TableError& e) {
    throw InvalidValue(e.what());
  }
}

double table_delta(const Table& t, double given) {
  if (std::isfinite(given)) return given;
  for (const auto& [k, v] : t.metadata)
    if (k == "delta") return std::stod(v);
  return 1.0;
}

namespace {

FitSpec make_spec(const FitOptions& o, double delta) {
  FitSpec s;
  if (o.mode == "free")
    s.mode = FitMode::free;
  else if (o.mode == "mean-field")
    s.mode = FitMode::mean_field;
  else if (o.mode == "hatano")
    s.mode = FitMode::hatano;
  else
    reject("--mode", o.mode, "free, mean-field or hatano");
  if (!(delta > 0)) reject("--delta", str(delta), "Delta > 0");
  s.delta = delta;
  for (const auto& f : o.fix) {
    const auto eq = f.find('=');
    if (eq == std::string::npos) reject("--fix", f, "NAME=VALUE, e.g. phi_J=0.84285 or y_gamma=0.4");
    try {
      s.fixed[f.substr(0, eq)] = std::stod(f.substr(eq + 1));
    } catch (...) {
      reject("--fix", f, "NAME=VALUE with a number VALUE");
    }
  }
  if (!(o.gdot_min >= 0)) reject("--gdot-min", str(o.gdot_min), ">= 0");
  if (!(o.gdot_max > o.gdot_min)) reject("--gdot-max", str(o.gdot_max), "> --gdot-min");
  if (!(o.dphi_max > 0)) reject("--dphi-max", str(o.dphi_max), "> 0");
  if (o.bootstrap < 0 || o.bootstrap > 100000) reject("--bootstrap", std::to_string(o.bootstrap), "0 to 100000");
  if (o.knots != 0 && (o.knots < 4 || o.knots > 40)) reject("--knots", std::to_string(o.knots), "4 to 40, or 0 (auto)");
  if (o.corrections == "auto")
    s.corrections = Corrections::automatic;
  else if (o.corrections == "on")
    s.corrections = Corrections::on;
  else if (o.corrections == "off")
    s.corrections = Corrections::off;
  else
    reject("--corrections", o.corrections, "auto, on or off");
  s.gdot_min = o.gdot_min;
  s.gdot_max = o.gdot_max;
  s.dphi_max = o.dphi_max;
  s.bootstrap = o.bootstrap;
  s.knots = o.knots;
  s.shared_alpha = o.shared_alpha;
  s.threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return s;
}

}  // namespace

std::string compare_verdict(double aic_mf, double aic_h, double chi_mf, double chi_h) {
  std::string verdict;
  if (!std::isfinite(aic_mf) && !std::isfinite(aic_h))
    verdict = "no verdict (neither fixed-exponent fit succeeded)";
  else if (!std::isfinite(aic_h))
    verdict = "no Hatano exponents to compare with; mean-field chi2/dof = " + str(std::round(100 * chi_mf) / 100);
  else if (!std::isfinite(aic_mf))
    verdict = "the mean-field fit failed; Hatano chi2/dof = " + str(std::round(100 * chi_h) / 100);
  else if (aic_mf + 10 < aic_h)
    verdict = "mean-field exponents describe the data better than Hatano's (AIC lower by " + str(std::round(aic_h - aic_mf)) + ")";
  else if (aic_h + 10 < aic_mf)
    verdict = "Hatano's exponents describe the data better than mean-field (AIC lower by " + str(std::round(aic_mf - aic_h)) + ")";
  else
    verdict = "undecided: the two sets of exponents fit about equally well (AIC within 10)";
  if (std::isfinite(chi_mf) && std::isfinite(chi_h) && std::min(chi_mf, chi_h) > 3) verdict += "; neither fits well (chi2/dof > 3)";
  return verdict;
}

nlohmann::json param_json(const FitParam& p) {
  if (!p.identifiable) return {{"value", nullptr}, {"err", nullptr}, {"identifiable", false}};
  nlohmann::json j{{"value", p.value}, {"err", p.err}, {"err_cov", p.err_cov}, {"err_boot", p.err_boot},
                   {"err_sys", p.err_sys}};
  if (p.err_tension > 0) j["err_tension"] = p.err_tension;
  if (p.err_window > 0) j["err_window"] = p.err_window;
  if (p.fixed) j["fixed"] = true;
  return j;
}

namespace {

std::string pm(const FitParam& p) {
  std::ostringstream os;
  if (!p.identifiable) return "not identifiable from these data";
  os.precision(6);
  os << p.value;
  if (p.fixed) return os.str() + " (fixed)";
  os.precision(2);
  os << " +- " << p.err << "  (cov " << p.err_cov << ", boot " << p.err_boot << ", sys " << p.err_sys;
  if (p.err_tension > 0) os << ", tension " << p.err_tension;
  if (p.err_window > 0) os << ", windows " << p.err_window;
  os << ")";
  return os.str();
}

}  // namespace

nlohmann::json predictions(const FitResult& r, double delta) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& f : r.fits) {
    const ExponentNames nm = exponent_names(f.observable);
    const ExponentPair mf = mean_field(f.observable, delta);
    const auto ht = hatano(f.observable, delta);
    for (int k = 0; k < 2; ++k) {
      const FitParam& p = f.params[k];
      const double m = k == 0 ? mf.a : mf.b;
      nlohmann::json e{{"mean_field", m}};
      if (ht) e["hatano"] = k == 0 ? ht->a : ht->b;
      if (p.identifiable && !p.fixed && p.err > 0) {
        e["z_mean_field"] = (p.value - m) / p.err;
        if (ht) e["z_hatano"] = (p.value - (k == 0 ? ht->a : ht->b)) / p.err;
      }
      j[k == 0 ? nm.phi : nm.gamma] = e;
    }
  }
  return j;
}

nlohmann::json result_json(const FitResult& r, double delta) {
  nlohmann::json j;
  j["mode"] = to_string(r.mode);
  j["phi_J"] = param_json(r.phi_J);
  if (r.alpha) j["alpha"] = param_json(*r.alpha);
  for (const auto& f : r.fits) {
    const bool joint = r.fits.size() > 1;
    for (const auto& p : f.params) {
      const bool per_observable = p.name == "A" || p.name == "rate_scale" || p.name == "correction";
      const std::string key = joint && per_observable ? p.name + "_" + to_string(f.observable) : p.name;
      j[key] = param_json(p);
    }
    nlohmann::json curve;
    curve["knots_zeta"] = f.knots;
    curve["spline"] = f.spline;
    j["master_curve"][to_string(f.observable)] = curve;
  }
  j["chi2"] = r.chi2;
  j["chi2_per_dof"] = r.chi2_per_dof;
  j["n_points"] = r.n_points;
  j["n_params"] = r.n_params;
  j["aic"] = r.aic;
  j["identifiable"] = r.identifiable;
  j["notes"] = r.notes;
  j["knots"] = r.knots;
  if (r.correction_exponent) j["correction_exponent"] = param_json(*r.correction_exponent);
  j["corrections"] = {{"included", r.correction_exponent.has_value()},
                      {"aicc_without", std::isfinite(r.aicc_without_correction) ? nlohmann::json(r.aicc_without_correction) : nlohmann::json(nullptr)},
                      {"aicc_with", std::isfinite(r.aicc_with_correction) ? nlohmann::json(r.aicc_with_correction) : nlohmann::json(nullptr)}};
  for (const auto& [k, aicc] : r.knot_scan) j["knot_scan"].push_back({{"knots", k}, {"aicc", aicc}});
  if (r.consistency) {
    const PhiJConsistency& c = *r.consistency;
    nlohmann::json cj{{"checked", c.checked},     {"chi2", c.chi2},           {"dof", c.dof},
                      {"birge_ratio", c.birge},   {"p_value", c.p_value},
                      {"tension", c.tension},     {"weighted_mean", c.weighted_mean},
                      {"weighted_err", c.weighted_err}, {"joint_err_before", c.err_before}};
    for (const auto& s : c.single)
      cj["single"][to_string(s.observable)] =
          s.identifiable ? nlohmann::json{{"phi_J", s.phi_J}, {"err", s.err}}
                         : nlohmann::json{{"identifiable", false}, {"failure", s.failure}};
    j["phi_J_consistency"] = cj;
  }
  j["predictions"] = predictions(r, delta);
  return j;
}

nlohmann::json window_test_json(const WindowTest& t) {
  nlohmann::json j{{"stable", t.stable}, {"notes", t.notes}};
  for (const auto& sh : t.shifts)
    j["parameters"][sh.name] = {{"value", sh.full}, {"err", sh.err}, {"spread", sh.spread},
                                {"shift_in_combined_errors", sh.shift}, {"stable", sh.stable}};
  for (const auto& w : t.windows) {
    nlohmann::json wj{{"gdot_min", w.gdot_min}, {"gdot_max", std::isfinite(w.gdot_max) ? nlohmann::json(w.gdot_max) : nlohmann::json(nullptr)},
                      {"limit_moved", w.upper ? "upper" : "lower"}, {"chi2_per_dof", w.fit.chi2_per_dof},
                      {"n_points", w.fit.n_points}};
    for (const auto& sh : t.shifts)
      if (const FitParam* p = w.fit.find(sh.name)) wj[sh.name] = param_json(*p);
    j["windows"].push_back(wj);
  }
  return j;
}

namespace {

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

std::vector<Observable> observables_of(const std::string& s) {
  if (s == "all") return {Observable::T, Observable::S, Observable::P, Observable::omega};
  const auto o = parse_observable(s);
  if (!o) reject("--observable", s, "T, S, P, omega or all");
  return {*o};
}

void run_fit(const FitOptions& o) {
  const Table t = load_table(o.table);
  const double delta = table_delta(t, o.delta);
  const FitSpec spec = make_spec(o, delta);
  std::vector<CollapseData> data;
  for (Observable ob : observables_of(o.observable)) data.push_back(load_observable(t, o.table, ob, o.relative_error));
  FitResult r;
  try {
    r = fit_collapse(data, spec);
  } catch (const FitError& e) {
    throw InvalidValue(o.table + ": " + e.what());
  }
  std::optional<WindowTest> wt;
  if (o.window_test) {
    wt = window_test(data, spec, r);
    include_window_spread(r, *wt);
  }
  nlohmann::json j = result_json(r, delta);
  if (wt) j["window_test"] = window_test_json(*wt);
  j["command"] = "fit";
  j["provenance"] = provenance();
  j["table"] = o.table;
  j["observable"] = o.observable;
  j["delta"] = delta;
  j["window"] = {{"gdot_min", o.gdot_min}, {"gdot_max", std::isfinite(o.gdot_max) ? nlohmann::json(o.gdot_max) : nlohmann::json(nullptr)},
                 {"dphi_max", std::isfinite(o.dphi_max) ? nlohmann::json(o.dphi_max) : nlohmann::json(nullptr)}};
  j["bootstrap_replicas"] = spec.bootstrap;
  std::printf("jamscale fit: %s, observable %s, Delta = %g\n", o.table.c_str(), o.observable.c_str(), delta);
  print_result(r, delta);
  // Two-point local exponents at phi_J, Eqs. (eq20)-(eq21).
  for (const auto& d : data) {
    const LocalExponent le = local_exponent(d, r.phi_J.value);
    if (le.values.empty()) continue;
    const std::string name = exponent_names(d.observable).gamma;
    std::printf("    local %s at phi = %g (Eqs. (eq20)-(eq21), %zu gdot pairs): %.4g +- %.2g (%s)\n", name.c_str(),
                le.phi, le.values.size(), le.mean, le.two_sd,
                le.two_sd_propagated ? "2 standard errors of the one pair" : "2 sd");
    j["local_exponents"][name] = {{"phi", le.phi},       {"mean", le.mean},     {"two_sd", le.two_sd},
                                  {"values", le.values}, {"pairs", le.pairs}, {"two_sd_propagated", le.two_sd_propagated}};
  }
  if (wt) print_window_test(*wt);
  if (o.scan && data.size() == 1) {
    std::printf("  window scan (free exponents against the upper gdot limit):\n");
    const auto scan = window_scan(data[0], spec);
    const ExponentNames nm = exponent_names(data[0].observable);
    for (const auto& w : scan) {
      const FitParam* a = w.fit.find(nm.phi);
      const FitParam* b = w.fit.find(nm.gamma);
      std::printf("    gdot <= %-9.3g phi_J %s\n      %s %s\n      %s %s\n", w.gdot_max, pm(w.fit.phi_J).c_str(), nm.phi,
                  pm(*a).c_str(), nm.gamma, pm(*b).c_str());
      j["scan"].push_back({{"gdot_max", w.gdot_max}, {"phi_J", param_json(w.fit.phi_J)}, {nm.phi, param_json(*a)},
                           {nm.gamma, param_json(*b)}, {"chi2_per_dof", w.fit.chi2_per_dof}});
    }
  }
  if (!o.json.empty()) {
    write_json_atomic(o.json, j);
    std::printf("  written: %s\n", o.json.c_str());
  }
}

void run_compare(const FitOptions& o) {
  const Table t = load_table(o.table);
  const double delta = table_delta(t, o.delta);
  const auto obs = observables_of(o.observable);
  if (obs.size() != 1) reject("--observable", o.observable, "T, S, P or omega (one observable)");
  const CollapseData d = load_observable(t, o.table, obs[0], o.relative_error);
  std::set<double> rates(d.gdot.begin(), d.gdot.end());
  const std::vector<double> r(rates.begin(), rates.end());
  // Windows: all rates, the smaller half, the larger half (Sec. V (i)).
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
  }
  if (!o.json.empty()) write_json_atomic(o.json, j);
}

void add_fit_options(CLI::App* sub, FitOptions& o, bool with_mode) {
  sub->add_option("table", o.table, "Table: HDF5 from jamscale generate, or CSV with a header naming phi, gdot, the "
                                    "observable and <obs>_err ('#' lines are comments); a directory stands for its table.h5")
      ->required();
  sub->add_option("--observable", o.observable, with_mode ? "T, S, P, omega, or all (joint fit sharing phi_J)" : "T, S, P or omega")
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
                "With --observable all: one ratio alpha = x_phi/x_gamma = y_phi/y_gamma = ... for all, Eq. (alpha)");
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
