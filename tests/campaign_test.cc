// Campaigns kept in a repository (sim/scan/campaign.cc): pack, then resume a
// fresh directory from the packed points with generate --from.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "scan_helpers.h"
#include "grid.h"
#include "point_file.h"
#include "run.h"
#include "scene.h"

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

}  // namespace
}  // namespace jamscale
