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
  const auto w = akaike_weights(m, 100);
  EXPECT_DOUBLE_EQ(w[0], 0.5);
  EXPECT_DOUBLE_EQ(w[1], 0.5);
  const auto var = model_choice_variance(m, {0.840}, false, {false}, 100);
  EXPECT_NEAR(std::sqrt(var[0]), 0.004 / std::sqrt(2.0), 1e-15);
}

TEST(ModelChoice, ALargerChi2OrMoreParametersLoseWeight) {
  // chi2 larger by 4 at equal k: Delta = 4, weight e^-2 / (1 + e^-2).
  const std::vector<ScoredModel> m{{{0.0}, 50.0, 10, false}, {{1.0}, 54.0, 10, false}};
  EXPECT_NEAR(akaike_weights(m, 100)[1], std::exp(-2.0) / (1 + std::exp(-2.0)), 1e-14);
  EXPECT_NEAR(model_choice_variance(m, {0.0}, false, {false}, 100)[0], std::exp(-2.0) / (1 + std::exp(-2.0)), 1e-14);
  // Equal chi2, one parameter more (n = 100, k = 5 and 6): Delta = 2 + 2*6*7/93 - 2*5*6/94.
  const std::vector<ScoredModel> k{{{0.0}, 50.0, 5, false}, {{1.0}, 50.0, 6, false}};
  const double delta = 2 + 84.0 / 93 - 60.0 / 94;
  EXPECT_NEAR(akaike_weights(k, 100)[1], std::exp(-delta / 2) / (1 + std::exp(-delta / 2)), 1e-14);
  // Too many parameters for the points, or a failed fit: no weight.
  const std::vector<ScoredModel> bad{{{0.0}, 50.0, 5, false}, {{1.0}, 10.0, 99, false}, {{2.0}, INFINITY, 5, false}};
  const auto wb = akaike_weights(bad, 100);
  EXPECT_DOUBLE_EQ(wb[0], 1.0);
  EXPECT_DOUBLE_EQ(wb[1], 0.0);
  EXPECT_DOUBLE_EQ(wb[2], 0.0);
  EXPECT_DOUBLE_EQ(model_choice_variance(bad, {0.0}, false, {false}, 100)[0], 0.0);
}

TEST(ModelChoice, TheCorrectionsSlotsAreSpreadOverTheCorrectedCandidatesOnly) {
  // Slots: phi_J, the correction's exponent w. The plain candidate's w means
  // nothing; the two corrected ones have equal weight among themselves.
  const std::vector<ScoredModel> m{
      {{0.840, 0.0}, 50.0, 10, false}, {{0.842, 0.5}, 50.0, 10, true}, {{0.843, 0.9}, 50.0, 10, true}};
  const std::vector<bool> corrected_only{false, true};
  const auto var = model_choice_variance(m, {0.842, 0.5}, true, corrected_only, 100);
  EXPECT_NEAR(var[0], (0.002 * 0.002 + 0.0 + 0.001 * 0.001) / 3, 1e-15);
  EXPECT_NEAR(var[1], 0.5 * 0.4 * 0.4, 1e-15);
  // A chosen fit without the correction has no spread in the correction's slots.
  EXPECT_EQ(model_choice_variance(m, {0.840, 0.0}, false, corrected_only, 100)[1], 0.0);
}

}  // namespace
}  // namespace jamscale
