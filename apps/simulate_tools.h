// What `jamscale simulate` does apart from the command line: its options
// checked into RunParams, and the JSON it writes. The command and the Python
// module (jamscale.simulate) share them.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

#include "cli_common.h"
#include "run.h"

namespace jamscale::cli {

// The command line's values: the state point's inputs as given (GivenParams,
// set into RunParams' defaults by validate_simulate). Two defaults are not
// RunParams': dt is the law's (check_run_params fills it) until dt is given,
// and g(r), off in RunParams, reaches RunParams::gr_r_max_when_on where
// --structure asks for it without --gr-r-max.
struct SimulateOptions {
  GivenParams given;
  std::string structure;  // g(r) and S(k) JSON; enables g(r)
  std::string json;
  bool quiet = false;
};

// One-line InvalidValue naming the option (--phi, --n, ...) and the accepted range.
RunParams validate_simulate(const SimulateOptions& o);
nlohmann::json inputs_json(const RunParams& p);
// Everything simulate --json holds: inputs, provenance, T, S, P, omega, Z with errors, run facts.
nlohmann::json simulate_json(const RunParams& p, const RunResult& r);

}  // namespace jamscale::cli
