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

// The command line's values. The numbers are the state point's own
// (RunParams, with its defaults), bound to the options as they are; the
// names (dispersion, law, damping) are parsed into it by validate_simulate.
// Two values differ from RunParams': dt, whose default is the law's
// (check_run_params fills it) until --dt is given, and the g(r) range of --structure,
// 5 sigma_0 (S(k) rings below k ~ 2 pi / r_max; a scene's [structure]
// defaults to 2.5, part of the scenes' identity), since RunParams' 0 means off.
struct SimulateOptions {
  RunParams p;
  std::string dispersion = to_string(p.dispersion);
  LawOptions law;
  bool dt_given = false;  // else the law's default
  std::string structure;  // g(r) and S(k) JSON; enables g(r)
  double gr_r_max = 5.0;
  std::string json;
  bool quiet = false;
};

// The command-line option of a RunParams field: gr_r_max -> --gr-r-max.
std::string option_of(const std::string& field);
// One-line InvalidValue naming the option (--phi, --n, ...) and the accepted range.
RunParams validate_simulate(const SimulateOptions& o);
nlohmann::json inputs_json(const RunParams& p);
// Everything simulate --json holds: inputs, provenance, T, S, P, omega, Z with errors, run facts.
nlohmann::json simulate_json(const RunParams& p, const RunResult& r);

}  // namespace jamscale::cli
