// g(r), S(k), Z and P from g(r) (sim/run/pair_correlation.h) against what they
// must give: 1 for an ideal gas, the limits of a dilute system, the directly
// counted contact number and the virial pressure.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "contact.h"
#include "helpers.h"
#include "pair_correlation.h"
#include "simulation.h"

namespace jamscale {
namespace {

using Linear = Contact<LinearSpring, LinearDashpot>;

TEST(PairCorrelation, UnitSphereSurfaces) {
  EXPECT_NEAR(unit_sphere_surface(2), 2 * M_PI, 1e-12);
  EXPECT_NEAR(unit_sphere_surface(3), 4 * M_PI, 1e-12);
  EXPECT_NEAR(unit_sphere_surface(4), 2 * M_PI * M_PI, 1e-12);
}

// Uncorrelated uniform positions: g(r) = 1 within its error bars, and the
// error bars mean what they say (chi^2 per bin near 1).
TEST(PairCorrelation, IdealGasIsOneWithinErrors) {
  const int n = 1000;
  LeesEdwardsBox<2> box({30.0, 30.0}, 1e-3);
  box.set_time(123.0);
  PairCorrelation<2> pc(5.0, 0.1, 5);
  for (int c = 0; c < 200; ++c) pc.add(testing::random_particles<2>(n, box, 100 + c, 0.0, Dispersion::mono), box);
  const auto g = pc.result();
  double chi2 = 0.0;
  int bins = 0;
  for (std::size_t b = 2; b < g.g.size(); ++b) {  // the first bins hold a handful of pairs
    const double z = (g.g[b].value - 1.0) / g.g[b].err;
    chi2 += z * z;
    ++bins;
  }
  EXPECT_GT(chi2 / bins, 0.6);
  EXPECT_LT(chi2 / bins, 1.5);
}

TEST(PairCorrelation, ChunksMergeInPairsWithoutChangingTheMeanAndSurviveACheckpoint) {
  const int n = 300;
  LeesEdwardsBox<2> box({20.0, 20.0}, 1e-3);
  PairCorrelation<2> merged(4.0, 0.1, 1, 8), plain(4.0, 0.1, 1, 64), resumed(4.0, 0.1, 1, 8);
  for (int c = 0; c < 32; ++c) {
    const auto p = testing::random_particles<2>(n, box, 500 + c, 0.0, Dispersion::mono);
    merged.add(p, box);
    plain.add(p, box);
    if (c == 12) resumed.restore(merged.state());  // mid-way, after one merge
    if (c >= 13) resumed.add(p, box);
  }
  EXPECT_LE(merged.complete_chunks(), 8u);
  const auto a = merged.result(), b = plain.result(), r = resumed.result();
  EXPECT_EQ(a.configurations, 32);
  EXPECT_EQ(b.configurations, 32);
  for (std::size_t i = 0; i < a.g.size(); ++i) {
    EXPECT_NEAR(a.g[i].value, b.g[i].value, 1e-12) << "bin " << i;
    EXPECT_EQ(r.g[i].value, a.g[i].value) << "bin " << i;
    EXPECT_EQ(r.g[i].err, a.g[i].err) << "bin " << i;
  }
}

// Hard discs at phi = 0.05 by random sequential addition: g = 0 inside the
// core, g -> 1 beyond a few diameters, S(k) -> 1 at large k.
TEST(PairCorrelation, DiluteSystemTendsToOneAtLargeRAndK) {
  const int n = 400;
  const double L = std::sqrt(n * M_PI / 4.0 / 0.05);
  LeesEdwardsBox<2> box({L, L}, 0.0);
  PairCorrelation<2> pc(8.0, 0.05, 5);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, L);
  for (int c = 0; c < 100; ++c) {
    Particles<2> p;
    p.resize(0);
    while (static_cast<int>(p.size()) < n) {
      const Vec<2> r{u(rng), u(rng)};
      bool free = true;
      for (std::size_t j = 0; j < p.size() && free; ++j) {
        const auto s = box.separation(r, p.position(j));
        free = s.dr[0] * s.dr[0] + s.dr[1] * s.dr[1] >= 1.0;
      }
      if (!free) continue;
      for (int d = 0; d < 2; ++d) {
        p.x[d].push_back(r[d]);
        p.v[d].push_back(0.0);
        p.f[d].push_back(0.0);
      }
      p.sigma.push_back(1.0);
    }
    pc.add(p, box);
  }
  const auto g = pc.result();
  for (std::size_t b = 0; g.r[b] < 0.95; ++b) EXPECT_EQ(g.g[b].value, 0.0) << "r = " << g.r[b];
  double far = 0.0;
  int m = 0;
  for (std::size_t b = 0; b < g.g.size(); ++b)
    if (g.r[b] > 4.0) {
      far += g.g[b].value;
      ++m;
    }
  EXPECT_NEAR(far / m, 1.0, 0.02);
  const auto S = structure_factor(g, {20.0, 30.0, 40.0});
  for (const auto& s : S) EXPECT_NEAR(s.value, 1.0, 0.05);
  // At k -> 0 a dilute hard-disc gas is nearly incompressible only slightly:
  // S(0) ~ (1 - phi)^3 / (1 + phi) ~ 0.82 (scaled-particle theory); the
  // truncated transform must at least come out below 1.
  EXPECT_LT(structure_factor(g, {0.3})[0].value, 1.0);
}

// A sheared dense monodisperse packing: Z from Eq. (Z:eq) is the counted
// contact number, and the pressure of Eq. (P:eq) is the elastic virial
// pressure up to the bins' discretisation.
TEST(PairCorrelation, FirstPeakErrorBarsMatchTheSpreadOfNoisyCopies) {
  // A Gaussian peak of height 4 and width 0.1 on g = 1, bins 0.01, 3 %
  // errors: g0_err and h0_err against the spread over 4000 noisy copies.
  PairCorrelationResult g;
  g.dr = 0.01;
  g.dim = 2;
  for (int b = 0; b < 200; ++b) {
    const double r = 0.005 + 0.01 * b, v = 1.0 + 3.0 * std::exp(-0.5 * std::pow((r - 1.0) / 0.1, 2));
    g.r.push_back(r);
    g.g.push_back({v, 0.03 * v});
  }
  const FirstPeak exact = first_peak(g);
  EXPECT_NEAR(exact.g0, 4.0, 0.01);
  // Half height 2 is reached at 3 exp(-x^2/2) = 1, x = sqrt(2 ln 3) sigma.
  EXPECT_NEAR(exact.h0, 2 * std::sqrt(2 * std::log(3.0)) * 0.1, 0.002);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  double s1 = 0, s2 = 0, h1 = 0, h2 = 0;
  const int reps = 4000;
  for (int k = 0; k < reps; ++k) {
    PairCorrelationResult q = g;
    for (auto& e : q.g) e.value += e.err * n(rng);
    // g0 from the exact peak bin, as the error bar refers to it
    std::size_t m = 0;
    for (std::size_t b = 0; b < g.g.size(); ++b)
      if (g.g[b].value > g.g[m].value) m = b;
    s1 += q.g[m].value, s2 += q.g[m].value * q.g[m].value;
    const double h = first_peak(q).h0;
    h1 += h, h2 += h * h;
  }
  const double sd_g0 = std::sqrt(s2 / reps - std::pow(s1 / reps, 2)), sd_h0 = std::sqrt(h2 / reps - std::pow(h1 / reps, 2));
  EXPECT_NEAR(exact.g0_err / sd_g0, 1.0, 0.1);
  EXPECT_NEAR(exact.h0_err / sd_h0, 1.0, 0.25) << exact.h0_err << " against " << sd_h0;
}

TEST(PairCorrelation, ContactNumberAndPressureFromG) {
  const int n = 500;
  auto box = testing::cubic_box<2>(n, 0.86, 1e-3, Dispersion::mono);
  Simulation<2, Linear> sim(testing::random_particles<2>(n, box, 9, 0.0, Dispersion::mono), box,
                            Linear{{1.0}, {1.0}}, 0.2, 0.3);
  sim.relax(20000, 0.1, 0.2, 0.02);
  for (int s = 0; s < 300; ++s) sim.step();
  PairCorrelation<2> pc(3.0, 0.001, 1);
  PairCorrelation<2> peak_only(1.1, 0.001, 1, 64, 0.9);  // structure.r_min: the first peak's bins only
  double z_counted = 0.0, p_virial = 0.0;
  const int configs = 20;
  for (int c = 0; c < configs; ++c) {
    for (int s = 0; s < 5; ++s) sim.step();
    Particles<2> p = sim.particles();
    ContactSums<2> sums;
    compute_forces<true>(p, sim.box(), build_all_pairs(p, sim.box(), 0.3), Linear{{1.0}, {1.0}}, &sums);
    z_counted += 2.0 * sums.contacts / n;
    p_virial += (sums.virial_elastic[0] + sums.virial_elastic[3]) / (2.0 * sim.box().volume());
    pc.add(sim.particles(), sim.box());
    peak_only.add(sim.particles(), sim.box());
  }
  z_counted /= configs;
  p_virial /= configs;
  const auto g = pc.result();
  ASSERT_GT(z_counted, 3.0);
  EXPECT_NEAR(contact_number_from_g(g, 1.0), z_counted, 1e-9 * z_counted);
  EXPECT_NEAR(pressure_from_g(g, 1.0, 1.0, 1.0), p_virial, 0.01 * p_virial);
  const FirstPeak peak = first_peak(g);
  EXPECT_LT(peak.r0, 1.0);  // overlapping contacts: the peak sits inside sigma_0
  EXPECT_GT(peak.g0, 3.0);
  EXPECT_GT(peak.h0, 0.0);
  EXPECT_LT(peak.h0, 0.2);

  // Bins from r_min = 0.9: the same bins as the full histogram there, so the
  // same first peak, Z and P (no pair is closer than 0.9 here); no S(k).
  const auto h = peak_only.result();
  EXPECT_DOUBLE_EQ(h.r_min, 0.9);
  ASSERT_EQ(h.g.size(), 200u);
  for (std::size_t b = 0; b < h.g.size(); ++b) {
    const std::size_t full = 900 + b;
    ASSERT_NEAR(h.r[b], g.r[full], 1e-12);
    EXPECT_NEAR(h.g[b].value, g.g[full].value, 1e-9 * (1.0 + g.g[full].value)) << "bin " << b;
    EXPECT_NEAR(h.g[b].err, g.g[full].err, 1e-9 * (1.0 + g.g[full].err)) << "bin " << b;
  }
  EXPECT_NEAR(contact_number_from_g(h, 1.0), z_counted, 1e-9 * z_counted);
  EXPECT_NEAR(pressure_from_g(h, 1.0, 1.0, 1.0), pressure_from_g(g, 1.0, 1.0, 1.0), 1e-9 * p_virial);
  const FirstPeak hp = first_peak(h);
  EXPECT_DOUBLE_EQ(hp.r0, peak.r0);
  EXPECT_NEAR(hp.g0, peak.g0, 1e-9 * peak.g0);
  EXPECT_NEAR(hp.h0, peak.h0, 1e-9 * peak.h0);
  EXPECT_THROW(structure_factor(h, {1.0}), std::invalid_argument);
  // Bins from 0.999 cut this packing's overlaps (up to several 1e-2): its
  // first peak is unknown, not a number from the tail.
  PairCorrelation<2> cut(1.1, 0.001, 1, 64, 0.999);
  cut.add(sim.particles(), sim.box());
  const FirstPeak cp = first_peak(cut.result());
  EXPECT_TRUE(std::isnan(cp.g0) && std::isnan(cp.h0) && std::isnan(cp.g0_err) && std::isnan(cp.h0_err));
}

}  // namespace
}  // namespace jamscale
