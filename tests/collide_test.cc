// The restitution coefficient: the paper's mapping eta -> e, and what the
// integrator realises at the production dt.
#include <gtest/gtest.h>

#include <cmath>

#include "collide.h"

namespace jamscale {
namespace {

double e_at(double eta, double dt, Damping damping = Damping::linear) {
  CollisionParams p;
  p.law.eta = eta;
  p.law.damping = damping;
  p.dt = dt;
  return collide(p).e_measured;
}

TEST(Restitution, AnalyticValuesOfThePaper) {
  // Sec. III A: eta = 1 -> e = 0.043; Sec. III E: eta = 0.018 -> e = 0.96.
  EXPECT_NEAR(restitution_linear(1.0, 1.0), std::exp(-M_PI), 1e-15);
  EXPECT_NEAR(restitution_linear(1.0, 1.0), 0.043, 0.0005);
  EXPECT_NEAR(restitution_linear(1.0, 0.018), 0.96, 0.001);
  EXPECT_EQ(restitution_linear(1.0, 3.0), 0.0);  // overdamped: no rebound
}

TEST(Restitution, CollideReproducesThePaperMappingAsDtGoesToZero) {
  EXPECT_NEAR(e_at(1.0, 0.001), 0.043, 0.0005);
  EXPECT_NEAR(e_at(0.018, 0.001), 0.961, 0.001);
}

TEST(Restitution, HalfStepDashpotErrorIsFirstOrderInDt) {
  // The dashpot sees v(t - dt/2): an O(dt) error in e, halving with dt.
  const double e_exact = std::exp(-M_PI);
  const double err1 = std::abs(e_at(1.0, 0.02) - e_exact);
  const double err2 = std::abs(e_at(1.0, 0.01) - e_exact);
  EXPECT_NEAR(err1 / err2, 2.0, 0.3);
}

TEST(Restitution, AtTheProductionStepTheLinearModelDissipatesMore) {
  // At dt = 0.2 the lagged dashpot removes more energy than the exact
  // solution: e falls below exp(-pi) (docs/model.md states the value).
  const double e = e_at(1.0, 0.2);
  EXPECT_GT(e, 0.0);
  EXPECT_LT(e, std::exp(-M_PI));
  // The nearly elastic case is barely affected.
  EXPECT_NEAR(e_at(0.018, 0.2), restitution_linear(1.0, 0.018), 0.01);
}

TEST(Restitution, HertzDampingIsDissipative) {
  const double e = e_at(1.0, 0.01, Damping::hertz);
  EXPECT_GT(e, 0.0);
  EXPECT_LT(e, 1.0);
}

}  // namespace
}  // namespace jamscale
