// The stored series: rows are exact means of blocks of consecutive
// measurements, checkpoints continue it bit for bit, old checkpoints that kept
// every measurement are reblocked, and a run's results do not depend on how
// long the stored series may grow.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "point_file.h"
#include "run.h"
#include "series_blocks.h"
#include "statistics.h"

namespace jamscale {
namespace {

SeriesRow measurement(long i) {
  const double x = static_cast<double>(i);
  return {1e-3 * x, 1.0 + std::sin(x), 2.0 + std::cos(0.3 * x), x * x, 0.5 * x, -x, std::sqrt(x)};
}

// The mean of measurements [first, first + count), strain the first's.
SeriesRow block_mean(long first, long count) {
  SeriesRow m = measurement(first);
  for (long i = first + 1; i < first + count; ++i) {
    const SeriesRow r = measurement(i);
    m.T += r.T, m.S += r.S, m.P += r.P, m.Z += r.Z, m.S_kinetic += r.S_kinetic, m.P_kinetic += r.P_kinetic;
  }
  m.T /= count, m.S /= count, m.P /= count, m.Z /= count, m.S_kinetic /= count, m.P_kinetic /= count;
  return m;
}

void expect_rows_near(const SeriesRow& a, const SeriesRow& b, double tol) {
  EXPECT_EQ(a.strain, b.strain);
  for (auto f : {&SeriesRow::T, &SeriesRow::S, &SeriesRow::P, &SeriesRow::Z, &SeriesRow::S_kinetic, &SeriesRow::P_kinetic})
    EXPECT_NEAR(a.*f, b.*f, tol * (1.0 + std::abs(b.*f)));
}

TEST(SeriesBlocks, RowsAreMeansOfPowerOfTwoBlocks) {
  SeriesBlocks s(64);
  const long n = 1000;
  for (long i = 0; i < n; ++i) s.push(measurement(i), 10.0 * i);
  // 1000 measurements in fewer than 64 rows: blocks of 16 (62 rows and 8 left).
  EXPECT_EQ(s.block(), 16);
  ASSERT_EQ(s.rows().size(), 62u);
  EXPECT_EQ(s.measurements(), n);
  for (std::size_t k = 0; k < s.rows().size(); ++k) {
    const long first = static_cast<long>(k) * s.block();
    expect_rows_near(s.rows()[k], block_mean(first, s.block()), 1e-13);
    EXPECT_EQ(s.walls()[k], 10.0 * first);
  }
}

TEST(SeriesBlocks, ACheckpointContinuesBitForBit) {
  SeriesBlocks whole(64), first(64);
  for (long i = 0; i < 999; ++i) whole.push(measurement(i), i);
  for (long i = 0; i < 537; ++i) first.push(measurement(i), i);  // mid-block
  SeriesBlocks second(64);
  second.restore(first.state());
  for (long i = 537; i < 999; ++i) second.push(measurement(i), i);
  ASSERT_EQ(second.rows().size(), whole.rows().size());
  for (std::size_t k = 0; k < whole.rows().size(); ++k) {
    EXPECT_EQ(second.rows()[k].S, whole.rows()[k].S);
    EXPECT_EQ(second.rows()[k].strain, whole.rows()[k].strain);
  }
  EXPECT_EQ(second.measurements(), whole.measurements());
  EXPECT_EQ(second.state().partial_sum.T, whole.state().partial_sum.T);
}

TEST(SeriesBlocks, AnOldCheckpointOfEveryMeasurementIsReblocked) {
  // 1001 rows of one measurement each, as checkpoints kept them before: the
  // odd last one becomes the partial block; the result is what pushing them
  // one by one gives.
  SeriesBlocks::State old;
  for (long i = 0; i < 1001; ++i) {
    old.rows.push_back(measurement(i));
    old.walls.push_back(i);
  }
  old.measurements = 1001;
  SeriesBlocks restored(64), pushed(64);
  restored.restore(old);
  for (long i = 0; i < 1001; ++i) pushed.push(measurement(i), i);
  EXPECT_EQ(restored.block(), pushed.block());
  ASSERT_EQ(restored.rows().size(), pushed.rows().size());
  for (std::size_t k = 0; k < pushed.rows().size(); ++k) expect_rows_near(restored.rows()[k], pushed.rows()[k], 1e-13);
  for (long i = 1001; i < 1100; ++i) restored.push(measurement(i), i), pushed.push(measurement(i), i);
  ASSERT_EQ(restored.rows().size(), pushed.rows().size());
  expect_rows_near(restored.rows().back(), pushed.rows().back(), 1e-13);
  EXPECT_THROW(SeriesBlocks(7), std::invalid_argument);
}

TEST(SeriesBlocks, ARunsResultsDoNotDependOnTheStoredLength) {
  RunParams p;  // 2D poly, Delta = 1: 5000 measurements
  p.phi = 0.84;
  p.n = 256;
  p.gdot = 1e-2;
  p.strain = 100.0;
  p.discard_strain = 5.0;
  p.seed = 4;
  const RunResult full = run_state_point(p);
  p.series_rows = 256;
  const RunResult blocked = run_state_point(p);
  EXPECT_EQ(full.series_block, 1);
  EXPECT_EQ(blocked.series_block, 32);
  EXPECT_LT(blocked.series.size(), 256u);
  // The same measurements. Where the transient is cut is chosen afresh on
  // each series (detect_transient's best of 41 cuts can move far when the
  // choice is flat), so the full series is taken from the blocked run's cut:
  // then the means agree far below the error bars, and the error bars come
  // from the same blocking levels.
  std::size_t first = 0;
  while (first < full.series.size() && full.series[first].strain < blocked.discarded_strain) ++first;
  EXPECT_NEAR(static_cast<double>(full.series.size() - first), static_cast<double>(blocked.samples_used),
              blocked.series_block);
  for (auto [f, row] : {std::pair{&RunResult::S, &SeriesRow::S}, std::pair{&RunResult::P, &SeriesRow::P},
                        std::pair{&RunResult::T, &SeriesRow::T}, std::pair{&RunResult::Z, &SeriesRow::Z}}) {
    std::vector<double> c;
    for (std::size_t k = first; k < full.series.size(); ++k) c.push_back(full.series[k].*row);
    const Estimate a = blocking_mean(c);
    const Estimate& b = blocked.*f;
    EXPECT_LT(std::abs(a.value - b.value), 0.3 * a.err) << a.value << " " << b.value << " +- " << a.err;
    EXPECT_NEAR(b.err / a.err, 1.0, 0.4) << a.err << " " << b.err;
  }
}

TEST(SeriesBlocks, PointFilesAndCheckpointsKeepTheBlocks) {
  RunParams p;
  p.phi = 0.84;
  p.n = 128;
  p.gdot = 1e-2;
  p.strain = 10.0;
  p.discard_strain = 1.0;
  p.series_rows = 64;
  const std::string dir = ::testing::TempDir();
  auto run = PointRun::start(p);
  run->advance(2357);
  const PointIdentity id{"h", 0, p};
  write_checkpoint(dir + "/blocks.ckpt.h5", run->checkpoint(), id);
  const PointCheckpoint c = read_checkpoint(dir + "/blocks.ckpt.h5", id);
  EXPECT_GT(c.series.block, 1);
  EXPECT_EQ(c.series.measurements, 236);
  auto resumed = PointRun::resume(p, &c);
  while (!resumed->advance(1000)) {
  }
  while (!run->advance(1000)) {
  }
  const RunResult a = run->result(), b = resumed->result();
  EXPECT_EQ(a.S.value, b.S.value);
  EXPECT_EQ(a.series.size(), b.series.size());
  write_point_file(dir + "/blocks.h5", p, a, {});
  const PointRecord rec = read_point_file(dir + "/blocks.h5");
  EXPECT_EQ(rec.result.series_block, a.series_block);
  EXPECT_EQ(rec.result.series.size(), a.series.size());
}

}  // namespace
}  // namespace jamscale
