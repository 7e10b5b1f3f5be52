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

struct SimulateOptions {
  int dim = 2;
  std::string dispersion = "poly";
  LawOptions law;
  double phi = 0.84;
  double gdot = 1e-3;
  int n = 500;
  double dt = 0.0;
  bool dt_given = false;  // else the law's default
  double strain = 10.0;
  double discard_strain = 1.0;
  double target_error = 0.0;
  std::string target_observable = "S";
  std::uint64_t seed = 1;
  int sample_every = 0;
  double skin = 0.3;
  int threads = 1;
  std::string structure;  // g(r) and S(k) JSON; enables g(r)
  double gr_r_max = 5.0, gr_dr = 0.01, gr_r_min = 0.0;
  int gr_every = 10;
  std::string json;
  bool quiet = false;
};

// One-line InvalidValue naming the option (--phi, --n, ...) and the accepted range.
RunParams validate_simulate(const SimulateOptions& o);
nlohmann::json inputs_json(const RunParams& p);
// Everything simulate --json holds: inputs, provenance, T, S, P, omega, Z with errors, run facts.
nlohmann::json simulate_json(const RunParams& p, const RunResult& r);

}  // namespace jamscale::cli
