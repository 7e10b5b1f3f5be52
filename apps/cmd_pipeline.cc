// jamscale pipeline SCENE --out DIR: generate -> fit every observable (free,
// mean-field, Hatano, joint) -> window scan and local exponents -> report.
#include <algorithm>
#include <set>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>

#include "atomic_file.h"
#include "cli_common.h"
#include "demo_scene.h"
#include "commands.h"
#include "fit_tools.h"
#include "budget.h"
#include "grid.h"
#include "report.h"
#include "report_analyses.h"
#include "structure_figures.h"
#include "params_check.h"
#include "run.h"
#include "scene.h"

namespace jamscale::cli {

namespace {

struct PipelineOptions {
  std::string scene, out, budget;
  std::string budget_keep = "size";  // what --budget cuts last: "size" (N) or "rates" (the gdot floor)
  bool dry_run = false;
  int jobs = 0;
  int bootstrap = 200;
  bool quiet = false;
};

std::string slurp_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidValue("cannot read " + path);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

nlohmann::json fit_or_error(const std::vector<CollapseData>& d, FitSpec spec, double delta, FitResult* keep = nullptr) {
  try {
    FitResult r = fit_collapse(d, spec);
    if (keep) *keep = r;
    return result_json(r, delta);
  } catch (const FitError& e) {
    return {{"error", e.what()}};
  }
}

nlohmann::json analyse(const std::string& dir, const Scene& scene, int bootstrap, int threads) {
  const std::string table_path = dir + "/table.h5";
  const Table table = load_table(table_path);
  const double delta = table_delta(table, NAN);
  nlohmann::json an;
  an["table"] = table_path;
  an["delta"] = delta;
  an["scene"] = scene.name;
  an["scene_hash"] = scene_hash(scene.text);
  an["provenance"] = provenance();
  double cpu = 0;
  for (std::size_t k = 0; k < scene.points(); ++k) {
    const std::string path = point_path(dir, k);
    if (!std::filesystem::exists(path)) continue;  // not run (a budget, a shard): the table says which
    try {
      cpu += read_point_file(path).result.wall_seconds;
    } catch (const PointFileError& e) {  // named, not dropped silently
      std::fprintf(stderr, "jamscale: warning: %s (its CPU time is left out of the report's cost)\n", e.what());
    }
  }
  an["simulation_cpu_seconds"] = cpu;
  FitSpec base;
  base.delta = delta;
  base.threads = threads;
  base.bootstrap = bootstrap;
  std::vector<CollapseData> all;
  std::vector<PhiJConsistency::Single> singles;  // the free fits, for the joint fit's cross-check
  int joint_knots = 0;
  for (const auto& name : scene.observables) {
    const auto obs = parse_observable(name);
    if (!obs) continue;  // Z is recorded, not fitted
    const CollapseData d = load_observable(table, table_path, *obs, 0);
    all.push_back(d);
    nlohmann::json oa;
    FitResult free;
    bool have_free = false;
    oa["free"] = fit_or_error({d}, base, delta, &free);
    have_free = !oa["free"].contains("error");
    if (have_free) {
      singles.push_back({*obs, free.phi_J.value, free.phi_J.err, free.phi_J.identifiable, ""});
      joint_knots = std::max(joint_knots, free.knots);
    } else {
      singles.push_back({*obs, NAN, NAN, false, oa["free"]["error"].get<std::string>()});
    }
    // The fits below take the free fit's master-curve flexibility: the model
    // is chosen once, on all the data.
    FitSpec fixed = base;
    if (have_free) fixed.knots = free.knots;
    fixed.bootstrap = std::min(bootstrap, 50);
    fixed.mode = FitMode::mean_field;
    // The verdict compares the two exponent sets as they are: a correction to
    // scaling, nearly degenerate with the exponents, could rescue the wrong set.
    fixed.corrections = Corrections::off;
    oa["mean-field"] = fit_or_error({d}, fixed, delta);
    if (hatano(*obs, delta)) {
      fixed.mode = FitMode::hatano;
      oa["hatano"] = fit_or_error({d}, fixed, delta);
    }
    if (have_free) {
      // Residuals for the report's figure: (phi, gdot, normalised residual).
      const auto& f = free.fits[0];
      for (std::size_t i = 0; i < f.used.size(); ++i)
        oa["residuals"].push_back({d.phi[f.used[i]], d.gdot[f.used[i]], f.residuals[i]});
      const LocalExponent le = local_exponent(d, free.phi_J.value);
      oa["local"] = {{"phi", le.phi}, {"mean", le.mean}, {"two_sd", le.two_sd}, {"values", le.values},
                     {"errors", le.errors}, {"pairs", le.pairs},
                     {"two_sd_propagated", le.two_sd_propagated}};
      // The window test (fit/window_stability.h): a parameter that moves
      // beyond its error bar across windows gets the spread in it.
      const WindowTest wt = window_test({d}, base, free);
      include_window_spread(free, wt);
      oa["free"] = result_json(free, delta);
      oa["window_test"] = window_test_json(wt);
      const ExponentNames nm = exponent_names(*obs);
      FitSpec scan = base;
      scan.knots = free.knots;
      scan.corrections = free.correction_exponent ? Corrections::on : Corrections::off;
      for (const auto& w : window_scan(d, scan))
        oa["scan"].push_back({{"gdot_max", w.gdot_max}, {"phi_J", param_json(w.fit.phi_J)},
                              {nm.phi, param_json(*w.fit.find(nm.phi))}, {nm.gamma, param_json(*w.fit.find(nm.gamma))},
                              {"chi2_per_dof", w.fit.chi2_per_dof}});
    }
    auto stat = [&](const char* mode, const char* key) {
      return oa.contains(mode) && oa[mode].contains(key) ? oa[mode][key].get<double>() : INFINITY;
    };
    oa["verdict"] = compare_verdict(stat("mean-field", "aic"), stat("hatano", "aic"), stat("mean-field", "chi2_per_dof"),
                                    stat("hatano", "chi2_per_dof"));
    // The verdict per window: the paper's mean-field window (gdot <= 5e-5,
    // Sec. V) and Hatano's (gdot >= 1e-4), where the table has three rates or
    // more in them (AIC and chi2/dof only: no bootstrap).
    if (hatano(*obs, delta)) {
      const std::set<double> rates(d.gdot.begin(), d.gdot.end());
      struct Win {
        const char* name;
        double lo, hi;
      };
      for (const Win w : {Win{"gdot <= 5e-5 (the paper's mean-field window)", 0.0, 5e-5 * 1.02},
                          Win{"gdot >= 1e-4 (Hatano's window)", 1e-4 * 0.98, INFINITY}}) {
        const auto n = std::count_if(rates.begin(), rates.end(), [&](double g) { return g >= w.lo && g <= w.hi; });
        if (n < 3 || static_cast<std::size_t>(n) == rates.size()) continue;
        FitSpec ws = base;
        if (have_free) ws.knots = free.knots;
        ws.bootstrap = 0;
        ws.windows = false;
        ws.gdot_min = w.lo;
        ws.gdot_max = w.hi;
        ws.corrections = Corrections::off;
        double aic[2] = {INFINITY, INFINITY}, chi[2] = {INFINITY, INFINITY};
        int k = 0;
        for (FitMode m : {FitMode::mean_field, FitMode::hatano}) {
          ws.mode = m;
          try {
            const FitResult r = fit_collapse({d}, ws);
            aic[k] = r.aic;
            chi[k] = r.chi2_per_dof;
          } catch (const FitError&) {
          }
          ++k;
        }
        oa["window_verdicts"].push_back({{"window", w.name},
                                         {"rates", n},
                                         {"aic_mean_field", std::isfinite(aic[0]) ? nlohmann::json(aic[0]) : nlohmann::json(nullptr)},
                                         {"aic_hatano", std::isfinite(aic[1]) ? nlohmann::json(aic[1]) : nlohmann::json(nullptr)},
                                         {"verdict", compare_verdict(aic[0], aic[1], chi[0], chi[1])}});
      }
    }
    an["observables"][name] = oa;
  }
  if (all.size() > 1) {
    // The joint fit with the largest of the free fits' knots, cross-checked
    // against those free fits (not fitted again).
    FitSpec joint = base;
    joint.bootstrap = std::min(bootstrap, 50);
    joint.knots = joint_knots;
    joint.consistency = false;
    try {
      FitResult j = fit_collapse(all, joint);
      j.consistency = include_tension(j, singles);
      an["joint"] = result_json(j, delta);
    } catch (const FitError& e) {
      an["joint"] = {{"error", e.what()}};
    }
  }
  if (!scene.analyses.empty()) {
    // The reference phi_J: the scene's (the paper's value), else the joint
    // fit's, else S's free fit.
    AnalysisSettings as;
    as.delta = delta;
    as.x_max = scene.analysis_x_max;
    as.bootstrap = std::min(bootstrap, 20);
    std::string source = "scene [analysis] phi_J";
    as.phi_J = scene.analysis_phi_J;
    auto fitted = [&](const nlohmann::json& f, const char* what) {
      if (!std::isfinite(as.phi_J) && f.is_object() && f.contains("phi_J") && f["phi_J"]["value"].is_number())
        as.phi_J = f["phi_J"]["value"].get<double>(), source = what;
    };
    if (an.contains("joint")) fitted(an["joint"], "joint collapse fit");
    if (an["observables"].contains("S")) fitted(an["observables"]["S"]["free"], "free collapse fit of S");
    an["analysis_phi_J"] = {{"value", as.phi_J}, {"source", source}};
    for (const auto& kind : scene.analyses) {
      if (!std::isfinite(as.phi_J)) {
        an["analyses"][kind] = analysis_json(Analysis{kind, kind, {}, {}, {}, {"no phi_J: give [analysis] phi_J in the scene"}, {}});
        continue;
      }
      an["analyses"][kind] = analysis_json(run_analysis(kind, table, as, threads));
    }
  }
  if (scene.base.gr_r_max > 0.0) {  // g(r) recorded: its figures
    double phi_J = scene.analysis_phi_J;
    if (!std::isfinite(phi_J) && an.contains("analysis_phi_J") && an["analysis_phi_J"]["value"].is_number())
      phi_J = an["analysis_phi_J"]["value"].get<double>();
    if (!std::isfinite(phi_J)) phi_J = 0.5 * (scene.phi.front() + scene.phi.back());
    an["analyses"]["structure"] = analysis_json(structure_analysis(dir, scene, phi_J));
  }
  return an;
}

std::string pm(const nlohmann::json& p) {
  if (!p.is_object() || !p["value"].is_number()) return "not identifiable";
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.6g +- %.2g", p["value"].get<double>(), p["err"].get<double>());
  return buf;
}

// --jobs, or every core when 0.
int jobs_or_cores(int jobs) { return jobs > 0 ? jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

// pipeline --dry-run: what --budget would change and what the scan would
// cost, with nothing run or written.
void pipeline_dry_run(const PipelineOptions& o) {
  Scene sc = o.scene.empty() ? parse_scene_text(kDemoScene, "the embedded default scene") : load_scene(o.scene);
  const int jobs = jobs_or_cores(o.jobs);
  if (!o.budget.empty()) {
    const std::string changes = fit_budget(sc, parse_duration(o.budget), jobs, o.budget_keep == "rates");
    std::printf("jamscale pipeline --dry-run: %s", changes.empty() ? "the scene fits the budget as it is\n" : changes.c_str());
  }
  print_cost_estimate(sc, jobs);
}

// Returns the analysis it wrote (DIR/analysis.json), for a collection's
// joint analysis; empty on a dry run and on MPI ranks other than 0.
nlohmann::json pipeline(PipelineOptions o) {
  if (o.dry_run) {
    pipeline_dry_run(o);
    return {};
  }
  if (o.scene.empty()) {  // the embedded default scene, written beside the output
    std::filesystem::create_directories(o.out);
    o.scene = o.out + "/demo.toml";
    if (!std::filesystem::exists(o.scene)) write_file_atomically(o.scene, kDemoScene);
    if (!o.quiet) std::printf("jamscale pipeline: the embedded default scene (data/scenes/demo.toml) -> %s\n", o.scene.c_str());
  }
  if (!o.budget.empty()) {
    const double budget = parse_duration(o.budget);
    Scene sc = load_scene(o.scene);
    const std::string scaled = o.out + "/budget-scene.toml", key_path = o.out + "/budget-source.txt";
    // The scaling rests on a speed measurement, so it may come out otherwise
    // on a busy machine: a rerun with the same scene and budget reuses the
    // scaled scene it made (taking the scene's [analysis] as it is now).
    const bool keep_rates = o.budget_keep == "rates";
    const std::string key =
        scene_hash(simulation_identity(sc)) + " " + format_number(budget) + (keep_rates ? " keep rates" : "") + "\n";
    bool reused = false;
    if (std::filesystem::exists(scaled) && std::filesystem::exists(key_path) && slurp_file(key_path) == key) {
      Scene old = load_scene(scaled);
      old.analyses = sc.analyses;
      old.analysis_phi_J = sc.analysis_phi_J;
      old.analysis_x_max = sc.analysis_x_max;
      const std::string text = slurp_file(scaled);
      const std::string head = text.substr(0, text.find("\n[") == std::string::npos ? 0 : text.find("\n[") + 1);
      std::string body;
      std::istringstream lines(head);
      for (std::string line; std::getline(lines, line);)
        if (line.rfind("# ", 0) == 0) body += line.substr(2) + "\n";
      write_file_atomically(scaled, scene_to_toml(old, body));
      o.scene = scaled;
      reused = true;
      if (!o.quiet) std::printf("jamscale pipeline: --budget %s: reusing the scaled scene %s\n", o.budget.c_str(), scaled.c_str());
    }
    const int jobs = jobs_or_cores(o.jobs);
    const std::string changes = reused ? std::string() : fit_budget(sc, budget, jobs, keep_rates);
    if (!changes.empty()) {
      std::printf("jamscale pipeline: %s", changes.c_str());
      std::filesystem::create_directories(o.out);
      write_file_atomically(scaled, scene_to_toml(sc, "Scaled down from " + o.scene + " by jamscale pipeline\n" + changes));
      try {
        load_scene(scaled);  // what was written must be a valid scene
      } catch (const SceneError& e) {
        throw InvalidValue(std::string("--budget: the scaled scene is invalid: ") + e.what());
      }
      write_file_atomically(key_path, key);
      o.scene = scaled;
    } else if (!reused && !o.quiet) {
      std::printf("jamscale pipeline: the scene fits --budget %s as it is\n", o.budget.c_str());
    }
  }
  generate_scan(o.scene, o.out, o.jobs, o.quiet);
  if (farm_rank() != 0) return {};
  const Scene scene = load_scene(o.out + "/scene.toml");
  const int threads = jobs_or_cores(o.jobs);
  if (!o.quiet) std::printf("jamscale pipeline: fitting (free, mean-field, Hatano, joint; %d bootstrap replicas)\n", o.bootstrap);
  const nlohmann::json an = analyse(o.out, scene, o.bootstrap, threads);
  write_file_atomically(o.out + "/analysis.json", an.dump(2) + "\n");
  const std::string html = write_report(o.out, an);

  std::printf("\njamscale pipeline: %s\n", scene.name.c_str());
  for (const auto& [name, oa] : an["observables"].items()) {
    const auto& f = oa["free"];
    if (f.contains("error")) {
      std::printf("  %-5s free fit failed: %s\n", name.c_str(), f["error"].get<std::string>().c_str());
      continue;
    }
    const ExponentNames nm = exponent_names(*parse_observable(name));
    std::printf("  %-5s phi_J = %s   %s = %s   %s = %s\n", name.c_str(), pm(f["phi_J"]).c_str(), nm.phi, pm(f[nm.phi]).c_str(),
                nm.gamma, pm(f[nm.gamma]).c_str());
    std::printf("        verdict: %s\n", oa["verdict"].get<std::string>().c_str());
  }
  if (an.contains("joint") && !an["joint"].contains("error"))
    std::printf("  joint phi_J = %s (all observables, one phi_J)\n", pm(an["joint"]["phi_J"]).c_str());
  if (an.contains("analyses")) {
    const auto& ref = an["analysis_phi_J"];
    std::printf("  analyses (phi_J = %s from %s):\n", ref["value"].is_number() ? format_number(ref["value"].get<double>()).c_str() : "unknown",
                ref["source"].get<std::string>().c_str());
    for (const auto& [kind, a] : an["analyses"].items()) {
      for (const auto& f : a["findings"]) std::printf("    %s: %s\n", kind.c_str(), f.get<std::string>().c_str());
      for (const auto& f : a["skipped"]) std::printf("    %s: not done: %s\n", kind.c_str(), f.get<std::string>().c_str());
    }
  }
  std::printf("  report: %s (and %s/report.md)\n", html.c_str(), o.out.c_str());
  return an;
}

// A collection (Figs. yg, ygd): each scene's pipeline into DIR/<scene name>,
// then y_gamma and y'_gamma against Delta from their critical analyses.

void run_collection(const Collection& c, const PipelineOptions& o) {
  std::vector<Scene> scenes;
  for (const auto& path : c.scenes) {
    scenes.push_back(load_scene(path));
    const auto& k = scenes.back().analyses;
    if (std::find(k.begin(), k.end(), "critical") == k.end())
      throw InvalidValue("collection " + c.path + ": scene " + path + " lacks [analysis] kinds = [\"critical\"] (delta_scan needs it)");
  }
  if (!o.dry_run) std::filesystem::create_directories(o.out);
  std::string budget;
  if (!o.budget.empty())  // shared equally by the parts
    budget = std::to_string(static_cast<long>(parse_duration(o.budget) / static_cast<double>(c.scenes.size()))) + "s";
  std::vector<DeltaPoint> points;
  nlohmann::json parts = nlohmann::json::array();
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    PipelineOptions po = o;
    po.scene = c.scenes[i];
    po.out = o.out + "/" + scenes[i].name;
    po.budget = budget;
    if (!o.quiet) std::printf("jamscale pipeline: collection %s, part %zu of %zu: %s\n", c.name.c_str(), i + 1, scenes.size(), po.scene.c_str());
    const nlohmann::json an = pipeline(po);
    if (farm_rank() != 0 || o.dry_run) continue;
    points.push_back({an["delta"].get<double>(), analysis_from_json(an["analyses"]["critical"])});
    parts.push_back({{"scene", scenes[i].name}, {"dir", po.out}, {"delta", an["delta"]}});
  }
  if (farm_rank() != 0 || o.dry_run) return;
  nlohmann::json an;
  an["collection"] = c.name;
  an["description"] = c.description;
  an["path"] = c.path;
  an["parts"] = parts;
  an["provenance"] = provenance();
  const Analysis scan = delta_scan_analysis(points);
  an["analyses"][scan.kind] = analysis_json(scan);
  write_file_atomically(o.out + "/analysis.json", an.dump(2) + "\n");
  const std::string html = write_report(o.out, an);
  std::printf("\njamscale pipeline: collection %s\n", c.name.c_str());
  for (const auto& f : scan.findings) std::printf("  %s\n", f.c_str());
  std::printf("  report: %s (and %s/report.md)\n", html.c_str(), o.out.c_str());
}

}  // namespace

void add_pipeline(CLI::App& root) {
  auto o = std::make_shared<PipelineOptions>();
  CLI::App* sub = root.add_subcommand(
      "pipeline",
      "Generate a scene's scan (resumable, all cores, MPI-aware), fit every recorded observable in free,\n"
      "mean-field and Hatano modes and jointly, scan the gdot window, compute local exponents, and write\n"
      "DIR/report.html and DIR/report.md. Rerunning continues where it stopped.");
  sub->add_option("scene", o->scene, "Scene file (TOML); default: the embedded demo scene (data/scenes/demo.toml)");
  sub->add_option("--out", o->out, "Output directory")->required();
  sub->add_option("--jobs", o->jobs, "Points run at once and fit threads (default: all cores)");
  sub->add_option("--bootstrap", o->bootstrap, "Bootstrap replicas of the free fits (fixed-exponent fits use at most 50)")
      ->capture_default_str();
  sub->add_option("--budget", o->budget,
                  "Wall-time budget (90s, 10m, 2h, 1d): scale the scene down (shorter runs, higher gdot floor, smaller N, "
                  "fewer phi) until its estimated cost fits, and print what changed");
  sub->add_option("--budget-keep", o->budget_keep,
                  "What --budget cuts last: 'size' keeps N longest (raises the gdot floor first), 'rates' keeps the "
                  "smallest gdot longest (halves N first, while N >= 250 and the box is valid)")
      ->capture_default_str();
  sub->add_flag("--dry-run", o->dry_run,
                "Print what --budget would change and each point's estimated wall time; run and write nothing");
  sub->add_flag("--quiet", o->quiet, "No progress or log lines");
  sub->callback([o] {
    if (o->bootstrap < 0 || o->bootstrap > 100000) reject("--bootstrap", std::to_string(o->bootstrap), "0 to 100000");
    if (o->budget_keep != "size" && o->budget_keep != "rates") reject("--budget-keep", o->budget_keep, "size or rates");
    if (!o->scene.empty())
      if (const auto c = load_collection(o->scene)) return run_collection(*c, *o);
    pipeline(*o);
  });
}

}  // namespace jamscale::cli
