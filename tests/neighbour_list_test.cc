// The cell-built Verlet list against its all-pairs twin, under shear.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <utility>

#include "contact.h"
#include "helpers.h"
#include "neighbour_list.h"
#include "simulation.h"

namespace jamscale {
namespace {

using PairSet = std::set<std::pair<std::uint32_t, std::uint32_t>>;

PairSet as_set(const NeighbourList& nl) {
  PairSet s;
  nl.for_each_pair([&](std::uint32_t i, std::uint32_t j) { s.insert({i, j}); });
  return s;
}

template <int D>
void check_cell_list_equals_all_pairs(int n, double phi) {
  auto box = testing::cubic_box<D>(n, phi, 1e-3);
  auto p = testing::random_particles<D>(n, box, 11 * D);
  // The same grains in cell order, as production runs keep them (a spatial
  // sort at each build): the builder then skips the cells below a grain's.
  auto in_cell_order = p;
  in_cell_order.permute(sort_into_cells(p, list_grid(p, box, 0.3)).members);
  {
    const auto members = sort_into_cells(in_cell_order, list_grid(in_cell_order, box, 0.3)).members;
    for (std::size_t m = 0; m < members.size(); ++m) ASSERT_EQ(members[m], m);  // the builder's skip applies
  }
  // Many offsets, wrapping the boundary many times over, including offsets
  // that are not multiples of the cell side.
  for (int k = 0; k < 60; ++k) {
    box.set_offset(k * 0.713 * box.length(0) + 0.01 * k);
    const auto fast = build_cell_list(p, box, 0.3);
    const auto slow = build_all_pairs(p, box, 0.3);
    ASSERT_GT(slow.pairs(), 0u);
    ASSERT_EQ(as_set(fast), as_set(slow)) << "offset " << box.offset();
    // The same order too: ascending j in each row, ascending (i, j) across.
    ASSERT_EQ(fast.start, slow.start);
    ASSERT_EQ(fast.nbr, slow.nbr);
    ASSERT_EQ(fast.across_i, slow.across_i);
    ASSERT_EQ(fast.across_j, slow.across_j);
    // In cell order (the stencil's lower half skipped): the same list as
    // the twin's, for those grains, on one thread and on three.
    const auto slow_sorted = build_all_pairs(in_cell_order, box, 0.3);
    for (const int threads : {1, 3}) {
      const auto sorted = build_cell_list(in_cell_order, box, 0.3, nullptr, threads);
      ASSERT_EQ(sorted.start, slow_sorted.start) << "offset " << box.offset();
      ASSERT_EQ(sorted.nbr, slow_sorted.nbr);
      ASSERT_EQ(sorted.across_i, slow_sorted.across_i);
      ASSERT_EQ(sorted.across_j, slow_sorted.across_j);
    }
    // Searched on three threads: the same list.
    const auto threaded = build_cell_list(p, box, 0.3, nullptr, 3);
    ASSERT_EQ(threaded.start, fast.start);
    ASSERT_EQ(threaded.nbr, fast.nbr);
    ASSERT_EQ(threaded.across_i, fast.across_i);
    ASSERT_EQ(threaded.across_j, fast.across_j);
    // The inner filtering, serial and on three threads: the same list, and
    // exactly the pairs within sigma_ij + 0.1.
    const auto inner = filter_list(fast, p, box, 0.1), inner3 = filter_list(fast, p, box, 0.1, 3);
    ASSERT_EQ(inner3.start, inner.start);
    ASSERT_EQ(inner3.nbr, inner.nbr);
    ASSERT_EQ(inner3.across_i, inner.across_i);
    ASSERT_EQ(inner3.across_j, inner.across_j);
    ASSERT_EQ(as_set(inner), as_set(build_all_pairs(p, box, 0.1)));
    // A pair is interior exactly when its nearest image is j itself.
    std::size_t interior = 0;
    fast.for_each_pair([&](std::uint32_t i, std::uint32_t j) {
      const auto ri = p.position(i), rj = p.position(j);
      const bool in_rows = std::find(fast.nbr.begin() + fast.start[i], fast.nbr.begin() + fast.start[i + 1], j) !=
                           fast.nbr.begin() + fast.start[i + 1];
      EXPECT_EQ(in_rows, is_unfolded(box.separation(ri, rj), ri, rj)) << "pair " << i << "," << j;
      interior += in_rows;
    });
    EXPECT_EQ(interior, fast.nbr.size());
  }
}

TEST(CellList, EqualsAllPairsUnderShear2D) { check_cell_list_equals_all_pairs<2>(400, 0.84); }
TEST(CellList, EqualsAllPairsUnderShear3D) { check_cell_list_equals_all_pairs<3>(400, 0.64); }
TEST(CellList, EqualsAllPairsUnderShear4D) { check_cell_list_equals_all_pairs<4>(800, 0.46); }
TEST(CellList, EqualsAllPairsInASmallBox) { check_cell_list_equals_all_pairs<2>(24, 0.5); }

// The pair loop runs over the inner list. Its twin is the outer list from
// the cells: at every step of a fast shear, through filterings and cell
// builds, both must give the same forces to the bit (the same contacts in the
// same order), with fewer pairs listed.
template <int D>
void check_inner_list_gives_the_outer_lists_forces(int n, double phi) {
  auto box = testing::cubic_box<D>(n, phi, 0.01);
  auto p = testing::random_particles<D>(n, box, 8, 0.05);
  using Law = Contact<LinearSpring, LinearDashpot>;
  Simulation<D, Law> sim(std::move(p), box, Law{{1.0}, {1.0}}, 0.1, 0.3, {.threads = 1, .spatial_sort = true});
  ASSERT_LT(sim.verlet().inner_skin(), sim.verlet().skin());
  sim.relax(5000, 0.2, 0.2, 0.02);
  std::size_t inner = 0, outer = 0;
  for (int s = 0; s < 3000; ++s) {
    sim.step();
    auto a = sim.particles(), b = sim.particles();
    compute_forces<false>(a, sim.box(), sim.verlet().list(), sim.law(), nullptr);
    compute_forces<false>(b, sim.box(), sim.verlet().outer(), sim.law(), nullptr);
    for (int d = 0; d < D; ++d) ASSERT_EQ(a.f[d], b.f[d]) << "step " << s;
    inner += sim.verlet().list().pairs();
    outer += sim.verlet().outer().pairs();
  }
  EXPECT_LT(inner, outer);
  EXPECT_GT(sim.verlet().builds(), 2);
  EXPECT_GT(sim.verlet().filterings(), 2 * sim.verlet().builds());
}

TEST(VerletList, TheInnerListGivesTheOuterListsForcesToTheBit2D) { check_inner_list_gives_the_outer_lists_forces<2>(300, 0.86); }
TEST(VerletList, TheInnerListGivesTheOuterListsForcesToTheBit3D) { check_inner_list_gives_the_outer_lists_forces<3>(400, 0.66); }

// The rebuild test counts particles past a bound on |u_i|^2 (rebuild_u2).
// It must agree with the criterion of the VerletList comment,
// 2 u_max + |dgamma| (sigma_max + 2 u_max) >= skin, on either side of it.
TEST(VerletList, TheDisplacementBoundIsTheRebuildCriterion) {
  const double gdot = 1e-2, skin = 0.3;
  auto box = testing::cubic_box<2>(200, 0.84, gdot);
  auto p = testing::random_particles<2>(200, box, 3);
  VerletList<2> list(skin);
  list.build(p, box, 0.0);
  const double sigma_max = *std::max_element(p.sigma.begin(), p.sigma.end());
  const auto x0 = list.state().x0;
  std::vector<double> u2(p.size());
  for (double t : {0.0, 1.0, 5.0, 20.0}) {
    const double g = gdot * t;
    const double u_edge = (skin - g * sigma_max) / (2.0 + 2.0 * g);  // where the criterion flips
    for (double rel : {-1e-6, 1e-6, -0.3, 0.3}) {
      const double u = u_edge * (1.0 + rel);
      // Everyone on the affine flow; particle 7 moved by u along y.
      for (std::size_t i = 0; i < p.size(); ++i) {
        p.x[0][i] = x0[0][i] + g * x0[1][i];
        p.x[1][i] = x0[1][i] + (i == 7 ? u : 0.0);
      }
      const bool criterion = 2.0 * u + g * (sigma_max + 2.0 * u) >= skin;
      EXPECT_EQ(criterion, rel > 0.0);
      EXPECT_EQ(list.displaced(p, 0, p.size(), g, list.rebuild_u2(box, t), u2.data()), criterion ? 1 : 0)
          << "t " << t << " u " << u;
      EXPECT_EQ(list.needs_rebuild(p, box, t), criterion);
    }
  }
  // Sheared so far that the skin is used up by the flow alone: always due.
  EXPECT_LT(list.rebuild_u2(box, skin / (gdot * sigma_max)), 0.0);
}

// During a sheared run the kept list must contain every pair in contact at
// every step, however far the offset has travelled.
template <int D>
void check_verlet_list_never_misses_a_contact(int n, double phi, double gdot, int steps) {
  auto box = testing::cubic_box<D>(n, phi, gdot);
  auto p = testing::random_particles<D>(n, box, 5, 0.05);
  using Law = Contact<LinearSpring, LinearDashpot>;
  Simulation<D, Law> sim(std::move(p), box, Law{{1.0}, {1.0}}, 0.1, 0.3);
  sim.relax(5000, 0.2, 0.2, 0.02);
  long checked = 0;
  for (int s = 0; s < steps; ++s) {
    sim.step();
    const auto kept = as_set(sim.verlet().list());
    const auto contacts = as_set(build_all_pairs(sim.particles(), sim.box(), 0.0));
    for (const auto& pr : contacts) ASSERT_TRUE(kept.count(pr)) << "step " << s << " pair " << pr.first << "," << pr.second;
    checked += static_cast<long>(contacts.size());
  }
  EXPECT_GT(checked, 0);
  EXPECT_GT(sim.strain(), 1.0) << "the offset should wrap several times";
  EXPECT_GT(sim.verlet().builds(), 2);
}

TEST(VerletList, NeverMissesAContactUnderShear2D) { check_verlet_list_never_misses_a_contact<2>(200, 0.86, 0.02, 1500); }
TEST(VerletList, NeverMissesAContactUnderShear3D) { check_verlet_list_never_misses_a_contact<3>(300, 0.66, 0.02, 800); }
TEST(VerletList, NeverMissesAContactUnderShear4D) { check_verlet_list_never_misses_a_contact<4>(600, 0.48, 0.02, 600); }

}  // namespace
}  // namespace jamscale
