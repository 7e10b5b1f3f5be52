// Sec. V (i): the same S data collapsed in Hatano's window and in the paper's
// (Figs. S_large, S_small, S_small_O); y_gamma against Delta (Figs. yg, ygd);
// the table of analyses by name.
#include <cmath>
#include <stdexcept>

#include "analysis_common.h"
#include "collapse.h"
#include "exponents.h"

namespace jamscale {

using namespace detail;

namespace {

struct Window {
  const char* name;
  double lo, hi;
};
// Hatano's range, 1e-4 <= gdot <= 1e-1, and the paper's, 5e-7 <= gdot <= 5e-5
// (with 2 % slack for rates written with fewer digits).
constexpr Window kLarge{"Hatano's window 1e-4 <= gdot <= 1e-1", 1e-4 * 0.98, 1e-1 * 1.02};
constexpr Window kSmall{"the paper's window 5e-7 <= gdot <= 5e-5", 5e-7 * 0.98, 5e-5 * 1.02};

AnalysisFigure collapse_figure(const std::string& name, const std::string& what, const CollapseData& d, const FitResult& r) {
  const ObservableFit& f = r.fits[0];
  const double a = f.params[0].value, b = f.params[1].value, phi_J = r.phi_J.value;
  AnalysisFigure fig{name, "S/|Phi|^y_phi against gdot/|Phi|^(y_phi/y_gamma) with " + what + " (y_phi = " + fmt(a) +
                               ", y_gamma = " + fmt(b) + ", phi_J fitted: " + pm(phi_J, r.phi_J.err) + "); chi2/dof " +
                               fmt(r.chi2_per_dof),
                     "gdot / |Phi|^{y_phi/y_gamma}", "S / |Phi|^{y_phi}"};
  fig.join = false;
  Curve jam{"jammed (phi > phi_J)"}, unj{"unjammed (phi < phi_J)"};
  for (std::size_t i : f.used) {
    const double Phi = d.phi[i] - phi_J;
    if (Phi == 0) continue;
    const double s = std::pow(std::abs(Phi), a);
    Curve& c = Phi > 0 ? jam : unj;
    c.x.push_back(d.gdot[i] / std::pow(std::abs(Phi), a / b));
    c.y.push_back(d.value[i] / s);
    c.err.push_back(d.err[i] / s);
  }
  fig.curves = {jam, unj};
  double A = 1, rs = 1;
  for (const auto& p : f.params) {
    if (p.name == "A") A = p.value;
    if (p.name == "rate_scale") rs = p.value;
  }
  fig.guides.push_back({"gdot^{y_gamma} (critical)", A * std::pow(rs, b), b});
  return fig;
}

}  // namespace

Analysis hatano_windows_analysis(const Table& t, const AnalysisSettings& s, int threads) {
  Analysis a;
  a.kind = "hatano_windows";
  a.title = "Hatano's window against the paper's (Sec. V (i), Figs. S_large, S_small, S_small_O)";
  const Column S = column(t, "S");
  const CollapseData d{Observable::S, S.phi, S.gdot, S.value, S.err};
  if (!hatano(Observable::S, s.delta)) {
    a.skipped.push_back("Hatano's exponents exist only for Delta = 1 and 3/2 (Delta = " + fmt(s.delta) + ")");
    return a;
  }
  const ExponentPair mf = mean_field(Observable::S, s.delta), ht = *hatano(Observable::S, s.delta);
  for (const Window* wp : {&kLarge, &kSmall}) {
    const Window& w = *wp;
    for (FitMode mode : {FitMode::hatano, FitMode::mean_field, FitMode::free}) {
      FitSpec spec;
      spec.mode = mode;
      spec.delta = s.delta;
      spec.gdot_min = w.lo;
      spec.gdot_max = w.hi;
      spec.bootstrap = s.bootstrap;
      spec.windows = false;
      spec.threads = threads;
      const std::string label = to_string(mode) + " exponents in " + w.name;
      try {
        const FitResult r = fit_collapse({d}, spec);
        const std::string key = std::string(&w == &kLarge ? "large" : "small") + "_" + to_string(mode);
        a.values["chi2_per_dof_" + key] = r.chi2_per_dof;
        a.values["phi_J_" + key] = r.phi_J.value;
        a.findings.push_back(label + ": phi_J = " + pm(r.phi_J.value, r.phi_J.err) + ", chi2/dof = " + fmt(r.chi2_per_dof) +
                             " on " + std::to_string(r.n_points) + " points");
        if (mode == FitMode::free) {
          const FitParam* yg = r.find("y_gamma");
          const FitParam* yp = r.find("y_phi");
          for (const auto* p : {yp, yg}) {
            if (!p || !p->identifiable) continue;
            ExponentCheck c;
            c.what = p->name + ", free fit in " + w.name + " (Hatano: " + fmt(p == yg ? ht.b : ht.a) + ")";
            c.fit.exponent = p->value;
            c.fit.exponent_err = p->err;
            c.fit.chi2_per_dof = r.chi2_per_dof;
            c.fit.n = r.n_points;
            c.predicted = p == yg ? mf.b : mf.a;
            c.equation = "exponents";
            a.checks.push_back(c);
          }
        } else if (mode == FitMode::hatano) {
          a.figures.push_back(collapse_figure(&w == &kLarge ? "S_large" : "S_small", "Hatano's exponents in " + std::string(w.name), d, r));
        } else if (&w == &kSmall) {
          a.figures.push_back(collapse_figure("S_small_O", "the mean-field exponents in " + std::string(w.name), d, r));
        }
      } catch (const FitError& e) {
        a.skipped.push_back(label + ": " + e.what());
      }
    }
  }
  for (const char* w : {"large", "small"}) {
    const auto h = a.values.find(std::string("chi2_per_dof_") + w + "_hatano");
    const auto m = a.values.find(std::string("chi2_per_dof_") + w + "_mean-field");
    if (h != a.values.end() && m != a.values.end())
      a.findings.push_back(std::string("in the ") + w + " window " +
                           (h->second < m->second ? "Hatano's exponents fit better" : "the mean-field exponents fit better") +
                           " (chi2/dof: Hatano " + fmt(h->second) + ", mean-field " + fmt(m->second) + ")");
  }
  return a;
}

Analysis delta_scan_analysis(const std::vector<DeltaPoint>& points) {
  Analysis a;
  a.kind = "delta_scan";
  a.title = "y_gamma and y'_gamma against Delta (Figs. yg, ygd)";
  AnalysisFigure yg{"yg", "y_gamma against Delta at phi_J: two-point values of Eq. (eq20) (error bar: twice the standard deviation, "
                          "as the paper) and power-law fits (one standard error); line: 2 Delta/(Delta+4), Eq. (exponents)",
                    "Delta", "y_gamma", false, false};
  AnalysisFigure ygd{"ygd", "y'_gamma against Delta at phi_J from P, Eq. (eq21); as Fig. yg", "Delta", "y'_gamma", false, false};
  Curve pred{"2 Delta/(Delta+4)"};
  for (int k = 0; k <= 60; ++k) {
    const double D = 0.25 + 2.5 * k / 60.0;
    pred.x.push_back(D), pred.y.push_back(2 * D / (D + 4));
  }
  for (auto* f : {&yg, &ygd}) {
    const char* name = f == &yg ? "y_gamma" : "yp_gamma";
    Curve local{"two-point, Eq. (" + std::string(f == &yg ? "eq20" : "eq21") + ")"}, fitted{"power-law fit"};
    for (const auto& p : points) {
      const auto m = p.critical.values.find(std::string(name) + "_local");
      if (m != p.critical.values.end())
        local.x.push_back(p.delta), local.y.push_back(m->second),
            local.err.push_back(std::max(1e-12, p.critical.values.at(std::string(name) + "_local_2sd")));
      for (const auto& c : p.critical.checks)
        if (c.what.rfind(std::string(name) + ":", 0) == 0) {
          fitted.x.push_back(p.delta * 1.01), fitted.y.push_back(c.fit.exponent), fitted.err.push_back(c.fit.exponent_err);
          ExponentCheck k = c;
          k.what = "Delta = " + fmt(p.delta) + ": " + c.what;
          a.checks.push_back(k);
        }
    }
    f->curves = {local, fitted, pred};
    a.figures.push_back(*f);
  }
  for (const auto& c : a.checks)
    a.findings.push_back(c.what + ": " + pm(c.fit.exponent, c.fit.exponent_err) + " against " + fmt(c.predicted, 4) + " (" +
                         fmt(c.z(), 2) + " standard errors)");
  return a;
}

const std::vector<std::string>& analysis_kinds() {
  static const std::vector<std::string> k{"viscosity", "garcia_rojo", "omega", "critical", "g0", "hatano_windows"};
  return k;
}

Analysis run_analysis(const std::string& kind, const Table& t, const AnalysisSettings& s, int threads) {
  if (!std::isfinite(s.phi_J)) throw std::invalid_argument("analysis " + kind + ": phi_J is not known");
  if (kind == "viscosity") return viscosity_analysis(t, s);
  if (kind == "garcia_rojo") return garcia_rojo_analysis(t, s);
  if (kind == "omega") return omega_analysis(t, s);
  if (kind == "critical") return critical_analysis(t, s);
  if (kind == "g0") return g0_analysis(t, s);
  if (kind == "hatano_windows") return hatano_windows_analysis(t, s, threads);
  throw std::invalid_argument("unknown analysis '" + kind + "'");
}

}  // namespace jamscale
