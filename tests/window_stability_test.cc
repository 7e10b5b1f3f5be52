// The window test (fit/window_stability.h): on a table with a correction to
// scaling, a fit without it drifts as the window of rates moves and is
// flagged, and its error bars take the spread; with the correction, or on
// exact scaling, the parameters stay put.
#include <gtest/gtest.h>

#include <cmath>

#include "synthetic.h"
#include "window_stability.h"

namespace jamscale {
namespace {

using synthetic::make_table;
using synthetic::Truth;

FitSpec covariance_only(Corrections c) {
  FitSpec s = synthetic::covariance_only();
  s.corrections = c;
  return s;
}

// Four rates leave no narrower window of at least four: the test is not
// made, and it says so instead of calling the parameters stable.
TEST(WindowStability, AWindowOfFourRatesIsUntestedNotStable) {
  const CollapseData d = make_table(Truth{}, 0.005, 0.005, 1);
  FitSpec s = covariance_only(Corrections::off);
  s.gdot_max = 3.5e-5;  // of the half decades from 1e-6: 1e-6, 3.2e-6, 1e-5, 3.2e-5
  FitResult r = fit_collapse({d}, s);
  const WindowTest wt = window_test({d}, s, r);
  EXPECT_FALSE(wt.tested());
  EXPECT_FALSE(wt.stable);
  EXPECT_TRUE(wt.shifts.empty());
  include_window_spread(r, wt);
  EXPECT_NE(r.notes.back().find("stability untested"), std::string::npos) << r.notes.back();
}

TEST(WindowStability, AMissingCorrectionDriftsAcrossWindowsAndWidensTheErrors) {
  Truth t;
  t.corr = 3.0;
  t.w = 0.3;
  const CollapseData d = make_table(t, 0.005, 0.005, 1);
  const FitSpec off = covariance_only(Corrections::off);
  FitResult biased = fit_collapse({d}, off);
  const double err_before = biased.find("y_gamma")->err;
  const WindowTest wt = window_test({d}, off, biased);
  ASSERT_GE(wt.windows.size(), 6u);  // 7 rates: 3 windows on each side
  EXPECT_FALSE(wt.stable);
  include_window_spread(biased, wt);
  const FitParam* yg = biased.find("y_gamma");
  EXPECT_GT(yg->err, 1.5 * err_before);
  EXPECT_GT(yg->err_window, 0.0);
  // The widened error bar now reaches the truth the biased fit missed.
  EXPECT_LT(std::abs(yg->value - t.b), 2.5 * yg->err);

  Truth exact;
  const CollapseData e = make_table(exact, 0.005, 0.005, 1);
  const FitResult plain = fit_collapse({e}, off);
  const WindowTest ok = window_test({e}, off, plain);
  EXPECT_TRUE(ok.stable);
  for (const auto& sh : ok.shifts) EXPECT_LE(sh.shift, 3.0) << sh.name;
}

}  // namespace
}  // namespace jamscale
