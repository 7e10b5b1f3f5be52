// The paper's analyses beyond the collapse (Sec. IV C-E, Sec. V (i)), as data
// for the report: each gives figures (curves with error bars and guide
// lines), fitted exponents beside the predicted ones, and one-line findings.
// The report draws every kind the same way; the numbers are made here.
#pragma once

#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "power_law.h"
#include "table.h"

namespace jamscale {

struct Curve {
  Curve(std::string l = {}, std::vector<double> x_ = {}, std::vector<double> y_ = {}, std::vector<double> e_ = {})
      : label(std::move(l)), x(std::move(x_)), y(std::move(y_)), err(std::move(e_)) {}
  std::string label;
  std::vector<double> x, y, err;  // err: one standard error of y (empty: drawn as a line)
};

// y = amplitude |x - x0|^exponent, drawn over the figure's range.
struct Guide {
  Guide(std::string l, double A, double e, double x0_ = 0, bool dash = false)
      : label(std::move(l)), amplitude(A), exponent(e), x0(x0_), dashed(dash) {}
  std::string label;
  double amplitude = 1, exponent = 0, x0 = 0;
  bool dashed = false;
};

struct AnalysisFigure {
  AnalysisFigure(std::string n, std::string c, std::string xl, std::string yl, bool lx = true, bool ly = true)
      : name(std::move(n)), caption(std::move(c)), xlabel(std::move(xl)), ylabel(std::move(yl)), logx(lx), logy(ly) {}
  std::string name, caption, xlabel, ylabel;
  bool logx = true, logy = true;
  bool join = true;  // join each curve's points (false: scattered points, as in a collapse)
  std::vector<Curve> curves;
  std::vector<Guide> guides;
};

// A fitted exponent beside its prediction.
struct ExponentCheck {
  std::string what;       // e.g. "mu/gdot ~ |Phi|^e, zero-shear unjammed points"
  PowerLawFit fit;
  double predicted = NAN;
  std::string equation;   // the paper's label of the prediction
  // Standard errors between fit and prediction.
  double z() const { return fit.exponent_err > 0 ? (fit.exponent - predicted) / fit.exponent_err : NAN; }
};

struct Analysis {
  std::string kind, title;
  std::vector<AnalysisFigure> figures;
  std::vector<ExponentCheck> checks;
  std::vector<std::string> findings;  // one line each
  std::vector<std::string> skipped;   // what the data could not give, and why
  std::map<std::string, double> values;  // named results (phi_mu, y_gamma_local, ...)
};

// Settings shared by the analyses (scene [analysis]).
struct AnalysisSettings {
  double phi_J = NAN;  // the reference phi_J (scene or fit)
  double delta = 1.0;  // contact exponent Delta
  // The zero-shear regime of Eqs. (unjammed:scaling) and (jammed:scaling):
  // points with gdot / |Phi|^((Delta+4)/2) <= x_max, the mean-field scaling
  // variable of Eq. (S:scale) with y_phi/y_gamma = (Delta+4)/2.
  double x_max = 3.0;
  int bootstrap = 20;  // replicas for the collapse fits of hatano_windows
};

bool in_zero_shear_regime(double phi, double gdot, const AnalysisSettings& s);

// Fig. eta_all: mu/gdot = S/gdot^2 against |Phi| in the unjammed phase, one
// curve per gdot; the exponent of the zero-shear points against -4
// (Eqs. (unjammed:scaling), (exponents)).
Analysis viscosity_analysis(const Table& t, const AnalysisSettings& s);

// Fig. eta_L: mu/sqrt(T) against phi at the table's smallest gdot, fitted by
// Garcia-Rojo's c/(phi_mu - phi) (phi_mu free) and by the prediction
// A (phi_J - phi)^-3; which describes the data better (AIC), and whether the
// viscosity stays finite beyond phi_mu.
Analysis garcia_rojo_analysis(const Table& t, const AnalysisSettings& s);

// Fig. omega: omega against Phi in the jammed phase, one curve per gdot; the
// exponent of the zero-shear points against z_phi = Delta/2, per gdot and pooled.
Analysis omega_analysis(const Table& t, const AnalysisSettings& s);

// At the phi nearest phi_J: X against gdot for S, P, T and omega (and g0 when
// recorded), the paper's two-point exponents, Eqs. (eq20)-(eq21) (mean and
// twice the standard deviation), and a power-law fit with its standard error,
// against Eq. (critical:scaling) with Eq. (exponents) (g0: Eq. (g_0:critical)).
Analysis critical_analysis(const Table& t, const AnalysisSettings& s);

// Figs. g0_ga, g0_phi_jammed, g0_phi_unjammed: the first peak g0 of g(r)
// against gdot and |Phi|, checked against Eqs. (g_0:unjammed)-(g_0:critical).
Analysis g0_analysis(const Table& t, const AnalysisSettings& s);

// Sec. V (i), Figs. S_large, S_small, S_small_O: S collapsed with Hatano's and
// with the mean-field exponents (phi_J fitted) in Hatano's window
// (gdot >= 1e-4) and in the paper's (5e-7 <= gdot <= 5e-5), and the free fit
// in each; chi2/dof says where each set of exponents holds.
Analysis hatano_windows_analysis(const Table& t, const AnalysisSettings& s, int threads);

// y_gamma and y'_gamma against Delta (Figs. yg, ygd) from one critical
// analysis per Delta.
struct DeltaPoint {
  double delta;
  Analysis critical;
};
Analysis delta_scan_analysis(const std::vector<DeltaPoint>& points);

// By name: viscosity, garcia_rojo, omega, critical, g0, hatano_windows.
Analysis run_analysis(const std::string& kind, const Table& t, const AnalysisSettings& s, int threads);
const std::vector<std::string>& analysis_kinds();

}  // namespace jamscale
