// Pieces of fit and compare that the pipeline and the report share.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "collapse.h"
#include "table.h"
#include "window_stability.h"

namespace jamscale::cli {

Table load_table(const std::string& path);  // errors as one line
// One observable's columns, checked row by row (finite, positive, error bars).
CollapseData load_observable(const Table& t, const std::string& path, Observable obs, double relative_error);
double table_delta(const Table& t, double given);  // given, else the table's metadata, else 1
nlohmann::json param_json(const FitParam& p);
nlohmann::json predictions(const FitResult& r, double delta);
nlohmann::json result_json(const FitResult& r, double delta);
nlohmann::json window_test_json(const WindowTest& t);
// Mean-field against Hatano by AIC (a difference of 10 decides).
std::string compare_verdict(double aic_mf, double aic_h, double chi_mf, double chi_h);

}  // namespace jamscale::cli
