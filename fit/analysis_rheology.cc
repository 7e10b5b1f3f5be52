// Viscosity (Figs. eta_all, eta_L), omega in the jammed phase (Fig. omega) and
// the exponents at phi_J (Figs. yg, ygd; Eqs. (eq20)-(eq21)).
#include <algorithm>
#include <cmath>
#include <numeric>

#include "analysis_common.h"
#include "collapse.h"
#include "exponents.h"

namespace jamscale {

using namespace detail;

bool in_zero_shear_regime(double phi, double gdot, const AnalysisSettings& s) {
  const double Phi = std::abs(phi - s.phi_J);
  return Phi > 0 && gdot / std::pow(Phi, 0.5 * (s.delta + 4.0)) <= s.x_max;
}

namespace {

std::string regime_note(const AnalysisSettings& s) {
  return "zero-shear points: gdot/|Phi|^" + fmt(0.5 * (s.delta + 4)) + " <= " + fmt(s.x_max) + ", phi_J = " + fmt(s.phi_J, 6);
}

}  // namespace

Analysis viscosity_analysis(const Table& t, const AnalysisSettings& s) {
  Analysis a;
  a.kind = "viscosity";
  a.title = "Viscosity mu = S/gdot in the unjammed phase (Fig. eta_all)";
  const Column S = column(t, "S");
  AnalysisFigure f{"eta_all", "mu/gdot = S/gdot^2 against |Phi| = phi_J - phi in the unjammed phase, one curve per gdot; "
                              "filled guide: fitted exponent on the zero-shear points, dashed: the prediction |Phi|^-4",
                   "|Phi| = phi_J - phi", "mu / gdot = S / gdot^2"};
  std::vector<double> x, y, e;
  for (double g : rates(S)) {
    Curve c{rate_label(g)};
    for (std::size_t i = 0; i < S.size(); ++i) {
      if (S.gdot[i] != g || !(S.phi[i] < s.phi_J)) continue;
      const double Phi = s.phi_J - S.phi[i];
      c.x.push_back(Phi);
      c.y.push_back(S.value[i] / (g * g));
      c.err.push_back(S.err[i] / (g * g));
      if (in_zero_shear_regime(S.phi[i], g, s)) x.push_back(Phi), y.push_back(c.y.back()), e.push_back(c.err.back());
    }
    if (!c.x.empty()) f.curves.push_back(c);
  }
  // mu ~ gdot |Phi|^(y_phi (1 - 2/y_gamma)) = gdot |Phi|^-4 for every Delta.
  const ExponentPair mf = mean_field(Observable::S, s.delta);
  const double predicted = mf.a * (1.0 - 2.0 / mf.b);
  if (add_check(a, "mu/gdot ~ |Phi|^e, all rates, " + regime_note(s), x, y, e, predicted, "unjammed:scaling")) {
    const auto& c = a.checks.back();
    const FixedPowerLaw p = draw_fit_and_prediction(f, c, "|Phi|", x, y, e);
    a.findings.push_back("mu/gdot ~ |Phi|^" + pm(c.fit.exponent, c.fit.exponent_err) + " on " + std::to_string(c.fit.n) +
                         " zero-shear points against the predicted " + fmt(predicted) + " (" + fmt(c.z(), 2) +
                         " standard errors); chi2/dof of the prediction with its amplitude fitted: " + fmt(p.chi2_per_dof));
  }
  // How much the exponent owes to the cut: the same fit with x_max a third
  // and three times as large.
  for (double factor : {1.0 / 3.0, 3.0}) {
    AnalysisSettings t = s;
    t.x_max = s.x_max * factor;
    std::vector<double> tx, ty, te;
    for (std::size_t i = 0; i < S.size(); ++i)
      if (S.phi[i] < s.phi_J && in_zero_shear_regime(S.phi[i], S.gdot[i], t)) {
        const double g = S.gdot[i];
        tx.push_back(s.phi_J - S.phi[i]), ty.push_back(S.value[i] / (g * g)), te.push_back(S.err[i] / (g * g));
      }
    add_check(a, "mu/gdot ~ |Phi|^e, cut sensitivity, " + regime_note(t), tx, ty, te, predicted, "unjammed:scaling");
  }
  // The plateau: points outside the zero-shear regime lie below the line.
  std::size_t plateau = 0;
  for (std::size_t i = 0; i < S.size(); ++i)
    if (S.phi[i] < s.phi_J && !in_zero_shear_regime(S.phi[i], S.gdot[i], s)) ++plateau;
  if (plateau) a.findings.push_back(std::to_string(plateau) + " unjammed points lie in the critical regime (the plateau of Fig. eta_all) and are not fitted");
  a.figures.push_back(f);
  return a;
}

Analysis garcia_rojo_analysis(const Table& t, const AnalysisSettings& s) {
  Analysis a;
  a.kind = "garcia_rojo";
  a.title = "mu/sqrt(T): Garcia-Rojo's (phi_mu - phi)^-1 against the prediction (phi_J - phi)^-3 (Fig. eta_L)";
  const Column S = column(t, "S"), T = column(t, "T");
  if (S.size() == 0 || T.size() == 0) {
    a.skipped.push_back("the table has no S or T");
    return a;
  }
  const double g = *rates(S).begin();
  std::vector<double> phi, y, e;
  for (std::size_t i = 0; i < S.size(); ++i) {
    if (S.gdot[i] != g || !(S.phi[i] < s.phi_J)) continue;
    for (std::size_t j = 0; j < T.size(); ++j)
      if (T.phi[j] == S.phi[i] && T.gdot[j] == g) {
        // mu/sqrt(T) = S / (gdot sqrt(T)); S and T errors combined as if
        // independent (their covariance is not recorded).
        const double v = S.value[i] / (g * std::sqrt(T.value[j]));
        phi.push_back(S.phi[i]);
        y.push_back(v);
        e.push_back(v * std::hypot(S.err[i] / S.value[i], 0.5 * T.err[j] / T.value[j]));
      }
  }
  AnalysisFigure f{"eta_L", "mu/sqrt(T) against phi at gdot = " + fmt(g) + " (unjammed points); solid: Garcia-Rojo's c/(phi_mu - phi), "
                            "dashed: the prediction A (phi_J - phi)^-3",
                   "phi", "mu / sqrt(T)", false, true};
  f.curves.push_back({rate_label(g), phi, y, e});
  if (phi.size() < 3) {
    a.skipped.push_back("fewer than three unjammed points at gdot = " + fmt(g));
    a.figures.push_back(f);
    return a;
  }
  // Garcia-Rojo: sqrt(T)/mu = (phi_mu - phi)/c is a line in phi.
  std::vector<double> inv(y.size()), inv_e(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) inv[i] = 1.0 / y[i], inv_e[i] = e[i] / (y[i] * y[i]);
  const LineFit l = fit_line(phi, inv, inv_e);
  if (!(l.c1 < 0)) {  // sqrt(T)/mu must fall towards a divergence
    a.skipped.push_back("sqrt(T)/mu does not fall with phi at gdot = " + fmt(g) + ": no phi_mu to fit");
    a.figures.push_back(f);
    return a;
  }
  const double phi_mu = -l.c0 / l.c1, c = -1.0 / l.c1;
  const double k = l.inflation();
  const double var = (l.cov00 / (l.c1 * l.c1) - 2 * l.cov01 * l.c0 / std::pow(l.c1, 3) + l.cov11 * l.c0 * l.c0 / std::pow(l.c1, 4)) * k * k;
  const double aic_gr = l.chi2 + 2 * 2;
  // The prediction with phi_J fixed: amplitude only.
  std::vector<double> dphi(phi.size());
  for (std::size_t i = 0; i < phi.size(); ++i) dphi[i] = s.phi_J - phi[i];
  const FixedPowerLaw oh = fit_fixed_power_law(dphi, y, e, -3.0);
  const double aic_oh = oh.chi2_per_dof * static_cast<double>(oh.n - 1) + 2 * 1;
  f.guides.push_back({"Garcia-Rojo: phi_mu = " + fmt(phi_mu, 4), c, -1.0, phi_mu});
  f.guides.push_back({"prediction (phi_J - phi)^{-3}", oh.amplitude, -3.0, s.phi_J, true});
  a.figures.push_back(f);
  add_check(a, "mu/sqrt(T) ~ (phi_J - phi)^e at gdot = " + fmt(g) + ", phi_J = " + fmt(s.phi_J, 6), dphi, y, e, -3.0,
            "unjammed:scaling");
  a.values["phi_mu"] = phi_mu;
  a.values["phi_mu_err"] = std::sqrt(std::max(0.0, var));
  a.values["chi2_per_dof_garcia_rojo"] = l.chi2_per_dof();
  a.values["chi2_per_dof_prediction"] = oh.chi2_per_dof;
  a.findings.push_back("Garcia-Rojo fit: phi_mu = " + pm(phi_mu, std::sqrt(std::max(0.0, var))) + ", chi2/dof " +
                       fmt(l.chi2_per_dof()) + " (AIC " + fmt(aic_gr) + "); prediction (phi_J - phi)^-3: chi2/dof " +
                       fmt(oh.chi2_per_dof) + " (AIC " + fmt(aic_oh) + ")");
  const double d_aic = aic_gr - aic_oh;
  a.findings.push_back(std::abs(d_aic) < 10 ? "neither description is preferred (AIC within 10)"
                       : d_aic > 0           ? "the prediction (phi_J - phi)^-3 describes the data better (AIC lower by " + fmt(d_aic) + ")"
                                             : "Garcia-Rojo's form describes the data better (AIC lower by " + fmt(-d_aic) + ")");
  // Above phi_mu Garcia-Rojo's viscosity is infinite; a finite S/gdot there
  // contradicts it (the paper's argument).
  std::size_t beyond = 0;
  for (std::size_t i = 0; i < S.size(); ++i)
    if (S.gdot[i] == g && S.phi[i] > phi_mu) ++beyond;
  a.findings.push_back(std::to_string(beyond) + " points at gdot = " + fmt(g) + " lie above phi_mu with a finite viscosity" +
                       (beyond ? " (so mu does not diverge at phi_mu)" : ""));
  return a;
}

Analysis omega_analysis(const Table& t, const AnalysisSettings& s) {
  Analysis a;
  a.kind = "omega";
  a.title = "omega against Phi in the jammed phase (Fig. omega)";
  const Column w = column(t, "omega");
  AnalysisFigure f{"omega", "omega against Phi = phi - phi_J in the jammed phase, one curve per gdot; dashed: |Phi|^(Delta/2) "
                            "(Eqs. (jammed:scaling), (exponents)) through the zero-shear points",
                   "Phi = phi - phi_J", "omega"};
  const double predicted = mean_field(Observable::omega, s.delta).a;
  std::vector<double> x, y, e;
  for (double g : rates(w)) {
    Curve c{rate_label(g)};
    std::vector<double> cx, cy, ce;
    for (std::size_t i = 0; i < w.size(); ++i) {
      if (w.gdot[i] != g || !(w.phi[i] > s.phi_J)) continue;
      c.x.push_back(w.phi[i] - s.phi_J);
      c.y.push_back(w.value[i]);
      c.err.push_back(w.err[i]);
      if (in_zero_shear_regime(w.phi[i], g, s))
        cx.push_back(c.x.back()), cy.push_back(c.y.back()), ce.push_back(c.err.back());
    }
    if (c.x.empty()) continue;
    f.curves.push_back(c);
    // Per rate, all its jammed points: the approach to |Phi|^(Delta/2) as gdot falls.
    if (c.x.size() >= 2)
      add_check(a, "omega ~ Phi^e at " + rate_label(g) + ", all jammed points", c.x, c.y, c.err, predicted, "jammed:scaling");
    x.insert(x.end(), cx.begin(), cx.end());
    y.insert(y.end(), cy.begin(), cy.end());
    e.insert(e.end(), ce.begin(), ce.end());
  }
  if (add_check(a, "omega ~ Phi^e, all rates, " + regime_note(s), x, y, e, predicted, "jammed:scaling")) {
    const auto& c = a.checks.back();
    draw_fit_and_prediction(f, c, "Phi", x, y, e);
    a.findings.push_back("omega ~ Phi^" + pm(c.fit.exponent, c.fit.exponent_err) + " on the zero-shear jammed points against z_phi = " +
                         fmt(predicted) + " (" + fmt(c.z(), 2) + " standard errors)");
  }
  a.figures.push_back(f);
  return a;
}

Analysis critical_analysis(const Table& t, const AnalysisSettings& s) {
  Analysis a;
  a.kind = "critical";
  a.title = "Exponents at phi_J: X against gdot (Eq. (critical:scaling), Eqs. (eq20)-(eq21))";
  AnalysisFigure f{"critical", "", "shear rate gdot", "X(gdot, phi nearest phi_J)"};
  struct Obs {
    const char* column;
    Observable o;
    const char* exponent;
  };
  const Obs list[] = {{"S", Observable::S, "y_gamma"}, {"P", Observable::P, "yp_gamma"}, {"T", Observable::T, "x_gamma"},
                      {"omega", Observable::omega, "z_gamma"}};
  double phi_at = NAN;
  for (const auto& ob : list) {
    const Column c = column(t, ob.column);
    if (c.size() == 0) continue;
    CollapseData d{ob.o, c.phi, c.gdot, c.value, c.err};
    const LocalExponent le = local_exponent(d, s.phi_J);
    phi_at = le.phi;
    Curve cv{ob.column};
    for (std::size_t i = 0; i < c.size(); ++i)
      if (c.phi[i] == le.phi) cv.x.push_back(c.gdot[i]), cv.y.push_back(c.value[i]), cv.err.push_back(c.err[i]);
    f.curves.push_back(cv);
    const double predicted = mean_field(ob.o, s.delta).b;
    if (add_check(a, std::string(ob.exponent) + ": " + ob.column + " ~ gdot^e at phi = " + fmt(le.phi, 6), cv.x, cv.y, cv.err,
                  predicted, "critical:scaling")) {
      const auto& ck = a.checks.back();
      f.guides.push_back({std::string(ob.column) + " fit: gdot^{" + fmt(ck.fit.exponent) + "}", ck.fit.amplitude, ck.fit.exponent});
    }
    if (!le.values.empty()) {
      a.values[std::string(ob.exponent) + "_local"] = le.mean;
      a.values[std::string(ob.exponent) + "_local_2sd"] = le.two_sd;
    }
    if (!le.values.empty())
      a.findings.push_back(std::string(ob.exponent) + " from Eqs. (eq20)-(eq21) over " + std::to_string(le.values.size()) +
                           " rate pairs: " + fmt(le.mean, 4) + " +- " + fmt(le.two_sd, 2) +
                           (le.two_sd_propagated ? " (2 standard errors of the one pair, from its points' error bars); "
                                                 : " (2 sd, as the paper plots it); ") +
                           "mean-field " + fmt(predicted, 4));
  }
  if (const Column g0 = column(t, "g0"); g0.size() > 0) {
    std::vector<double> x, y, e;
    for (std::size_t i = 0; i < g0.size(); ++i)
      if (g0.phi[i] == phi_at) x.push_back(g0.gdot[i]), y.push_back(g0.value[i]), e.push_back(g0.err[i]);
    f.curves.push_back({"g0", x, y, e});
    add_check(a, "g0 ~ gdot^e at phi = " + fmt(phi_at, 6), x, y, e, -2.0 / (s.delta + 4.0), "g_0:critical");
  }
  f.caption = "S, P, T and omega (and g0) against gdot at phi = " + fmt(phi_at, 6) + ", the table's phi nearest phi_J = " +
              fmt(s.phi_J, 6) + ", with power-law fits";
  a.figures.push_back(f);
  return a;
}

}  // namespace jamscale
