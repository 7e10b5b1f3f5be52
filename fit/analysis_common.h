// Helpers shared by the analysis files (not part of the public interface).
#pragma once

#include <map>
#include <set>
#include <sstream>
#include <string>

#include "analysis.h"
#include "power_law.h"

namespace jamscale::detail {

inline std::string fmt(double x, int digits = 3) {
  std::ostringstream os;
  os.precision(digits);
  os << x;
  return os.str();
}

inline std::string pm(double v, double e) { return fmt(v, 4) + " +- " + fmt(e, 2); }

// One observable with its error column, row by row; rows with a non-finite
// or non-positive value or error are left out.
struct Column {
  std::vector<double> phi, gdot, value, err;
  std::size_t size() const { return phi.size(); }
};

inline Column column(const Table& t, const std::string& name) {
  Column c;
  if (!t.has(name) || !t.has(name + "_err")) return c;
  const auto &phi = t.column("phi"), &gdot = t.column("gdot"), &v = t.column(name), &e = t.column(name + "_err");
  for (std::size_t i = 0; i < t.rows(); ++i)
    if (std::isfinite(v[i]) && v[i] > 0 && std::isfinite(e[i]) && e[i] > 0) {
      c.phi.push_back(phi[i]);
      c.gdot.push_back(gdot[i]);
      c.value.push_back(v[i]);
      c.err.push_back(e[i]);
    }
  return c;
}

inline std::set<double> rates(const Column& c) { return {c.gdot.begin(), c.gdot.end()}; }

// Fits and records a check when there are at least two points with distinct x.
inline bool add_check(Analysis& a, const std::string& what, const std::vector<double>& x, const std::vector<double>& y,
                      const std::vector<double>& err, double predicted, const std::string& equation) {
  if (std::set<double>(x.begin(), x.end()).size() < 2) {
    a.skipped.push_back(what + ": fewer than two points in the regime");
    return false;
  }
  ExponentCheck c;
  c.what = what;
  c.fit = fit_power_law(x, y, err);
  c.predicted = predicted;
  c.equation = equation;
  a.checks.push_back(c);
  return true;
}

// The guides of a check that add_check has just recorded: the fitted power
// law (solid) and the predicted exponent with its amplitude fitted to the
// same points (dashed). var names the abscissa in the labels ("|Phi|").
inline FixedPowerLaw draw_fit_and_prediction(AnalysisFigure& f, const ExponentCheck& c, const std::string& var,
                                             const std::vector<double>& x, const std::vector<double>& y,
                                             const std::vector<double>& err) {
  f.guides.push_back({"fit: " + var + "^{" + fmt(c.fit.exponent) + "}", c.fit.amplitude, c.fit.exponent});
  const FixedPowerLaw p = fit_fixed_power_law(x, y, err, c.predicted);
  f.guides.push_back({"prediction " + var + "^{" + fmt(c.predicted) + "}", p.amplitude, c.predicted, 0, true});
  return p;
}

inline std::string rate_label(double gdot) { return "gdot = " + fmt(gdot, 3); }

}  // namespace jamscale::detail
