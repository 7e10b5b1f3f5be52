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

// The command line's values, before they are checked into RunParams. The
// defaults are RunParams' own (one table of them), but for two: dt, 0 until
// given (then the law's default, params_check.h), and the g(r) range of
// --structure, 5 sigma_0 (S(k) rings below k ~ 2 pi / r_max; a scene's
// [structure] defaults to 2.5, part of the scenes' identity).
struct SimulateOptions {
  static inline const RunParams defaults{};
  int dim = defaults.dim;
  std::string dispersion = to_string(defaults.dispersion);
  LawOptions law;
  double phi = defaults.phi;
  double gdot = defaults.gdot;
  int n = defaults.n;
  double dt = 0.0;
  bool dt_given = false;  // else the law's default
  double strain = defaults.strain;
  double discard_strain = defaults.discard_strain;
  double target_error = defaults.target_error;
  std::string target_observable = defaults.target_observable;
  std::uint64_t seed = defaults.seed;
  int sample_every = defaults.sample_every;
  double skin = defaults.skin;
  int threads = defaults.threads;
  std::string structure;  // g(r) and S(k) JSON; enables g(r)
  double gr_r_max = 5.0, gr_dr = defaults.gr_dr, gr_r_min = defaults.gr_r_min;
  int gr_every = defaults.gr_every;
  std::string json;
  bool quiet = false;
};

// One-line InvalidValue naming the option (--phi, --n, ...) and the accepted range.
RunParams validate_simulate(const SimulateOptions& o);
nlohmann::json inputs_json(const RunParams& p);
// Everything simulate --json holds: inputs, provenance, T, S, P, omega, Z with errors, run facts.
nlohmann::json simulate_json(const RunParams& p, const RunResult& r);

}  // namespace jamscale::cli
