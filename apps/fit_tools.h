// Pieces of fit and compare that the pipeline and the report share.
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "collapse.h"
#include "table.h"
#include "window_stability.h"

namespace jamscale::cli {

// The options of fit and compare, as the command line gives them.
struct FitOptions {
  std::string table;
  std::string observable = "S";
  std::string mode = "free";
  double delta = NAN;
  std::vector<std::string> fix;
  double gdot_min = 0, gdot_max = INFINITY, dphi_max = INFINITY;
  int bootstrap = 200;
  int knots = 0;
  std::string corrections = "auto";
  int search = 2;
  bool window_test = false;
  bool scan = false;
  bool shared_alpha = false;
  double relative_error = 0;
  std::string json;
  int threads = 0;
};

// The options checked (one-line InvalidValue naming the option) and turned into a FitSpec.
FitSpec make_spec(const FitOptions& o, double delta);
// --observable: T, S, P, omega, or all (joint fit).
std::vector<Observable> observables_of(const std::string& s);

// What `jamscale fit` computes and writes to --json, without the printing:
// the command and the Python module (jamscale.fit) share it, so that both
// give the same numbers. SOURCE names the table in messages and in the JSON.
struct FitRun {
  double delta = 1;
  FitSpec spec;
  std::vector<CollapseData> data;
  FitResult result;
  std::optional<WindowTest> window_test;
  std::vector<LocalExponent> local;  // one per data set, Eqs. (eq20)-(eq21)
  std::vector<WindowPoint> scan;     // with o.scan and one observable
  nlohmann::json json;
};
FitRun compute_fit(const FitOptions& o, const Table& t, const std::string& source);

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
