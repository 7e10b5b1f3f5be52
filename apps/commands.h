// Subcommands of the jamscale command, one file each.
#pragma once

#include <CLI/CLI.hpp>

namespace jamscale::cli {

void add_simulate(CLI::App& root);
void add_collide(CLI::App& root);
void add_bench(CLI::App& root);
void add_generate(CLI::App& root);  // generate and merge
void add_fit(CLI::App& root);       // fit and compare

class MpiFarm;
void set_farm(MpiFarm* farm);

}  // namespace jamscale::cli
