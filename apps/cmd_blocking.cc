// jamscale blocking FILE: mean and standard error of every column of a time
// series (the same blocking analysis and transient detection as simulate),
// for series written by other programs (bench/lammps/compare reads LAMMPS's).
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli_common.h"
#include "commands.h"
#include "statistics.h"

namespace jamscale::cli {

namespace {

struct BlockingOptions {
  std::string file;
  double skip = 0.0;
  bool detect = false;
  std::string json;
};

struct Columns {
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;
};

// Whitespace-separated numbers, one row per line; a first line starting with
// '#' names the columns.
Columns read_columns(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InvalidValue("FILE " + path + ": cannot be read");
  Columns c;
  std::string line;
  long row = 0;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::istringstream is(line);
    if (line[0] == '#') {
      if (row == 0 && c.names.empty()) {
        std::string w;
        is.get();
        while (is >> w) c.names.push_back(w);
      }
      continue;
    }
    std::vector<double> r;
    std::string w;
    while (is >> w) {
      try {
        std::size_t used = 0;
        r.push_back(std::stod(w, &used));
        if (used != w.size()) throw std::invalid_argument(w);
      } catch (const std::exception&) {
        throw InvalidValue("FILE " + path + ": line " + std::to_string(row + 1) + ": '" + w + "' is not a number");
      }
    }
    if (c.values.empty()) c.values.resize(r.size());
    if (r.size() != c.values.size())
      throw InvalidValue("FILE " + path + ": row " + std::to_string(row + 1) + " has " + std::to_string(r.size()) +
                         " columns, the first has " + std::to_string(c.values.size()));
    for (std::size_t k = 0; k < r.size(); ++k) c.values[k].push_back(r[k]);
    ++row;
  }
  if (row < 16) throw InvalidValue("FILE " + path + ": " + std::to_string(row) + " rows; need at least 16");
  while (c.names.size() < c.values.size()) c.names.push_back("col" + std::to_string(c.names.size() + 1));
  return c;
}

void run(const BlockingOptions& o) {
  if (!(o.skip >= 0.0 && o.skip < 1.0)) reject("--skip", str(o.skip), "0 <= skip < 1 (a fraction of the rows)");
  const Columns c = read_columns(o.file);
  const std::size_t rows = c.values[0].size();
  std::size_t first = static_cast<std::size_t>(o.skip * static_cast<double>(rows));
  if (o.detect)
    for (const auto& v : c.values) first = std::max(first, detect_transient(v, first));
  nlohmann::json j;
  j["command"] = "blocking";
  j["provenance"] = provenance();
  j["file"] = o.file;
  j["rows"] = rows;
  j["first_row_used"] = first;
  std::printf("%s: %zu rows, rows %zu.. used\n", o.file.c_str(), rows, first);
  for (std::size_t k = 0; k < c.values.size(); ++k) {
    const std::vector<double> tail(c.values[k].begin() + static_cast<long>(first), c.values[k].end());
    const Estimate e = blocking_mean(tail);
    std::printf("  %-12s %s%s\n", c.names[k].c_str(), plus_minus(e).c_str(),
                e.converged ? "" : "  (blocking did not converge: error bar is a lower bound)");
    j["columns"][c.names[k]] = to_json(e);
  }
  if (!o.json.empty()) write_json_atomic(o.json, j);
}

}  // namespace

void add_blocking(CLI::App& root) {
  auto o = std::make_shared<BlockingOptions>();
  CLI::App* sub = root.add_subcommand(
      "blocking",
      "Mean and standard error of each column of a time series file (blocking analysis with Jonsson's test,\n"
      "as simulate uses), e.g. for series from other programs. Rows: whitespace-separated numbers; a first\n"
      "line '# name name ...' names the columns.");
  sub->add_option("FILE", o->file, "The series, one row per sample, equally spaced in time")->required();
  sub->add_option("--skip", o->skip, "Fraction of the rows discarded as transient")->capture_default_str();
  sub->add_flag("--detect-transient", o->detect,
                "Also discard the transient found by maximising the effective sample size (as simulate does)");
  sub->add_option("--json", o->json, "Write the estimates to this JSON file");
  sub->callback([o] { run(*o); });
}

}  // namespace jamscale::cli
