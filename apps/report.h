// jamscale report DIR: report.md and a self-contained report.html with
// gnuplot figures (each beside its .gp script and .dat file), from the scan's
// table and the pipeline's analysis (DIR/analysis.json).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace jamscale::cli {

// Writes DIR/report/ (figures), DIR/report.md, DIR/report.html from the
// pipeline's analysis (as it wrote it to DIR/analysis.json); returns the
// path of report.html. Throws InvalidValue when gnuplot is missing.
std::string write_report(const std::string& dir, const nlohmann::json& analysis);
// The same from DIR/analysis.json (jamscale report DIR); InvalidValue when it
// is absent.
std::string write_report(const std::string& dir);

}  // namespace jamscale::cli
