// The first peak g0 of g(r) against gdot and Phi (Figs. g0_ga, g0_phi_jammed,
// g0_phi_unjammed; Eqs. (g_0:unjammed)-(g_0:critical)).
#include <cmath>
#include <cstdlib>
#include <map>

#include "analysis_common.h"

namespace jamscale {

using namespace detail;

namespace {

// A peak narrower than a few bins is averaged over by its bin: its g0 is the
// bins', biased low, not the system's. Points whose half-height width h0 is
// below kMinBinsPerPeak bins (table metadata gr_dr) are left out, and said so.
constexpr double kMinBinsPerPeak = 5.0;

Column resolved_g0(const Table& t, Analysis& a) {
  Column all = column(t, "g0");
  double dr = 0.0;
  for (const auto& [k, v] : t.metadata)
    if (k == "gr_dr") dr = std::atof(v.c_str());
  if (!(dr > 0.0) || !t.has("h0")) return all;
  std::map<std::pair<double, double>, double> h0;  // (phi, gdot) -> h0
  for (std::size_t i = 0; i < t.rows(); ++i) h0[{t.column("phi")[i], t.column("gdot")[i]}] = t.column("h0")[i];
  Column kept;
  std::string left;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const double w = h0[{all.phi[i], all.gdot[i]}];
    if (w >= kMinBinsPerPeak * dr) {
      kept.phi.push_back(all.phi[i]), kept.gdot.push_back(all.gdot[i]);
      kept.value.push_back(all.value[i]), kept.err.push_back(all.err[i]);
    } else {
      left += (left.empty() ? "" : ", ") + std::string("(phi ") + fmt(all.phi[i], 5) + ", gdot " + fmt(all.gdot[i], 3) + ")";
    }
  }
  if (!left.empty())
    a.skipped.push_back("points whose first peak is narrower than " + fmt(kMinBinsPerPeak) + " bins (h0 < " +
                        fmt(kMinBinsPerPeak * dr, 2) + ", g0 biased low by the bins; finer structure.dr resolves them): " + left);
  return kept;
}

}  // namespace

Analysis g0_analysis(const Table& t, const AnalysisSettings& s) {
  Analysis a;
  a.kind = "g0";
  a.title = "First peak g0 of g(r) (Figs. g0_ga, g0_phi_jammed, g0_phi_unjammed)";
  const Column g0 = resolved_g0(t, a);
  if (g0.size() == 0) {
    a.skipped.push_back(t.has("g0") ? "no point with a resolved first peak"
                                    : "the table has no g0 column (give the scene a [structure] table to record g(r))");
    return a;
  }
  const double D = s.delta;
  // Fig. g0_ga: g0 against gdot per phi.
  AnalysisFigure ga{"g0_ga", "g0 against gdot, one curve per phi; solid: gdot^(-2/(Delta+4)) at phi_J (Eq. (g_0:critical)), "
                             "dashed: gdot^(-2/Delta) (Eq. (g_0:unjammed))",
                    "shear rate gdot", "g0"};
  double phi_c = g0.phi[0];
  for (double p : g0.phi)
    if (std::abs(p - s.phi_J) < std::abs(phi_c - s.phi_J)) phi_c = p;
  // Eq. (g_0:critical) holds at phi_J; a grid without a phi that close (about
  // the error bar of a fitted phi_J) has no critical line to test.
  constexpr double kAtPhiJ = 1e-3;
  if (std::abs(phi_c - s.phi_J) > kAtPhiJ)
    a.skipped.push_back("g0 ~ gdot^e at phi_J (Eq. (g_0:critical)): no phi within " + fmt(kAtPhiJ) + " of phi_J = " +
                        fmt(s.phi_J, 6) + " (nearest " + fmt(phi_c, 6) + ")");
  std::set<double> phis(g0.phi.begin(), g0.phi.end());
  for (double p : phis) {
    Curve c{"phi = " + fmt(p, 5)};
    std::vector<double> zx, zy, ze;  // zero-shear points of an unjammed phi
    for (std::size_t i = 0; i < g0.size(); ++i) {
      if (g0.phi[i] != p) continue;
      c.x.push_back(g0.gdot[i]), c.y.push_back(g0.value[i]), c.err.push_back(g0.err[i]);
      if (p < s.phi_J && in_zero_shear_regime(p, g0.gdot[i], s))
        zx.push_back(g0.gdot[i]), zy.push_back(g0.value[i]), ze.push_back(g0.err[i]);
    }
    ga.curves.push_back(c);
    const bool critical = p == phi_c && std::abs(phi_c - s.phi_J) <= kAtPhiJ;
    if (critical && add_check(a, "g0 ~ gdot^e at phi = " + fmt(p, 6) + " (nearest phi_J)", c.x, c.y, c.err,
                              -2.0 / (D + 4.0), "g_0:critical")) {
      ga.guides.push_back({"gdot^{" + fmt(-2.0 / (D + 4.0)) + "}", fit_fixed_power_law(c.x, c.y, c.err, -2.0 / (D + 4.0)).amplitude,
                           -2.0 / (D + 4.0)});
    }
    if (p < s.phi_J && zx.size() >= 2 &&
        add_check(a, "g0 ~ gdot^e at phi = " + fmt(p, 6) + ", zero-shear points", zx, zy, ze, -2.0 / D, "g_0:unjammed"))
      ga.guides.push_back({"gdot^{" + fmt(-2.0 / D) + "} (phi = " + fmt(p, 5) + ")", fit_fixed_power_law(zx, zy, ze, -2.0 / D).amplitude,
                           -2.0 / D, 0, true});
  }
  a.figures.push_back(ga);

  // Figs. g0_phi_jammed and g0_phi_unjammed: against |Phi| per gdot.
  AnalysisFigure jam{"g0_phi_jammed", "g0 against Phi in the jammed phase, one curve per gdot; dashed: |Phi|^-1 (Eq. (g_0:jammed))",
                     "Phi = phi - phi_J", "g0"};
  AnalysisFigure unj{"g0_phi_unjammed", "g0 gdot^(2/Delta) against |Phi| in the unjammed phase, one curve per gdot; dashed: "
                                        "|Phi|^(4/Delta) (Eq. (g_0:unjammed))",
                     "|Phi| = phi_J - phi", "g0 gdot^{2/Delta}"};
  std::vector<double> jx, jy, je, ux, uy, ue;
  for (double g : rates(g0)) {
    Curve cj{rate_label(g)}, cu{rate_label(g)};
    std::vector<double> rx, ry, re;  // this rate's jammed zero-shear points
    const double scale = std::pow(g, 2.0 / D);
    for (std::size_t i = 0; i < g0.size(); ++i) {
      if (g0.gdot[i] != g) continue;
      const double Phi = g0.phi[i] - s.phi_J;
      const bool zero = in_zero_shear_regime(g0.phi[i], g, s);
      if (Phi > 0) {
        cj.x.push_back(Phi), cj.y.push_back(g0.value[i]), cj.err.push_back(g0.err[i]);
        if (zero) {
          jx.push_back(Phi), jy.push_back(g0.value[i]), je.push_back(g0.err[i]);
          rx.push_back(Phi), ry.push_back(g0.value[i]), re.push_back(g0.err[i]);
        }
      } else if (Phi < 0) {
        cu.x.push_back(-Phi), cu.y.push_back(g0.value[i] * scale), cu.err.push_back(g0.err[i] * scale);
        if (zero) ux.push_back(-Phi), uy.push_back(cu.y.back()), ue.push_back(cu.err.back());
      }
    }
    // Per rate too: Eq. (g_0:jammed) is the limit gdot -> 0, which the
    // exponents of successive rates approach (or not).
    if (rx.size() >= 3)
      add_check(a, "g0 ~ |Phi|^e, jammed zero-shear points at gdot = " + fmt(g), rx, ry, re, -1.0, "g_0:jammed");
    if (!cj.x.empty()) jam.curves.push_back(cj);
    if (!cu.x.empty()) unj.curves.push_back(cu);
  }
  if (add_check(a, "g0 ~ |Phi|^e, jammed zero-shear points, all rates", jx, jy, je, -1.0, "g_0:jammed"))
    draw_fit_and_prediction(jam, a.checks.back(), "|Phi|", jx, jy, je);
  if (add_check(a, "g0 gdot^(2/Delta) ~ |Phi|^e, unjammed zero-shear points, all rates", ux, uy, ue, 4.0 / D, "g_0:unjammed"))
    draw_fit_and_prediction(unj, a.checks.back(), "|Phi|", ux, uy, ue);
  if (!jam.curves.empty()) a.figures.push_back(jam);
  if (!unj.curves.empty()) a.figures.push_back(unj);

  // The two steps from g(r) to Eqs. (g_0:unjammed)-(g_0:critical): Eq. (Z:app)
  // g0 h0 ~ Z, and Eq. (g0_P) g0 ~ P^(-1/Delta), which follows from it only
  // where Z is constant (Eq. (g_h), Z = 2D near point J). Testing both tells
  // which step fails when the laws in gdot and Phi do not hold.
  const Column P = column(t, "P"), Z = column(t, "Z"), h0 = column(t, "h0");
  auto index = [](const Column& c) {
    std::map<std::pair<double, double>, std::size_t> m;
    for (std::size_t i = 0; i < c.size(); ++i) m[{c.phi[i], c.gdot[i]}] = i;
    return m;
  };
  const auto iP = index(P), iZ = index(Z), ih = index(h0);
  std::vector<double> px, py, pe, zx, zy, ze;
  for (std::size_t i = 0; i < g0.size(); ++i) {
    const std::pair<double, double> key{g0.phi[i], g0.gdot[i]};
    const double rel = g0.err[i] / g0.value[i];
    if (const auto p = iP.find(key); p != iP.end())
      px.push_back(P.value[p->second]), py.push_back(g0.value[i]), pe.push_back(g0.err[i]);
    const auto z = iZ.find(key), h = ih.find(key);
    if (z != iZ.end() && h != ih.end()) {
      const double hv = h0.value[h->second], hr = h0.err[h->second] / hv;
      zx.push_back(Z.value[z->second]), zy.push_back(g0.value[i] * hv), ze.push_back(g0.value[i] * hv * std::hypot(rel, hr));
    }
  }
  add_check(a, "g0 ~ P^e, all points with a resolved peak", px, py, pe, -1.0 / D, "g0_P");
  add_check(a, "g0 h0 ~ Z^e, all points with a resolved peak", zx, zy, ze, 1.0, "Z:app");
  for (const auto& c : a.checks)
    a.findings.push_back(c.what + ": e = " + pm(c.fit.exponent, c.fit.exponent_err) + " against " + fmt(c.predicted) + " (Eq. (" +
                         c.equation + "), " + fmt(c.z(), 2) + " standard errors)");
  return a;
}

}  // namespace jamscale
