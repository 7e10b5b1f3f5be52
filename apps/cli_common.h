// What every subcommand shares: contact-law options, validation messages,
// provenance, atomic JSON output, number formatting and progress display.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <stdexcept>
#include <string>

#include "contact.h"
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

// The law's options; defaults LawParams' own.
struct LawOptions {
  static inline const LawParams defaults{};
  std::string law = to_string(defaults.law);
  std::string damping = to_string(defaults.damping);
  double delta = defaults.delta;
  double k = defaults.k;
  double eta = defaults.eta;
  double epsilon = defaults.epsilon;
};
void add_law_options(CLI::App& app, LawOptions& o);
LawParams validate_law(const LawOptions& o);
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
