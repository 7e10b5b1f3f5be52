// jamscale bench: ns per particle-step of the production loop, steady shear.
#include <cstdio>
#include <memory>
#include <vector>

#include "cli_common.h"
#include "commands.h"
#include "run.h"

namespace jamscale::cli {

namespace {

struct BenchCase {
  const char* name;
  RunParams params;
};

std::vector<BenchCase> standard_cases() {
  RunParams p2;
  p2.dim = 2;
  p2.dispersion = Dispersion::poly;
  p2.phi = 0.84;
  p2.gdot = 1e-4;
  p2.dt = 0.2;
  RunParams a = p2, b = p2, c = p2;
  a.n = 2000;
  b.n = 8000;
  c.dim = 3;
  c.dispersion = Dispersion::mono;
  c.phi = 0.64;
  c.n = 2000;
  return {{"2D poly phi=0.84 gdot=1e-4 N=2000", a},
          {"2D poly phi=0.84 gdot=1e-4 N=8000", b},
          {"3D mono phi=0.64 gdot=1e-4 N=2000", c}};
}

struct BenchOptions {
  long steps = 20000;
  double warm_strain = 1.0;
  std::string json;
};

void run(const BenchOptions& o) {
  if (o.steps < 100) reject("--steps", std::to_string(o.steps), ">= 100");
  if (!(o.warm_strain >= 0.0)) reject("--warm-strain", str(o.warm_strain), ">= 0");
  nlohmann::json j;
  j["command"] = "bench";
  j["provenance"] = provenance();
  j["cases"] = nlohmann::json::array();
  std::printf("jamscale bench: one thread, Delta = 1, linear damping, eta = 1, dt = 0.2, skin 0.3,\n"
              "measuring every 10 steps; %ld timed steps after %.3g strain of shear\n",
              o.steps, o.warm_strain);
  for (const auto& c : standard_cases()) {
    const Throughput t = measure_throughput(c.params, o.warm_strain, o.steps);
    std::printf("  %-36s %7.1f ns/particle-step  (%.2f listed pairs/particle, %ld list builds)\n", c.name,
                t.ns_per_particle_step, t.mean_pairs_per_particle, t.list_builds);
    std::fflush(stdout);
    j["cases"].push_back({{"name", c.name},
                          {"dim", c.params.dim},
                          {"n", c.params.n},
                          {"phi", c.params.phi},
                          {"gdot", c.params.gdot},
                          {"ns_per_particle_step", t.ns_per_particle_step},
                          {"steps", t.steps},
                          {"seconds", t.seconds},
                          {"list_builds", t.list_builds}});
  }
  if (!o.json.empty()) write_json_atomic(o.json, j);
}

}  // namespace

void add_bench(CLI::App& root) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* sub = root.add_subcommand(
      "bench", "Time the simulator's production loop (ns per particle-step, one thread) on the standard cases.");
  sub->add_option("--steps", o->steps, "Timed steps per case")->capture_default_str();
  sub->add_option("--warm-strain", o->warm_strain, "Strain sheared before timing")->capture_default_str();
  sub->add_option("--json", o->json, "Write the timings here");
  sub->callback([o] { run(*o); });
}

}  // namespace jamscale::cli
