// The generic pair loop: Newton's third law, central forces, the virial,
// and the fast list against the all-pairs reference kernel.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "contact.h"
#include "helpers.h"
#include "pair_loop.h"
#include "simulation.h"

namespace jamscale {
namespace {

using Linear = Contact<LinearSpring, LinearDashpot>;

TEST(PairLoop, TwoGrainsFeelEqualAndOppositeCentralForces) {
  LeesEdwardsBox<3> box({10.0, 10.0, 10.0}, 0.0);
  Particles<3> p;
  p.resize(2);
  p.sigma = {1.0, 0.8};
  p.set_position(0, {5.0, 5.0, 5.0});
  p.set_position(1, {5.5, 5.3, 5.2});
  p.set_velocity(0, {0.1, -0.2, 0.05});
  p.set_velocity(1, {-0.3, 0.1, 0.2});
  const Linear law{{1.0}, {1.0}};
  const auto nl = build_all_pairs(p, box, 0.3);
  ContactSums<3> sums;
  compute_forces<true>(p, box, nl, law, &sums);
  const Vec<3> dr{-0.5, -0.3, -0.2};
  const double r = std::sqrt(0.25 + 0.09 + 0.04);
  const double xi = 0.9 - r;
  const Vec<3> dv{0.4, -0.3, -0.15};
  const double vn = (dv[0] * dr[0] + dv[1] * dr[1] + dv[2] * dr[2]) / r;
  const double f = xi - vn;  // k xi - eta v_n
  for (int d = 0; d < 3; ++d) {
    EXPECT_NEAR(p.f[d][0], f * dr[d] / r, 1e-14);
    EXPECT_NEAR(p.f[d][0] + p.f[d][1], 0.0, 1e-15);
  }
  EXPECT_EQ(sums.contacts, 1);
}

TEST(PairLoop, ViscousForceActsAlongTheNormalOnly) {
  // Purely tangential relative motion: no viscous force at all.
  LeesEdwardsBox<2> box({10.0, 10.0}, 0.0);
  Particles<2> p;
  p.resize(2);
  p.set_position(0, {5.0, 5.0});
  p.set_position(1, {5.9, 5.0});
  p.set_velocity(0, {0.0, 0.7});
  p.set_velocity(1, {0.0, -0.7});
  const auto nl = build_all_pairs(p, box, 0.3);
  compute_forces<false>(p, box, nl, Linear{{1.0}, {5.0}}, nullptr);
  EXPECT_NEAR(p.f[0][0], -0.1, 1e-14);  // elastic only, along x
  EXPECT_NEAR(p.f[1][0], 0.0, 1e-14);   // nothing along y
}

template <int D>
void check_momentum_and_twin(int n, double phi) {
  auto box = testing::cubic_box<D>(n, phi, 0.01);
  box.set_offset(0.37 * box.length(0));
  auto p = testing::random_particles<D>(n, box, 3);
  const Contact<PowerLaw, HertzDashpot> law{{1.0, 1.5}, {1.0}};
  auto q = p;
  compute_forces<false>(p, box, build_cell_list(p, box, 0.3), law, nullptr);
  // Reference kernel: every pair, no cells.
  compute_forces<false>(q, box, build_all_pairs(q, box, box.length(0)), law, nullptr);
  for (int d = 0; d < D; ++d) {
    double sum = 0, scale = 0;
    for (int i = 0; i < n; ++i) {
      sum += p.f[d][i];
      scale += std::abs(p.f[d][i]);
      ASSERT_NEAR(p.f[d][i], q.f[d][i], 1e-12 * (1 + std::abs(q.f[d][i])));
    }
    EXPECT_LT(std::abs(sum), 1e-12 * scale) << "axis " << d;
    EXPECT_GT(scale, 0.0);
  }
}

TEST(PairLoop, ForcesSumToZeroAndMatchTheAllPairsKernel2D) { check_momentum_and_twin<2>(300, 0.84); }
TEST(PairLoop, ForcesSumToZeroAndMatchTheAllPairsKernel3D) { check_momentum_and_twin<3>(300, 0.64); }
TEST(PairLoop, ForcesSumToZeroAndMatchTheAllPairsKernel4D) { check_momentum_and_twin<4>(500, 0.46); }

// The list's interior pairs skip the minimum image (neighbour_list.h). Its
// obviously correct twin sends every listed pair through the box's sheared
// minimum image, as a list with every pair across a boundary. At every step
// of a fast shear, through list builds and many wraps of the offset, both
// must give the same contacts and the same forces and virial to round-off
// (the order of the additions differs).
template <int D>
NeighbourList all_across(const NeighbourList& nl) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  nl.for_each_pair([&](std::uint32_t i, std::uint32_t j) { pairs.push_back({i, j}); });
  std::sort(pairs.begin(), pairs.end());
  NeighbourList all;
  all.start.assign(nl.start.size(), 0);
  for (const auto& [i, j] : pairs) {
    all.across_i.push_back(i);
    all.across_j.push_back(j);
  }
  return all;
}

template <int D>
void check_interior_pairs_skip_the_image_exactly(int n, double phi) {
  auto box = testing::cubic_box<D>(n, phi, 0.05);
  auto p = testing::random_particles<D>(n, box, 21, 0.05);
  Simulation<D, Linear> sim(std::move(p), box, Linear{{1.0}, {1.0}}, 0.1, 0.3, {.threads = 1, .spatial_sort = true});
  sim.relax(5000, 0.2, 0.2, 0.02);
  std::size_t interior = 0, across = 0;
  for (int s = 0; s < 1500; ++s) {
    sim.step();
    const NeighbourList& nl = sim.verlet().list();
    interior += nl.nbr.size();
    across += nl.across_i.size();
    auto fast = sim.particles(), slow = sim.particles();
    ContactSums<D> sf, ss;
    compute_forces<true>(fast, sim.box(), nl, sim.law(), &sf);
    compute_forces<true>(slow, sim.box(), all_across<D>(nl), sim.law(), &ss);
    ASSERT_EQ(sf.contacts, ss.contacts) << "step " << s;
    ASSERT_GT(sf.contacts, 0);
    for (int d = 0; d < D; ++d)
      for (int i = 0; i < n; ++i)
        ASSERT_NEAR(fast.f[d][i], slow.f[d][i], 1e-13 * (1e-3 + std::abs(slow.f[d][i]))) << "step " << s;
    for (int k = 0; k < D * D; ++k)
      ASSERT_NEAR(sf.virial[k], ss.virial[k], 1e-12 * std::abs(ss.virial[0])) << "step " << s;
  }
  EXPECT_GT(sim.strain(), 5.0) << "the offset should wrap several times";
  EXPECT_GT(sim.verlet().builds(), 5);
  EXPECT_GT(across, 0u) << "some pairs must cross the boundary";
  EXPECT_GT(interior, 0u) << "and some not";
}

TEST(PairLoop, InteriorPairsSkipTheImageExactly2D) { check_interior_pairs_skip_the_image_exactly<2>(300, 0.86); }
TEST(PairLoop, InteriorPairsSkipTheImageExactly3D) { check_interior_pairs_skip_the_image_exactly<3>(300, 0.66); }

TEST(Stress, TensorIsSymmetricAndSAndPArePositiveInADenseShearedSystem) {
  auto box = testing::cubic_box<2>(400, 0.86, 1e-3);
  auto p = testing::random_particles<2>(400, box, 9, 0.0);
  Simulation<2, Linear> sim(std::move(p), box, Linear{{1.0}, {1.0}}, 0.2, 0.3);
  sim.relax(5000, 0.2, 0.2, 0.02);
  double S = 0, P = 0;
  int samples = 0;
  for (int s = 0; s < 20000; ++s) {
    if (s % 10) {
      sim.step();
      continue;
    }
    // The elastic virial against an independent sum over all N(N-1)/2 pairs at the positions the
    // step measures at (forces come before the move), each pair at its nearest image found by trying
    // the neighbouring periods (the image j + n_y (offset, L_y) + n_x (L_x, 0)), not by the box's folding.
    const Particles<2> before = sim.particles();
    const double offset = sim.box().offset(), Lx = sim.box().length(0), Ly = sim.box().length(1);
    const Sample m = sim.step_measured();
    if (s % 1000 == 0) {
      std::array<double, 4> w{};
      for (std::size_t i = 0; i < before.size(); ++i)
        for (std::size_t j = i + 1; j < before.size(); ++j) {
          const double dx0 = before.x[0][i] - before.x[0][j], dy0 = before.x[1][i] - before.x[1][j];
          const double ny0 = std::round(dy0 / Ly);
          double best = INFINITY, bx = 0, by = 0;
          for (double ny = ny0 - 1; ny <= ny0 + 1; ++ny) {
            const double dy = dy0 - ny * Ly, dxs = dx0 - ny * offset, nx0 = std::round(dxs / Lx);
            for (double nx = nx0 - 1; nx <= nx0 + 1; ++nx) {
              const double dx = dxs - nx * Lx;
              if (dx * dx + dy * dy < best) best = dx * dx + dy * dy, bx = dx, by = dy;
            }
          }
          const double r = std::sqrt(best), sij = 0.5 * (before.sigma[i] + before.sigma[j]);
          if (r >= sij) continue;
          const double f_over_r = 1.0 * (sij - r) / r;  // Eq. (elastic:force), Delta = 1, k = 1
          const double d[2] = {bx, by};
          for (int a = 0; a < 2; ++a)
            for (int b = 0; b < 2; ++b) w[a * 2 + b] += d[a] * f_over_r * d[b];
        }
      const auto& v = sim.last_contact_sums().virial_elastic;
      ASSERT_GT(w[0], 0.0) << "a dense packing has contacts";
      for (int k = 0; k < 4; ++k) EXPECT_NEAR(v[k], w[k], 1e-10 * std::abs(w[0])) << "step " << s << ", component " << k;
      EXPECT_NEAR(v[1], v[2], 1e-10 * std::abs(w[0])) << "step " << s;
    }
    if (s > 10000) {  // strain > 2
      S += m.S;
      P += m.P;
      ++samples;
    }
  }
  EXPECT_GT(S / samples, 0.0) << "a sheared packing resists the shear";
  EXPECT_GT(P / samples, 0.0);
}

}  // namespace
}  // namespace jamscale
