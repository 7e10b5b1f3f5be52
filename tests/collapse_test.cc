// Collapse fitting against synthetic tables with a known truth.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

#include "collapse.h"
#include "synthetic.h"
#include "table.h"

namespace jamscale {
namespace {

using synthetic::Truth;
using synthetic::make_table;

// The cross-check of the observables' phi_J is tested on its own below.
FitSpec quick() { return synthetic::covariance_only(); }
// For tests of what a correction to scaling is not about, on tables of
// exact scaling: the model choice tries no correction (it would try one at
// each knot count, the better half of these tests' time).
FitSpec quick_exact() {
  FitSpec s = quick();
  s.corrections = Corrections::off;
  return s;
}

TEST(Collapse, NoiseFreeTableGivesTheTruth) {
  const Truth t;  // S, mean-field Delta = 1: y_phi = 1, y_gamma = 2/5
  FitSpec s = quick();
  s.knots = 14;
  const FitResult r = fit_collapse({make_table(t, 0.0, 0.02, 1)}, s);
  EXPECT_NEAR(r.phi_J.value, t.phi_J, 1e-5);
  EXPECT_NEAR(r.find("y_phi")->value, t.a, 1e-4);
  EXPECT_NEAR(r.find("y_gamma")->value, t.b, 1e-4);
  EXPECT_TRUE(r.identifiable);
  EXPECT_LT(r.chi2_per_dof, 0.1);
}

TEST(Collapse, NoiseFreeTemperatureAndOmega) {
  for (Observable o : {Observable::T, Observable::omega, Observable::P}) {
    Truth t;
    t.obs = o;
    const ExponentPair mf = mean_field(o, 1.5);
    t.a = mf.a;
    t.b = mf.b;
    t.bagnold = 0.0;
    const FitResult r = fit_collapse({make_table(t, 0.0, 0.02, 1)}, quick());
    EXPECT_NEAR(r.phi_J.value, t.phi_J, 1e-5) << to_string(o);
    EXPECT_NEAR(r.fits[0].params[0].value, t.a, 1e-4) << to_string(o);
    EXPECT_NEAR(r.fits[0].params[1].value, t.b, 1e-4) << to_string(o);
    EXPECT_NEAR(r.fits[0].params[2].value, t.A, 1e-4 * t.A) << "A of " << to_string(o);
    EXPECT_NEAR(r.fits[0].params[3].value, t.r, 1e-4 * t.r) << "rate_scale of " << to_string(o);
  }
}

// The error machinery's calibration (bootstrap, windows) with the model held
// fixed (12 knots, no correction): model selection is tested on its own above
// and below, and fifty tables of it would take minutes.
TEST(Collapse, NoisyTablesAreWithinTwoSigmaNinetyPercentOfTheTime) {
  const Truth t;
  FitSpec s = quick();
  s.windows = true;
  s.knots = 12;
  s.corrections = Corrections::off;
  int ok_phi = 0, ok_a = 0, ok_b = 0;
  const int tables = 50;
  for (int k = 0; k < tables; ++k) {
    const FitResult r = fit_collapse({make_table(t, 0.02, 0.02, 100 + k)}, s);
    ok_phi += std::abs(r.phi_J.value - t.phi_J) <= 2 * r.phi_J.err;
    ok_a += std::abs(r.find("y_phi")->value - t.a) <= 2 * r.find("y_phi")->err;
    ok_b += std::abs(r.find("y_gamma")->value - t.b) <= 2 * r.find("y_gamma")->err;
  }
  EXPECT_GE(ok_phi, 45);
  EXPECT_GE(ok_a, 45);
  EXPECT_GE(ok_b, 45);
}

TEST(Collapse, OneSigmaCoversTheTruthAboutTwoThirdsOfTheTime) {
  // The suite's smaller version of the calibration benchmark
  // (bench/fit_calibration: >= 100 tables, 60-76 % required there).
  const Truth t;
  FitSpec s = quick();
  s.bootstrap = 40;
  s.windows = true;
  s.threads = 2;
  s.knots = 12;  // the model held fixed, as above
  s.corrections = Corrections::off;
  int covered = 0;
  const int tables = 40;
  for (int k = 0; k < tables; ++k) {
    const FitResult r = fit_collapse({make_table(t, 0.02, 0.02, 500 + k)}, s);
    covered += std::abs(r.phi_J.value - t.phi_J) <= r.phi_J.err;
  }
  const double frac = double(covered) / tables;
  EXPECT_GT(frac, 0.50);  // binomial 2.3 sigma around 0.68 for 40 tables
  EXPECT_LT(frac, 0.86);
}

// Exact scaling over three decades of gdot (1e-6 to 1e-3) with 0.4 % noise
// and honest 0.4 % error bars: a correct model gives chi2/dof near 1 (its
// spread for about 40 degrees of freedom is +- 0.22). Twelve fixed knots
// are too stiff for such precise data (chi2/dof 1.5 to 1.8); the knots
// chosen by AICc are not.
// The master curve's bootstrap band (drawn in the report's collapse figures):
// it holds the true curve, X / |Phi|^a = A (r x)^b H(+-(r x)^(-b/a)) at x =
// gdot / |Phi|^(a/b), and its width follows the data's error bars.
TEST(Collapse, TheMasterCurveBandHoldsTheTrueCurveAndNarrowsWithTheErrors) {
  const Truth t;
  auto truth = [&](double x, int branch) {
    const double rx = t.r * x;
    return t.A * std::pow(rx, t.b) * std::exp(true_log_H(t, branch * std::pow(rx, -t.b / t.a)));
  };
  auto mean_log_width = [&](double rel, unsigned seed, double* inside, double claimed = 0) {
    FitSpec s = quick();
    s.bootstrap = 60;
    s.threads = 2;
    const FitResult r = fit_collapse({make_table(t, rel, claimed > 0 ? claimed : rel, seed)}, s);
    const ObservableFit& f = r.fits[0];
    double width = 0, held = 0, n = 0;
    for (const auto& [band, branch] : {std::pair{&f.band_jammed, 1}, std::pair{&f.band_unjammed, -1}}) {
      EXPECT_GE(band->size(), 40u);
      for (const BandPoint& q : *band) {
        EXPECT_LE(q.lo, q.hi);
        const double y = truth(q.x, branch), half = 0.5 * std::log(q.hi / q.lo);
        // Within three half-widths (the 16-84 % band is one standard error each side). The band is the
        // bootstrap's, statistical only: one realisation's fit lies up to 2 of its errors from the truth
        // (seeds 1-7 of this test), and the band with it.
        held += std::abs(std::log(y) - 0.5 * std::log(q.hi * q.lo)) <= 3 * half + 1e-12;
        width += std::log(q.hi / q.lo);
        ++n;
      }
    }
    *inside = held / n;
    return width / n;
  };
  double inside_wide = 0, inside_narrow = 0;
  const double wide = mean_log_width(0.02, 3, &inside_wide), narrow = mean_log_width(0.005, 3, &inside_narrow);
  EXPECT_GT(inside_wide, 0.9);
  EXPECT_GT(inside_narrow, 0.9);
  EXPECT_GT(narrow, 0);
  // Four times smaller error bars: a band about four times narrower.
  EXPECT_NEAR(wide / narrow, 4.0, 1.5);
  // Error bars that claim half the scatter (chi2/dof about 4): the band is
  // scaled by sqrt(chi2/dof), as the bootstrap's errors are, so it keeps the
  // width the scatter gives (unscaled it would be half of it).
  double inside_claimed = 0;
  const double claimed = mean_log_width(0.02, 3, &inside_claimed, 0.01);
  EXPECT_NEAR(claimed / wide, 1.0, 0.3);
  EXPECT_GT(inside_claimed, 0.9);
}

TEST(Collapse, KnotsChosenByTheDataGiveChi2PerDofNearOne) {
  const Truth t;
  for (unsigned seed : {1u, 2u, 3u}) {
    const CollapseData d = make_table(t, 0.004, 0.004, seed);
    FitSpec fixed = quick();
    fixed.knots = 12;
    const FitResult stiff = fit_collapse({d}, fixed);
    const FitResult r = fit_collapse({d}, quick());
    EXPECT_NEAR(r.chi2_per_dof, 1.0, 0.3) << "seed " << seed << ", " << r.knots << " knots";
    EXPECT_GT(stiff.chi2_per_dof, 1.3) << "seed " << seed;
    EXPECT_GT(r.knots, 12);
    EXPECT_GE(r.knot_scan.size(), 6u);
    EXPECT_NEAR(r.phi_J.value, t.phi_J, 2 * r.phi_J.err);
    // On exact scaling the candidates that carry weight agree: the model
    // choice's spread (fit/model_choice.h) is there, but within the
    // statistical error (its weights, not a plain mean over all 20
    // candidates, some of them far off with 5 knots).
    EXPECT_GT(r.phi_J.err_model, 0.0) << "seed " << seed;
    EXPECT_LT(r.phi_J.err_model, r.phi_J.err_cov) << "seed " << seed;
    EXPECT_LT(r.find("y_gamma")->err_model, r.find("y_gamma")->err_cov) << "seed " << seed;
    EXPECT_NEAR(r.phi_J.err * r.phi_J.err,
                r.phi_J.err_cov * r.phi_J.err_cov + r.phi_J.err_sys * r.phi_J.err_sys +
                    r.phi_J.err_model * r.phi_J.err_model,
                1e-12 * r.phi_J.err * r.phi_J.err);
    // The fit with the correction starts from the one without (c = 0), so
    // its chi2 is never larger: its AICc exceeds the other's by at most the
    // two parameters' penalty (k = K + 3 for one observable: phi_J, a, b,
    // ln A, ln r and K - 2 spline values; AICc = chi2 + 2k + 2k(k+1)/(n-k-1)).
    const double n = static_cast<double>(d.size());
    auto penalty = [&](double k) { return 2 * k + 2 * k * (k + 1) / (n - k - 1); };
    for (const auto& k : r.knot_scan) {
      ASSERT_TRUE(std::isfinite(k.aicc_corrected)) << k.knots << " knots";
      EXPECT_LE(k.aicc_corrected, k.aicc + penalty(k.knots + 5) - penalty(k.knots + 3) + 1e-6) << k.knots << " knots";
    }
  }
}

TEST(Collapse, AWiderSearchNeverEndsAKnotCountInAPoorerOptimum) {
  // The decisive table's T in the seed's window, where the knot scan from the
  // multi-start's best optimum alone ends some counts in poorer minima: each
  // count keeps the best of its bases, so its AICc can only fall, and here
  // it does for some.
  const Table t = read_table(JAMSCALE_SOURCE_DIR "/data/tables/poly2d_delta1_n2000/table.csv");
  CollapseData d;
  d.observable = Observable::T;
  d.phi = t.column("phi"), d.gdot = t.column("gdot"), d.value = t.column("T"), d.err = t.column("T_err");
  FitSpec spec = quick();
  spec.gdot_min = 1e-6, spec.gdot_max = 5e-5;
  spec.corrections = Corrections::off;
  spec.search = 0;
  const FitResult narrow = fit_collapse({d}, spec);
  spec.search = 2;
  const FitResult wide = fit_collapse({d}, spec);
  ASSERT_EQ(narrow.knot_scan.size(), wide.knot_scan.size());
  int lower = 0;
  for (std::size_t i = 0; i < wide.knot_scan.size(); ++i) {
    EXPECT_LE(wide.knot_scan[i].aicc, narrow.knot_scan[i].aicc + 1e-6) << wide.knot_scan[i].knots << " knots";
    lower += wide.knot_scan[i].aicc < narrow.knot_scan[i].aicc - 0.1;
  }
  EXPECT_GE(lower, 1);
}

TEST(Collapse, ConvergesWhenPhiJIsFarFromTheMiddleOfTheData) {
  Truth t;
  t.phi_J = 0.82285;  // 0.02 below the middle of the phi range
  const FitResult r = fit_collapse({make_table(t, 0.0, 0.02, 1)}, quick());
  EXPECT_NEAR(r.phi_J.value, t.phi_J, 1e-4);
  EXPECT_NEAR(r.find("y_gamma")->value, t.b, 1e-3);
}

TEST(Collapse, MeanFieldDataPreferMeanFieldModeAndHatanoDataHatanoMode) {
  Truth mf;  // mean-field S exponents for Delta = 1
  const auto data_mf = make_table(mf, 0.02, 0.02, 11);
  FitSpec s = quick_exact();
  s.mode = FitMode::mean_field;
  const FitResult a = fit_collapse({data_mf}, s);
  s.mode = FitMode::hatano;
  const FitResult b = fit_collapse({data_mf}, s);
  EXPECT_GT(a.chi2_per_dof, 0.6);
  EXPECT_LT(a.chi2_per_dof, 1.5);
  EXPECT_GT(b.chi2_per_dof, 5.0);

  Truth ht;  // Hatano's S exponents for Delta = 1: y_phi = 1.2, y_gamma = 0.63
  ht.a = 1.2;
  ht.b = 0.63;
  const auto data_h = make_table(ht, 0.02, 0.02, 12);
  const FitResult c = fit_collapse({data_h}, s);
  s.mode = FitMode::mean_field;
  const FitResult d = fit_collapse({data_h}, s);
  EXPECT_GT(c.chi2_per_dof, 0.6);
  EXPECT_LT(c.chi2_per_dof, 1.5);
  EXPECT_GT(d.chi2_per_dof, 5.0);
}

TEST(Collapse, OneSidedDataLeavePhiJNotIdentifiable) {
  const Truth t;
  const FitResult r = fit_collapse({make_table(t, 0.01, 0.01, 3, 0.85, 0.88)}, quick());
  EXPECT_FALSE(r.phi_J.identifiable);
  EXPECT_FALSE(r.identifiable);
}

TEST(Collapse, TooFewPointsIsAClearError) {
  const Truth t;
  CollapseData d = make_table(t, 0.0, 0.02, 1);
  d.phi.resize(8), d.gdot.resize(8), d.value.resize(8), d.err.resize(8);
  try {
    fit_collapse({d}, quick());
    FAIL() << "no error";
  } catch (const FitError& e) {
    EXPECT_NE(std::string(e.what()).find("too few points"), std::string::npos) << e.what();
  }
}

TEST(Collapse, FixedParametersStayFixedAndJointFitSharesPhiJ) {
  const Truth t;
  FitSpec s = quick_exact();
  s.fixed["phi_J"] = 0.84285;
  const FitResult r = fit_collapse({make_table(t, 0.01, 0.01, 4)}, s);
  EXPECT_EQ(r.phi_J.value, 0.84285);
  EXPECT_TRUE(r.phi_J.fixed);
  Truth p = t;
  p.obs = Observable::P;
  p.A = 0.3;
  const FitResult j = fit_collapse({make_table(t, 0.01, 0.01, 5), make_table(p, 0.01, 0.01, 6)}, quick_exact());
  ASSERT_EQ(j.fits.size(), 2u);
  EXPECT_NEAR(j.phi_J.value, t.phi_J, 3 * j.phi_J.err);
  EXPECT_LT(j.phi_J.err, fit_collapse({make_table(t, 0.01, 0.01, 5)}, quick_exact()).phi_J.err);
}

// Two observables generated with phi_J 0.003 apart (S at 0.84135, P at
// 0.84435), each precise to about 5e-5: a joint fit must say that they
// disagree and widen its phi_J error to cover both; two that share phi_J
// are found to agree, their joint error not widened beyond the single ones.
// S at 0.84135 and P at 0.84435.
std::pair<Truth, Truth> s_and_p_apart() {
  Truth s, p;
  p.obs = Observable::P;
  p.A = 0.3;
  s.phi_J = 0.84135;
  p.phi_J = 0.84435;
  return {s, p};
}

TEST(Collapse, JointFitReportsTheTensionOfObservablesThatDisagreeOnPhiJ) {
  auto [s, p] = s_and_p_apart();
  FitSpec checked = quick();
  checked.consistency = true;
  const FitResult j = fit_collapse({make_table(s, 0.01, 0.01, 7), make_table(p, 0.01, 0.01, 8)}, checked);
  ASSERT_TRUE(j.consistency);
  const PhiJConsistency& c = *j.consistency;
  ASSERT_EQ(c.single.size(), 2u);
  EXPECT_NEAR(c.single[0].phi_J, s.phi_J, 3 * c.single[0].err);
  EXPECT_NEAR(c.single[1].phi_J, p.phi_J, 3 * c.single[1].err);
  EXPECT_TRUE(c.tension);
  EXPECT_GT(c.birge, 5.0);
  EXPECT_LT(c.err_before, 0.001);  // precise, not honest
  for (const auto& one : c.single) EXPECT_LE(std::abs(one.phi_J - j.phi_J.value), j.phi_J.err);
  EXPECT_GT(j.phi_J.err_tension, 0.0);
  bool said = false;
  for (const auto& n : j.notes) said = said || n.find("disagree on phi_J") != std::string::npos;
  EXPECT_TRUE(said);

  p.phi_J = s.phi_J;
  const FitResult k = fit_collapse({make_table(s, 0.01, 0.01, 7), make_table(p, 0.01, 0.01, 8)}, checked);
  ASSERT_TRUE(k.consistency);
  EXPECT_FALSE(k.consistency->tension);
  EXPECT_NEAR(k.phi_J.value, s.phi_J, 3 * k.phi_J.err);
  for (const auto& one : k.consistency->single) EXPECT_LE(k.phi_J.err, 1.5 * one.err);
}

// Three observables whose chi2 passes (p > 0.01) while two of them are more
// than 2 combined errors apart (the decisive table's seed window, 2026-12-17):
// the joint error bar still covers each, and the note names the pair.
TEST(Consistency, TwoObservablesApartAreCoveredWhenChi2Passes) {
  FitResult joint;
  joint.phi_J.value = 0.8421046;
  joint.phi_J.err = 0.0001225;
  const std::vector<PhiJConsistency::Single> single{
      {Observable::T, 0.842357, 0.000093}, {Observable::S, 0.841948, 0.000155}, {Observable::P, 0.842135, 0.000178}};
  const PhiJConsistency c = include_tension(joint, single);
  EXPECT_FALSE(c.tension);
  EXPECT_GT(c.p_value, 0.01);
  EXPECT_EQ(c.max_pair, "T-S");
  EXPECT_NEAR(c.max_pair_z, (0.842357 - 0.841948) / std::hypot(0.000093, 0.000155), 1e-9);
  for (const auto& one : single) EXPECT_LE(std::abs(one.phi_J - joint.phi_J.value), joint.phi_J.err * (1 + 1e-12));
  ASSERT_FALSE(joint.notes.empty());
  EXPECT_NE(joint.notes.back().find("T-S are 2.3 combined standard errors apart"), std::string::npos) << joint.notes.back();
  // Within 2 of each other: Birge's scaling only.
  FitResult close;
  close.phi_J.value = 0.8421;
  close.phi_J.err = 0.0001;
  const PhiJConsistency d =
      include_tension(close, {{Observable::T, 0.84215, 0.0001}, {Observable::S, 0.84205, 0.0001}});
  EXPECT_LT(d.max_pair_z, 2.0);
  EXPECT_NEAR(close.phi_J.err, 0.0001 * std::max(1.0, d.birge), 1e-15);
}

// The same two observables without the correction: the joint fit fails to
// determine phi_J (the two branches cannot share it), and it still says that
// the observables disagree, rather than nothing.
TEST(Collapse, AJointFitThatCannotDeterminePhiJStillSaysTheObservablesDisagree) {
  const auto [s, p] = s_and_p_apart();
  FitSpec checked = quick_exact();
  checked.consistency = true;
  const FitResult j = fit_collapse({make_table(s, 0.01, 0.01, 7), make_table(p, 0.01, 0.01, 8)}, checked);
  ASSERT_FALSE(j.phi_J.identifiable);  // what this test is about
  ASSERT_TRUE(j.consistency);
  EXPECT_TRUE(j.consistency->checked);
  EXPECT_TRUE(j.consistency->tension);
  EXPECT_FALSE(j.consistency->widened);
  EXPECT_EQ(j.phi_J.err_tension, 0.0);
  bool said = false;
  for (const auto& n : j.notes)
    said = said || (n.find("disagree on phi_J") != std::string::npos &&
                    n.find("the joint phi_J is not identifiable") != std::string::npos);
  EXPECT_TRUE(said);
}

// A table with a known correction to scaling, X (1 + c (r gdot)^w) with
// c = 3, w = 0.3 (a 13 % correction at the largest rate, 2 % at the
// smallest), 0.5 % noise. Without the correction the fit is biased (y_gamma
// and y_phi more than 3 sigma off, chi2/dof above 3); the default (auto)
// includes it and recovers phi_J and the exponents within 2 sigma. On exact
// scaling it adds nothing.
TEST(Collapse, CorrectionToScalingRemovesTheBiasItCauses) {
  Truth t;
  t.corr = 3.0;
  t.w = 0.3;
  for (unsigned seed : {1u}) {
    const CollapseData d = make_table(t, 0.005, 0.005, seed);
    FitSpec off = quick();
    off.corrections = Corrections::off;
    const FitResult biased = fit_collapse({d}, off);
    EXPECT_GT(biased.chi2_per_dof, 3.0) << seed;
    EXPECT_GT(std::abs(biased.find("y_gamma")->value - t.b), 3 * biased.find("y_gamma")->err) << seed;
    EXPECT_GT(std::abs(biased.find("y_phi")->value - t.a), 3 * biased.find("y_phi")->err) << seed;
    EXPECT_FALSE(biased.correction_exponent);

    // With the error parts the product uses (bootstrap, windows): the
    // correction is nearly degenerate with the exponents, and the covariance
    // alone is then too narrow (y_gamma 0.407 +- 0.0027 for seed 1).
    FitSpec full = quick();
    full.bootstrap = 40;
    full.windows = true;
    full.threads = 2;
    const FitResult r = fit_collapse({d}, full);
    ASSERT_TRUE(r.correction_exponent) << seed;
    EXPECT_LT(r.aicc_with_correction, r.aicc_without_correction - 2) << seed;
    EXPECT_LT(r.chi2_per_dof, 1.5) << seed;
    EXPECT_NEAR(r.phi_J.value, t.phi_J, 2 * r.phi_J.err) << seed;
    EXPECT_NEAR(r.find("y_gamma")->value, t.b, 2 * r.find("y_gamma")->err) << seed;
    EXPECT_NEAR(r.find("y_phi")->value, t.a, 2 * r.find("y_phi")->err) << seed;
    ASSERT_EQ(r.fits[0].params.size(), 5u);
    EXPECT_EQ(r.fits[0].params[4].name, "correction");
    EXPECT_GT(r.fits[0].params[4].value, 0.0);
    // The model the report draws includes the correction.
    const std::size_t i = d.size() - 1;
    EXPECT_NEAR(model_log_value(r, 0, d.phi[i], d.gdot[i]), std::log(d.value[i]), 4 * d.err[i] / d.value[i]);
  }
  Truth exact;
  const FitResult plain = fit_collapse({make_table(exact, 0.005, 0.005, 1)}, quick());
  EXPECT_FALSE(plain.correction_exponent);
  EXPECT_TRUE(std::isfinite(plain.aicc_with_correction));
}

// A correction stronger than the amplitude's bound allows (c = 150 in the
// truth's own rate scale, w = 0.3; the fit's |c| <= 50): the bounded optimum
// is biased far beyond its covariance errors (y_phi 2.2 against the truth's
// 1, y_gamma 0.88 against 0.4, chi2/dof about 1800). The refit with a wider
// bound moves them back, and its moves in the error bars make them cover the
// truth: wide, not falsely precise. Without those moves (kBoundRelaxation =
// 1) y_phi's error is 0.39 (the covariance's, scaled by sqrt(chi2/dof) = 42)
// and the truth 3 of them away; y_gamma's 0.15, the truth 3.2 away.
TEST(Collapse, AnAmplitudeAtItsBoundWidensTheErrorBarsToCoverWhatTheDataAllow) {
  Truth t;
  t.corr = 150.0;
  t.w = 0.3;
  const FitResult r = fit_collapse({make_table(t, 0.005, 0.005, 1)}, quick());
  ASSERT_TRUE(r.correction_exponent);
  ASSERT_EQ(r.fits[0].params[4].name, "correction");
  EXPECT_DOUBLE_EQ(std::abs(r.fits[0].params[4].value), 50.0);
  bool noted = false;
  for (const auto& note : r.notes) noted = noted || note.find("ran to its bound (|c| = 50): refitted") != std::string::npos;
  EXPECT_TRUE(noted);
  for (const char* name : {"y_phi", "y_gamma"}) {
    const FitParam* p = r.find(name);
    EXPECT_GT(p->err_sys, 2 * p->err_cov) << name << ": the move dominates the error";
  }
  EXPECT_NEAR(r.find("y_phi")->value, t.a, 2 * r.find("y_phi")->err);
  EXPECT_NEAR(r.find("y_gamma")->value, t.b, 2 * r.find("y_gamma")->err);
  EXPECT_NEAR(r.phi_J.value, t.phi_J, 2 * r.phi_J.err);
}

TEST(Collapse, JointFitWithASharedAlphaRecoversIt) {
  // Mean-field exponents share alpha = (Delta + 4)/2 = 2.5, Eq. (alpha).
  Truth s;  // S: y_phi = 1, y_gamma = 0.4
  Truth t = s;
  t.obs = Observable::T;
  t.a = 3.0;  // x_phi, x_gamma = 1.2 for Delta = 1
  t.b = 1.2;
  t.A = 20.0;
  FitSpec spec = quick();
  spec.shared_alpha = true;
  const FitResult r = fit_collapse({make_table(s, 0.01, 0.01, 21), make_table(t, 0.01, 0.01, 22)}, spec);
  ASSERT_TRUE(r.alpha.has_value());
  EXPECT_NEAR(r.alpha->value, 2.5, 3 * r.alpha->err);
  EXPECT_GT(r.alpha->err, 0.0);
  EXPECT_LT(r.alpha->err, 0.1);
  EXPECT_NEAR(r.find("y_phi")->value / r.find("y_gamma")->value, r.alpha->value, 1e-9);
  EXPECT_NEAR(r.find("x_phi")->value / r.find("x_gamma")->value, r.alpha->value, 1e-9);
  EXPECT_NEAR(r.find("y_gamma")->value, 0.4, 3 * r.find("y_gamma")->err);
  EXPECT_THROW(fit_collapse({make_table(s, 0.01, 0.01, 21)}, spec), FitError);  // one observable: nothing to share
}

// alpha is a parameter like the others: when the observables do not share it
// (S mean-field, a / b = 2.5; T with Hatano's x_phi = 2.5, x_gamma = 1.3,
// a / b = 1.92), the shared fit's alpha moves with the window, and that
// spread is in its error bar as in every exponent's (it used to carry the
// statistical error only).
TEST(Collapse, ASharedAlphaCarriesTheWindowsSpreadAsEveryParameterDoes) {
  Truth s;
  Truth t = s;
  t.obs = Observable::T;
  t.a = 2.5;
  t.b = 1.3;
  t.A = 20.0;
  FitSpec spec = quick();
  spec.shared_alpha = true;
  spec.windows = true;
  spec.knots = 10;
  const FitResult r = fit_collapse({make_table(s, 0.01, 0.01, 21), make_table(t, 0.01, 0.01, 22)}, spec);
  ASSERT_TRUE(r.alpha.has_value());
  const FitParam& al = *r.alpha;
  // The windows' spread of a shared alpha the data do not share exceeds its
  // statistical error (0.058 against 0.035 here).
  EXPECT_GT(al.err_sys, al.err_cov);
  EXPECT_NEAR(al.err, std::sqrt(al.err_cov * al.err_cov + al.err_sys * al.err_sys + al.err_model * al.err_model),
              1e-12 * al.err);
  // The same windows move the exponents whose ratio it is.
  EXPECT_GT(r.find("y_gamma")->err_sys, 0.0);
}

TEST(LocalExponents, PaperPairsOnAPowerLaw) {
  // At phi_J, S = c gdot^0.4 exactly: every pair gives 0.4, spread 0.
  CollapseData d;
  for (double g : {5e-7, 1.5e-6, 5e-6, 1.5e-5, 5e-5})
    for (double phi : {0.84, 0.845}) {
      d.phi.push_back(phi), d.gdot.push_back(g), d.value.push_back(2.0 * std::pow(g, 0.4)), d.err.push_back(0.01);
    }
  const LocalExponent le = local_exponent(d, 0.8429);
  EXPECT_EQ(le.phi, 0.845);
  EXPECT_EQ(le.values.size(), 6u);
  EXPECT_NEAR(le.mean, 0.4, 1e-12);
  EXPECT_NEAR(le.two_sd, 0.0, 1e-12);
  EXPECT_FALSE(le.two_sd_propagated);
}

TEST(LocalExponents, OtherRatesUseNeighboursAndOnePairGetsAPropagatedError) {
  // Rates 1.58e-6 ... 5e-5 (gdot_log, per_decade = 2) match only one of the
  // paper's pairs (5e-6, 5e-5): the table's neighbouring pairs are used.
  CollapseData d;
  for (double g : {1.5811e-6, 5e-6, 1.5811e-5, 5e-5})
    d.phi.push_back(0.8429), d.gdot.push_back(g), d.value.push_back(2.0 * std::pow(g, 0.4)), d.err.push_back(0.02 * 2.0 * std::pow(g, 0.4));
  const LocalExponent le = local_exponent(d, 0.8429);
  EXPECT_EQ(le.values.size(), 3u);
  EXPECT_NEAR(le.mean, 0.4, 1e-12);
  EXPECT_FALSE(le.two_sd_propagated);
  // Each pair's own error: sqrt(0.02^2 + 0.02^2) / ln(gdot_2 / gdot_1), half a decade apart.
  ASSERT_EQ(le.errors.size(), 3u);
  for (double e : le.errors) EXPECT_NEAR(e, std::sqrt(2.0) * 0.02 / (0.5 * std::log(10.0)), 1e-3);
  // Two rates only: one pair, whose spread would be 0; its error is
  // propagated, 2 sqrt(0.02^2 + 0.02^2) / ln 10 for a decade with 2 % errors.
  CollapseData two;
  for (double g : {1e-5, 1e-4})
    two.phi.push_back(0.8429), two.gdot.push_back(g), two.value.push_back(std::pow(g, 0.4)), two.err.push_back(0.02 * std::pow(g, 0.4));
  const LocalExponent one = local_exponent(two, 0.8429);
  ASSERT_EQ(one.values.size(), 1u);
  EXPECT_TRUE(one.two_sd_propagated);
  EXPECT_NEAR(one.two_sd, 2.0 * std::sqrt(2.0) * 0.02 / std::log(10.0), 1e-12);
}

// --- the command line on bad tables -----------------------------------------

std::string run_fit(const std::string& csv_text, const std::string& extra = "") {
  const std::string dir = ::testing::TempDir() + "/fit_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  static int n = 0;
  const std::string path = dir + "/t" + std::to_string(++n) + ".csv", out = path + ".out";
  std::ofstream(path) << csv_text;
  const int rc = std::system((std::string(JAMSCALE_BINARY) + " fit " + path + " " + extra + " >" + out + " 2>&1").c_str());
  std::ifstream in(out);
  std::string s((std::istreambuf_iterator<char>(in)), {});
  return std::to_string(WEXITSTATUS(rc)) + ":" + s;
}

TEST(FitCli, BadTablesGetOneLineNamingTheProblemAndTheRow) {
  auto one_line = [](const std::string& s) { return std::count(s.begin(), s.end(), '\n') == 1; };
  std::string r = run_fit("phi,gdot,S\n0.8,1e-3,1e-4\n");
  EXPECT_EQ(r.substr(0, 2), "2:") << r;
  EXPECT_NE(r.find("S_err"), std::string::npos) << r;
  EXPECT_TRUE(one_line(r)) << r;
  r = run_fit("phi,gdot,S,S_err\n0.8,1e-3,1e-4,1e-6\n0.81,1e-3,nan,1e-6\n");
  EXPECT_NE(r.find("row 2"), std::string::npos) << r;
  EXPECT_NE(r.find("not finite"), std::string::npos) << r;
  r = run_fit("phi,gdot,S,S_err\n0.8,1e-3,1e-4,1e-6\n0.81,1e-3,-2e-4,1e-6\n");
  EXPECT_NE(r.find("row 2"), std::string::npos) << r;
  EXPECT_NE(r.find("must be > 0"), std::string::npos) << r;
  r = run_fit("");
  EXPECT_NE(r.find("empty table"), std::string::npos) << r;
  r = run_fit("phi,S,S_err\n0.8,1e-4,1e-6\n");
  EXPECT_NE(r.find("no column 'gdot'"), std::string::npos) << r;
  r = run_fit("phi,gdot,S,S_err\n0.8,1e-3,abc,1e-6\n");
  EXPECT_NE(r.find("line 2"), std::string::npos) << r;
  EXPECT_TRUE(one_line(r)) << r;
}

TEST(FitCli, TheShippedTablesGivePhiJWithAnErrorBar) {
  for (const char* name : {"poly2d_delta1_n1000", "poly2d_hertz_n1000"}) {
    // The folder stands for its table: build/jamscale fit data/tables/NAME.
    const std::string table = std::string(JAMSCALE_SOURCE_DIR "/data/tables/") + name;
    if (!std::filesystem::exists(table + "/table.h5")) {
      ADD_FAILURE() << "missing shipped table " << table;
      continue;
    }
    const std::string json = ::testing::TempDir() + "/shipped_" + name + std::to_string(getpid()) + ".json";
    const int rc = std::system((std::string(JAMSCALE_BINARY) + " fit " + table + " --bootstrap 20 --threads 2 --json " +
                                json + " >/dev/null 2>&1").c_str());
    ASSERT_EQ(WEXITSTATUS(rc), 0) << name;
    std::ifstream in(json);
    const std::string j((std::istreambuf_iterator<char>(in)), {});
    // phi_J with an error bar, inside the tables' phi range [0.826, 0.856].
    const auto at = j.find("\"phi_J\"");
    ASSERT_NE(at, std::string::npos) << name;
    const auto v = j.find("\"value\":", at);
    const double phi_J = std::stod(j.substr(v + 8));
    EXPECT_GT(phi_J, 0.826) << name;
    EXPECT_LT(phi_J, 0.856) << name;
    const auto e = j.find("\"err\":", at);
    EXPECT_GT(std::stod(j.substr(e + 6)), 0.0) << name;
  }
}

TEST(FitCli, FitsASyntheticCsvAndWritesTheDocumentedJson) {
  const Truth t;
  const CollapseData d = make_table(t, 0.01, 0.01, 9);
  std::string csv = "# synthetic\nphi,gdot,S,S_err,extra\n";
  for (std::size_t i = 0; i < d.size(); ++i) {
    char line[200];
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,7\n", d.phi[i], d.gdot[i], d.value[i], d.err[i]);
    csv += line;
  }
  const std::string json = ::testing::TempDir() + "/fit_" + std::to_string(getpid()) + ".json";
  const std::string r = run_fit(csv, "--bootstrap 20 --threads 2 --json " + json);
  ASSERT_EQ(r.substr(0, 2), "0:") << r;
  std::ifstream in(json);
  const std::string j((std::istreambuf_iterator<char>(in)), {});
  for (const char* k : {"\"phi_J\"", "\"y_phi\"", "\"y_gamma\"", "\"A\"", "\"rate_scale\"", "\"err_cov\"", "\"err_boot\"",
                        "\"err_sys\"", "\"chi2_per_dof\"", "\"aic\"", "\"identifiable\"", "\"predictions\"", "\"z_mean_field\"",
                        "\"z_hatano\"", "\"n_points\"", "\"n_params\"", "\"notes\""})
    EXPECT_NE(j.find(k), std::string::npos) << k;
  EXPECT_NE(r.find("phi_J      = 0.842"), std::string::npos) << r;
}

}  // namespace
}  // namespace jamscale

