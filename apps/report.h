// jamscale report DIR: report.md and a self-contained report.html with
// gnuplot figures (each beside its .gp script and .dat file), from the scan's
// table and the pipeline's analysis (DIR/analysis.json).
#pragma once

#include <string>

namespace jamscale::cli {

// Writes DIR/report/ (figures), DIR/report.md, DIR/report.html; returns the
// path of report.html. Throws InvalidValue when gnuplot is missing or the
// analysis is absent.
std::string write_report(const std::string& dir);

}  // namespace jamscale::cli
