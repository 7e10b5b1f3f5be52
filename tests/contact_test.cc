// Contact laws against their potentials and their defining properties.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <type_traits>

#include "contact.h"

namespace jamscale {
namespace {

// f_el = -dU/dr = dU/dxi, by central differences in the separation r.
template <class Elastic>
void expect_force_is_minus_gradient(const Elastic& e, double sigma, double r) {
  const double h = 1e-6;
  const double xi = sigma - r;
  const double dU_dr = (e.energy(sigma - (r + h), sigma) - e.energy(sigma - (r - h), sigma)) / (2 * h);
  const double f = e.force(xi, sigma);
  EXPECT_NEAR(f, -dU_dr, 1e-7 * std::max(1.0, std::abs(f))) << "r = " << r;
}

TEST(PowerLaw, ForceIsMinusGradientOfEnergyForAnyDelta) {
  for (double delta : {0.5, 1.0, 1.5, 2.0, 2.5}) {
    const PowerLaw law{1.3, delta};
    for (double r : {0.99, 0.95, 0.9, 0.8, 0.7}) expect_force_is_minus_gradient(law, 1.0, r);
  }
}

TEST(LinearSpring, IsTheDeltaOneTwinOfPowerLaw) {
  const PowerLaw slow{0.7, 1.0};
  const LinearSpring fast{0.7};
  for (double xi : {1e-6, 0.01, 0.1, 0.3}) {
    EXPECT_DOUBLE_EQ(fast.force(xi, 1.0), slow.force(xi, 1.0));
    EXPECT_DOUBLE_EQ(fast.energy(xi, 1.0), slow.energy(xi, 1.0));
  }
  expect_force_is_minus_gradient(fast, 0.85, 0.8);
}

TEST(HertzSpring, IsTheDeltaThreeHalvesTwinOfPowerLaw) {
  const PowerLaw slow{1.3, 1.5};
  const HertzSpring fast{1.3};
  for (double xi : {1e-6, 0.01, 0.1, 0.3}) {
    EXPECT_NEAR(fast.force(xi, 1.0), slow.force(xi, 1.0), 1e-15 * (1 + slow.force(xi, 1.0)));
    EXPECT_NEAR(fast.energy(xi, 1.0), slow.energy(xi, 1.0), 1e-15);
    EXPECT_NEAR(fast.stiffness(xi), slow.stiffness(xi), 1e-14);
  }
  expect_force_is_minus_gradient(fast, 0.85, 0.8);
}

TEST(HalfIntegerPowerLaw, IsTheTwinOfPowerLawForDeltaOneHalfTwoAndFiveHalves) {
  for (double delta : {0.5, 2.0, 2.5, 3.0, 4.5}) {
    const PowerLaw slow{1.3, delta};
    const int n = half_integer_delta(delta);
    ASSERT_EQ(n, static_cast<int>(2 * delta));
    const HalfIntegerPowerLaw fast{1.3, n};
    for (double xi : {1e-6, 0.01, 0.1, 0.3}) {
      const double f = slow.force(xi, 1.0);
      EXPECT_NEAR(fast.force(xi, 1.0), f, 1e-14 * f) << delta << " " << xi;
      EXPECT_NEAR(fast.energy(xi, 1.0), slow.energy(xi, 1.0), 1e-14 * slow.energy(xi, 1.0)) << delta;
      EXPECT_NEAR(fast.stiffness(xi), slow.stiffness(xi), 1e-13 * slow.stiffness(xi)) << delta;
    }
    expect_force_is_minus_gradient(fast, 0.85, 0.8);
  }
  // At contact, as PowerLaw: 0 for Delta > 1, infinite for Delta < 1.
  EXPECT_EQ((HalfIntegerPowerLaw{1.3, 4}.stiffness(0.0)), PowerLaw({1.3, 2.0}).stiffness(0.0));
  EXPECT_EQ((HalfIntegerPowerLaw{1.3, 1}.stiffness(0.0)), PowerLaw({1.3, 0.5}).stiffness(0.0));
  EXPECT_EQ(half_integer_delta(1.2), 0);  // other Delta keep pow()
  EXPECT_EQ(half_integer_delta(0.25), 0);
  // The scene's Delta = 2 runs the twin, not pow().
  LawParams p;
  p.delta = 2.0;
  EXPECT_TRUE(with_contact_law(p, [](auto c) {
    return std::is_same_v<typename decltype(c)::elastic_type, HalfIntegerPowerLaw>;
  }));
  p.delta = 1.2;
  EXPECT_TRUE(with_contact_law(p, [](auto c) { return std::is_same_v<typename decltype(c)::elastic_type, PowerLaw>; }));
}

TEST(RepulsiveLJ, ForceIsMinusGradientAndVanishesAtContact) {
  const RepulsiveLJ lj{1.0};
  for (double sigma : {0.7, 1.0})
    for (double r : {0.999, 0.98, 0.95, 0.9}) expect_force_is_minus_gradient(lj, sigma, r * sigma);
  // F(sigma_ij) = 0 and U(sigma_ij) = 0: the law is continuous at contact.
  EXPECT_NEAR(lj.force(0.0, 0.85), 0.0, 1e-14);
  EXPECT_NEAR(lj.energy(0.0, 0.85), 0.0, 1e-14);
  // Delta = 1 near contact: F ~ F'(sigma) (sigma - r) with F' = 72 eps / sigma^2.
  const double xi = 1e-6;
  EXPECT_NEAR(lj.force(xi, 1.0) / xi, 72.0, 1e-3);
}

TEST(Dashpots, OpposeTheNormalRelativeVelocity) {
  const LinearDashpot lin{1.0};
  const HertzDashpot her{1.0};
  // Approaching (v_n < 0) pushes apart; receding pulls together.
  EXPECT_DOUBLE_EQ(lin.force(0.1, -0.2), 0.2);
  EXPECT_DOUBLE_EQ(lin.force(0.1, 0.2), -0.2);
  EXPECT_DOUBLE_EQ(her.force(0.04, -0.5), 0.5 * std::sqrt(0.04));
  EXPECT_DOUBLE_EQ(her.force(0.0, -0.5), 0.0);
}

// The dispatch is elastic part then dissipative part: every pair of names a
// scene can give reaches a contact whose parts carry those names, and whose
// traits are the laws' own (contact.h): the stiffness at the reference
// overlap 0.1 (0.01 for Delta < 1), 72 eps / sigma^2 for LJ at contact.
TEST(ContactLaw, DispatchReachesTheNamedPartsAndTheirTraits) {
  struct Case {
    ElasticLaw law;
    double delta;
    double stiffness;  // k Delta xi_ref^(Delta - 1), k = 2, or 72 eps with eps = 2
  };
  const Case cases[] = {{ElasticLaw::power, 1.0, 2.0},
                        {ElasticLaw::power, 1.5, 2.0 * 1.5 * std::sqrt(0.1)},
                        {ElasticLaw::power, 2.5, 2.0 * 2.5 * std::pow(0.1, 1.5)},
                        {ElasticLaw::power, 1.2, 2.0 * 1.2 * std::pow(0.1, 0.2)},
                        {ElasticLaw::power, 0.75, 2.0 * 0.75 * std::pow(0.01, -0.25)},
                        {ElasticLaw::lj, 1.0, 144.0}};
  for (const Case& c : cases)
    for (Damping damping : {Damping::linear, Damping::hertz}) {
      LawParams p;
      p.law = c.law;
      p.delta = c.delta;
      p.damping = damping;
      p.k = 2.0;
      p.epsilon = 2.0;
      p.eta = 3.0;
      with_contact_law(p, [&](auto contact) {
        using C = decltype(contact);
        EXPECT_EQ(std::string(C::elastic_type::name), to_string(c.law)) << c.delta;
        EXPECT_EQ(std::string(decltype(contact.dashpot)::name), to_string(damping)) << c.delta;
        EXPECT_NEAR(contact.elastic.reference_stiffness(), c.stiffness, 1e-12 * c.stiffness) << c.delta;
        // The soft start leaves LJ, whose force grows as r^-13, less overlap.
        EXPECT_EQ(contact.elastic.soft_start_overlap(), c.law == ElasticLaw::lj ? 0.02 : 0.25);
        EXPECT_DOUBLE_EQ(contact.dashpot.reference_damping(), damping == Damping::hertz ? 3.0 * std::sqrt(0.1) : 3.0);
      });
    }
  for (ElasticLaw law : {ElasticLaw::power, ElasticLaw::lj}) EXPECT_EQ(parse_law(to_string(law)), law);
  for (Damping d : {Damping::linear, Damping::hertz}) EXPECT_EQ(parse_damping(to_string(d)), d);
  EXPECT_FALSE(parse_law("hooke").has_value());
}

}  // namespace
}  // namespace jamscale
