// Subcommands of the jamscale command, one file each.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

namespace jamscale {
struct Scene;
}

namespace jamscale::cli {

void add_simulate(CLI::App& root);
void add_collide(CLI::App& root);
void add_bench(CLI::App& root);
void add_blocking(CLI::App& root);  // error bars of any series file
void add_generate(CLI::App& root);  // generate and merge
void add_fit(CLI::App& root);       // fit and compare
void add_pipeline(CLI::App& root);
void add_scenes(CLI::App& root);    // the shipped scenes and their costs
void add_report(CLI::App& root);    // the report, redrawn from analysis.json

// generate SCENE --out DIR, for the pipeline; farm_rank() is 0 off MPI.
void generate_scan(const std::string& scene, const std::string& out, int jobs, bool quiet);
int farm_rank();
// generate --dry-run's table for a scene in memory: each point's steps and
// estimated wall time on `jobs` jobs, from the simulator's measured speed.
void print_cost_estimate(const Scene& scene, int jobs);

class MpiFarm;
void set_farm(MpiFarm* farm);

}  // namespace jamscale::cli
