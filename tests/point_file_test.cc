// Checkpoints on disk (sim/scan/point_file.cc): a state of any dimension
// survives the file bit for bit, and the checkpoints the campaign committed,
// written by earlier versions, still resume.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>
#include <variant>

#include "point_file.h"
#include "run.h"
#include "scene.h"

namespace jamscale {
namespace {

namespace fs = std::filesystem;

TEST(Checkpoint, A3DRunResumedFromItsFileIsIdenticalToTheBit) {
  RunParams p;
  p.dim = 3;
  p.dispersion = Dispersion::mono;
  p.phi = 0.64;
  p.n = 256;
  p.gdot = 1e-2;
  p.strain = 3.0;
  const RunResult whole = run_state_point(p);
  auto first = PointRun::start(p);
  first->advance(777);
  ASSERT_FALSE(first->finished());
  const std::string path = ::testing::TempDir() + "/ckpt3d_" + std::to_string(getpid()) + ".h5";
  const PointIdentity id{"hash", 4, p};
  write_checkpoint(path, first->checkpoint(), id);
  first.reset();
  const PointCheckpoint c = read_checkpoint(path, id);
  ASSERT_EQ(c.dim(), 3);
  EXPECT_TRUE(std::get<SimulationState<3>>(c.simulation).holds(256));
  EXPECT_FALSE(c.pair_correlation);
  auto second = PointRun::resume(p, &c);
  while (!second->advance(1000)) {
  }
  const RunResult resumed = second->result();
  EXPECT_EQ(resumed.steps, whole.steps);
  EXPECT_EQ(resumed.S.value, whole.S.value);
  EXPECT_EQ(resumed.T.value, whole.T.value);
  EXPECT_EQ(resumed.list_builds, whole.list_builds);
  // A 3D checkpoint does not resume a 2D point.
  RunParams q = p;
  q.dim = 2;
  q.dispersion = Dispersion::poly;
  q.phi = 0.84;
  EXPECT_THROW(PointRun::resume(q, &c), std::invalid_argument);
  fs::remove(path);
}

// The checkpoints packed into data/tables/poly2d_delta1_n2000 by the campaign
// (some from before the checkpoint held the run's State types) read, and
// their runs go on from the step they recorded.
TEST(Checkpoint, TheCampaignsCommittedCheckpointsResume) {
  const std::string dir = std::string(JAMSCALE_SOURCE_DIR) + "/data/tables/poly2d_delta1_n2000";
  if (!fs::is_directory(dir + "/checkpoints")) GTEST_SKIP() << "the campaign has no checkpoint left";
  const Scene scene = load_scene(dir + "/scene.toml");
  const std::string hash = scene_hash(simulation_identity(scene));
  const std::string legacy = scene_hash(legacy_simulation_identity(scene));
  int resumed = 0;
  for (const auto& e : fs::directory_iterator(dir + "/checkpoints")) {
    const std::string stem = e.path().stem().string();  // point_0033
    ASSERT_EQ(stem.rfind("point_", 0), 0u) << stem;
    const std::size_t k = std::stoul(stem.substr(6));
    RunParams p = scene.point(k);
    p.threads = 0;  // any: the file records its own
    const PointCheckpoint c = read_checkpoint(e.path().string(), {hash, k, p, legacy});
    ASSERT_EQ(c.dim(), 2) << stem;
    const auto& st = std::get<SimulationState<2>>(c.simulation);
    EXPECT_TRUE(st.holds(static_cast<std::size_t>(p.n))) << stem;
    p.threads = 1;
    auto run = PointRun::resume(p, &c);
    EXPECT_EQ(run->steps(), st.steps) << stem;
    EXPECT_DOUBLE_EQ(run->strain(), p.gdot * st.time) << stem;
    run->advance(20);
    EXPECT_EQ(run->steps(), st.steps + 20) << stem;
    ++resumed;
  }
  if (resumed == 0) GTEST_SKIP() << "the campaign has no checkpoint left";
}

// The campaign's packed point files, written before the inputs were written
// from the schema (sim/run/params_schema.h), read with their identity.
TEST(PointFile, TheCampaignsCommittedPointsReadAsTheirPoints) {
  const std::string dir = std::string(JAMSCALE_SOURCE_DIR) + "/data/tables/poly2d_delta1_n2000";
  const Scene scene = load_scene(dir + "/scene.toml");
  const std::string hash = scene_hash(simulation_identity(scene));
  int read = 0;
  for (const auto& e : fs::directory_iterator(dir + "/points")) {
    const std::size_t k = std::stoul(e.path().stem().string().substr(6));  // point_0001
    RunParams p = scene.point(k);
    p.threads = 0;
    const PointRecord rec = read_point_file(e.path().string());
    EXPECT_NO_THROW(check_point_identity(e.path().string(), rec, {hash, k, p})) << e.path();
    EXPECT_GT(rec.result.S.value, 0.0) << e.path();
    ++read;
  }
  EXPECT_GE(read, 58);
}

}  // namespace
}  // namespace jamscale
