// What fit and compare compute, apart from the command line and the printing:
// shared with the pipeline, the report and the Python module (apps/python).
#include "fit_tools.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <thread>

#include "cli_common.h"

namespace jamscale::cli {

namespace {
// JSON has no NaN or infinity: null.
nlohmann::json finite_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }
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


FitSpec make_spec(const FitOptions& o, double delta) {
  FitSpec s;
  if (o.scan && observables_of(o.observable).size() != 1)
    reject("--observable", o.observable, "one observable with --scan (the window scan fits one)");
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
  if (o.search < 0 || o.search > 8) reject("--search", std::to_string(o.search), "0 to 8");
  s.search = o.search;
  s.shared_alpha = o.shared_alpha;
  if (o.threads < 0 || o.threads > 256) reject("--threads", std::to_string(o.threads), "0 (all cores) to 256");
  if (!(o.relative_error >= 0 && o.relative_error < 1))
    reject("--relative-error", str(o.relative_error), "0 < X < 1 (a fraction of the value; 0: the table's errors)");
  s.threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return s;
}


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
                   {"err_sys", p.err_sys}, {"err_model", p.err_model}};
  if (p.err_tension > 0) j["err_tension"] = p.err_tension;
  if (p.err_window > 0) j["err_window"] = p.err_window;
  if (p.fixed) j["fixed"] = true;
  return j;
}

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
    // x = gdot / |Phi|^(a/b), the 16th and 84th percentiles of X / |Phi|^a over the bootstrap.
    for (const auto& [key, band] : {std::pair{"band_jammed", &f.band_jammed}, std::pair{"band_unjammed", &f.band_unjammed}})
      if (!band->empty()) {
        nlohmann::json rows = nlohmann::json::array();
        for (const BandPoint& q : *band) rows.push_back({q.x, q.lo, q.hi});
        curve[key] = rows;
      }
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
                      {"aicc_without", finite_or_null(r.aicc_without_correction)},
                      {"aicc_with", finite_or_null(r.aicc_with_correction)}};
  for (const auto& k : r.knot_scan)
    j["knot_scan"].push_back({{"knots", k.knots}, {"aicc", k.aicc}, {"aicc_corrected", finite_or_null(k.aicc_corrected)}});
  if (r.consistency) {
    const PhiJConsistency& c = *r.consistency;
    nlohmann::json cj{{"checked", c.checked},     {"chi2", c.chi2},           {"dof", c.dof},
                      {"birge_ratio", c.birge},   {"p_value", c.p_value},
                      {"tension", c.tension},     {"weighted_mean", c.weighted_mean},
                      {"weighted_err", c.weighted_err}, {"joint_err_before", finite_or_null(c.err_before)},
                      {"widened", c.widened}, {"max_pair_z", c.max_pair_z}, {"max_pair", c.max_pair}};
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
  nlohmann::json j{{"tested", t.tested()}, {"stable", t.tested() ? nlohmann::json(t.stable) : nlohmann::json(nullptr)},
                   {"notes", t.notes}};
  for (const auto& sh : t.shifts)
    j["parameters"][sh.name] = {{"value", sh.full}, {"err", sh.err}, {"spread", sh.spread},
                                {"shift_in_combined_errors", sh.shift}, {"stable", sh.stable}};
  for (const auto& w : t.windows) {
    nlohmann::json wj{{"gdot_min", w.gdot_min}, {"gdot_max", finite_or_null(w.gdot_max)},
                      {"limit_moved", w.upper ? "upper" : "lower"}, {"chi2_per_dof", w.fit.chi2_per_dof},
                      {"n_points", w.fit.n_points}};
    for (const auto& sh : t.shifts)
      if (const FitParam* p = w.fit.find(sh.name)) wj[sh.name] = param_json(*p);
    j["windows"].push_back(wj);
  }
  return j;
}

std::vector<Observable> observables_of(const std::string& s) {
  if (s == "all") return {Observable::T, Observable::S, Observable::P, Observable::omega};
  // A comma list fits those jointly (one phi_J): T,S,P leaves omega out.
  const auto refuse = [&] { reject("--observable", s, "T, S, P, omega, all, or a list of distinct ones such as T,S,P"); };
  std::vector<Observable> out;
  std::stringstream list(s);
  std::string name;
  while (std::getline(list, name, ',')) {
    const auto o = parse_observable(name);
    if (!o || std::find(out.begin(), out.end(), *o) != out.end()) refuse();
    out.push_back(*o);
  }
  if (out.empty() || s.back() == ',') refuse();
  return out;
}


FitRun compute_fit(const FitOptions& o, const Table& t, const std::string& source) {
  FitRun run;
  run.delta = table_delta(t, o.delta);
  run.spec = make_spec(o, run.delta);
  for (Observable ob : observables_of(o.observable)) run.data.push_back(load_observable(t, source, ob, o.relative_error));
  if (const auto f = run.spec.fixed.find("phi_J"); f != run.spec.fixed.end()) {
    // A phi_J outside every phi of the table is extrapolation, not a fit (the table's phi are in (0, 1)).
    const auto [lo, hi] = std::minmax_element(run.data[0].phi.begin(), run.data[0].phi.end());
    if (!(f->second >= *lo && f->second <= *hi))
      reject("--fix", "phi_J=" + str(f->second), "within the table's phi, " + str(*lo) + " to " + str(*hi));
  }
  FitResult& r = run.result;
  try {
    r = fit_collapse(run.data, run.spec);
  } catch (const FitError& e) {
    throw InvalidValue(source + ": " + e.what());
  }
  if (o.window_test) {
    run.window_test = window_test(run.data, run.spec, r);
    include_window_spread(r, *run.window_test);
  }
  nlohmann::json& j = run.json;
  j = result_json(r, run.delta);
  if (run.window_test) j["window_test"] = window_test_json(*run.window_test);
  j["command"] = "fit";
  j["provenance"] = provenance();
  j["table"] = source;
  j["observable"] = o.observable;
  j["delta"] = run.delta;
  j["window"] = {{"gdot_min", o.gdot_min}, {"gdot_max", finite_or_null(o.gdot_max)},
                 {"dphi_max", finite_or_null(o.dphi_max)}};
  j["bootstrap_replicas"] = run.spec.bootstrap;
  // Two-point local exponents at phi_J, Eqs. (eq20)-(eq21), from the rates
  // of the fit's window only.
  for (const auto& all : run.data) {
    CollapseData d;
    d.observable = all.observable;
    for (std::size_t i = 0; i < all.size(); ++i)
      if (in_gdot_window(all.gdot[i], run.spec)) {
        d.phi.push_back(all.phi[i]);
        d.gdot.push_back(all.gdot[i]);
        d.value.push_back(all.value[i]);
        d.err.push_back(all.err[i]);
      }
    run.local.push_back(local_exponent(d, r.phi_J.value));
    const LocalExponent& le = run.local.back();
    if (le.values.empty()) continue;
    j["local_exponents"][exponent_names(d.observable).gamma] = {
        {"phi", le.phi},       {"mean", le.mean},   {"two_sd", le.two_sd},
        {"values", le.values}, {"pairs", le.pairs}, {"two_sd_propagated", le.two_sd_propagated}};
  }
  if (o.scan) {
    run.scan = window_scan(run.data[0], run.spec);
    const ExponentNames nm = exponent_names(run.data[0].observable);
    for (const auto& w : run.scan)
      j["scan"].push_back({{"gdot_max", w.gdot_max}, {"phi_J", param_json(w.fit.phi_J)}, {nm.phi, param_json(*w.fit.find(nm.phi))},
                           {nm.gamma, param_json(*w.fit.find(nm.gamma))}, {"chi2_per_dof", w.fit.chi2_per_dof}});
  }
  return run;
}

}  // namespace jamscale::cli
