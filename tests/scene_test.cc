// Scene files (sim/scan/scene.cc): defaults, ranges and one-line errors, the
// identity that decides which files a scan may reuse, the shipped scenes.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "scan_helpers.h"
#include "scene.h"

namespace jamscale {
namespace {

namespace fs = std::filesystem;
using namespace testing;

// --- scenes ---------------------------------------------------------------

std::string scene_error(const std::string& text) {
  try {
    parse_scene_text(text, "s.toml");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

TEST(Scene, DefaultsAndRanges) {
  const Scene s = parse_scene_text(R"([grid]
phi_range = { from = 0.80, to = 0.88, count = 5 }
gdot_log = { from = 1e-6, to = 1e-3, per_decade = 2 })",
                                   "s.toml");
  EXPECT_EQ(s.base.dim, 2);
  EXPECT_EQ(s.base.n, 500);
  EXPECT_EQ(s.base.dt, 0.2);
  ASSERT_EQ(s.phi.size(), 5u);
  EXPECT_DOUBLE_EQ(s.phi[2], 0.84);
  ASSERT_EQ(s.gdot.size(), 7u);
  EXPECT_EQ(s.gdot.front(), 1e-6);
  EXPECT_EQ(s.gdot.back(), 1e-3);
  EXPECT_NEAR(s.gdot[2], 1e-5, 1e-18);
  EXPECT_EQ(s.points(), 35u);
  EXPECT_EQ(s.point(8).phi, s.phi[1]);
  EXPECT_EQ(s.point(8).gdot, s.gdot[1]);
  EXPECT_EQ(s.point(8).seed, 1u + 8u);
  const Scene lj = parse_scene_text("[contact]\nlaw = \"lj\"\n[grid]\nphi = [0.6]\ngdot = [1e-3]\n", "s.toml");
  EXPECT_EQ(lj.base.dt, 0.01);  // the paper's LJ step
  // Delta < 1: 0.2 heats the system (docs/results.md), 0.05 does not.
  EXPECT_EQ(parse_scene_text("[contact]\ndelta = 0.5\n[grid]\nphi = [0.84]\ngdot = [1e-3]\n", "s.toml").base.dt, 0.05);
}

TEST(Scene, ErrorsNameTheKeyTheValueAndTheRange) {
  EXPECT_NE(scene_error("[grid]\nphi = [0.8]\ngdot = [1e-3]\nphy = 2\n").find("unknown key 'grid.phy'"), std::string::npos);
  EXPECT_NE(scene_error("[run]\nstrian = 3\n[grid]\nphi = [0.8]\ngdot = [1e-3]\n").find("run.strian"), std::string::npos);
  const std::string range = scene_error("[grid]\nphi = [0.8, 1.2]\ngdot = [1e-3]\n");
  EXPECT_NE(range.find("grid.phi[1] = 1.2"), std::string::npos) << range;
  EXPECT_NE(range.find("0 < phi < 1"), std::string::npos) << range;
  const std::string n = scene_error("[system]\nn = 501\n[grid]\nphi = [0.8]\ngdot = [1e-3]\n");
  EXPECT_NE(n.find("system.n = 501"), std::string::npos) << n;
  const std::string type = scene_error("[system]\nn = \"many\"\n[grid]\nphi = [0.8]\ngdot = [1e-3]\n");
  EXPECT_NE(type.find("system.n"), std::string::npos) << type;
  EXPECT_NE(type.find("integer"), std::string::npos) << type;
  EXPECT_NE(scene_error("[grid]\nphi = [0.8]\ngdot = [-1e-3]\n").find("grid.gdot[0]"), std::string::npos);
  EXPECT_NE(scene_error("[grid]\nphi = [0.8]\n").find("grid.gdot"), std::string::npos);
  EXPECT_NE(scene_error("[grid\nphi = 1").find("s.toml:1"), std::string::npos);  // syntax, with the line
  EXPECT_NE(scene_error("[contact]\ndelta = 0\n[grid]\nphi = [0.8]\ngdot = [1e-3]\n").find("contact.delta = 0"), std::string::npos);
}

// Integers are checked as the 64-bit values written, before they are
// narrowed: n = 4294967360 would otherwise run with N = 64.
TEST(Scene, LargeIntegersAreRefusedAsWrittenNotWrapped) {
  const std::string grid = "[grid]\nphi = [0.8]\ngdot = [1e-3]\n";
  for (const auto& [text, shown] : std::vector<std::pair<std::string, std::string>>{
           {"[system]\nn = 4294967360\n", "system.n = 4294967360"},
           {"[system]\nn = 100000000000\n", "system.n = 100000000000"},
           {"[system]\ndim = 4294967298\n", "system.dim = 4294967298"},
           {"[run]\nsample_every = 4294967306\n", "run.sample_every = 4294967306"},
           {"[structure]\nevery = -4294967295\n", "structure.every = -4294967295"},
           {"[run]\nseed = -3\n", "run.seed = -3"}}) {
    const std::string e = scene_error(text + grid);
    EXPECT_NE(e.find(shown), std::string::npos) << text << ": " << e;
    EXPECT_NE(e.find("accepted range"), std::string::npos) << e;
  }
}

TEST(Scene, ControlBytesInANameAreRefused) {
  const std::string e = scene_error("[scene]\nname = \"a\\u001b[31mb\"\n[grid]\nphi = [0.8]\ngdot = [1e-3]\n");
  EXPECT_NE(e.find("scene.name"), std::string::npos) << e;
  EXPECT_NE(e.find("printable text"), std::string::npos) << e;
}

TEST(Scene, AGridValueGivenTwiceIsRefused) {
  const std::string e = scene_error("[grid]\nphi = [0.84, 0.85, 0.84]\ngdot = [1e-3]\n");
  EXPECT_NE(e.find("grid.phi = 0.84 given twice"), std::string::npos) << e;
}

// The checkpoint interval is how often, not what: changing it resumes the scan.
TEST(Generate, ChangingOnlyTheCheckpointIntervalResumes) {
  const std::string d = tmpdir("ckpt_interval");
  const std::string first = write_scene(d + "_scene1", kSmall);
  ASSERT_EQ(sh(gen(first, d, "--quiet")).status, 0);
  std::string text = kSmall;
  text.replace(text.find("discard_strain = 0.5"), 20, "discard_strain = 0.5\ncheckpoint_seconds = 7");
  const std::string second = write_scene(d + "_scene2", text);
  const Outcome o = sh(gen(second, d));
  ASSERT_EQ(o.status, 0) << o.out;
  EXPECT_NE(o.out.find("6 already done"), std::string::npos) << o.out;
}

TEST(Scene, AnalysisAndStructureTables) {
  const std::string grid = "[grid]\nphi = [0.8]\ngdot = [1e-3]\n";
  const Scene s = parse_scene_text(grid + "[analysis]\nkinds = [\"viscosity\", \"g0\"]\nphi_J = 0.84285\n"
                                          "[structure]\nr_max = 2.0\ndr = 0.02\nevery = 5\n", "s.toml");
  EXPECT_EQ(s.analyses, (std::vector<std::string>{"viscosity", "g0"}));
  EXPECT_EQ(s.analysis_phi_J, 0.84285);
  EXPECT_EQ(s.base.gr_r_max, 2.0);
  EXPECT_EQ(s.point(0).gr_every, 5);
  // The scene written back keeps both.
  const Scene back = parse_scene_text(scene_to_toml(s, "x"), "back.toml");
  EXPECT_EQ(back.analyses, s.analyses);
  EXPECT_EQ(back.base.gr_dr, 0.02);
  // Analyses do not change what is simulated; g(r) does.
  EXPECT_EQ(simulation_identity(s), simulation_identity(parse_scene_text(grid + "[structure]\nr_max = 2.0\ndr = 0.02\nevery = 5\n", "s.toml")));
  EXPECT_NE(simulation_identity(s), simulation_identity(parse_scene_text(grid, "s.toml")));
  const std::string kind = scene_error(grid + "[analysis]\nkinds = [\"viscosty\"]\n");
  EXPECT_NE(kind.find("analysis.kinds = 'viscosty'"), std::string::npos) << kind;
  EXPECT_NE(kind.find("garcia_rojo"), std::string::npos) << kind;  // the accepted names
  EXPECT_NE(scene_error(grid + "[analysis]\nphi_J = 1.5\n").find("analysis.phi_J = 1.5"), std::string::npos);
  EXPECT_NE(scene_error(grid + "[analysis]\nx_max = 0\n").find("analysis.x_max = 0"), std::string::npos);
  EXPECT_NE(scene_error(grid + "[structure]\ndr = 0\n").find("structure.dr = 0"), std::string::npos);
  EXPECT_NE(scene_error(grid + "[structure]\nrmax = 2\n").find("unknown key 'structure.rmax'"), std::string::npos);
  // r_min: bins over the first peak only; kept when written back, and part of what is simulated.
  const std::string peak = grid + "[structure]\nr_min = 0.98\nr_max = 1.02\ndr = 1e-5\n";
  const Scene f = parse_scene_text(peak, "f.toml");
  EXPECT_EQ(f.point(0).gr_r_min, 0.98);
  EXPECT_EQ(parse_scene_text(scene_to_toml(f, "x"), "back.toml").base.gr_r_min, 0.98);
  EXPECT_NE(simulation_identity(f), simulation_identity(parse_scene_text(grid + "[structure]\nr_max = 1.02\ndr = 1e-5\n", "s.toml")));
  const std::string r_min = scene_error(grid + "[structure]\nr_min = 1.5\nr_max = 1.52\ndr = 0.01\n");
  EXPECT_NE(r_min.find("structure.r_min = 1.5"), std::string::npos) << r_min;
  EXPECT_NE(r_min.find("r_max - 4 dr = 1.48"), std::string::npos) << r_min;
}

TEST(Scene, ShippedScenesParse) {
  for (const auto& e : fs::recursive_directory_iterator(JAMSCALE_SOURCE_DIR "/data/scenes"))
    if (e.path().extension() == ".toml") {
      if (const auto c = load_collection(e.path().string())) {  // its scenes are loaded and checked
        EXPECT_GE(c->scenes.size(), 2u) << e.path();
        continue;
      }
      EXPECT_NO_THROW(load_scene(e.path().string())) << e.path();
    }
}

TEST(Scenes, EveryShippedSceneIsListedWithItsCost) {
  const Outcome o = sh(std::string(JAMSCALE_BINARY) + " scenes");
  ASSERT_EQ(o.status, 0) << o.out;
  for (const char* s : {"demo.toml", "paper/H_2d.toml", "paper/S_LJ.toml", "paper/yg_delta2p5.toml", "paper/S_small.toml",
                        "paper/eta_L.toml", "paper/omega.toml", "systems/mono3d_elastic.toml"})
    EXPECT_NE(o.out.find(s), std::string::npos) << s;
  EXPECT_EQ(o.out.find("cost not estimated"), std::string::npos) << o.out;
  EXPECT_EQ(o.out.find("does not parse"), std::string::npos) << o.out;
}

}  // namespace
}  // namespace jamscale
