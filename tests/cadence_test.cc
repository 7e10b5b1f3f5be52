// The automatic measuring cadence (sim/run/cadence.h): a measuring step moves the
// grains exactly as a plain one, so a sparser cadence samples the same
// trajectory; and it keeps means and error bars.
#include <gtest/gtest.h>

#include <cmath>
#include <variant>

#include "cadence.h"
#include "run.h"
#include "statistics.h"

namespace jamscale {
namespace {

// The statistical inefficiencies bench/cadence_probe measured (2D poly,
// N = 2000, dt = 0.2; docs/speed-accuracy.md), the shortest of T, S and P at
// each state point, in steps. The rule must leave at least 15 samples in each.
TEST(Cadence, RuleLeavesManySamplesPerCorrelationTime) {
  struct Seen {
    double phi, gdot, g_steps;
  };
  for (const Seen s : {Seen{0.843, 1e-4, 734}, Seen{0.843, 1e-5, 2111}, Seen{0.856, 1e-5, 465},
                       Seen{0.834, 1e-5, 5937}, Seen{0.843, 1e-6, 3.97e4}}) {
    const int every = auto_sample_every(s.gdot, 0.2);
    EXPECT_GE(s.g_steps / every, 15.0) << "phi " << s.phi << " gdot " << s.gdot;
    EXPECT_EQ(every % kBaseSampleEvery, 0);
  }
  // At large rates the old cadence; sparser only where correlation times are long.
  EXPECT_EQ(auto_sample_every(1e-3, 0.2), 10);
  EXPECT_EQ(auto_sample_every(4e-5, 0.2), 10);
  EXPECT_GT(auto_sample_every(1e-6, 0.2), 5 * auto_sample_every(1e-4, 0.2));
  EXPECT_EQ(resolved_sample_every(7, 1e-6, 0.2), 7);
}

RunParams small_point(double gdot, int sample_every) {
  RunParams p;
  p.dim = 2;
  p.n = 256;
  p.phi = 0.85;
  p.gdot = gdot;
  p.sample_every = sample_every;
  p.seed = 5;
  p.series_rows = std::size_t(1) << 22;  // every measurement kept
  return p;
}

// Auto (30 steps at gdot = 1e-5) against every 10 steps: the same positions
// and velocities bit for bit, and the auto run's measurements are every third
// of the other's, through list builds.
TEST(Cadence, SparserMeasuringSamplesTheSameTrajectory) {
  RunParams dense = small_point(1e-5, 10), sparse = small_point(1e-5, 0);
  dense.strain = sparse.strain = 0.02;
  dense.discard_strain = sparse.discard_strain = 0.0;
  auto a = PointRun::start(dense), b = PointRun::start(sparse);
  a->advance(6000);
  b->advance(6000);
  const PointCheckpoint ca = a->checkpoint(), cb = b->checkpoint();
  const auto& sa = std::get<SimulationState<2>>(ca.simulation);
  const auto& sb = std::get<SimulationState<2>>(cb.simulation);
  ASSERT_GT(sa.list.builds, 2);
  EXPECT_EQ(sa.particles.x, sb.particles.x);
  EXPECT_EQ(sa.particles.v, sb.particles.v);
  const auto& ra = ca.series.rows;
  const auto& rb = cb.series.rows;
  ASSERT_EQ(rb.size(), 200u);
  ASSERT_EQ(ra.size(), 600u);
  for (std::size_t i = 0; i < rb.size(); ++i) {
    EXPECT_EQ(rb[i].T, ra[3 * i].T) << i;
    EXPECT_EQ(rb[i].S, ra[3 * i].S) << i;
    EXPECT_EQ(rb[i].P, ra[3 * i].P) << i;
  }
  EXPECT_EQ(b->result().sample_every, 30);
}

// Means and error bars at the auto cadence against every 10 steps, on one
// run's series (the sparse series is every third measurement, as above): the
// means agree within a fifth of an error bar and the errors within 25 %.
TEST(Cadence, AutoKeepsMeansAndErrorBars) {
  RunParams p = small_point(1e-5, 10);
  p.strain = 1.2;
  p.discard_strain = 0.4;
  const RunResult r = run_state_point(p);
  std::size_t first = 0;
  while (first < r.series.size() && r.series[first].strain < r.discarded_strain) ++first;
  const int thin = auto_sample_every(p.gdot, p.dt) / 10;
  ASSERT_EQ(thin, 3);
  for (double SeriesRow::*field : {&SeriesRow::T, &SeriesRow::S, &SeriesRow::P}) {
    std::vector<double> all, sparse;
    for (std::size_t i = first; i < r.series.size(); ++i) all.push_back(r.series[i].*field);
    for (std::size_t i = first; i < r.series.size(); i += thin) sparse.push_back(r.series[i].*field);
    const Estimate ea = blocking_mean(all), es = blocking_mean(sparse);
    EXPECT_NEAR(es.value, ea.value, 0.2 * ea.err);
    EXPECT_NEAR(es.err / ea.err, 1.0, 0.25);
  }
  EXPECT_GT(r.correlation_steps, 10.0 * auto_sample_every(p.gdot, p.dt));
}

}  // namespace
}  // namespace jamscale

namespace jamscale {
namespace {

// The per-strain cost of jamscale bench: the parts add up to the clocked
// time, the cadence is the automatic one, and the cost is the time per step
// over the strain per step.
TEST(StrainCost, PartsAddUpAndTheCostIsPerUnitStrain) {
  RunParams p = small_point(1e-5, 0);
  const StrainCost c = measure_strain_cost(p, 100, 900);
  EXPECT_EQ(c.sample_every, 30);
  EXPECT_NEAR(c.lists + c.forces + c.measured_forces + c.measure + c.update, 1.0, 1e-12);
  // The clocks cover the step: nothing big happens outside the parts. (Wall clocks: on a loaded machine, a
  // time slice lost between two laps counts outside, and this run lasts only a few of them; 0.9 failed there
  // once in ctest -j2 beside a campaign on both cores.)
  EXPECT_GT(c.clocked, 0.5);
  EXPECT_LE(c.clocked, 1.0);
  EXPECT_GT(c.forces, c.measured_forces);  // 29 plain steps to one measuring one
  EXPECT_GT(c.measured_forces, 0.0);
  EXPECT_NEAR(c.cpu_seconds_per_strain, c.ns_per_particle_step * 1e-9 * p.n / (p.gdot * p.dt),
              1e-9 * c.cpu_seconds_per_strain);
  // In 2D the vector kernel does a plain step's kick and drift in its pass 2, and says so; the scalar loop and
  // 3D keep the update a part of its own.
  EXPECT_TRUE(c.update_in_pair_loop);
  RunParams scalar = p;
  scalar.simd = false;
  EXPECT_FALSE(measure_strain_cost(scalar, 10, 60).update_in_pair_loop);
  RunParams three = p;
  three.dim = 3;
  three.phi = 0.64;
  EXPECT_FALSE(measure_strain_cost(three, 10, 60).update_in_pair_loop);
}

}  // namespace
}  // namespace jamscale
