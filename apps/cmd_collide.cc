// jamscale collide: the restitution coefficient the integrator realises.
#include <cstdio>
#include <memory>

#include "cli_common.h"
#include "collide.h"
#include "commands.h"
#include "params_check.h"
#include "run.h"

namespace jamscale::cli {

namespace {

struct CollideOptions {
  GivenParams law;  // the contact law's inputs
  double dt = 0.2;
  double v0 = 0.1;
  int phases = 32;
  std::string json;
};

void run(const CollideOptions& o) {
  CollisionParams p;
  RunParams with_law;
  apply_params(with_law, o.law);
  p.law = with_law.law;
  if (const auto e = check_law(p.law)) reject(option_of(e->field), e->value, e->range);
  if (!(o.dt > 0.0)) reject("--dt", str(o.dt), "dt > 0");
  bool exact = false;
  const double bound = dt_bound(p.law, &exact);
  if (exact && o.dt >= bound)
    reject("--dt", str(o.dt), "dt < " + str(bound) + " (leap-frog stability bound of one colliding pair)");
  if (!(o.v0 > 0.0 && o.v0 < 1.0)) reject("--v0", str(o.v0), "0 < v0 < 1 (sigma_0 per time unit)");
  if (o.phases < 1 || o.phases > 10000) reject("--phases", std::to_string(o.phases), "1 to 10000");
  p.dt = o.dt;
  p.v0 = o.v0;
  p.phases = o.phases;
  const CollisionResult r = collide(p);

  nlohmann::json j;
  j["command"] = "collide";
  j["provenance"] = provenance();
  j["inputs"] = law_json(p.law);
  j["inputs"]["dt"] = p.dt;
  j["inputs"]["v0"] = p.v0;
  j["inputs"]["phases"] = p.phases;
  j["e_measured"] = r.e_measured;
  j["e_min"] = r.e_min;
  j["e_max"] = r.e_max;
  j["e_analytic"] = r.analytic_known ? nlohmann::json(r.e_analytic) : nlohmann::json(nullptr);
  j["contact_steps"] = r.contact_steps;
  j["notes"] =
      "e_measured is the mean over contact onsets spread uniformly over one step; e_min and e_max bound it. "
      "e_analytic = exp(-pi gamma/omega), gamma = eta/m, omega = sqrt(2k/m - gamma^2) (linear model only).";
  if (!o.json.empty()) write_json_atomic(o.json, j);

  std::printf("jamscale collide: %s law, %s damping, eta=%g, dt=%g, v0=%g\n", to_string(p.law.law).c_str(),
              to_string(p.law.damping).c_str(), p.law.eta, p.dt, p.v0);
  std::printf("  e_measured = %.6g  (range over %d onset phases: %.6g .. %.6g; %.1f steps in contact)\n",
              r.e_measured, p.phases, r.e_min, r.e_max, r.contact_steps);
  if (r.analytic_known)
    std::printf("  e_analytic = %.6g  (exp(-pi gamma / omega), linear spring-dashpot)\n", r.e_analytic);
  else
    std::printf("  e_analytic: no closed form for this law\n");
}

}  // namespace

void add_collide(CLI::App& root) {
  auto o = std::make_shared<CollideOptions>();
  CLI::App* sub = root.add_subcommand(
      "collide",
      "Collide two equal grains (m = 1, sigma = 1) head-on and print the realised restitution\n"
      "coefficient beside the analytic one of the linear model.");
  add_param_options(*sub, o->law, [](const ParamField& f) { return f.scene_table() == "contact"; });
  sub->add_option("--dt", o->dt, "Time step, units of sqrt(m sigma_0^(1-Delta)/k)")->capture_default_str();
  sub->add_option("--v0", o->v0, "Approach speed, sigma_0 per time unit")->capture_default_str();
  sub->add_option("--phases", o->phases, "Contact onsets averaged over one step")->capture_default_str();
  sub->add_option("--json", o->json, "Write e_measured, e_analytic, inputs and provenance here");
  sub->callback([o] { run(*o); });
}

}  // namespace jamscale::cli
