// Physics results stay what they were: two small scans (tests/reference/),
// run again by today's binary, give tables equal to the bit to the
// references, and a point file of the binary from before the restructuring
// of issue 17 (commit 148799a) still reads as its scan's point (the scene's
// identity, which decides resuming, is unchanged). A change that moves any
// result by a rounding fails here; one that means to must make the
// references again and say so (tests/reference/PROVENANCE.md). The vector
// pair kernel did so: its sums run in another order, and the runs part as
// round-off grows. So the tables of 148799a stay beside the references, and
// every T, S, P, omega and Z of today's scans must lie within 3 combined
// standard errors of theirs.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "point_file.h"
#include "scene.h"
#include "shell.h"
#include "table.h"

namespace jamscale {
namespace {

namespace fs = std::filesystem;

void expect_same_scan(const std::string& name) {
#if !defined(__FMA__)
  GTEST_SKIP() << "the references were made by a build with FMA (-march=native on a CPU that has it); this one has none";
#endif
  const std::string ref = std::string(JAMSCALE_SOURCE_DIR) + "/tests/reference/" + name;
  const std::string out = ::testing::TempDir() + "/reference_" + name + "_" + std::to_string(getpid());
  fs::remove_all(out);
  const std::string cmd = std::string(JAMSCALE_BINARY) + " generate " + ref + ".toml --out " + out + " --jobs 2 --quiet";
  const testing::Outcome o = testing::sh(cmd);
  ASSERT_EQ(o.status, 0) << cmd << "\n" << o.out;
  const Table before = read_table(ref + ".csv");
  const Table now = read_table(out + "/table.csv");
  const Table scalar_era = read_table(ref + "_148799a.csv");
  fs::remove_all(out);
  ASSERT_EQ(now.columns, before.columns);
  ASSERT_EQ(before.rows(), 4u);
  ASSERT_EQ(now.rows(), before.rows());
  for (std::size_t c = 0; c < before.columns.size(); ++c)
    for (std::size_t r = 0; r < before.rows(); ++r) {
      const double a = now.data[c][r], b = before.data[c][r];
      EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << before.columns[c] << ", row " << r << ": " << a
                                                               << " now, " << b << " before";
    }
  ASSERT_EQ(scalar_era.rows(), now.rows());
  for (const char* o : {"T", "S", "P", "omega", "Z"})
    for (std::size_t r = 0; r < now.rows(); ++r) {
      const double a = now.column(o)[r], b = scalar_era.column(o)[r];
      const double ea = now.column(std::string(o) + "_err")[r], eb = scalar_era.column(std::string(o) + "_err")[r];
      EXPECT_LE(std::abs(a - b), 3.0 * std::hypot(ea, eb)) << o << ", row " << r << ": " << a << " +- " << ea
                                                           << " now, " << b << " +- " << eb << " at 148799a";
    }
  // The old binary's point 0 is point 0 of today's reading of the scene: a
  // scan made before resumes instead of starting again.
  const Scene scene = load_scene(ref + ".toml");
  RunParams p = scene.point(0);
  p.threads = 0;  // any: the file records its own
  const std::string file = ref + "_point_0000.h5";
  EXPECT_NO_THROW(check_point_identity(file, read_point_file(file), {scene_hash(simulation_identity(scene)), 0, p}));
}

TEST(ReferenceScan, A2DLinearScanIsWhatItWasToTheBit) { expect_same_scan("small_2d"); }
TEST(ReferenceScan, A3DHertzScanWithATargetErrorIsWhatItWasToTheBit) { expect_same_scan("small_3d_hertz"); }

}  // namespace
}  // namespace jamscale
