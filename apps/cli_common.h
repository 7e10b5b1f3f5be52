// What every subcommand shares: the state point's options (from the
// parameter schema), validation messages, provenance, atomic JSON output,
// number formatting and progress display.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <map>
#include <stdexcept>
#include <string>

#include "contact.h"
#include "params_schema.h"
#include "run.h"
#include "statistics.h"

namespace jamscale::cli {

// A value outside its accepted range: printed as one line, exit status 2.
struct InvalidValue : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// "--phi 1.5: accepted range 0 < phi < 1"
[[noreturn]] void reject(const std::string& option, const std::string& value, const std::string& range);
std::string str(double x);

// Text quoted from input files (a CSV field, a scene value) with its control
// bytes, terminal escapes included, shown as \xNN; newlines and tabs kept
// where KEEP_LAYOUT.
std::string printable(const std::string& s, bool keep_layout = false);

// The command-line option of a RunParams field: gr_r_max -> --gr-r-max.
std::string option_of(const std::string& field);
// Sets the field F of P from TEXT as the command line spells it (the Python
// module passes its arguments so too). Refused in reject's words, naming the
// option: a name F does not accept, a text that is not a number (an
// integer, decimal), an integer F's member cannot hold (a negative seed
// would wrap). Numbers are read correctly rounded (std::from_chars), so a
// Python float arrives as itself. Ranges are check_run_params'
// (params_check.h).
void set_param(RunParams& p, const ParamField& f, const std::string& text);
// The options given, by field name, as typed. apply_params sets them in the
// schema's order once the command line is parsed: --help then wins over a
// bad value, and the command line and Python name the same bad value first.
using GivenParams = std::map<std::string, std::string>;
void apply_params(RunParams& p, const GivenParams& given);
// The default a user is told: RunParams{}'s, with g(r)'s range where g(r) is
// taken (RunParams::gr_r_max_when_on).
const RunParams& shown_defaults();
// One option per schema field that PICK takes (params_schema.h), recorded in
// GIVEN, with the schema's help and shown_defaults()' value (dt's depends on
// the law, and its help says so).
void add_param_options(CLI::App& app, GivenParams& given, bool (*pick)(const ParamField&));
nlohmann::json law_json(const LawParams& law);

// The command line, set once by main().
void set_command_line(int argc, char** argv);
nlohmann::json provenance();

nlohmann::json to_json(const Estimate& e);
// "1.2345(67)e-03"-free plain form: "1.2345e-03 +- 6.7e-06"
std::string plus_minus(const Estimate& e);

// Fails (one line naming OPTION) unless a file can be written at PATH: run
// before the work whose result goes there. An empty PATH passes.
void probe_writable(const std::string& option, const std::string& path);

// Writes to PATH.tmp.PID, then renames: a reader never sees half a file.
void write_json_atomic(const std::string& path, const nlohmann::json& j);

// Progress with ETA on a terminal (stderr); silent otherwise.
class ProgressLine {
 public:
  explicit ProgressLine(std::string label);
  void update(double done, double total);
  void finish();

 private:
  std::string label_;
  bool tty_;
  std::chrono::steady_clock::time_point t0_;
  bool shown_ = false;
};

}  // namespace jamscale::cli
