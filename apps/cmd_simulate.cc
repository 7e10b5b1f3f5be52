// jamscale simulate: one state point (phi, gdot) in steady shear.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "commands.h"
#include "dispersion.h"
#include "params_check.h"
#include "run.h"
#include "simulate_tools.h"

namespace jamscale::cli {

namespace {

// g(r), S(k) and what the paper derives from them, Sec. VI.
nlohmann::json structure_json(const RunParams& p, const RunResult& r) {
  const PairCorrelationResult& g = *r.pair_correlation;
  nlohmann::json j;
  j["command"] = "simulate --structure";
  j["provenance"] = provenance();
  j["inputs"] = inputs_json(p);
  j["gr_r_max"] = p.gr_r_max;
  j["gr_dr"] = p.gr_dr;
  j["gr_r_min"] = p.gr_r_min;
  j["gr_every"] = p.gr_every;
  j["configurations"] = g.configurations;
  j["number_density"] = g.number_density;
  std::vector<double> gv, ge, ks;
  for (const auto& e : g.g) {
    gv.push_back(e.value);
    ge.push_back(e.err);
  }
  j["r"] = g.r;
  j["g"] = gv;
  j["g_err"] = ge;
  const double k_max = M_PI / g.dr;  // the bins resolve k below pi / dr
  std::vector<double> sv, se;
  if (g.r_min == 0.0) {  // S(k) needs g(r) from r = 0
    for (double k = 0.05; k <= std::min(40.0, k_max); k += 0.05) ks.push_back(k);
    for (const auto& e : structure_factor(g, ks)) {
      sv.push_back(e.value);
      se.push_back(e.err);
    }
  }
  j["k"] = ks;
  j["S_k"] = sv;
  j["S_k_err"] = se;
  const FirstPeak pk = first_peak(g);
  j["first_peak"] = {{"r0", pk.r0}, {"g0", pk.g0}, {"g0_err", pk.g0_err}, {"h0", pk.h0}, {"h0_err", pk.h0_err}};
  j["Z_from_g"] = contact_number_from_g(g, 1.0);
  j["Z_counted"] = to_json(r.Z);
  if (p.law.law == ElasticLaw::power) j["P_elastic_from_g"] = pressure_from_g(g, 1.0, p.law.k, p.law.delta);
  j["conventions"] = {
      {"g", "Eq. (barg:def), isotropic, bins of width gr_dr centred at r, one standard error (blocking over chunks)"},
      {"S_k", "1 + (2 pi)^(D/2) n int r^(D-1) (g - 1) J_{D/2-1}(kr) / (kr)^(D/2-1) dr, cut at gr_r_max: rings for "
              "k < 2 pi / gr_r_max; empty when gr_r_min > 0"},
      {"Z_from_g", "Eq. (Z:eq) with sigma_0 = 1 and without the paper's factor 1/2 (2 N_contacts / N, as Z_counted); "
                   "equals Z_counted for monodisperse systems only"},
      {"P_elastic_from_g", "Eq. (P:eq) with its factor 1/D: S_D n^2 / (2D) int r^D k (1 - r)^Delta g dr; "
                           "monodisperse systems only, and only as fine as gr_dr is small against the typical "
                           "overlap (bins are evaluated at their centres)"}};
  return j;
}

void run(const SimulateOptions& o) {
  const RunParams p = validate_simulate(o);
  probe_writable("--json", o.json);  // fail before the run, not after it
  probe_writable("--structure", o.structure);
  ProgressLine bar("strain");
  const RunResult r = run_state_point(p, [&](double done, double total) { bar.update(done, total); });
  bar.finish();

  const nlohmann::json j = simulate_json(p, r);
  if (!o.json.empty()) write_json_atomic(o.json, j);
  if (!o.structure.empty()) {
    if (!r.pair_correlation) throw InvalidValue("--structure: no g(r) configuration in steady state; run longer");
    write_json_atomic(o.structure, structure_json(p, r));
  }

  if (!o.quiet) {
    std::printf("jamscale simulate: D=%d %s N=%d phi=%g gdot=%g, %s law Delta=%g, %s damping eta=%g, dt=%g\n",
                p.dim, to_string(p.dispersion).c_str(), p.n, p.phi, p.gdot, to_string(p.law.law).c_str(),
                p.law.law == ElasticLaw::lj ? 1.0 : p.law.delta, to_string(p.law.damping).c_str(), p.law.eta,
                p.dt);
    std::printf("  strain %.4g in %ld steps (transient discarded: %.3g strain), %.3g s, %.1f ns/particle-step\n",
                r.strain, r.steps, r.discarded_strain, r.wall_seconds,
                r.particle_steps_per_second > 0 ? 1e9 / r.particle_steps_per_second : 0.0);
    std::printf("  T     = %s\n", plus_minus(r.T).c_str());
    std::printf("  S     = %s\n", plus_minus(r.S).c_str());
    std::printf("  P     = %s\n", plus_minus(r.P).c_str());
    std::printf("  omega = %s\n", plus_minus(r.omega).c_str());
    std::printf("  Z     = %s\n", plus_minus(r.Z).c_str());
    if (p.target_error > 0 && !r.target_reached)
      std::printf("  target relative error %g on %s not reached within strain %g\n", p.target_error,
                  p.target_observable.c_str(), p.strain);
    if (r.pair_correlation) {
      const auto& g = *r.pair_correlation;
      const FirstPeak pk = first_peak(g);
      std::printf("  g(r)  : first peak g0 = %.4g +- %.2g at r = %.4g (bin width %g), half-height width h0 = %.3g +- %.2g (%ld configurations)\n",
                  pk.g0, pk.g0_err, pk.r0, g.dr, pk.h0, pk.h0_err, g.configurations);
      std::printf("  Z from g(r), Eq. (Z:eq) with sigma_0 = 1: %.4g\n", contact_number_from_g(g, 1.0));
      std::printf("  written: %s\n", o.structure.c_str());
    }
    if (!o.json.empty()) std::printf("  written: %s\n", o.json.c_str());
  }
}

}  // namespace

void add_simulate(CLI::App& root) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* sub = root.add_subcommand(
      "simulate",
      "Shear one state point (phi, gdot) under Lees-Edwards boundaries and print T, S, P, omega and Z\n"
      "with standard errors (blocking analysis of the steady-state time series).");
  // Every input of the state point, from the schema (params_schema.h).
  add_param_options(*sub, o->given, [](const ParamField&) { return true; });
  sub->add_option("--structure", o->structure,
                  "Also accumulate g(r) in steady state (Eq. (barg:def)) and write g(r), S(k), the first peak g0, h0 "
                  "and Z, P from g(r) (Eqs. (Z:eq), (P:eq)) to this JSON file; S(k) is resolved above k ~ 2 pi / --gr-r-max");
  sub->add_option("--json", o->json, "Write the results, inputs and provenance to this JSON file");
  sub->add_flag("--quiet", o->quiet, "No summary on stdout");
  sub->callback([o] { run(*o); });
}

}  // namespace jamscale::cli
