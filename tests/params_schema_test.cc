// The state point's inputs are described once (sim/run/params_schema.h), and
// every format carries every field of that description: the scene file, the
// point file (with the identity check that compares them), and the command
// line with its JSON. Each test walks the schema, so a field added there and
// forgotten in one format fails here without a line added by hand.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "params_schema.h"
#include "point_file.h"
#include "run.h"
#include "scene.h"
#include "shell.h"
#include "simulate_tools.h"

namespace jamscale {
namespace {

namespace fs = std::filesystem;

// A state point whose every input but dim and law differs from RunParams'
// default, valid and quick to run (at most 4000 steps of 256 grains): a
// 256-grain box at phi 0.8 is too small for 3D, and the LJ law would make
// Delta, k and the JSON's delta moot; both are varied in the file test.
RunParams every_field_set() {
  RunParams p;
  p.dim = 2;
  p.dispersion = Dispersion::bi;
  p.law.law = ElasticLaw::power;
  p.law.delta = 1.5;
  p.law.damping = Damping::hertz;
  p.law.k = 2.0;
  p.law.eta = 0.5;
  p.law.epsilon = 3.0;
  p.phi = 0.8;
  p.gdot = 1e-2;
  p.n = 256;
  p.dt = 0.05;
  p.strain = 2.0;
  p.discard_strain = 0.5;
  p.target_error = 0.5;
  p.target_observable = "P";
  p.seed = 9;
  p.sample_every = 20;
  p.skin = 0.25;
  p.threads = 2;
  p.gr_r_max = 3.0;
  p.gr_dr = 0.05;
  p.gr_r_min = 0.5;
  p.gr_every = 3;
  return p;
}

TEST(ParamsSchema, EveryFieldIsSetAwayFromItsDefaultByTheTestPoint) {
  const RunParams d, p = every_field_set();
  for (const ParamField& f : param_fields())
    if (f.name != "dim" && f.name != "law") EXPECT_FALSE(f.same(p, d)) << f.name << " is " << f.shown(d) << " in both";
  EXPECT_EQ(param_fields().size(), 24u);  // RunParams' inputs (series_rows is storage, not an input)
  EXPECT_THROW(param_field("no_such"), std::out_of_range);
}

TEST(ParamsSchema, ASceneCarriesEveryFieldWithASceneKey) {
  Scene s;
  s.name = "schema";
  s.base = every_field_set();
  s.phi = {s.base.phi};
  s.gdot = {s.base.gdot};
  const Scene back = parse_scene_text(scene_to_toml(s, "schema test"), "schema.toml");
  const RunParams q = back.point(0);
  int checked = 0;
  for (const ParamField& f : param_fields()) {
    if (f.scene_key.empty()) continue;
    EXPECT_TRUE(f.same(q, s.base)) << f.scene_key << ": " << f.shown(q) << ", not " << f.shown(s.base);
    ++checked;
  }
  EXPECT_EQ(checked, 23);  // all but threads, which is how a scan runs, not what
}

TEST(ParamsSchema, APointFileRecordsEveryFieldAndTheIdentityCheckComparesEach) {
  const RunParams p = every_field_set();
  const RunResult r = run_state_point(p);
  const std::string path = ::testing::TempDir() + "/schema_" + std::to_string(getpid()) + ".h5";
  write_point_file(path, p, r, {});
  const PointRecord rec = read_point_file(path);
  for (const ParamField& f : param_fields())
    EXPECT_TRUE(f.same(rec.params, p)) << f.name << ": " << f.shown(rec.params) << ", not " << f.shown(p);
  EXPECT_EQ(inputs_mismatch(rec.params, p), "");
  // The two fields left at their defaults, set too (the file does not check
  // its inputs against its results).
  RunParams other = p;
  other.dim = 3;
  other.law.law = ElasticLaw::lj;
  write_point_file(path, other, r, {});
  EXPECT_EQ(inputs_mismatch(read_point_file(path).params, other), "");
  EXPECT_EQ(read_point_file(path).params.dim, 3);
  EXPECT_EQ(read_point_file(path).params.law.law, ElasticLaw::lj);
  fs::remove(path);
  // Each physics and g(r) input, changed alone, is named by the check.
  for (const ParamField& f : param_fields()) {
    RunParams q = p;
    if (f.kind == ParamField::Kind::text) {
      for (const char* other : {"poly", "lj", "linear", "S"}) f.set_text(q, other);
    } else {
      f.set_number(q, f.number(p) + 1.0);
    }
    ASSERT_FALSE(f.same(q, p)) << f.name;
    const std::string said = inputs_mismatch(p, q);
    if (f.role == ParamField::Role::how)
      EXPECT_EQ(said, "") << f.name;
    else
      EXPECT_EQ(said.rfind(f.name + " " + f.shown(p) + ", not " + f.shown(q), 0), 0u) << f.name << ": " << said;
  }
}

// With several differences the check names the first physics number, then
// g(r), then the names: the order its one-line message always had.
TEST(ParamsSchema, TheIdentityCheckNamesNumbersBeforeGOfRBeforeNames) {
  const RunParams p = every_field_set();
  RunParams q = p;
  q.dispersion = Dispersion::poly;
  q.gr_every = 4;
  EXPECT_EQ(inputs_mismatch(p, q).rfind("gr_every 3, not 4", 0), 0u) << inputs_mismatch(p, q);
  q.skin = 0.3;
  EXPECT_EQ(inputs_mismatch(p, q).rfind("skin 0.25, not ", 0), 0u) << inputs_mismatch(p, q);
  RunParams old = p;  // a file from before g(r) was recorded
  old.gr_r_max = NAN;
  RunParams r = p;
  r.gr_every = 4;
  EXPECT_EQ(inputs_mismatch(old, r), "");
}

TEST(ParamsSchema, TheCommandLineTakesEveryFieldAndItsJsonRecordsEach) {
  const RunParams p = every_field_set();
  const std::string dir = ::testing::TempDir() + "/schema_cli_" + std::to_string(getpid());
  fs::create_directories(dir);
  std::string cmd = std::string(JAMSCALE_BINARY) + " simulate --quiet --json " + dir + "/s.json --structure " + dir +
                    "/g.json";
  for (const ParamField& f : param_fields()) cmd += " " + cli::option_of(f.name) + " " + f.shown(p);
  const testing::Outcome o = testing::sh(cmd);
  ASSERT_EQ(o.status, 0) << cmd << "\n" << o.out;
  const nlohmann::json in = nlohmann::json::parse(std::ifstream(dir + "/s.json"))["inputs"];
  for (const ParamField& f : param_fields()) {
    ASSERT_TRUE(in.contains(f.name)) << f.name;
    if (f.kind == ParamField::Kind::text)
      EXPECT_EQ(in[f.name].get<std::string>(), f.text(p)) << f.name;
    else
      EXPECT_EQ(in[f.name].get<double>(), f.number(p)) << f.name;
  }
  // The seed as given, to the last of its 64 bits (beyond a double's whole numbers).
  const std::string big = std::string(JAMSCALE_BINARY) + " simulate --quiet --n 64 --phi 0.8 --gdot 1e-2 --strain 0.2 " +
                          "--discard-strain 0.1 --seed 18446744073709551557 --json " + dir + "/big.json";
  ASSERT_EQ(testing::sh(big).status, 0) << big;
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(dir + "/big.json"))["inputs"]["seed"].get<std::uint64_t>(),
            18446744073709551557ull);
  fs::remove_all(dir);
}

// A scene that sets nothing but its grid runs with RunParams' defaults, and a
// bare [structure] with RunParams::gr_r_max_when_on: the reader takes every
// default from the schema, not from a table of its own.
TEST(ParamsSchema, ASceneThatSetsNothingRunsWithEveryDefault) {
  const std::string grid = "[grid]\nphi = [0.84]\ngdot = [1e-3]\n";
  const RunParams d;
  const RunParams q = parse_scene_text(grid, "bare.toml").point(0);
  for (const ParamField& f : param_fields())
    if (f.name != "seed") EXPECT_TRUE(f.same(q, d)) << f.name << ": " << f.shown(q) << ", not " << f.shown(d);
  EXPECT_EQ(q.seed, d.seed);  // point 0's seed is the scene's
  const RunParams g = parse_scene_text(grid + "[structure]\n", "bare.toml").point(0);
  EXPECT_EQ(g.gr_r_max, RunParams::gr_r_max_when_on);
  EXPECT_EQ(cli::shown_defaults().gr_r_max, RunParams::gr_r_max_when_on);
  for (const char* name : {"gr_dr", "gr_r_min", "gr_every"}) EXPECT_TRUE(param_field(name).same(g, d)) << name;
}

// Each integer is refused, where it is read, beyond what its member holds;
// the seed reaches its 64th bit from the command line.
TEST(ParamsSchema, IntegersBeyondTheirMemberAreRefusedAtEachEdge) {
  RunParams p;
  EXPECT_THROW(cli::set_param(p, param_field("n"), "4294967360"), cli::InvalidValue);
  EXPECT_THROW(cli::set_param(p, param_field("seed"), "-3"), cli::InvalidValue);
  EXPECT_THROW(cli::set_param(p, param_field("dim"), "2.5"), cli::InvalidValue);
  EXPECT_THROW(cli::set_param(p, param_field("phi"), "dense"), cli::InvalidValue);
  EXPECT_THROW(cli::set_param(p, param_field("law"), "hooke"), cli::InvalidValue);
  cli::set_param(p, param_field("seed"), "18446744073709551615");
  EXPECT_EQ(p.seed, 18446744073709551615ull);
  cli::set_param(p, param_field("n"), "-7");  // held; check_run_params refuses it
  EXPECT_EQ(p.n, -7);
  try {
    cli::set_param(p, param_field("seed"), "-3");
    ADD_FAILURE() << "a negative seed was taken";
  } catch (const cli::InvalidValue& e) {
    EXPECT_EQ(std::string(e.what()), "--seed -3: accepted range 0 to 18446744073709551615 (a negative value would wrap around)");
  }
}

// --help shows every field's option with its schema help and default.
TEST(ParamsSchema, TheCommandLinesHelpShowsEveryFieldAndDefault) {
  const testing::Outcome o = testing::sh(std::string(JAMSCALE_BINARY) + " simulate --help");
  ASSERT_EQ(o.status, 0) << o.out;
  for (const ParamField& f : param_fields()) {
    const std::string option = cli::option_of(f.name);
    const auto at = o.out.find("  " + option + " ");
    ASSERT_NE(at, std::string::npos) << option << "\n" << o.out;
    const std::string line = o.out.substr(at, o.out.find('\n', at) - at);
    EXPECT_NE(line.find(f.help.substr(0, 30)), std::string::npos) << line;
    if (f.name == "dt") continue;  // the law's
    const std::string shown = f.kind == ParamField::Kind::number ? cli::str(f.number(cli::shown_defaults()))
                                                                : f.shown(cli::shown_defaults());
    EXPECT_NE(line.find("=" + shown + " "), std::string::npos) << line;
  }
}

}  // namespace
}  // namespace jamscale
