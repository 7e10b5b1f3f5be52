// The report's part for the paper's analyses beyond the collapse
// (fit/analysis.h): JSON for DIR/analysis.json, and figures, tables of
// exponents and findings drawn from it.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "analysis.h"
#include "report_tools.h"

namespace jamscale::cli {

nlohmann::json analysis_json(const Analysis& a);
Analysis analysis_from_json(const nlohmann::json& j);  // what analysis_json wrote

struct AnalysesSection {
  std::string md, html;
  std::vector<Figure> figures;
};
// Draws every figure of every analysis into fig_dir (gnuplot; .gp and .dat
// beside each .png) and writes the text: per analysis its fitted exponents
// against the predictions, its findings and what it had to skip.
AnalysesSection render_analyses(const nlohmann::json& analyses, const std::string& fig_dir);

}  // namespace jamscale::cli
