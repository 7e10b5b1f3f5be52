// The pipeline's budget (apps/budget.cc): a scene scaled down to fit, and
// what it says it changed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "scan_helpers.h"
#include "scene.h"

namespace jamscale {
namespace {

namespace fs = std::filesystem;
using namespace testing;

TEST(Pipeline, BudgetScalesTheSceneDownAndSaysWhatChanged) {
  const std::string d = tmpdir("budget");
  std::string text = kSmall;
  text.replace(text.find("strain = 3.0"), 12, "strain = 40.0");
  // S alone: the budget and the reuse are the point here, not the fits of every observable.
  text.replace(text.find("gdot = [1e-2, 3e-3]"), 19, "gdot = [3e-2, 2e-2, 1e-2, 5e-3, 3e-3, 1e-3]\nobservables = [\"S\"]");
  const std::string scene = write_scene(d + "_scene", text);
  // A budget well below the scan's estimated cost (2 s at about 20 ns per
  // particle-step on the Zen 5 host of the sixteenth session, more on slower
  // ones): with a budget of 2 s the scan sometimes fitted as it was there.
  const Outcome o = sh(std::string(JAMSCALE_BINARY) + " pipeline " + scene + " --out " + d + " --budget 0.5s --bootstrap 0 --jobs 2");
  ASSERT_EQ(o.status, 0) << o.out;
  EXPECT_NE(o.out.find("--budget 0.5 s: estimated"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("run.strain 40 -> 20"), std::string::npos) << o.out;
  const Scene scaled = load_scene(d + "/budget-scene.toml");
  EXPECT_LT(scaled.base.strain, 40.0);
  EXPECT_GE(scaled.gdot.size(), 4u);
  EXPECT_TRUE(fs::exists(d + "/table.csv"));
  // Rerun on a loaded machine, with an analysis added: the scaled scene is
  // reused (not re-derived from a slower speed measurement) and the points stand.
  write_scene(d + "_scene", text + "[analysis]\nkinds = [\"critical\"]\nphi_J = 0.84\n");
  // The load's PIDs are killed by number: a non-interactive sh has no job
  // control, so "kill %1" left them running after the test.
  const Outcome again = sh("(yes > /dev/null & a=$!; yes > /dev/null & b=$!; " + std::string(JAMSCALE_BINARY) + " pipeline " +
                           scene + " --out " + d + " --budget 0.5s --bootstrap 0 --jobs 2; s=$?; kill $a $b; exit $s)");
  ASSERT_EQ(again.status, 0) << again.out;
  EXPECT_NE(again.out.find("reusing the scaled scene"), std::string::npos) << again.out;
  EXPECT_NE(again.out.find("0 computed"), std::string::npos) << again.out;
  EXPECT_EQ(load_scene(d + "/budget-scene.toml").analyses, std::vector<std::string>{"critical"});
  const Outcome bad = sh(std::string(JAMSCALE_BINARY) + " pipeline " + scene + " --out " + d + "_x --budget soon");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.out.find("--budget soon"), std::string::npos) << bad.out;
}

// --budget-keep picks which cut comes first once the runs are as short as they
// may be: the gdot floor (size, the default) or N (rates). --dry-run shows it
// and writes nothing.
TEST(Pipeline, BudgetKeepOrdersTheCutsAndDryRunWritesNothing) {
  const std::string d = tmpdir("budget_keep");
  const std::string scene = write_scene(d + "_scene", R"([scene]
name = "budget_keep"
[system]
n = 1000
[run]
strain = 1.5
discard_strain = 0.5
[grid]
phi = [0.82, 0.84, 0.86]
gdot = [1e-3, 5e-4, 3e-4, 2e-4, 1.5e-4, 1e-4]
)");
  // About 10 s of wall time at 20-40 ns per particle-step: a 0.5 s budget
  // needs both a smaller N and a higher floor on any machine.
  const auto dry = [&](const std::string& keep) {
    return sh(std::string(JAMSCALE_BINARY) + " pipeline " + scene + " --out " + d + " --budget 0.5s --jobs 2 --dry-run" + keep);
  };
  const Outcome size = dry(""), rates = dry(" --budget-keep rates");
  ASSERT_EQ(size.status, 0) << size.out;
  ASSERT_EQ(rates.status, 0) << rates.out;
  for (const Outcome* o : {&size, &rates}) {
    EXPECT_NE(o->out.find("system.n 1000 -> 500"), std::string::npos) << o->out;
    EXPECT_NE(o->out.find("grid.gdot: dropped 0.0001 "), std::string::npos) << o->out;
    EXPECT_NE(o->out.find("steps"), std::string::npos) << o->out;  // the cost table of the scaled scene
  }
  EXPECT_LT(size.out.find("grid.gdot: dropped"), size.out.find("system.n"));
  EXPECT_LT(rates.out.find("system.n"), rates.out.find("grid.gdot: dropped"));
  EXPECT_FALSE(fs::exists(d));
  const Outcome bad = dry(" --budget-keep both");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.out.find("--budget-keep both"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("size or rates"), std::string::npos) << bad.out;
}

}  // namespace
}  // namespace jamscale
