// Steady shear: independent seeds agree within their error bars, runs are
// reproducible, and the measured state is the paper's.
#include <gtest/gtest.h>

#include "point_file.h"

#include <cmath>
#include <variant>

#include "run.h"

namespace jamscale {
namespace {

RunParams paper_point(std::uint64_t seed) {
  RunParams p;  // 2D poly, Delta = 1, linear damping, eta = 1, dt = 0.2
  p.dim = 2;
  p.dispersion = Dispersion::poly;
  p.phi = 0.84;
  p.gdot = 1e-3;
  p.n = 500;
  p.strain = 30.0;
  p.seed = seed;
  return p;
}

void expect_agree(const Estimate& a, const Estimate& b, const char* what) {
  const double combined = std::sqrt(a.err * a.err + b.err * b.err);
  EXPECT_GT(a.err, 0.0) << what;
  EXPECT_LT(std::abs(a.value - b.value), 3.0 * combined)
      << what << ": " << a.value << " +- " << a.err << " vs " << b.value << " +- " << b.err;
}

TEST(SteadyState, TwoSeedsAgreeWithinThreeCombinedStandardErrors) {
  const RunResult a = run_state_point(paper_point(1));
  const RunResult b = run_state_point(paper_point(2));
  expect_agree(a.S, b.S, "S");
  expect_agree(a.P, b.P, "P");
  expect_agree(a.T, b.T, "T");
  // Sheared, dense: positive stress and pressure, discarded at least 1 strain.
  EXPECT_GT(a.S.value, 0.0);
  EXPECT_GT(a.P.value, 0.0);
  EXPECT_GE(a.discarded_strain, 1.0);
  // omega = gdot S / (n T) is what it says.
  EXPECT_NEAR(a.omega.value, 1e-3 * a.S.value / (a.number_density * a.T.value), 1e-12 * a.omega.value);
  // Components add up: S = S_contact + S_kinetic, P likewise.
  EXPECT_NEAR(a.S_contact.value + a.S_kinetic.value, a.S.value, 1e-9 * std::abs(a.S.value));
  EXPECT_NEAR(a.P_contact.value + a.P_kinetic.value, a.P.value, 1e-9 * a.P.value);
  // The paper's kinetic pressure is n T (Eqs. (T:calc) and (P:ex)).
  EXPECT_NEAR(a.P_kinetic.value, a.number_density * a.T.value, 1e-9 * a.P_kinetic.value);
}

TEST(SteadyState, SameInputsAndSeedGiveIdenticalResults) {
  RunParams p = paper_point(7);
  p.strain = 3.0;
  const RunResult a = run_state_point(p);
  const RunResult b = run_state_point(p);
  EXPECT_EQ(a.S.value, b.S.value);
  EXPECT_EQ(a.P.value, b.P.value);
  EXPECT_EQ(a.T.value, b.T.value);
  EXPECT_EQ(a.S.err, b.S.err);
  EXPECT_EQ(a.steps, b.steps);
  p.seed = 8;
  EXPECT_NE(run_state_point(p).S.value, a.S.value);
}

TEST(SteadyState, TargetErrorStopsEarlyOnceReached) {
  RunParams p = paper_point(3);
  p.strain = 200.0;       // cap
  p.target_error = 0.05;  // 5 % on S
  const RunResult r = run_state_point(p);
  EXPECT_TRUE(r.target_reached);
  EXPECT_LT(r.strain, 200.0);
  EXPECT_LE(r.S.err, 0.05 * r.S.value * 1.0001);
}

TEST(SteadyState, UnjammedStressFollowsBagnoldScalingInGdot) {
  // Far below phi_J, S ~ gdot^2 (Eq. (unjammed:scaling), Bagnold): halving
  // gdot divides S by about 4.
  RunParams p = paper_point(5);
  p.phi = 0.70;
  p.gdot = 2e-3;
  p.strain = 20.0;
  const RunResult a = run_state_point(p);
  p.gdot = 1e-3;
  const RunResult b = run_state_point(p);
  const double ratio = a.S.value / b.S.value;
  const double err = ratio * std::hypot(a.S.err / a.S.value, b.S.err / b.S.value);
  EXPECT_NEAR(ratio, 4.0, std::max(4.0 * err, 0.4));
}

}  // namespace
}  // namespace jamscale

namespace jamscale {
namespace {

// A short, fast shear (2000 steps) with many list filterings and cell builds.
RunParams short_fast_shear() {
  RunParams p = paper_point(9);
  p.phi = 0.84;
  p.n = 256;
  p.gdot = 1e-2;
  p.strain = 4.0;
  return p;
}

TEST(Checkpoint, ResumedRunIsIdenticalToTheBitToAnUninterruptedOne) {
  for (int dim : {2, 3}) {
    RunParams p = short_fast_shear();
    p.dim = dim;
    p.phi = dim == 2 ? 0.84 : 0.64;
    const RunResult whole = run_state_point(p);
    auto first = PointRun::start(p);
    first->advance(777);  // strain 1.55 of 4, not a multiple of the sampling interval
    ASSERT_FALSE(first->finished());
    const PointCheckpoint c = first->checkpoint();
    // The inner list was filtered after the last cell build: both are kept.
    EXPECT_EQ(c.dim(), dim);
    std::visit(
        [&](const auto& st) {
          EXPECT_GT(st.list.time0, st.list.outer_time0) << "D = " << dim;
          EXPECT_NE(st.list.x0, st.list.outer_x0);
        },
        c.simulation);
    first.reset();
    auto second = PointRun::resume(p, &c);
    while (!second->advance(3001)) {
    }
    const RunResult resumed = second->result();
    EXPECT_EQ(resumed.steps, whole.steps);
    EXPECT_EQ(resumed.S.value, whole.S.value) << "D = " << dim;
    EXPECT_EQ(resumed.P.value, whole.P.value);
    EXPECT_EQ(resumed.T.value, whole.T.value);
    EXPECT_EQ(resumed.Z.value, whole.Z.value);
    EXPECT_EQ(resumed.S.err, whole.S.err);
    EXPECT_EQ(resumed.list_builds, whole.list_builds);
    ASSERT_EQ(resumed.series.size(), whole.series.size());
    EXPECT_EQ(resumed.series.back().S, whole.series.back().S);
  }
}

// A checkpoint from before the two-level list has one list, built at x0
// and time0: it resumes as if the cells had been searched then.
TEST(Checkpoint, ACheckpointWithoutTheOuterListResumes) {
  RunParams p = short_fast_shear();
  const RunResult whole = run_state_point(p);
  auto first = PointRun::start(p);
  first->advance(777);
  ASSERT_FALSE(first->finished());
  PointCheckpoint c = first->checkpoint();
  auto& st = std::get<SimulationState<2>>(c.simulation);
  for (auto& axis : st.list.outer_x0) axis.clear();
  st.list.outer_time0 = 0.0;
  auto second = PointRun::resume(p, &c);
  while (!second->advance(3001)) {
  }
  const RunResult resumed = second->result();
  EXPECT_EQ(resumed.steps, whole.steps);
  // Another trajectory after the resume (other cell builds), the same state.
  for (auto f : {&RunResult::S, &RunResult::P, &RunResult::T}) {
    const Estimate &a = whole.*f, &b = resumed.*f;
    EXPECT_LT(std::abs(a.value - b.value), 4.0 * std::hypot(a.err, b.err)) << a.value << " " << b.value;
  }
}

TEST(Checkpoint, GOfRSurvivesACheckpointFileBitForBit) {
  RunParams p = short_fast_shear();
  p.gr_r_max = 2.0;
  p.gr_dr = 0.05;
  p.gr_every = 2;
  const RunResult whole = run_state_point(p);
  ASSERT_TRUE(whole.pair_correlation);
  auto first = PointRun::start(p);
  first->advance(1301);  // strain 2.6: in steady state, g(r) chunks under way
  ASSERT_FALSE(first->finished());
  const std::string path = ::testing::TempDir() + "/gr_checkpoint.h5";
  const PointIdentity id{"hash", 0, p};
  write_checkpoint(path, first->checkpoint(), id);
  first.reset();
  const PointCheckpoint c = read_checkpoint(path, id);
  ASSERT_TRUE(c.pair_correlation);
  EXPECT_GT(c.pair_correlation->configurations, 0);
  auto second = PointRun::resume(p, &c);
  while (!second->advance(997)) {
  }
  const RunResult resumed = second->result();
  ASSERT_TRUE(resumed.pair_correlation);
  const auto &a = *whole.pair_correlation, &b = *resumed.pair_correlation;
  EXPECT_EQ(a.configurations, b.configurations);
  ASSERT_EQ(a.g.size(), b.g.size());
  for (std::size_t i = 0; i < a.g.size(); ++i) {
    EXPECT_EQ(a.g[i].value, b.g[i].value) << "bin " << i;
    EXPECT_EQ(a.g[i].err, b.g[i].err) << "bin " << i;
  }
  // The point file keeps g(r) and its errors.
  const std::string pf = ::testing::TempDir() + "/gr_point.h5";
  write_point_file(pf, p, resumed, {{"test", "1"}});
  const PointRecord rec = read_point_file(pf);
  ASSERT_TRUE(rec.result.pair_correlation);
  EXPECT_EQ(rec.result.pair_correlation->g[30].value, b.g[30].value);
  EXPECT_EQ(rec.result.pair_correlation->g[30].err, b.g[30].err);
  EXPECT_EQ(first_peak(*rec.result.pair_correlation).g0, first_peak(b).g0);
  // A checkpoint without g(r) does not resume a run that asks for it.
  RunParams q = p;
  q.gr_r_max = 0.0;
  auto plain = PointRun::start(q);
  plain->advance(500);
  const PointCheckpoint pc = plain->checkpoint();
  EXPECT_THROW(PointRun::resume(p, &pc), std::invalid_argument);
}

}  // namespace
}  // namespace jamscale
