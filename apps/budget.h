// pipeline --budget: a scene scaled down until its estimated cost fits a
// wall-time budget (shorter runs, a higher gdot floor, smaller N, fewer phi),
// from the simulator's measured speed.
#pragma once

#include <string>

#include "scene.h"

namespace jamscale::cli {

// "90s", "10m", "2h", "1d" in seconds; a one-line InvalidValue naming --budget otherwise.
double parse_duration(const std::string& s);

// Scales S down until its estimated wall time on JOBS jobs fits BUDGET
// seconds; with KEEP_RATES, smaller N before a higher gdot floor. Returns the
// changes made, one per line (empty: it fits as it is).
std::string fit_budget(Scene& s, double budget, int jobs, bool keep_rates);

}  // namespace jamscale::cli
