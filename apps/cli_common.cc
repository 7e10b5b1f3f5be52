#include "cli_common.h"

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <mutex>
#include <optional>
#include <sstream>

#include "atomic_file.h"
#include "params_check.h"
#include "version.h"

namespace jamscale::cli {

namespace {
// Set by main() once, by the Python module per call (while fits run on other threads).
std::mutex g_command_line_mutex;
std::string g_command_line;
}

void reject(const std::string& option, const std::string& value, const std::string& range) {
  throw InvalidValue(option + " " + value + ": accepted range " + range);
}

std::string printable(const std::string& s, bool keep_layout) {
  std::string out;
  for (const unsigned char c : s) {
    if ((c < 0x20 && !(keep_layout && (c == '\n' || c == '\t'))) || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

std::string str(double x) {
  std::ostringstream os;
  os << std::setprecision(10) << x;
  return os.str();
}

std::string option_of(const std::string& field) {
  std::string o = "--" + field;
  for (auto& c : o)
    if (c == '_') c = '-';
  return o;
}

namespace {

// T from the whole of TEXT, or nothing: std::from_chars reads decimal only
// (no base prefixes, no sign on unsigned types) and says when a value is out
// of T's range.
template <class T>
std::optional<T> whole(const std::string& text, std::errc* why) {
  T v{};
  const char* end = text.data() + text.size();
  const auto [at, ec] = std::from_chars(text.data(), end, v);
  *why = ec;
  if (ec != std::errc() || at != end) return std::nullopt;
  return v;
}

}  // namespace

void set_param(RunParams& p, const ParamField& f, const std::string& text) {
  const std::string option = option_of(f.name);
  std::errc why{};
  switch (f.kind) {
    case ParamField::Kind::text:
      if (!f.set_text(p, text)) reject(option, text, f.choices);
      return;
    case ParamField::Kind::number: {
      const auto v = whole<double>(text, &why);
      if (!v) reject(option, text, "a number");
      f.set_number(p, *v);
      return;
    }
    case ParamField::Kind::integer: {
      const std::string at_most = "at most " + std::to_string(f.hi);
      if (f.lo == 0 && !text.empty() && text[0] == '-')
        reject(option, text, "0 to " + std::to_string(f.hi) + " (a negative value would wrap around)");
      if (f.lo < 0) {
        const auto v = whole<std::int64_t>(text, &why);
        if (why == std::errc::result_out_of_range) reject(option, text, text[0] == '-' ? "at least " + std::to_string(f.lo) : at_most);
        if (!v) reject(option, text, "an integer");
        if (*v < f.lo) reject(option, text, "at least " + std::to_string(f.lo));
        if (*v > 0 && static_cast<std::uint64_t>(*v) > f.hi) reject(option, text, at_most);
        f.set_integer(p, *v);
      } else {
        const auto u = whole<std::uint64_t>(text, &why);
        if (why == std::errc::result_out_of_range) reject(option, text, at_most);
        if (!u) reject(option, text, "an integer");
        if (*u > f.hi) reject(option, text, at_most);
        // An unsigned member gets u's bits back through the int64 (modular).
        f.set_integer(p, static_cast<std::int64_t>(*u));
      }
      return;
    }
  }
}

void apply_params(RunParams& p, const GivenParams& given) {
  for (const ParamField& f : param_fields())
    if (const auto it = given.find(f.name); it != given.end()) set_param(p, f, it->second);
}

const RunParams& shown_defaults() {
  static const RunParams d = [] {
    RunParams p;
    p.gr_r_max = RunParams::gr_r_max_when_on;
    return p;
  }();
  return d;
}

void add_param_options(CLI::App& app, GivenParams& given, bool (*pick)(const ParamField&)) {
  for (const ParamField& f : param_fields()) {
    if (!pick(f)) continue;
    CLI::Option* o = app.add_option_function<std::string>(
        option_of(f.name), [&given, &f](const std::string& v) { given[f.name] = v; }, f.help);
    o->type_name(f.kind == ParamField::Kind::text ? "TEXT" : f.kind == ParamField::Kind::integer ? "INT" : "FLOAT");
    if (f.name == "dt") continue;
    const RunParams& d = shown_defaults();
    o->default_str(f.kind == ParamField::Kind::text      ? f.text(d)
                   : f.kind == ParamField::Kind::integer ? f.shown(d)
                                                         : str(f.number(d)));
  }
}

nlohmann::json law_json(const LawParams& law) {
  nlohmann::json j;
  j["law"] = to_string(law.law);
  j["damping"] = to_string(law.damping);
  j["eta"] = law.eta;
  if (law.law == ElasticLaw::power) {
    j["delta"] = law.delta;
    j["k"] = law.k;
  } else {
    j["delta"] = 1.0;  // the LJ law behaves as Delta = 1 near contact
    j["epsilon"] = law.epsilon;
  }
  return j;
}

void set_command_line(int argc, char** argv) {
  const std::lock_guard<std::mutex> lock(g_command_line_mutex);
  g_command_line.clear();
  for (int i = 0; i < argc; ++i) {
    if (i) g_command_line += ' ';
    g_command_line += argv[i];
  }
}

nlohmann::json provenance() {
  std::string command_line;
  {
    const std::lock_guard<std::mutex> lock(g_command_line_mutex);
    command_line = g_command_line;
  }
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  const std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return {{"program", "jamscale"},
          {"version", JAMSCALE_VERSION},
          {"git_commit", JAMSCALE_GIT_COMMIT},
          {"command_line", command_line},
          {"host", host},
          {"date", date}};
}

nlohmann::json to_json(const Estimate& e) {
  nlohmann::json j;
  j["value"] = e.value;
  j["err"] = e.err;
  if (!e.converged) j["converged"] = false;
  return j;
}

std::string plus_minus(const Estimate& e) {
  std::ostringstream os;
  os << std::setprecision(6) << e.value << " +- " << std::setprecision(2) << e.err;
  if (!e.converged) os << "  (error bar not converged: run longer)";
  return os.str();
}

void probe_writable(const std::string& option, const std::string& path) {
  if (path.empty()) return;
  const std::string tmp = temporary_name(path, "probe");
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) reject(option, path, "a path in a writable directory");
  std::fclose(f);
  std::remove(tmp.c_str());
}

void write_json_atomic(const std::string& path, const nlohmann::json& j) {
  try {
    write_file_atomically(path, j.dump(2) + "\n");
  } catch (const FileWriteError& e) {
    throw InvalidValue(std::string("--json ") + e.what());
  }
}

ProgressLine::ProgressLine(std::string label)
    : label_(std::move(label)), tty_(isatty(fileno(stderr))), t0_(std::chrono::steady_clock::now()) {}

void ProgressLine::update(double done, double total) {
  if (!tty_ || total <= 0) return;
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  const double frac = std::min(1.0, done / total);
  const double eta = frac > 0 ? sec * (1.0 - frac) / frac : 0.0;
  std::fprintf(stderr, "\r%s %.3g / %.3g (%3.0f%%)  elapsed %.0f s  ETA %.0f s   ", label_.c_str(), done,
               total, 100.0 * frac, sec, eta);
  std::fflush(stderr);
  shown_ = true;
}

void ProgressLine::finish() {
  if (shown_) std::fprintf(stderr, "\r%*s\r", 79, "");
  shown_ = false;
}

}  // namespace jamscale::cli
