// The Houdayer-Hartmann baseline (fit/quality_collapse.h): the quality
// function on data whose collapse is known exactly, and the Nelder-Mead fit
// on synthetic tables with a known truth.
#include <gtest/gtest.h>

#include <cmath>

#include "synthetic.h"
#include "quality_collapse.h"

namespace jamscale {
namespace {

// Two curves (gdot 1 and e) of points on one straight line in the scaled
// variables: the local lines reproduce every bracketed point, S = 0.
TEST(Quality, PointsOnOneLineGiveZero) {
  CollapseData d;
  const double phi_J = 0.5, a = 1.0, b = 0.5;
  for (const double g : {1.0, std::exp(1.0)})
    for (int k = 0; k < 6; ++k) {
      const double phi = 0.3 + 0.07 * k + (g > 1.0 ? 0.03 : 0.0);
      const double x = (phi - phi_J) * std::pow(g, -b / a);
      const double y = 0.2 + 2.0 * x;  // ln X - b ln gdot
      d.phi.push_back(phi);
      d.gdot.push_back(g);
      d.value.push_back(std::exp(y + b * std::log(g)));
      d.err.push_back(0.01 * d.value.back());
    }
  std::size_t used = 0;
  EXPECT_NEAR(quality_function(d, phi_J, a, b, &used), 0.0, 1e-18);
  EXPECT_GE(used, 8u);  // the points inside the other curve's range
  EXPECT_GT(quality_function(d, phi_J + 0.05, a, b), 1.0);
}

// On a dense phi grid (step 0.001) the local lines interpolate the master
// curve well; on the paper's step of 0.01 the straight lines across the wide
// gaps of the slow curves are off by more than the errors (the benchmark
// charts show what that does to the fit).
TEST(Quality, TruthScoresNearOneAndAWrongPhiJMuchWorse) {
  synthetic::Truth t;
  const CollapseData d = synthetic::make_table(t, 0.02, 0.02, 3, 0.80, 0.88, 0.001);
  const double at_truth = quality_function(d, t.phi_J, t.a, t.b);
  // Noise of 2 % with error bars of 2 %: (y - Y)^2 / (dy^2 + dY^2) averages
  // to about 1 (somewhat less: dY includes the neighbours' noise).
  EXPECT_GT(at_truth, 0.3);
  EXPECT_LT(at_truth, 2.0);
  EXPECT_GT(quality_function(d, t.phi_J + 0.01, t.a, t.b), 5.0 * at_truth);
}

TEST(Quality, NelderMeadFindsTheTruthFromTheMeanFieldStart) {
  synthetic::Truth t;
  const CollapseData d = synthetic::make_table(t, 0.02, 0.02, 5, 0.80, 0.88, 0.001);
  QualitySpec spec;
  spec.phi_J0 = 0.84;
  spec.a0 = 1.0;  // mean-field y_phi for S, Delta = 1
  spec.b0 = 1.0 / 3.0;
  const QualityFit r = fit_quality(d, spec);
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.phi_J, t.phi_J, 0.002);
  EXPECT_NEAR(r.b, t.b, 0.05);
  EXPECT_GT(r.err_phi_J, 0.0);
  EXPECT_LT(r.S_min, quality_function(d, t.phi_J, t.a, t.b) + 1e-12);
}

}  // namespace
}  // namespace jamscale
