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
  RunParams a = p2, b = p2, c = p2, big = p2;
  a.n = 2000;
  b.n = 8000;
  big.n = 20000;
  c.dim = 3;
  c.dispersion = Dispersion::mono;
  c.phi = 0.64;
  c.n = 2000;
  return {{"2D poly phi=0.84 gdot=1e-4 N=2000", a},
          {"2D poly phi=0.84 gdot=1e-4 N=8000", b},
          {"2D poly phi=0.84 gdot=1e-4 N=20000", big},
          {"3D mono phi=0.64 gdot=1e-4 N=2000", c}};
}

struct BenchOptions {
  long steps = 20000;
  double warm_strain = 1.0;
  int threads = 2;
  std::string json;
};

nlohmann::json case_json(const BenchCase& c, const Throughput& t, int threads) {
  return {{"name", c.name},
          {"dim", c.params.dim},
          {"n", c.params.n},
          {"phi", c.params.phi},
          {"gdot", c.params.gdot},
          {"threads", threads},
          {"ns_per_particle_step", t.ns_per_particle_step},
          {"ns_best_chunk", t.ns_best},
          {"ns_mean", t.ns_mean},
          {"steps", t.steps},
          {"seconds", t.seconds},
          {"list_builds", t.list_builds}};
}

void run(const BenchOptions& o) {
  if (o.steps < 100) reject("--steps", std::to_string(o.steps), ">= 100");
  if (!(o.warm_strain >= 0.0)) reject("--warm-strain", str(o.warm_strain), ">= 0");
  if (o.threads < 1 || o.threads > 256) reject("--threads", std::to_string(o.threads), "1 to 256");
  nlohmann::json j;
  j["command"] = "bench";
  j["provenance"] = provenance();
  j["cases"] = nlohmann::json::array();
  std::printf("jamscale bench: one thread (then --threads on the N = 20000 case), Delta = 1, linear damping, eta = 1, dt = 0.2, skin 0.3,\n"
              "measuring every 10 steps; %ld timed steps after %.3g strain of shear, in 20 chunks\n"
              "(the figure is the median chunk)\n",
              o.steps, o.warm_strain);
  const auto cases = standard_cases();
  for (const auto& c : cases) {
    const Throughput t = measure_throughput(c.params, o.warm_strain, o.steps);
    std::printf("  %-36s %7.1f ns/particle-step (best chunk %.1f; %.2f listed pairs/particle, %ld list builds)\n",
                c.name, t.ns_per_particle_step, t.ns_best, t.mean_pairs_per_particle, t.list_builds);
    std::fflush(stdout);
    j["cases"].push_back(case_json(c, t, 1));
  }
  if (o.threads > 1) {
    // Strong scaling on the largest case: the same run on o.threads threads.
    std::size_t big = 0;  // the largest case
    for (std::size_t k = 0; k < cases.size(); ++k)
      if (cases[k].params.n > cases[big].params.n) big = k;
    const BenchCase& c = cases[big];
    const double one = j["cases"][big]["ns_per_particle_step"].get<double>();
    BenchCase ct = c;
    ct.params.threads = o.threads;
    const Throughput t = measure_throughput(ct.params, o.warm_strain, o.steps);
    std::printf("  %-36s %7.1f ns/particle-step on %d threads: speed-up %.2f over one thread\n", c.name,
                t.ns_per_particle_step, o.threads, one / t.ns_per_particle_step);
    auto cj = case_json(ct, t, o.threads);
    cj["speedup"] = one / t.ns_per_particle_step;
    j["cases"].push_back(cj);
  }
  if (!o.json.empty()) write_json_atomic(o.json, j);
}

}  // namespace

void add_bench(CLI::App& root) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* sub = root.add_subcommand(
      "bench", "Time the simulator's production loop (ns per particle-step, one thread) on the standard cases,\n"
      "then the N = 20000 case on --threads threads (speed-up over one thread).");
  sub->add_option("--steps", o->steps, "Timed steps per case")->capture_default_str();
  sub->add_option("--warm-strain", o->warm_strain, "Strain sheared before timing")->capture_default_str();
  sub->add_option("--threads", o->threads,
                  "Threads for the scaling case (2D N = 20000 on this many threads against one; 1: skip)")
      ->capture_default_str();
  sub->add_option("--json", o->json, "Write the timings here");
  sub->callback([o] { run(*o); });
}

}  // namespace jamscale::cli
