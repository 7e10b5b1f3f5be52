#include "cli_common.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <mutex>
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

void add_law_options(CLI::App& app, LawOptions& o) {
  app.add_option("--law", o.law,
                 "Elastic contact law: 'power' = k xi^Delta, Eq. (elastic:force); 'lj' = repulsive "
                 "Lennard-Jones cut at sigma_ij, Eq. (repLJ)")
      ->capture_default_str();
  app.add_option("--delta", o.delta, "Exponent Delta of the power law (> 0; 1 = linear spring, 1.5 = Hertz)")
      ->capture_default_str();
  app.add_option("--damping", o.damping,
                 "Dashpot: 'linear' f_vis = -eta v_n, Eq. (dis:lin); 'hertz' f_vis = -eta sqrt(xi) v_n, "
                 "Eq. (dis:her)")
      ->capture_default_str();
  app.add_option("--k", o.k, "Spring constant k of the power law (> 0; the unit of force, k = 1)")
      ->capture_default_str();
  app.add_option("--eta", o.eta,
                 "Viscous constant eta (>= 0); eta = 1 gives restitution e = 0.043 for the linear "
                 "model, eta = 0.018 gives e = 0.96")
      ->capture_default_str();
  app.add_option("--epsilon", o.epsilon, "Energy scale epsilon of the LJ law (> 0; the unit of energy)")
      ->capture_default_str();
}

LawParams validate_law(const LawOptions& o) {
  LawParams p;
  const auto law = parse_law(o.law);
  if (!law) reject("--law", o.law, "power or lj");
  p.law = *law;
  const auto damping = parse_damping(o.damping);
  if (!damping) reject("--damping", o.damping, "linear or hertz");
  p.damping = *damping;
  p.delta = o.delta;
  p.k = o.k;
  p.eta = o.eta;
  p.epsilon = o.epsilon;
  if (const auto e = check_law(p)) reject("--" + e->field, e->value, e->range);
  return p;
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
