// Without dissipation and shear the leap-frog conserves energy to O(dt^2).
#include <gtest/gtest.h>

#include <cmath>

#include "contact.h"
#include "helpers.h"
#include "simulation.h"

namespace jamscale {
namespace {

// Largest |E(t) - E(0)| / E(0) over a fixed time span.
template <class Elastic>
double max_energy_error(const Elastic& elastic, double dt, double t_total) {
  using Law = Contact<Elastic, LinearDashpot>;
  auto box = testing::cubic_box<2>(200, 0.86, 0.0);
  auto p = testing::random_particles<2>(200, box, 21, 0.0);
  Simulation<2, Law> sim(std::move(p), box, Law{elastic, {0.0}}, dt, 0.3);
  sim.relax(20000, 0.05, 0.2, 0.01);
  // Random velocities, same for every dt: the same trajectory, resolved finer.
  std::mt19937_64 rng(4);
  std::normal_distribution<double> g(0.0, 0.02);
  auto& q = sim.particles();
  for (std::size_t i = 0; i < q.size(); ++i)
    for (int d = 0; d < 2; ++d) q.v[d][i] = g(rng);
  const long steps = std::lround(t_total / dt);
  double e0 = 0, worst = 0;
  for (long s = 0; s < steps; ++s) {
    const Sample m = sim.step_measured();
    const double e = m.potential_energy + m.lab_kinetic_energy;
    if (s == 0) e0 = e;
    worst = std::max(worst, std::abs(e - e0));
  }
  return worst / e0;
}

template <class Elastic>
void check_second_order(const Elastic& elastic) {
  const double t = 200.0;
  const double e1 = max_energy_error(elastic, 0.1, t);
  const double e2 = max_energy_error(elastic, 0.05, t);
  const double e3 = max_energy_error(elastic, 0.025, t);
  // Stated bound: |dE| / E < 2 dt^2 over the span (the leap-frog's error
  // constant is of order (omega dt)^2 with omega ~ 1 here).
  EXPECT_LT(e1, 2.0 * 0.1 * 0.1);
  EXPECT_LT(e2, 2.0 * 0.05 * 0.05);
  EXPECT_LT(e3, 2.0 * 0.025 * 0.025);
  // ... and it shrinks as dt^2: each halving of dt divides it by about 4.
  EXPECT_GT(e1 / e2, 2.8);
  EXPECT_LT(e1 / e2, 5.7);
  EXPECT_GT(e2 / e3, 2.8);
  EXPECT_LT(e2 / e3, 5.7);
}

TEST(Energy, LinearSpringConservesEnergyToSecondOrder) { check_second_order(LinearSpring{1.0}); }
TEST(Energy, HertzSpringConservesEnergyToSecondOrder) { check_second_order(HertzSpring{1.0}); }
TEST(Energy, PowerLawOfDeltaThreeHalvesConservesEnergyToSecondOrder) { check_second_order(PowerLaw{1.0, 1.5}); }

}  // namespace
}  // namespace jamscale
