#include "simulate_tools.h"

#include <cstdint>
#include <cstdio>

#include "dispersion.h"
#include "params_check.h"
#include "params_schema.h"

namespace jamscale::cli {

RunParams validate_simulate(const SimulateOptions& o) {
  RunParams p;
  apply_params(p, o.given);
  // g(r) only with --structure; without it, its settings are RunParams' (off).
  const RunParams off;
  if (o.structure.empty()) {
    p.gr_r_max = off.gr_r_max, p.gr_dr = off.gr_dr, p.gr_r_min = off.gr_r_min, p.gr_every = off.gr_every;
  } else if (!o.given.count("gr_r_max")) {
    p.gr_r_max = RunParams::gr_r_max_when_on;
  } else if (p.gr_r_max == 0.0) {
    reject("--gr-r-max", "0", "r_max > 0 with --structure (which asks for g(r))");
  }
  if (const auto e = check_run_params(p, o.given.count("dt") > 0)) {
    // check_box explains itself in a full sentence naming --n.
    if (e->range.rfind("--n ", 0) == 0) throw InvalidValue(e->range);
    reject(option_of(e->field), e->value, e->range);
  }
  if (const auto w = dt_warning(p); !w.empty()) std::fprintf(stderr, "jamscale: warning: --%s\n", w.c_str());
  return p;
}

// Every input of the schema (params_schema.h), then the law as law_json
// gives it (Delta = 1 for LJ, which behaves so near contact).
nlohmann::json inputs_json(const RunParams& p) {
  nlohmann::json j;
  for (const ParamField& f : param_fields()) {
    if (f.kind == ParamField::Kind::text)
      j[f.name] = f.text(p);
    else if (f.kind == ParamField::Kind::integer && f.hi > static_cast<std::uint64_t>(INT64_MAX))
      j[f.name] = static_cast<std::uint64_t>(f.integer(p));  // the seed, to 2^64 - 1: its bits back
    else if (f.kind == ParamField::Kind::integer)
      j[f.name] = f.integer(p);
    else
      j[f.name] = f.number(p);
  }
  j.update(law_json(p.law));
  j["mass"] = 1.0;
  return j;
}

nlohmann::json simulate_json(const RunParams& p, const RunResult& r) {
  nlohmann::json j;
  j["command"] = "simulate";
  j["provenance"] = provenance();
  j["inputs"] = inputs_json(p);
  j["T"] = to_json(r.T);
  j["S"] = to_json(r.S);
  j["P"] = to_json(r.P);
  j["omega"] = to_json(r.omega);
  j["Z"] = to_json(r.Z);
  j["S_contact"] = to_json(r.S_contact);
  j["S_kinetic"] = to_json(r.S_kinetic);
  j["P_contact"] = to_json(r.P_contact);
  j["P_kinetic"] = to_json(r.P_kinetic);
  j["strain"] = r.strain;
  j["steps"] = r.steps;
  j["discarded_strain"] = r.discarded_strain;
  j["samples_used"] = r.samples_used;
  j["series_block"] = r.series_block;  // measurements per stored series row (sim/run/series_blocks.h)
  j["sample_every_used"] = r.sample_every;  // the cadence run (sim/run/cadence.h resolves sample_every = 0)
  j["correlation_steps"] = r.correlation_steps;  // shortest statistical inefficiency of T, S, P
  j["target_reached"] = r.target_reached;
  j["wall_seconds"] = r.wall_seconds;
  j["production_wall_seconds"] = r.production_wall_seconds;
  j["particle_steps_per_second"] = r.particle_steps_per_second;
  j["neighbour_list_builds"] = r.list_builds;
  j["soft_start_iterations"] = r.relax_iterations;
  j["box_side"] = r.box_side;
  j["number_density"] = r.number_density;
  j["conventions"] = {
      {"T", "Eq. (T:calc): (1/(N D)) sum |p|^2/(2m), p = m (v - gdot y e_x)"},
      {"S", "Eq. (S:calc): contact (elastic + viscous) + kinetic sum p_x p_y/(2m), S > 0 resists shear"},
      {"P", "Eq. (P:ex): contact + kinetic sum |p|^2/(2m) / (D V)"},
      {"omega", "Eq. (omega): gdot S / (n T)"},
      {"Z", "contacts per particle, 2 N_contacts / N"},
      {"err", "one standard error of the time average (automated blocking)"}};
  return j;
}

}  // namespace jamscale::cli
