// The fast paths of the production loop against their slow twins: the
// threaded pair loop against the serial one on the brute-force list, spatial
// sorting as a pure relabelling, and a threaded, sorted run against a serial,
// unsorted one (same physics to round-off).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "contact.h"
#include "helpers.h"
#include "twin_checks.h"
#include "neighbour_list.h"
#include "parallel_forces.h"
#include "simulation.h"

namespace jamscale {
namespace {

using Linear = Contact<LinearSpring, LinearDashpot>;
using HertzLaw = Contact<HertzSpring, HertzDashpot>;

template <int D, class Law>
void check_threads_against_reference(int n, double phi, int threads, const Law& law) {
  auto box = testing::cubic_box<D>(n, phi, 1e-2);
  box.set_time(37.3);  // a non-trivial Lees-Edwards offset
  Particles<D> ref = testing::random_particles<D>(n, box, 11, 0.1);
  Particles<D> fast = ref;
  ContactSums<D> s_ref, s_fast;
  compute_forces<true>(ref, box, build_all_pairs(ref, box, 0.3), law, &s_ref);
  ParallelForces<D> parallel(threads);
  parallel.template compute<true>(fast, box, build_cell_list(fast, box, 0.3), law, &s_fast);

  testing::expect_twin_output(ref, fast, s_ref, s_fast);
}

TEST(Parallel, TwoThreadsGiveTheReferenceForces2D) {
  check_threads_against_reference<2>(2000, 0.84, 2, Linear{{1.0}, {1.0}});
}
TEST(Parallel, ThreeThreadsGiveTheReferenceForces3DHertz) {
  // An odd thread count: uneven slices, three buffers.
  check_threads_against_reference<3>(1500, 0.64, 3, HertzLaw{{1.0}, {1.0}});
}
TEST(Parallel, MoreThreadsThanWorkStillAddsUp) {
  check_threads_against_reference<2>(200, 0.84, 8, Linear{{1.0}, {1.0}});
}

TEST(Parallel, SpatialOrderIsAPermutationThatGroupsCells) {
  const int n = 3000;
  auto box = testing::cubic_box<2>(n, 0.84, 1e-2);
  box.set_time(11.0);
  Particles<2> p = testing::random_particles<2>(n, box, 5, 0.1);
  const Particles<2> before = p;
  const CellGrid<2> grid = list_grid(p, box, 0.3);
  const CellSort cells = sort_into_cells(p, grid);
  const auto& order = cells.members;
  std::vector<std::uint32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < n; ++i) ASSERT_EQ(sorted[i], static_cast<std::uint32_t>(i));
  p.permute(order);
  // The relabelled sort is the sort of the permuted particles.
  const CellSort again = sort_into_cells(p, grid), relabelled = cells.after_permutation();
  EXPECT_EQ(again.cell_of, relabelled.cell_of);
  EXPECT_EQ(again.members, relabelled.members);
  EXPECT_EQ(again.cell_start, relabelled.cell_start);
  for (int k = 0; k < n; ++k) {
    EXPECT_EQ(p.x[0][k], before.x[0][order[k]]);
    EXPECT_EQ(p.v[1][k], before.v[1][order[k]]);
    EXPECT_EQ(p.sigma[k], before.sigma[order[k]]);
    if (k > 0) {
      ASSERT_LE(grid.cell_of(p, k - 1), grid.cell_of(p, k));
    }
  }
}

// The production options against the plain loop, step by step: T, S, P and
// the contact count of each measured step agree to round-off (the runs
// diverge only as round-off grows in a chaotic system, far beyond 60 steps).
TEST(Parallel, ThreadedSortedRunFollowsTheSerialRun) {
  const int n = 2000;
  auto box = testing::cubic_box<2>(n, 0.85, 1e-3);
  Particles<2> p = testing::random_particles<2>(n, box, 3, 0.0);
  Simulation<2, Linear> plain(p, box, Linear{{1.0}, {1.0}}, 0.2, 0.3);
  plain.relax(20000, 0.1, 0.2, 0.02);
  for (int s = 0; s < 200; ++s) plain.step();  // leave the soft start behind
  const auto st = plain.state();
  SimOptions threaded{.threads = 2, .spatial_sort = true};
  threaded.simd = false;  // ParallelForces and the sliced update, not the vector kernel
  Simulation<2, Linear> fast(st.particles, box, Linear{{1.0}, {1.0}}, 0.2, 0.3, threaded);
  fast.restore(st);
  long builds = fast.verlet().builds();
  testing::expect_runs_follow(plain, fast, 60);
  if (HasFatalFailure()) return;
  // The sorted run rebuilt (and reordered) at least once on the way.
  for (int s = 0; s < 400; ++s) fast.step();
  EXPECT_GT(fast.verlet().builds(), builds);
}

}  // namespace
}  // namespace jamscale
