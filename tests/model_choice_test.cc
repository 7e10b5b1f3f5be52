// The model choice's error part (fit/model_choice.h) against Akaike weights
// worked out by hand.
#include "model_choice.h"

#include <gtest/gtest.h>

#include <cmath>

namespace jamscale {
namespace {

TEST(ModelChoice, EqualScoresShareTheWeightAndTheSpreadIsAboutTheChosenValue) {
  // Two candidates with the same chi2 and k: weights 1/2 each; phi_J 0.840
  // (chosen) and 0.844: var = 1/2 0.004^2, err = 0.004 / sqrt(2).
  const std::vector<ScoredModel> m{{{0.840}, 50.0, 10, false}, {{0.844}, 50.0, 10, false}};
  const auto w = akaike_weights(m, 100, 1.0);
  EXPECT_DOUBLE_EQ(w[0], 0.5);
  EXPECT_DOUBLE_EQ(w[1], 0.5);
  const auto var = model_choice_variance(m, {0.840}, false, {false}, 100, 1.0);
  EXPECT_NEAR(std::sqrt(var[0]), 0.004 / std::sqrt(2.0), 1e-15);
}

TEST(ModelChoice, OverdispersionShrinksTheDifferencesAndParametersArePenalised) {
  // chi2 larger by 4 at equal k: Delta = 4 with c_hat = 1, weight e^-2 / (1 + e^-2);
  // with c_hat = 2, Delta = 2: e^-1 / (1 + e^-1).
  const std::vector<ScoredModel> m{{{0.0}, 50.0, 10, false}, {{1.0}, 54.0, 10, false}};
  EXPECT_NEAR(akaike_weights(m, 100, 1.0)[1], std::exp(-2.0) / (1 + std::exp(-2.0)), 1e-14);
  EXPECT_NEAR(akaike_weights(m, 100, 2.0)[1], std::exp(-1.0) / (1 + std::exp(-1.0)), 1e-14);
  // Equal chi2, one parameter more (n = 100, k = 5 and 6): Delta = 2 + 2*6*7/93 - 2*5*6/94.
  const std::vector<ScoredModel> k{{{0.0}, 50.0, 5, false}, {{1.0}, 50.0, 6, false}};
  const double delta = 2 + 84.0 / 93 - 60.0 / 94;
  EXPECT_NEAR(akaike_weights(k, 100, 1.0)[1], std::exp(-delta / 2) / (1 + std::exp(-delta / 2)), 1e-14);
  // Too many parameters for the points, or a failed fit: no weight.
  const std::vector<ScoredModel> bad{{{0.0}, 50.0, 5, false}, {{1.0}, 10.0, 99, false}, {{2.0}, INFINITY, 5, false}};
  const auto wb = akaike_weights(bad, 100, 1.0);
  EXPECT_DOUBLE_EQ(wb[0], 1.0);
  EXPECT_DOUBLE_EQ(wb[1], 0.0);
  EXPECT_DOUBLE_EQ(wb[2], 0.0);
  EXPECT_DOUBLE_EQ(model_choice_variance(bad, {0.0}, false, {false}, 100, 1.0)[0], 0.0);
}

TEST(ModelChoice, OverdispersionIsTheSmallestChi2PerDofAndCountsAsAParameter) {
  // n = 40: chi2/dof 60/30 = 2 and 105/35 = 3: c_hat = 2; below 1: 1.
  EXPECT_DOUBLE_EQ(overdispersion({{{0.0}, 60.0, 10, false}, {{0.0}, 105.0, 5, false}}, 40), 2.0);
  EXPECT_DOUBLE_EQ(overdispersion({{{0.0}, 15.0, 10, false}, {{0.0}, 105.0, 5, false}}, 40), 1.0);
  // With c_hat = 2, K = k + 1: QAICc = 60/2 + 2*11 + 2*11*12/(40-12).
  EXPECT_NEAR(qaicc(60.0, 10, 40, 2.0), 30 + 22 + 264.0 / 28, 1e-12);
  EXPECT_NEAR(qaicc(60.0, 10, 40, 1.0), 60 + 20 + 220.0 / 29, 1e-12);
}

TEST(ModelChoice, TheCorrectionsSlotsAreSpreadOverTheCorrectedCandidatesOnly) {
  // Slots: phi_J, the correction's exponent w. The plain candidate's w means
  // nothing; the two corrected ones have equal weight among themselves.
  const std::vector<ScoredModel> m{
      {{0.840, 0.0}, 50.0, 10, false}, {{0.842, 0.5}, 50.0, 10, true}, {{0.843, 0.9}, 50.0, 10, true}};
  const std::vector<bool> corrected_only{false, true};
  const auto var = model_choice_variance(m, {0.842, 0.5}, true, corrected_only, 100, 1.0);
  EXPECT_NEAR(var[0], (0.002 * 0.002 + 0.0 + 0.001 * 0.001) / 3, 1e-15);
  EXPECT_NEAR(var[1], 0.5 * 0.4 * 0.4, 1e-15);
  // A chosen fit without the correction has no spread in the correction's slots.
  EXPECT_EQ(model_choice_variance(m, {0.840, 0.0}, false, corrected_only, 100, 1.0)[1], 0.0);
}

}  // namespace
}  // namespace jamscale
