// Campaigns kept in a repository (sim/scan/campaign.cc): pack, then resume a
// fresh directory from the packed points with generate --from.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <utility>

#include "scan_helpers.h"
#include "grid.h"
#include "point_file.h"
#include "run.h"
#include "scene.h"
#include "table.h"

namespace jamscale {
namespace {

namespace fs = std::filesystem;
using namespace testing;

// A campaign kept in a repository: pack the finished points of a scan (and
// the checkpoint of a running one), then a fresh directory, as in a fresh
// clone, takes them with --from: nothing finished is recomputed, the running
// point resumes, and the table is the one the uninterrupted scan gives.
TEST(Campaign, PackThenGenerateFromResumesWithoutRecomputing) {
  const std::string whole = tmpdir("camp_whole"), a = tmpdir("camp_a"), packed = tmpdir("camp_packed"),
                    fresh = tmpdir("camp_fresh");
  const std::string scene = write_scene(a + "_scene", kSmall);
  ASSERT_EQ(sh(gen(scene, whole, "--quiet")).status, 0);
  // Half the scan, as an interrupted campaign leaves it: two finished points
  // and a checkpoint of a third.
  ASSERT_EQ(sh(gen(scene, a, "--shard 0/3 --quiet")).status, 0);
  const Scene sc = load_scene(scene);
  {
    auto run = PointRun::start(sc.point(1));
    run->advance(3000);
    write_checkpoint(checkpoint_path(a, 1), run->checkpoint(), {scene_hash(simulation_identity(sc)), 1, sc.point(1)});
  }
  const Outcome p = sh(std::string(JAMSCALE_BINARY) + " pack " + a + " " + packed + " --rows 32 --checkpoints");
  ASSERT_EQ(p.status, 0) << p.out;
  EXPECT_NE(p.out.find("2 new of 2 finished points"), std::string::npos) << p.out;
  EXPECT_NE(p.out.find("1 checkpoint;"), std::string::npos) << p.out;
  {
    // The cost it reports is the finished points' own wall seconds, summed
    // (each ran on one core), read here from the scan's files.
    double seconds = 0;
    for (std::size_t k = 0; k < sc.points(); ++k)
      if (fs::exists(point_path(a, k))) seconds += read_point_file(point_path(a, k)).result.wall_seconds;
    ASSERT_GT(seconds, 0.0);
    const auto at = p.out.find(" CPU hours in them");
    ASSERT_NE(at, std::string::npos) << p.out;
    const auto from = p.out.rfind(' ', at - 1) + 1;
    EXPECT_NEAR(std::stod(p.out.substr(from, at - from)), seconds / 3600, 1e-3 * seconds / 3600) << p.out;
  }
  // A packed file copied over another point's is packed again from DIR, not kept.
  fs::copy_file(point_path(packed, 3), point_path(packed, 0), fs::copy_options::overwrite_existing);
  const Outcome again = sh(std::string(JAMSCALE_BINARY) + " pack " + a + " " + packed + " --rows 32");
  ASSERT_EQ(again.status, 0) << again.out;
  EXPECT_NE(again.out.find("1 new of 2 finished points"), std::string::npos) << again.out;
  const PointRecord full = read_point_file(point_path(a, 0)), small = read_point_file(point_path(packed, 0));
  EXPECT_LE(small.result.series.size(), 32u);
  EXPECT_GT(full.result.series.size(), 32u);
  EXPECT_EQ(small.result.S.value, full.result.S.value);
  EXPECT_EQ(small.result.S.err, full.result.S.err);
  const Outcome g = sh(gen(scene, fresh, "--from " + packed));
  ASSERT_EQ(g.status, 0) << g.out;
  EXPECT_NE(g.out.find("2 finished points and 1 checkpoint taken"), std::string::npos) << g.out;
  EXPECT_NE(g.out.find("4 computed (1 resumed from checkpoints)"), std::string::npos) << g.out;
  EXPECT_NE(g.out.find("2 already done"), std::string::npos) << g.out;
  EXPECT_EQ(data_rows(fresh + "/table.csv"), data_rows(whole + "/table.csv"));
  EXPECT_EQ(data_rows(packed + "/table.csv").empty(), false);
  const Outcome bad = sh(gen(scene, tmpdir("camp_bad"), "--from " + tmpdir("camp_none")));
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.out.find("--from"), std::string::npos) << bad.out;
}


// Do the decisive table's error bars mean what they say? Its replica
// (data/tables/poly2d_delta1_n2000_replica: the same 45 points at gdot >=
// 1e-5, other seeds) is an independent run of each point, so z = (x_1 -
// x_2) / sqrt(err_1^2 + err_2^2) is standard normal where both errors are
// honest: its rms over 45 points is 1 +- 0.11. Errors half as large as they
// should be would give 2. scripts/replica-check, which docs/results.md
// quotes, prints the same rms.
TEST(Replica, TheDecisiveTablesErrorBarsMatchAnIndependentRun) {
  const std::string dir = JAMSCALE_SOURCE_DIR "/data/tables/";
  const Table a = read_table(dir + "poly2d_delta1_n2000/table.csv");
  const Table b = read_table(dir + "poly2d_delta1_n2000_replica/table.csv");
  std::map<std::pair<double, double>, std::size_t> row_of;
  for (std::size_t r = 0; r < a.rows(); ++r) row_of[{a.column("phi")[r], a.column("gdot")[r]}] = r;
  const Outcome script = sh("'" JAMSCALE_SOURCE_DIR "/scripts/replica-check' '" + dir + "poly2d_delta1_n2000/table.csv' '" +
                            dir + "poly2d_delta1_n2000_replica/table.csv'");
  ASSERT_EQ(script.status, 0) << script.out;
  for (const std::string o : {"T", "S", "P", "omega"}) {
    double sum = 0;
    int n = 0;
    for (std::size_t r = 0; r < b.rows(); ++r) {
      const auto it = row_of.find({b.column("phi")[r], b.column("gdot")[r]});
      ASSERT_NE(it, row_of.end()) << "a replica point the table lacks";
      const std::size_t k = it->second;
      const double z = (a.column(o)[k] - b.column(o)[r]) / std::hypot(a.column(o + "_err")[k], b.column(o + "_err")[r]);
      sum += z * z;
      ++n;
    }
    ASSERT_EQ(n, 45);
    const double rms = std::sqrt(sum / n);
    EXPECT_GT(rms, 0.7) << o << ": errors larger than the runs' scatter";
    EXPECT_LT(rms, 1.4) << o << ": errors smaller than the runs' scatter";
    char want[64];
    std::snprintf(want, sizeof want, "| %s | all | 45 | **%.2f**", o.c_str(), rms);
    EXPECT_NE(script.out.find(want), std::string::npos) << want << "\n" << script.out;
  }
}

}  // namespace
}  // namespace jamscale
