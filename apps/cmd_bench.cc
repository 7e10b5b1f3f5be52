// jamscale bench: ns per particle-step of the production loop, steady shear.
#include <algorithm>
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
  long cost_steps = 40000;
  long cost_warm_steps = 200000;
  bool skip_cost = false;
  int sample_every = 0;
  bool scalar_pairs = false;
};

// The user's figure: what a unit of strain costs at the rates where the
// theories differ, for the two systems a campaign runs.
std::vector<BenchCase> strain_cost_cases() {
  struct System {
    const char* name;
    int dim;
    Dispersion dispersion;
    double phi;
  };
  std::vector<BenchCase> out;
  for (const System& s : {System{"2D poly phi=0.843 N=2000", 2, Dispersion::poly, 0.843},
                          System{"3D mono phi=0.64 N=2000", 3, Dispersion::mono, 0.64}})
    for (double gdot : {1e-4, 1e-5, 1e-6}) {
      RunParams p;
      p.dim = s.dim;
      p.dispersion = s.dispersion;
      p.phi = s.phi;
      p.n = 2000;
      p.gdot = gdot;
      out.push_back({s.name, p});
    }
  return out;
}

void strain_costs(const BenchOptions& o, nlohmann::json& j) {
  std::printf("\nCPU seconds per unit strain (one thread; the production cadence, sim/run/cadence.h, and lists; %ld timed steps\n"
              "after min(%ld steps, 1 strain) of shear) and the share of each part of the step:\n",
              o.cost_steps, o.cost_warm_steps);
  std::printf("  %-26s %7s %6s %12s %9s %7s %8s %11s %8s %7s %6s\n", "system", "gdot", "every", "CPU s/strain",
              "ns/p-step", "builds", "pair", "meas.pair", "meas.rest", "update", "lists");
  j["strain_costs"] = nlohmann::json::array();
  bool fused_any = false;
  for (const auto& c : strain_cost_cases()) {
    BenchCase cc = c;
    cc.params.sample_every = o.sample_every;
    cc.params.simd = !o.scalar_pairs;
    const long warm = std::min<long>(o.cost_warm_steps, static_cast<long>(1.0 / (c.params.gdot * c.params.dt)));
    const StrainCost s = measure_strain_cost(cc.params, warm, o.cost_steps);
    std::printf("  %-26s %7.0e %6d %12.1f %9.1f %7ld %7.1f%%%c %9.1f%% %8.1f%% %6.1f%% %5.1f%%\n", c.name, c.params.gdot,
                s.sample_every, s.cpu_seconds_per_strain, s.ns_per_particle_step, s.list_builds, 100 * s.forces,
                s.update_in_pair_loop ? '*' : ' ', 100 * s.measured_forces, 100 * s.measure, 100 * s.update,
                100 * s.lists);
    fused_any |= s.update_in_pair_loop;
    std::fflush(stdout);
    j["strain_costs"].push_back({{"name", c.name},
                                 {"dim", c.params.dim},
                                 {"n", c.params.n},
                                 {"phi", c.params.phi},
                                 {"gdot", c.params.gdot},
                                 {"sample_every", s.sample_every},
                                 {"warm_steps", warm},
                                 {"steps", s.steps},
                                 {"cpu_seconds_per_strain", s.cpu_seconds_per_strain},
                                 {"ns_per_particle_step", s.ns_per_particle_step},
                                 {"list_builds", s.list_builds},
                                 {"update_in_pair_loop", s.update_in_pair_loop},
                                 {"share", {{"pair_loop", s.forces},
                                            {"measuring_pair_loop", s.measured_forces},
                                            {"measuring_rest", s.measure},
                                            {"update", s.update},
                                            {"lists", s.lists}}}});
  }
  if (fused_any)
    std::printf("  * pair includes the plain steps' kick and drift, done in the vector kernel's pass 2 (sim/core/simd_pair_loop.h,\n"
                "    kFusedUpdate); update is then the measuring steps' own\n");
}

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
  if (o.cost_steps < 100) reject("--cost-steps", std::to_string(o.cost_steps), ">= 100");
  if (o.sample_every < 0) reject("--sample-every", std::to_string(o.sample_every), ">= 0 (0: automatic)");
  if (o.cost_warm_steps < 0) reject("--cost-warm-steps", std::to_string(o.cost_warm_steps), ">= 0");
  nlohmann::json j;
  j["command"] = "bench";
  j["pair_loop"] = o.scalar_pairs ? "scalar" : "vector";
  j["provenance"] = provenance();
  j["cases"] = nlohmann::json::array();
  std::printf("jamscale bench: one thread (then --threads on the N = 20000 case), Delta = 1, linear damping, eta = 1, dt = 0.2, skin 0.3,\n"
              "the %s pair loop, measuring every 10 steps (the automatic cadence at this rate); %ld timed steps after %.3g strain of shear, in 20 chunks\n"
              "(the figure is the median chunk)\n",
              o.scalar_pairs ? "scalar" : "vector", o.steps, o.warm_strain);
  auto cases = standard_cases();
  for (auto& c : cases) {
    c.params.simd = !o.scalar_pairs;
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
  if (!o.skip_cost) strain_costs(o, j);
  if (!o.json.empty()) write_json_atomic(o.json, j);
}

}  // namespace

void add_bench(CLI::App& root) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* sub = root.add_subcommand(
      "bench", "Time the simulator's production loop (ns per particle-step, one thread) on the standard cases,\n"
      "then the N = 20000 case on --threads threads (speed-up over one thread), then CPU seconds per unit strain\n"
      "at gdot = 1e-4, 1e-5, 1e-6 (2D poly and 3D mono, N = 2000) with the share of each part of the step.");
  sub->add_option("--steps", o->steps, "Timed steps per case")->capture_default_str();
  sub->add_option("--warm-strain", o->warm_strain, "Strain sheared before timing")->capture_default_str();
  sub->add_option("--threads", o->threads,
                  "Threads for the scaling case (2D N = 20000 on this many threads against one; 1: skip)")
      ->capture_default_str();
  sub->add_option("--json", o->json, "Write the timings here");
  sub->add_option("--cost-steps", o->cost_steps, "Timed steps per case of the per-strain costs")->capture_default_str();
  sub->add_option("--cost-warm-steps", o->cost_warm_steps,
                  "Steps of shear before timing a per-strain case (at most 1 strain)")
      ->capture_default_str();
  sub->add_flag("--skip-strain-cost", o->skip_cost, "Leave out the per-strain costs");
  sub->add_option("--sample-every", o->sample_every,
                  "Cadence of the per-strain cases (0: the automatic one; 10: every 10 steps, as before it)")
      ->capture_default_str();
  sub->add_flag("--scalar-pairs", o->scalar_pairs,
                "Time the scalar pair loop, the slow twin of the vector kernel (sim/core/simd_pair_loop.h) that "
                "production runs use where the law allows");
  sub->callback([o] { run(*o); });
}

}  // namespace jamscale::cli
