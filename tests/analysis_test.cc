// The paper's analyses beyond the collapse (fit/analysis.h) on tables made
// from known laws: each must recover the exponent it was given, with error
// bars that cover it, and tell the laws apart where the paper does.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis.h"
#include "synthetic.h"
#include "power_law.h"
#include "scene.h"

namespace jamscale {
namespace {

// A table with columns phi, gdot and (name, name_err) for each law given.
struct Maker {
  std::vector<double> phi, gdot;
  std::map<std::string, std::vector<double>> cols;
  void add(double p, double g, const std::map<std::string, double>& values, double rel_err, std::mt19937_64* rng = nullptr) {
    phi.push_back(p), gdot.push_back(g);
    std::normal_distribution<double> n(0.0, 1.0);
    for (const auto& [k, v] : values) {
      cols[k].push_back(rng ? v * (1 + rel_err * n(*rng)) : v);
      cols[k + "_err"].push_back(rel_err * v);
    }
  }
  Table table() const {
    Table t;
    t.add_column("phi", phi);
    t.add_column("gdot", gdot);
    for (const auto& [k, v] : cols) t.add_column(k, v);
    return t;
  }
};

const ExponentCheck& check(const Analysis& a, const std::string& start) {
  for (const auto& c : a.checks)
    if (c.what.rfind(start, 0) == 0) return c;
  ADD_FAILURE() << "no check starting with " << start;
  static ExponentCheck none;
  return none;
}

TEST(Analysis, TheSceneAcceptsExactlyTheKindsThatExist) { EXPECT_EQ(scene_analysis_kinds(), analysis_kinds()); }

TEST(PowerLaw, ExactDataGiveTheExponentAndNoisyOnesCoverIt) {
  const std::vector<double> x{1, 2, 4, 8, 16};
  std::vector<double> y, e;
  for (double v : x) y.push_back(3.0 * std::pow(v, -1.5)), e.push_back(0.01 * y.back());
  const PowerLawFit f = fit_power_law(x, y, e);
  EXPECT_NEAR(f.exponent, -1.5, 1e-12);
  EXPECT_NEAR(f.amplitude, 3.0, 1e-12);
  EXPECT_NEAR(f.chi2_per_dof, 0.0, 1e-12);
  // 2000 noisy replicas with 5 % errors: the error bar covers the truth 68 % of the time.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  int inside = 0;
  const int reps = 2000;
  for (int r = 0; r < reps; ++r) {
    std::vector<double> yn, en;
    for (double v : x) {
      const double t = 3.0 * std::pow(v, -1.5);
      yn.push_back(t * std::exp(0.05 * n(rng))), en.push_back(0.05 * t);
    }
    const PowerLawFit g = fit_power_law(x, yn, en);
    // The inflation by sqrt(chi2/dof) when > 1 makes the bars a little wider
    // than the bare ones, never narrower.
    if (std::abs(g.exponent + 1.5) < g.exponent_err) ++inside;
  }
  EXPECT_GT(inside, 0.66 * reps);
  EXPECT_LT(inside, 0.85 * reps);
  EXPECT_THROW(fit_power_law({1.0}, {1.0}, {0.1}), std::invalid_argument);
  EXPECT_THROW(fit_power_law({1.0, 2.0}, {1.0, -1.0}, {0.1, 0.1}), std::invalid_argument);
}

TEST(Analysis, ViscosityRecoversMinusFourAndLeavesThePlateauOut) {
  // Unjammed S = gdot^2 |Phi|^-4 (Bagnold) in the zero-shear regime and
  // S = gdot^(2/5) (critical, Delta = 1) beyond it, the two meeting at the
  // crossover gdot = |Phi|^(5/2).
  AnalysisSettings s;
  s.phi_J = 0.84;
  s.delta = 1.0;
  s.x_max = 1.0;
  Maker m;
  for (double Phi : {0.004, 0.008, 0.016, 0.032})
    for (double g : {1e-7, 1e-6, 1e-5, 1e-4}) {
      const double x = g / std::pow(Phi, 2.5);
      const double S = x <= 1 ? g * g * std::pow(Phi, -4.0) : std::pow(g, 0.4);
      m.add(s.phi_J - Phi, g, {{"S", S}}, 0.02);
    }
  const Analysis a = viscosity_analysis(m.table(), s);
  const ExponentCheck& c = check(a, "mu/gdot");
  EXPECT_NEAR(c.fit.exponent, -4.0, 1e-9);
  EXPECT_DOUBLE_EQ(c.predicted, -4.0);
  std::size_t zero = 0;
  for (double Phi : {0.004, 0.008, 0.016, 0.032})
    for (double g : {1e-7, 1e-6, 1e-5, 1e-4}) zero += g / std::pow(Phi, 2.5) <= 1;
  EXPECT_EQ(c.fit.n, zero);
  ASSERT_EQ(a.figures.size(), 1u);
  EXPECT_EQ(a.figures[0].curves.size(), 4u);  // one per rate
}

TEST(Analysis, GarciaRojoFindsPhiMuOnItsOwnLawAndLosesToTheCubeOnOurs) {
  AnalysisSettings s;
  s.phi_J = 0.64;
  const double g = 5e-7;
  // mu/sqrt(T) = S/(gdot sqrt(T)); T = 1 makes it S/gdot.
  Maker gr, oh;
  std::mt19937_64 rng(3);
  for (double phi = 0.60; phi < 0.638; phi += 0.004) {
    gr.add(phi, g, {{"S", g * 0.01 / (0.632 - phi + 0.02)}, {"T", 1.0}}, 0.01, &rng);  // phi_mu = 0.652 > phi_J
    oh.add(phi, g, {{"S", g * 1e-6 * std::pow(s.phi_J - phi, -3.0)}, {"T", 1.0}}, 0.01, &rng);
  }
  const Analysis a = garcia_rojo_analysis(gr.table(), s);
  EXPECT_NEAR(a.values.at("phi_mu"), 0.652, 3 * a.values.at("phi_mu_err"));
  EXPECT_LT(a.values.at("chi2_per_dof_garcia_rojo"), a.values.at("chi2_per_dof_prediction"));
  const Analysis b = garcia_rojo_analysis(oh.table(), s);
  EXPECT_LT(b.values.at("chi2_per_dof_prediction"), b.values.at("chi2_per_dof_garcia_rojo"));
  EXPECT_NEAR(check(b, "mu/sqrt(T)").fit.exponent, -3.0, 4 * check(b, "mu/sqrt(T)").fit.exponent_err);
}

TEST(Analysis, OmegaInTheJammedPhaseGivesDeltaOverTwo) {
  AnalysisSettings s;
  s.phi_J = 0.84;
  s.delta = 1.5;
  Maker m;
  for (double Phi : {0.01, 0.02, 0.04, 0.08})
    for (double g : {5e-8, 5e-7}) m.add(s.phi_J + Phi, g, {{"omega", 0.3 * std::pow(Phi, 0.75)}}, 0.01);
  const Analysis a = omega_analysis(m.table(), s);
  const ExponentCheck& c = check(a, "omega ~ Phi^e, all rates");
  EXPECT_NEAR(c.fit.exponent, 0.75, 1e-9);
  EXPECT_DOUBLE_EQ(c.predicted, 0.75);
}

TEST(Analysis, CriticalGivesTheTwoPointExponentsOfEq20) {
  AnalysisSettings s;
  s.phi_J = 0.84285;
  s.delta = 2.0;
  Maker m;
  for (double g : {5e-7, 1.5e-6, 5e-6, 1.5e-5, 5e-5})
    m.add(0.84285, g, {{"S", std::pow(g, 2.0 / 3.0)}, {"P", 2 * std::pow(g, 0.6)}}, 0.02);
  m.add(0.80, 1e-6, {{"S", 1.0}, {"P", 1.0}}, 0.02);  // another phi, not used
  const Analysis a = critical_analysis(m.table(), s);
  EXPECT_NEAR(a.values.at("y_gamma_local"), 2.0 / 3.0, 1e-9);
  EXPECT_NEAR(a.values.at("yp_gamma_local"), 0.6, 1e-9);
  EXPECT_NEAR(a.values.at("y_gamma_local_2sd"), 0.0, 1e-9);
  EXPECT_NEAR(check(a, "y_gamma").fit.exponent, 2.0 / 3.0, 1e-9);
  EXPECT_NEAR(check(a, "y_gamma").predicted, 2.0 / 3.0, 1e-12);  // 2 Delta/(Delta+4)
  // Across Delta: the scan collects each Delta's values.
  const Analysis d = delta_scan_analysis({{2.0, a}, {0.5, a}});
  ASSERT_EQ(d.figures.size(), 2u);
  EXPECT_EQ(d.figures[0].curves[0].y.size(), 2u);
  EXPECT_EQ(d.checks.size(), 4u);  // y_gamma and yp_gamma for each
}

TEST(Analysis, G0FollowsEqsG0UnjammedJammedAndCritical) {
  // g0 = P^(-1/Delta) (Eq. (g0_P)) with P from the mean-field limits:
  // unjammed gdot^2 |Phi|^-4, jammed |Phi|^Delta, critical gdot^(2 Delta/(Delta+4)).
  AnalysisSettings s;
  s.phi_J = 0.639;
  s.delta = 1.0;
  s.x_max = 1.0;
  Maker m;
  for (double Phi : {-0.03, -0.02, -0.01, 0.0, 0.01, 0.02, 0.03})
    for (double g : {1e-7, 1e-6, 1e-5}) {
      const double a = std::abs(Phi);
      double P;
      if (Phi == 0 || g / std::pow(a, 2.5) > 1) P = std::pow(g, 0.4);
      else P = Phi < 0 ? g * g * std::pow(a, -4.0) : std::pow(a, 1.0);
      m.add(s.phi_J + Phi, g, {{"g0", std::pow(P, -1.0)}}, 0.01);
    }
  const Analysis a = g0_analysis(m.table(), s);
  EXPECT_NEAR(check(a, "g0 ~ gdot^e at phi = 0.639").fit.exponent, -0.4, 1e-9);
  EXPECT_NEAR(check(a, "g0 ~ |Phi|^e, jammed zero-shear points, all rates").fit.exponent, -1.0, 1e-9);
  EXPECT_EQ(check(a, "g0 ~ |Phi|^e, jammed zero-shear points, all rates").fit.n, 9u);
  for (const char* g : {"1e-07", "1e-06", "1e-05"}) {  // and rate by rate, 3 points each
    const ExponentCheck& c = check(a, std::string("g0 ~ |Phi|^e, jammed zero-shear points at gdot = ") + g);
    EXPECT_NEAR(c.fit.exponent, -1.0, 1e-9) << g;
    EXPECT_EQ(c.fit.n, 3u) << g;
  }
  EXPECT_NEAR(check(a, "g0 gdot^(2/Delta)").fit.exponent, 4.0, 1e-9);
  EXPECT_NEAR(check(a, "g0 gdot^(2/Delta)").predicted, 4.0, 1e-12);
  EXPECT_EQ(a.figures.size(), 3u);
  // Eqs. (g0_P) and (Z:app) on a table that obeys them with a Z that varies:
  // g0 = Z / P, h0 = P, so g0 ~ P^-1 fails where Z varies and g0 h0 ~ Z holds.
  Maker z;
  for (double P : {1e-7, 1e-6, 1e-5, 1e-4}) {
    const double Zc = 4.0 * std::pow(P / 1e-4, 0.2);
    z.add(0.62, P, {{"g0", Zc / P}, {"h0", P}, {"P", P}, {"Z", Zc}}, 0.01);
  }
  const Analysis za = g0_analysis(z.table(), s);
  EXPECT_NEAR(check(za, "g0 h0 ~ Z^e").fit.exponent, 1.0, 1e-9);
  EXPECT_NEAR(check(za, "g0 ~ P^e").fit.exponent, -0.8, 1e-9);
  EXPECT_NEAR(check(za, "g0 ~ P^e").predicted, -1.0, 1e-12);
  // No g0 column: said, not invented.
  Maker none;
  none.add(0.6, 1e-6, {{"S", 1.0}}, 0.01);
  EXPECT_TRUE(g0_analysis(none.table(), s).checks.empty());
  EXPECT_FALSE(g0_analysis(none.table(), s).skipped.empty());
}

TEST(Analysis, G0LeavesOutPeaksNarrowerThanFiveBinsAndNeedsAPhiAtPhiJ) {
  // As above, with h0 = P^(1/Delta) and bins of dr = 2e-8: where h0 < 5 dr the
  // bins cap g0 at about 1 / (5 dr), as a histogram does. Those points must be
  // left out (and said); the others still give the exact exponents.
  AnalysisSettings s;
  s.phi_J = 0.639;
  s.delta = 1.0;
  s.x_max = 1.0;
  const double dr = 2e-8;
  Maker m;
  int capped = 0;
  for (double Phi : {-0.03, -0.02, -0.01, 0.0, 0.01})
    for (double g : {1e-7, 1e-6, 1e-5}) {
      const double a = std::abs(Phi);
      double P;
      if (Phi == 0 || g / std::pow(a, 2.5) > 1) P = std::pow(g, 0.4);
      else P = Phi < 0 ? g * g * std::pow(a, -4.0) : a;
      const bool narrow = P < 5 * dr;
      capped += narrow;
      m.add(s.phi_J + Phi, g, {{"g0", narrow ? 1.0 / (5 * dr) : 1.0 / P}, {"h0", P}}, 0.01);
    }
  ASSERT_EQ(capped, 2);  // (Phi -0.03 and -0.02, gdot 1e-7)
  Table t = m.table();
  t.metadata.emplace_back("gr_dr", "2e-08");
  const Analysis a = g0_analysis(t, s);
  EXPECT_NEAR(check(a, "g0 gdot^(2/Delta)").fit.exponent, 4.0, 1e-9);
  EXPECT_NEAR(check(a, "g0 ~ gdot^e at phi = 0.609").fit.exponent, -2.0, 1e-9);
  EXPECT_EQ(check(a, "g0 ~ gdot^e at phi = 0.609").fit.n, 2u);
  bool said = false;
  for (const auto& k : a.skipped) said |= k.find("narrower than 5 bins") != std::string::npos && k.find("0.609") != std::string::npos;
  EXPECT_TRUE(said);
  // Without the bin width the capped points would be fitted: the same data
  // then miss 4 (which is why the filter exists).
  const Analysis blind = g0_analysis(m.table(), s);
  EXPECT_GT(std::abs(check(blind, "g0 gdot^(2/Delta)").fit.exponent - 4.0), 0.1);

  // No phi within 1e-3 of phi_J: no critical check, and said.
  AnalysisSettings off = s;
  off.phi_J = 0.6415;
  const Analysis c = g0_analysis(t, off);
  for (const auto& k : c.checks) EXPECT_EQ(k.what.find("nearest phi_J"), std::string::npos) << k.what;
  bool no_phi = false;
  for (const auto& k : c.skipped) no_phi |= k.find("no phi within") != std::string::npos;
  EXPECT_TRUE(no_phi);
}

TEST(Analysis, HatanoWindowsTellTheExponentSetsApart) {
  // S from a master curve with mean-field exponents, 2 % noise: in the
  // paper's window the mean-field exponents fit (chi2/dof about 1) and
  // Hatano's do worse; with Hatano's exponents as the truth, the reverse.
  AnalysisSettings s;
  s.phi_J = 0.84285;
  s.delta = 1.0;
  s.bootstrap = 0;  // chi2 is what is compared
  for (bool truth_mf : {true, false}) {
    synthetic::Truth t;
    if (!truth_mf) t.a = 1.2, t.b = 0.63;
    const CollapseData d = synthetic::make_table(t, 0.02, 0.02, 11, 0.80, 0.88, 0.01);
    Maker m;
    for (std::size_t i = 0; i < d.size(); ++i) {
      m.phi.push_back(d.phi[i]), m.gdot.push_back(d.gdot[i]);
      m.cols["S"].push_back(d.value[i]), m.cols["S_err"].push_back(d.err[i]);
    }
    const Analysis a = hatano_windows_analysis(m.table(), s, 1);
    const double mf = a.values.at("chi2_per_dof_small_mean-field"), ht = a.values.at("chi2_per_dof_small_hatano");
    if (truth_mf) {
      EXPECT_LT(mf, 2.0);
      EXPECT_GT(ht, mf);
    } else {
      EXPECT_LT(ht, 2.0);
      EXPECT_GT(mf, ht);
    }
    EXPECT_EQ(a.figures.size(), 3u);  // S_large, S_small, S_small_O
  }
}

}  // namespace
}  // namespace jamscale
