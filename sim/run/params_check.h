// Validation of a state point's parameters, shared by the command line and
// scene files: the edge checks once, the core assumes.
#pragma once

#include <optional>
#include <string>

#include "run.h"

namespace jamscale {

// One violated constraint: the parameter's name (as in RunParams / the
// scene's keys: "phi", "dt", "delta", ...), its value, the accepted range.
struct ParamError {
  std::string field;
  std::string value;
  std::string range;
};

std::string format_number(double x);

// Checks that the box can hold the list: every side above 2 (sigma_max + skin).
// Returns an empty string or a one-line explanation naming --n.
std::string check_box(const RunParams& p);

// The single-pair leap-frog dt bound for the law (stability.h), and whether
// it is exact for it.
double dt_bound(const LawParams& law, bool* exact);

// The contact law's constants.
std::optional<ParamError> check_law(const LawParams& law);

// The first violated constraint, or nothing. Fills in defaults that depend
// on other parameters first (dt: 0.2, or 0.01 for the LJ law, when dt <= 0
// and dt_given is false).
std::optional<ParamError> check_run_params(RunParams& p, bool dt_given);

// A warning (empty when none) for a dt above half the single-pair bound.
std::string dt_warning(const RunParams& p);

}  // namespace jamscale
