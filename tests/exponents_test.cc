// fit/exponents.cc against the paper, every row written out here from its
// equations (not from the code): the mean-field exponents of Eq. (exponents),
// Hatano's values of Eqs. (exponents_Hatano_L) and (exponents_Hatano_H), and
// the asymptotes of Eqs. (unjammed:scaling) and (jammed:scaling).
#include <gtest/gtest.h>

#include <cmath>

#include "exponents.h"

namespace jamscale {
namespace {

void expect_pair(std::optional<ExponentPair> got, double a, double b, const char* what) {
  ASSERT_TRUE(got.has_value()) << what;
  EXPECT_DOUBLE_EQ(got->a, a) << what;
  EXPECT_DOUBLE_EQ(got->b, b) << what;
}

// Eq. (exponents): x_Phi = 2 + Delta, x_gamma = (2 Delta + 4)/(Delta + 4), y_Phi = Delta,
// y_gamma = 2 Delta/(Delta + 4), y'_Phi = Delta, y'_gamma = 2 Delta/(Delta + 4),
// z_Phi = Delta/2, z_gamma = Delta/(Delta + 4).
TEST(Exponents, MeanFieldRowsAreThoseOfEqExponents) {
  // Delta = 1 (linear): x = (3, 6/5), y = y' = (1, 2/5), z = (1/2, 1/5).
  expect_pair(mean_field(Observable::T, 1.0), 3.0, 1.2, "T, Delta = 1");
  expect_pair(mean_field(Observable::S, 1.0), 1.0, 0.4, "S, Delta = 1");
  expect_pair(mean_field(Observable::P, 1.0), 1.0, 0.4, "P, Delta = 1");
  expect_pair(mean_field(Observable::omega, 1.0), 0.5, 0.2, "omega, Delta = 1");
  // Delta = 3/2 (Hertz): x = (7/2, 14/11), y = y' = (3/2, 6/11), z = (3/4, 3/11).
  expect_pair(mean_field(Observable::T, 1.5), 3.5, 14.0 / 11.0, "T, Delta = 3/2");
  expect_pair(mean_field(Observable::S, 1.5), 1.5, 6.0 / 11.0, "S, Delta = 3/2");
  expect_pair(mean_field(Observable::P, 1.5), 1.5, 6.0 / 11.0, "P, Delta = 3/2");
  expect_pair(mean_field(Observable::omega, 1.5), 0.75, 3.0 / 11.0, "omega, Delta = 3/2");
  // Delta = 1/2 and 2 (Figs. S_Dhalf, S_Dtwo): y = (1/2, 2/9) and (2, 2/3).
  expect_pair(mean_field(Observable::S, 0.5), 0.5, 2.0 / 9.0, "S, Delta = 1/2");
  expect_pair(mean_field(Observable::S, 2.0), 2.0, 2.0 / 3.0, "S, Delta = 2");
  // omega = gdot S / (n T), Eq. (omega), with one rate exponent alpha = y_Phi / y_gamma = x_Phi / x_gamma
  // shared by all, Eq. (alpha): z_gamma = 1 + y_gamma - x_gamma and z_Phi = alpha + y_Phi - x_Phi.
  for (double d : {0.5, 1.0, 1.5, 2.0, 2.5}) {
    const ExponentPair s = mean_field(Observable::S, d), t = mean_field(Observable::T, d), w = mean_field(Observable::omega, d);
    const double alpha = s.a / s.b;
    EXPECT_NEAR(t.a / t.b, alpha, 1e-12) << "Delta " << d;
    EXPECT_NEAR(w.b, 1 + s.b - t.b, 1e-12) << "Delta " << d;
    EXPECT_NEAR(w.a, alpha + s.a - t.a, 1e-12) << "Delta " << d;
  }
}

// Eq. (exponents_Hatano_L), Delta = 1: x = (2.5, 1.3), y = (1.2, 0.63), y' = (1.2, 0.57).
// Eq. (exponents_Hatano_H), Delta = 3/2: x = (3.2, 1.3), y = (1.8, 0.75), y' = (1.8, 0.72).
TEST(Exponents, HatanoRowsAreThoseOfHisTwoEquations) {
  expect_pair(hatano(Observable::T, 1.0), 2.5, 1.3, "T, Delta = 1");
  expect_pair(hatano(Observable::S, 1.0), 1.2, 0.63, "S, Delta = 1");
  expect_pair(hatano(Observable::P, 1.0), 1.2, 0.57, "P, Delta = 1");
  expect_pair(hatano(Observable::T, 1.5), 3.2, 1.3, "T, Delta = 3/2");
  expect_pair(hatano(Observable::S, 1.5), 1.8, 0.75, "S, Delta = 3/2");
  expect_pair(hatano(Observable::P, 1.5), 1.8, 0.72, "P, Delta = 3/2");
  // He gave none for omega, nor for other Delta.
  EXPECT_FALSE(hatano(Observable::omega, 1.0).has_value());
  EXPECT_FALSE(hatano(Observable::S, 2.0).has_value());
  EXPECT_FALSE(hatano(Observable::S, 0.5).has_value());
}

// Eq. (unjammed:scaling): T, S, P ~ gdot^2 and omega ~ gdot as gdot -> 0 below phi_J;
// Eq. (jammed:scaling): T ~ gdot, and S, P, omega ~ gdot^0 (yield values) above it.
TEST(Exponents, AsymptotesAreThoseOfTheZeroShearLimits) {
  const std::pair<Observable, Asymptotes> rows[] = {{Observable::T, {1.0, 2.0}},
                                                    {Observable::S, {0.0, 2.0}},
                                                    {Observable::P, {0.0, 2.0}},
                                                    {Observable::omega, {0.0, 1.0}}};
  for (const auto& [o, want] : rows) {
    EXPECT_EQ(asymptotes(o).c_jammed, want.c_jammed) << to_string(o);
    EXPECT_EQ(asymptotes(o).c_unjammed, want.c_unjammed) << to_string(o);
  }
}

TEST(Exponents, NamesAreThePapers) {
  const std::pair<Observable, std::pair<const char*, const char*>> rows[] = {
      {Observable::T, {"x_phi", "x_gamma"}},
      {Observable::S, {"y_phi", "y_gamma"}},
      {Observable::P, {"yp_phi", "yp_gamma"}},
      {Observable::omega, {"z_phi", "z_gamma"}}};
  for (const auto& [o, names] : rows) {
    EXPECT_STREQ(exponent_names(o).phi, names.first);
    EXPECT_STREQ(exponent_names(o).gamma, names.second);
    EXPECT_EQ(parse_observable(to_string(o)), o);
  }
  EXPECT_FALSE(parse_observable("X").has_value());
}

}  // namespace
}  // namespace jamscale
