// The command line: bad input gets one line naming the option, the value and
// the accepted range, a non-zero exit, and no output file.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace {

struct Outcome {
  int status;
  std::string err;
  std::string out;
};

Outcome run(const std::string& args) {
  // ctest runs the tests of this file as parallel processes: unique names.
  static int calls = 0;
  const std::string tag = std::to_string(getpid()) + "_" + std::to_string(++calls);
  const std::string errf = ::testing::TempDir() + "/cli_err_" + tag + ".txt";
  const std::string outf = ::testing::TempDir() + "/cli_out_" + tag + ".txt";
  const std::string cmd = std::string(JAMSCALE_BINARY) + " " + args + " >" + outf + " 2>" + errf;
  const int rc = std::system(cmd.c_str());
  auto slurp = [](const std::string& f) {
    std::ifstream in(f);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  return {WEXITSTATUS(rc), slurp(errf), slurp(outf)};
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

void expect_rejected(const std::string& args, const std::string& option, const std::string& value) {
  const std::string json = ::testing::TempDir() + "/never_" + std::to_string(getpid()) + ".json";
  std::filesystem::remove(json);
  const Outcome o = run("simulate " + args + " --json " + json);
  EXPECT_NE(o.status, 0) << args;
  EXPECT_EQ(lines(o.err), 1) << args << ": " << o.err;
  EXPECT_NE(o.err.find(option), std::string::npos) << args << ": " << o.err;
  EXPECT_NE(o.err.find(value), std::string::npos) << args << ": " << o.err;
  EXPECT_FALSE(std::filesystem::exists(json)) << args;
}

TEST(Cli, RejectsValuesOutOfRange) {
  expect_rejected("--phi 1.5", "--phi", "1.5");
  expect_rejected("--phi 0", "--phi", "0 < phi < 1");
  expect_rejected("--gdot -1e-3", "--gdot", "-0.001");
  expect_rejected("--dt 0", "--dt", "dt > 0");
  expect_rejected("--dt -0.1", "--dt", "-0.1");
  expect_rejected("--dt 5", "--dt", "stability");
  expect_rejected("--n 501", "--n", "multiple of 4");
  expect_rejected("--n 8", "--n", "use --n >=");
  expect_rejected("--delta 0", "--delta", "Delta > 0");
  expect_rejected("--dim 5", "--dim", "2, 3 or 4");
  expect_rejected("--dispersion tri", "--dispersion", "poly, bi or mono");
  expect_rejected("--law hooke", "--law", "power or lj");
  expect_rejected("--damping coulomb", "--damping", "linear or hertz");
  expect_rejected("--strain 1 --discard-strain 2", "--strain", "discard_strain (2)");
  expect_rejected("--eta -1", "--eta", "eta >= 0");
}

TEST(Cli, RejectsUnknownOptionsAndBadTypes) {
  Outcome o = run("simulate --bogus 3");
  EXPECT_NE(o.status, 0);
  EXPECT_EQ(lines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find("--bogus"), std::string::npos) << o.err;
  o = run("simulate --phi lots");
  EXPECT_NE(o.status, 0);
  EXPECT_EQ(lines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find("phi"), std::string::npos) << o.err;
}

// What a careful user met (issue: damaged files, races and wrapped integers):
// each is one line naming what was wrong, a non-zero exit, and no output file.
void expect_refused(const std::string& args, const std::string& needle, bool quiet_before = true) {
  const std::string json = ::testing::TempDir() + "/never_" + std::to_string(getpid()) + ".json";
  std::filesystem::remove(json);
  const Outcome o = run(args + " --json " + json);
  EXPECT_NE(o.status, 0) << args << ": " << o.err;
  EXPECT_EQ(lines(o.err), 1) << args << ": " << o.err;
  EXPECT_NE(o.err.find(needle), std::string::npos) << args << ": " << o.err;
  EXPECT_FALSE(std::filesystem::exists(json)) << args;
  if (quiet_before) {
    EXPECT_EQ(o.out.find("mode "), std::string::npos) << args << ": printed results before the error: " << o.out;
  }
}

TEST(Cli, FitAndCompareRefuseBadOptionsBeforeAnyWork) {
  const std::string t = std::string(JAMSCALE_SOURCE_DIR) + "/data/tables/poly2d_delta1_n1000/table.h5";
  expect_refused("fit " + t + " --fix phi_J=2", "--fix phi_J=2");
  expect_refused("fit " + t + " --fix phi_J=-0.5", "--fix phi_J=-0.5");
  expect_refused("fit " + t + " --fix phi_J=0.5", "within the table's phi, 0.826 to 0.856");
  expect_refused("fit " + t + " --threads -1", "--threads -1");
  expect_refused("fit " + t + " --observable T,T", "--observable T,T");
  expect_refused("fit " + t + " --observable T,Q", "a list of distinct ones");
  expect_refused("fit " + t + " --observable T,", "--observable T,");
  expect_refused("compare " + t + " --observable T,S", "one observable");
  expect_refused("fit " + t + " --observable T,S --scan", "one observable with --scan");
  expect_refused("fit " + t + " --relative-error -0.1", "--relative-error -0.1");
  expect_refused("compare " + t + " --knots 2", "--knots 2");
  expect_refused("fit " + t + " --search 9", "--search 9");
  // An unwritable --json is found before the fit, not after it.
  const Outcome o = run("fit " + t + " --json /nonexistent-dir/fit.json");
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.err.find("--json /nonexistent-dir/fit.json"), std::string::npos) << o.err;
  EXPECT_EQ(o.out.find("phi_J"), std::string::npos) << o.out;
}

// A comma list is a joint fit of those observables alone: one phi_J, each
// observable's amplitudes, and the consistency check over just them.
TEST(Cli, FitOfAListOfObservablesIsAJointFitOfThose) {
  const std::string t = std::string(JAMSCALE_SOURCE_DIR) + "/data/tables/poly2d_delta1_n1000/table.h5";
  const std::string json = ::testing::TempDir() + "/list_" + std::to_string(getpid()) + ".json";
  const Outcome o = run("fit " + t + " --observable T,S --bootstrap 0 --knots 8 --corrections off --json " + json);
  ASSERT_EQ(o.status, 0) << o.err;
  const auto j = nlohmann::json::parse(std::ifstream(json));
  EXPECT_TRUE(j.contains("A_T") && j.contains("A_S")) << j.dump();
  EXPECT_FALSE(j.contains("A_P") || j.contains("A_omega")) << j.dump();
  ASSERT_TRUE(j.contains("phi_J_consistency"));
  EXPECT_EQ(j["phi_J_consistency"]["single"].size(), 2u) << j["phi_J_consistency"].dump();
  std::filesystem::remove(json);
}

// compare halves the rates inside its --gdot-min, --gdot-max window (the
// table's rates 1e-6 to 1e-3; above 3e-5: four of them), not the table's.
TEST(Cli, CompareHalvesTheRatesOfItsWindow) {
  const std::string t = std::string(JAMSCALE_SOURCE_DIR) + "/data/tables/poly2d_delta1_n1000/table.h5";
  const std::string json = ::testing::TempDir() + "/halves_" + std::to_string(getpid()) + ".json";
  const Outcome o = run("compare " + t + " --observable T --gdot-min 3e-5 --bootstrap 0 --knots 8 --json " + json);
  ASSERT_EQ(o.status, 0) << o.err;
  const auto j = nlohmann::json::parse(std::ifstream(json));
  ASSERT_EQ(j["windows"].size(), 3u) << j.dump();
  EXPECT_EQ(j["windows"][1]["window"], "gdot <= 0.0001");
  EXPECT_EQ(j["windows"][2]["window"], "gdot >= 0.000316227766");
  // The lower half: the two rates 3.16e-5 and 1e-4 at each of the six phi.
  EXPECT_EQ(j["windows"][1]["mean-field"]["n_points"], 12) << j["windows"][1].dump().substr(0, 300);
  std::filesystem::remove(json);
}

TEST(Cli, CompareWithoutAVerdictExitsNonZeroAndWritesNoJson) {
  const std::string csv = ::testing::TempDir() + "/three_rows_" + std::to_string(getpid()) + ".csv";
  std::ofstream(csv) << "phi,gdot,S,S_err\n0.83,1e-4,1e-4,1e-6\n0.84,1e-4,2e-4,2e-6\n0.85,1e-4,3e-3,3e-5\n";
  expect_refused("compare " + csv, "no verdict", false);  // after the attempts it printed
}

TEST(Cli, NegativeSeedIsRefusedNotWrapped) { expect_refused("simulate --n 64 --seed -3", "--seed"); }

TEST(Cli, ControlBytesOfAnInputFileAreNeverPrintedRaw) {
  const std::string csv = ::testing::TempDir() + "/escape_" + std::to_string(getpid()) + ".csv";
  std::ofstream(csv) << "phi,gdot,S,S_err\n0.84,\x1b[31m1e-3,1,0.1\n";
  const Outcome o = run("fit " + csv);
  EXPECT_NE(o.status, 0);
  EXPECT_EQ(o.err.find('\x1b'), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("\\x1b[31m1e-3"), std::string::npos) << o.err;
}

TEST(Cli, ADirectoryGivenAsTheSceneIsNamedAsSuch) {
  const Outcome o = run("generate " + std::string(JAMSCALE_SOURCE_DIR) + "/data --out " + ::testing::TempDir() +
                        "/never_dir_scene --dry-run");
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.err.find("a directory, not a scene file"), std::string::npos) << o.err;
}

TEST(Cli, HelpExplainsUnitsAndDefaults) {
  const Outcome o = run("simulate --help");
  EXPECT_EQ(o.status, 0);
  for (const char* s : {"--phi", "--gdot", "--dt", "0.84", "0.001", "sigma_0", "Eq. (dis:her)", "--target-error"})
    EXPECT_NE(o.out.find(s), std::string::npos) << s;
}

TEST(Cli, SimulateWritesTheDocumentedJson) {
  const std::string json = ::testing::TempDir() + "/sim.json";
  std::filesystem::remove(json);
  const Outcome o = run("simulate --n 200 --phi 0.8 --gdot 2e-3 --strain 3 --seed 4 --json " + json);
  ASSERT_EQ(o.status, 0) << o.err;
  std::ifstream in(json);
  const auto j = nlohmann::json::parse(in);
  for (const char* k : {"T", "S", "P", "omega", "Z"}) {
    ASSERT_TRUE(j.contains(k)) << k;
    EXPECT_GT(j[k]["err"].get<double>(), 0.0) << k;
    EXPECT_TRUE(j[k]["value"].is_number()) << k;
  }
  for (const char* k : {"strain", "steps", "wall_seconds", "particle_steps_per_second"}) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_NEAR(j["strain"].get<double>(), 3.0, 1e-9);
  EXPECT_EQ(j["inputs"]["n"], 200);
  EXPECT_EQ(j["inputs"]["seed"], 4);
  EXPECT_EQ(j["inputs"]["dt"], 0.2);
  EXPECT_EQ(j["inputs"]["law"], "power");
  EXPECT_TRUE(j["provenance"].contains("git_commit"));
  EXPECT_NE(o.out.find("S     ="), std::string::npos);
}

TEST(Cli, CollideReportsMeasuredAndAnalyticRestitution) {
  const std::string json = ::testing::TempDir() + "/collide.json";
  const Outcome o = run("collide --eta 1 --dt 0.001 --json " + json);
  ASSERT_EQ(o.status, 0) << o.err;
  std::ifstream in(json);
  const auto j = nlohmann::json::parse(in);
  EXPECT_NEAR(j["e_analytic"].get<double>(), 0.0432139, 1e-6);
  EXPECT_NEAR(j["e_measured"].get<double>(), 0.043, 5e-4);
}

TEST(Cli, ABlownUpRunStopsWithAMessageNamingTheStep) {
  // Repulsive LJ is stiff (72 eps / sigma^2 at contact, more when deeper):
  // dt = 0.15 passes the single-pair estimate with a warning, then blows up.
  const std::string json = ::testing::TempDir() + "/blown.json";
  std::filesystem::remove(json);
  const Outcome o = run("simulate --law lj --dim 3 --dispersion mono --n 500 --phi 0.7 --gdot 1e-3 --dt 0.15 "
                        "--strain 2 --json " + json);
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.err.find("blew up at step"), std::string::npos) << o.err;
  EXPECT_FALSE(std::filesystem::exists(json));
}

}  // namespace

namespace {

// jamscale blocking on a series with a known answer: an AR(1) process
// x_t = rho x_{t-1} + e_t has mean 0 and standard error of the mean
// sigma_e / (1 - rho) / sqrt(n) for large n (sigma_e = 1, rho = 0.8: 5/sqrt(n)).
TEST(Cli, BlockingGivesTheKnownErrorOfACorrelatedSeries) {
  const std::string series = ::testing::TempDir() + "/ar1_" + std::to_string(getpid()) + ".txt";
  const std::string json = series + ".json";
  {
    std::FILE* f = std::fopen(series.c_str(), "w");
    std::fprintf(f, "# x twice\n");
    unsigned long long s = 12345;
    double x = 0.0;
    const int n = 1 << 17;
    for (int t = 0; t < n; ++t) {
      // Box-Muller on a 64-bit LCG: independent of the library's generators.
      s = s * 6364136223846793005ULL + 1442695040888963407ULL;
      const double u1 = ((s >> 11) + 0.5) / 9007199254740992.0;
      s = s * 6364136223846793005ULL + 1442695040888963407ULL;
      const double u2 = ((s >> 11) + 0.5) / 9007199254740992.0;
      x = 0.8 * x + std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
      std::fprintf(f, "%.12g %.12g\n", x, 2.0 * x);
    }
    std::fclose(f);
  }
  const Outcome o = run("blocking " + series + " --json " + json);
  ASSERT_EQ(o.status, 0) << o.err;
  std::ifstream in(json);
  const auto j = nlohmann::json::parse(in);
  const double expected = 5.0 / std::sqrt(double(1 << 17));
  EXPECT_NEAR(j["columns"]["x"]["err"].get<double>(), expected, 0.2 * expected);
  EXPECT_NEAR(j["columns"]["x"]["value"].get<double>(), 0.0, 4.0 * expected);
  EXPECT_NEAR(j["columns"]["twice"]["err"].get<double>(), 2.0 * j["columns"]["x"]["err"].get<double>(), 1e-12);
}

TEST(Cli, BlockingRejectsBadFilesInOneLine) {
  const std::string bad = ::testing::TempDir() + "/bad_" + std::to_string(getpid()) + ".txt";
  {
    std::ofstream f(bad);
    for (int i = 0; i < 20; ++i) f << i << " " << (i == 7 ? "oops" : "1") << "\n";
  }
  Outcome o = run("blocking " + bad);
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(lines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find("'oops' is not a number"), std::string::npos) << o.err;
  o = run("blocking " + bad + " --skip 1.5");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("--skip 1.5"), std::string::npos) << o.err;
  o = run("blocking /nonexistent/series.txt");
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(lines(o.err), 1) << o.err;
}

}  // namespace

namespace {

// simulate --structure: g(r) of a sheared monodisperse packing, S(k), and Z
// from Eq. (Z:eq), which must agree with the counted Z (same steady state).
TEST(Cli, SimulateStructureWritesGAndSAndAgreesOnZ) {
  const std::string out = ::testing::TempDir() + "/structure_" + std::to_string(getpid()) + ".json";
  const Outcome o = run("simulate --dispersion mono --phi 0.90 --n 500 --gdot 1e-3 --strain 4 --quiet "
                        "--structure " + out + " --gr-r-max 4 --gr-dr 0.01 --gr-every 5");
  ASSERT_EQ(o.status, 0) << o.err;
  std::ifstream in(out);
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j["r"].size(), 400u);
  ASSERT_EQ(j["g"].size(), j["g_err"].size());
  EXPECT_EQ(j["g"][10].get<double>(), 0.0);  // r = 0.105: no pair that close
  const double z_g = j["Z_from_g"].get<double>(), z = j["Z_counted"]["value"].get<double>();
  const double z_err = j["Z_counted"]["err"].get<double>();
  EXPECT_GT(z, 3.0);
  EXPECT_NEAR(z_g, z, 4.0 * z_err + 0.05);
  EXPECT_GT(j["first_peak"]["g0"].get<double>(), 3.0);
  EXPECT_FALSE(j["provenance"].is_null());
}

TEST(Cli, SimulateStructureRejectsARangeBeyondHalfTheBox) {
  const std::string out = ::testing::TempDir() + "/structure_bad_" + std::to_string(getpid()) + ".json";
  const Outcome o = run("simulate --n 500 --structure " + out + " --gr-r-max 50");
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(lines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find("--gr-r-max 50"), std::string::npos) << o.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
