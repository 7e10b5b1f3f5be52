// The vector pair kernel (sim/core/simd_pair_loop.h) against its slow twin,
// the one generic scalar loop on the brute-force list: forces and every
// contact sum to round-off for each law it serves, in 2D and 3D, with a
// Lees-Edwards offset (pairs across a boundary), grain counts that leave a
// partial block of four, and a worst contact that is the same pair. Then a
// run with the kernel follows a run with the scalar loop step by step through
// list builds and a wrap of the offset.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "contact.h"
#include "helpers.h"
#include "twin_checks.h"
#include "neighbour_list.h"
#include "pair_loop.h"
#include "simd_pair_loop.h"
#include "simulation.h"
#include "update.h"

namespace jamscale {
namespace {

using Linear = Contact<LinearSpring, LinearDashpot>;
using HertzLaw = Contact<HertzSpring, HertzDashpot>;

static_assert(SimdLaw<Linear> && SimdLaw<HertzLaw> && SimdLaw<Contact<RepulsiveLJ, LinearDashpot>> &&
              SimdLaw<Contact<HalfIntegerPowerLaw, HertzDashpot>>);
static_assert(!SimdLaw<Contact<PowerLaw, LinearDashpot>>, "pow() has no vector form: the scalar loop serves it");

// The pairs of nl that grain g is part of: its entries in the kernel's pass 2.
std::size_t entries_of(const NeighbourList& nl, std::uint32_t g) {
  std::size_t c = std::count(nl.across_i.begin(), nl.across_i.end(), g) +
                  std::count(nl.across_j.begin(), nl.across_j.end(), g) + std::count(nl.nbr.begin(), nl.nbr.end(), g);
  if (g < nl.rows()) c += nl.start[g + 1] - nl.start[g];
  return c;
}

// big_sigma > 0: the middle grain takes that diameter, so that it has more
// entries than a row of pass 2 holds (the entries past the row are added
// after), as the pair's i and as its j, and lies in the second of three
// threads' slices.
template <int D, class Law>
void check_against_reference(int n, double phi, const Law& law, Dispersion disp = Dispersion::poly,
                             double v_scale = 0.1, double big_sigma = 0.0) {
  auto box = testing::cubic_box<D>(n, phi, 1e-2, disp);
  box.set_time(37.3);  // a non-trivial Lees-Edwards offset
  Particles<D> ref = testing::random_particles<D>(n, box, 11, v_scale, disp);
  ASSERT_EQ(ref.size(), static_cast<std::size_t>(n));
  const std::uint32_t big = static_cast<std::uint32_t>(n / 2);
  if (big_sigma > 0.0) ref.sigma[big] = big_sigma;
  Particles<D> fast = ref;
  ContactSums<D> s_ref, s_fast;
  const NeighbourList nl = build_cell_list(fast, box, 0.3);
  ASSERT_GT(nl.across_i.size(), 0u);  // the boundary pairs take the scalar loop's path
  if (big_sigma > 0.0) {
    ASSERT_GT(entries_of(nl, big), 2u * SimdPairLoop<D>::kWidth);
    // The j of more pairs than a row's subtracted part holds (3D), and of some (2D).
    const auto as_j = std::count(nl.nbr.begin(), nl.nbr.end(), big) +
                      std::count(nl.across_j.begin(), nl.across_j.end(), big);
    ASSERT_GT(as_j, std::max<long>(SimdPairLoop<D>::kSub, 1));
    ASSERT_GT(entries_of(nl, big) - as_j, SimdPairLoop<D>::kAdd);  // and the i of more than its added part holds
  }
  compute_forces<true>(ref, box, build_all_pairs(ref, box, 0.3), law, &s_ref);
  SimdPairLoop<D> simd;
  simd.prepare(nl, fast);
  for (int d = 0; d < D; ++d) std::fill(fast.f[d].begin(), fast.f[d].end(), 1e300);  // assigned, not added to
  simd.template compute<true>(fast, box, nl, law, &s_fast);

  testing::expect_twin_output(ref, fast, s_ref, s_fast);  // the worst ratio as xi (1 / sigma_min): to ulps
  EXPECT_EQ(s_fast.worst_i, s_ref.worst_i);
  EXPECT_EQ(s_fast.worst_j, s_ref.worst_j);

  // A plain step's forces are the measuring step's to the bit.
  Particles<D> plain = fast;
  simd.template compute<false>(plain, box, nl, law, nullptr);
  for (int d = 0; d < D; ++d) EXPECT_EQ(plain.f[d], fast.f[d]);

  // On three threads: the same forces to the bit, the sums to round-off.
  Particles<D> threaded = fast;
  ContactSums<D> s_threaded;
  simd.template compute<true>(threaded, box, nl, law, &s_threaded, 3);
  for (int d = 0; d < D; ++d) EXPECT_EQ(threaded.f[d], fast.f[d]);
  EXPECT_EQ(s_threaded.contacts, s_fast.contacts);
  EXPECT_NEAR(s_threaded.potential_energy, s_fast.potential_energy, 1e-12 * s_fast.potential_energy);
  for (int k = 0; k < D * D; ++k) EXPECT_NEAR(s_threaded.virial[k], s_fast.virial[k], 1e-12 * std::abs(s_fast.virial[0]));
  EXPECT_EQ(s_threaded.worst_overlap_ratio, s_fast.worst_overlap_ratio);
  EXPECT_EQ(s_threaded.worst_i, s_fast.worst_i);
  EXPECT_EQ(s_threaded.worst_j, s_fast.worst_j);
}

TEST(SimdPairLoop, LinearForcesAndSumsAreTheScalarLoops2D) {
  check_against_reference<2>(2000, 0.84, Linear{{1.0}, {1.0}});
}
TEST(SimdPairLoop, APartialBlockAndAPartialPackAddUp2D) {
  // n, and the pair count, not multiples of 4.
  check_against_reference<2>(1998, 0.86, Linear{{2.0}, {0.5}}, Dispersion::bi);
}
TEST(SimdPairLoop, HertzForcesAndSumsAreTheScalarLoops3D) {
  check_against_reference<3>(1500, 0.64, HertzLaw{{1.0}, {1.0}});
}
TEST(SimdPairLoop, AGrainWithMoreEntriesThanARowHoldsAddsThemAll) {
  check_against_reference<2>(2000, 0.84, Linear{{1.0}, {1.0}}, Dispersion::poly, 0.1, 6.0);
  check_against_reference<3>(1500, 0.64, HertzLaw{{1.0}, {1.0}}, Dispersion::mono, 0.1, 4.0);
}
TEST(SimdPairLoop, HalfIntegerAndLennardJonesLawsAreTheScalarLoops) {
  check_against_reference<2>(1002, 0.84, Contact<HalfIntegerPowerLaw, LinearDashpot>{{1.0, 5}, {1.0}},
                             Dispersion::bi);
  check_against_reference<3>(999, 0.64, Contact<RepulsiveLJ, HertzDashpot>{{1.0}, {0.7}}, Dispersion::mono, 0.01);
}

// The fused update (update.h) against its twin, to the bit: positions,
// velocities and the count of grains past the rebuild bound; and the records
// it writes give the forces that the kernel's own packing gives.
template <int D>
void check_fused_update(int n, double phi, Dispersion disp) {
  auto box = testing::cubic_box<D>(n, phi, 1e-2, disp);
  box.set_time(5.0);
  Particles<D> p = testing::random_particles<D>(n, box, 17, 0.1, disp);
  VerletList<D> list(0.3, 0.05);
  list.build(p, box, 5.0);
  const Linear law{{1.0}, {1.0}};
  SimdPairLoop<D> simd;
  simd.prepare(list.list(), p);
  simd.template compute<false>(p, box, list.list(), law, nullptr);
  Particles<D> a = p, b = p;
  std::vector<double> u2(n);
  KickDrift<D> kd{0.2, 0.2, 0.004, 0.0, &list.state().x0};
  kick_drift_reference(a, 0, n, kd, list, u2.data());
  std::vector<double> sorted = u2;
  std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
  kd.u2_rebuild = sorted[n / 2];  // about half the grains past it
  a = p;
  const long count_a = kick_drift_reference(a, 0, n, kd, list, u2.data());
  const long count_b = kick_drift_fused(b, 0, n, kd, simd);
  simd.records_written();
  EXPECT_EQ(count_b, count_a);
  EXPECT_GT(count_a, n / 3);
  EXPECT_LT(count_a, 2 * n / 3);
  for (int d = 0; d < D; ++d) {
    EXPECT_EQ(b.x[d], a.x[d]);
    EXPECT_EQ(b.v[d], a.v[d]);
  }
  Particles<D> c = b;
  simd.template compute<false>(b, box, list.list(), law, nullptr);  // from the written records
  SimdPairLoop<D> packing;
  packing.prepare(list.list(), c);
  packing.template compute<false>(c, box, list.list(), law, nullptr);  // packs them itself
  for (int d = 0; d < D; ++d) EXPECT_EQ(b.f[d], c.f[d]);
}

TEST(SimdPairLoop, TheFusedUpdateIsItsTwinAndWritesTheRecords) {
  check_fused_update<2>(1998, 0.84, Dispersion::bi);  // a partial block of four grains
  check_fused_update<3>(999, 0.64, Dispersion::mono);
}

// A plain step with the kick and drift in the kernel's pass 2 (advance(),
// 2D) against the two passes apart (compute, then kick_drift_fused), to the
// bit: forces, positions, velocities, the rebuild count and the records the
// next step reads; with grains whose entries overflow their rows (added
// after them, before their update: one in a block of four, one in the tail),
// a partial block of four grains, and on 1 and 3 threads. (Both sides run
// the same four-grain sums; that these give the forces of one grain at a
// time, to the bit, the reference scans hold: tests/reference_scan_test.cc.)
void check_fused_pass2(int n, int threads) {
  auto box = testing::cubic_box<2>(n, 0.84, 1e-2, Dispersion::bi);
  box.set_time(5.0);
  Particles<2> p = testing::random_particles<2>(n, box, 23, 0.1, Dispersion::bi);
  ASSERT_EQ(p.size(), static_cast<std::size_t>(n));
  const std::uint32_t big = static_cast<std::uint32_t>(n / 2), last = static_cast<std::uint32_t>(n - 1);
  p.sigma[big] = 6.0;
  p.sigma[last] = 4.0;
  VerletList<2> list(0.3, 0.05);
  list.build(p, box, 5.0);
  ASSERT_GT(entries_of(list.list(), big), 2u * SimdPairLoop<2>::kWidth);
  ASSERT_GT(entries_of(list.list(), last), SimdPairLoop<2>::kWidth);
  const Linear law{{1.0}, {1.0}};
  KickDrift<2> kd{0.2, 0.2, 0.004, 0.0, &list.state().x0};
  SimdPairLoop<2> apart, fused;
  apart.prepare(list.list(), p);
  fused.prepare(list.list(), p);
  Particles<2> a = p, b = p;
  for (int d = 0; d < 2; ++d) std::fill(b.f[d].begin(), b.f[d].end(), 1e300);  // assigned, not added to
  apart.compute<false>(a, box, list.list(), law, nullptr, threads);
  // The bound at the median displacement: about half the grains past it.
  std::vector<double> u2(n);
  Particles<2> probe = a;
  kick_drift_reference(probe, 0, n, kd, list, u2.data());
  std::nth_element(u2.begin(), u2.begin() + n / 2, u2.end());
  kd.u2_rebuild = u2[n / 2];
  const long count_a = kick_drift_fused(a, 0, n, kd, apart);
  apart.records_written();
  const long count_b = fused.advance(b, box, list.list(), law, kd, threads);
  EXPECT_EQ(count_b, count_a);
  EXPECT_GT(count_a, n / 3);
  EXPECT_LT(count_a, 2 * n / 3);
  for (int d = 0; d < 2; ++d) {
    EXPECT_EQ(b.f[d], a.f[d]);
    EXPECT_EQ(b.x[d], a.x[d]);
    EXPECT_EQ(b.v[d], a.v[d]);
  }
  // The records fused wrote: the next forces as the packing from p gives them,
  // and read (not packed again) by the next step: a grain moved behind the
  // kernel's back does not change them.
  apart.compute<false>(a, box, list.list(), law, nullptr);
  const std::uint32_t moved = list.list().nbr[0];
  const double x_moved = b.x[0][moved];
  b.x[0][moved] += 0.05;
  Particles<2> repacked = b;  // what packing the moved grain would give
  SimdPairLoop<2> repacking;
  repacking.prepare(list.list(), repacked);
  repacking.compute<false>(repacked, box, list.list(), law, nullptr);
  ASSERT_NE(repacked.f[0], a.f[0]);
  fused.compute<false>(b, box, list.list(), law, nullptr);
  b.x[0][moved] = x_moved;
  SimdPairLoop<2> packing;
  Particles<2> c = b;
  packing.prepare(list.list(), c);
  packing.compute<false>(c, box, list.list(), law, nullptr);
  for (int d = 0; d < 2; ++d) {
    EXPECT_EQ(b.f[d], a.f[d]);
    EXPECT_EQ(b.f[d], c.f[d]);
  }
}

TEST(SimdPairLoop, TheUpdateInPass2IsThePassesApartToTheBit) {
  static_assert(SimdPairLoop<2>::kFusedUpdate && !SimdPairLoop<3>::kFusedUpdate);
  check_fused_pass2(1998, 1);  // 1998: a partial block of four grains
  check_fused_pass2(1998, 3);
}

// With the kernel the thread count changes no trajectory: two runs from one
// state, on one thread and on two, stay equal to the bit through list builds
// and reorderings.
TEST(SimdPairLoop, TwoThreadsRunTheOneThreadTrajectoryToTheBit) {
  const int n = 2000;
  auto box = testing::cubic_box<2>(n, 0.85, 1e-3);
  Particles<2> p = testing::random_particles<2>(n, box, 5, 0.0);
  Simulation<2, Linear> one(p, box, Linear{{1.0}, {1.0}}, 0.2, 0.3, SimOptions{.threads = 1, .spatial_sort = true});
  one.relax(20000, 0.1, 0.2, 0.02);
  const auto st = one.state();
  Simulation<2, Linear> two(st.particles, box, Linear{{1.0}, {1.0}}, 0.2, 0.3, SimOptions{.threads = 2, .spatial_sort = true});
  two.restore(st);
  for (int s = 0; s < 600; ++s) {
    if (s % 10 == 0) {
      const Sample a = one.step_measured(), b = two.step_measured();
      ASSERT_EQ(a.Z, b.Z) << "step " << s;
      ASSERT_NEAR(a.S, b.S, 1e-12 * std::abs(a.P)) << "step " << s;
    } else {
      one.step();
      two.step();
    }
  }
  EXPECT_GT(one.verlet().builds(), 1);
  for (int d = 0; d < 2; ++d) {
    EXPECT_EQ(one.particles().x[d], two.particles().x[d]);
    EXPECT_EQ(one.particles().v[d], two.particles().v[d]);
  }
}

// A run with the kernel against one with the scalar loop, from one state:
// every measured step's T, S, P and contact count agree to round-off while
// the lists are built again and the offset wraps past L_x.
TEST(SimdPairLoop, ARunFollowsTheScalarRunThroughBuildsAndAnOffsetWrap) {
  const int n = 2000;
  auto box = testing::cubic_box<2>(n, 0.85, 2e-3);
  Particles<2> p = testing::random_particles<2>(n, box, 3, 0.0);
  SimOptions scalar_options;
  scalar_options.simd = false;
  Simulation<2, Linear> scalar(p, box, Linear{{1.0}, {1.0}}, 0.2, 0.3, scalar_options);
  scalar.relax(20000, 0.1, 0.2, 0.02);
  for (int s = 0; s < 200; ++s) scalar.step();
  // Start just before the offset gdot L_y t passes L_x.
  auto st = scalar.state();
  const double wrap_time = box.length(0) / (box.gdot() * box.length(1));
  st.time = wrap_time - 30 * 0.2;
  scalar.restore(st);
  Simulation<2, Linear> simd(st.particles, box, Linear{{1.0}, {1.0}}, 0.2, 0.3);
  simd.restore(st);
  const long builds = simd.verlet().builds(), filterings = simd.verlet().filterings();
  testing::expect_runs_follow(scalar, simd, 80);
  if (HasFatalFailure()) return;
  EXPECT_GT(simd.time(), wrap_time);
  EXPECT_GT(simd.verlet().filterings() + simd.verlet().builds(), filterings + builds);
}

}  // namespace
}  // namespace jamscale
