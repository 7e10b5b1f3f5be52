// The pipeline end to end on a small scan, and its report in a real browser:
// every figure loads, and the numbers in the table are the fit's.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "shell.h"

namespace {

namespace fs = std::filesystem;

std::string run(const std::string& cmd, int* status) {
  const auto o = jamscale::testing::sh(cmd);
  *status = o.status;
  return o.out;
}

TEST(Pipeline, SmallScanToReportThatABrowserShowsWithTheFitsNumbers) {
  const std::string dir = ::testing::TempDir() + "/pipe_" + std::to_string(getpid());
  fs::remove_all(dir);
  fs::create_directories(dir + "_scene");
  const std::string scene = dir + "_scene/small.toml";
  std::ofstream(scene) << R"([scene]
name = "small"
[system]
n = 200
[run]
strain = 3.0
discard_strain = 0.5
[grid]
phi = [0.80, 0.82, 0.83, 0.84, 0.85, 0.86, 0.88]
gdot_log = { from = 3e-3, to = 3e-2, per_decade = 4 }
)";
  int status = 0;
  const std::string out = run(std::string(JAMSCALE_BINARY) + " pipeline " + scene + " --out " + dir + " --bootstrap 10 --jobs 2", &status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(out.find("phi_J = "), std::string::npos) << out;
  EXPECT_NE(out.find("verdict: "), std::string::npos) << out;
  EXPECT_NE(out.find("report: "), std::string::npos) << out;
  for (const char* f : {"/report.html", "/report.md", "/analysis.json", "/report/collapse_S.png", "/report/collapse_S.gp",
                        "/report/collapse_S.dat", "/report/raw_T.png", "/report/scan_S.png", "/report/local_S.png"})
    EXPECT_TRUE(fs::exists(dir + f)) << f;

  if (run("command -v chromium", &status), status != 0) GTEST_SKIP() << "chromium not installed";
  const std::string dom = run("timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-background-networking "
                              "--disable-component-update --disable-sync --no-first-run --user-data-dir=" + dir +
                                  "/chromium --virtual-time-budget=10000 --dump-dom file://" + dir + "/report.html 2>/dev/null",
                              &status);
  ASSERT_EQ(status, 0) << dom.substr(0, 2000);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dom, m, std::regex("figures loaded: (\\d+) of (\\d+)"))) << dom.substr(0, 2000);
  EXPECT_EQ(m[1], m[2]) << "a figure did not load";
  EXPECT_GE(std::stoi(m[2]), 15) << "raw, collapse, residuals, scan and local figures for T, S, P, omega";

  // Every number in the parameter table equals the analysis JSON's.
  std::ifstream in(dir + "/analysis.json");
  const auto an = nlohmann::json::parse(in);
  const std::regex cell("data-key=\"([^\"]+)\" data-value=\"([^\"]+)\"");
  int checked = 0;
  for (auto it = std::sregex_iterator(dom.begin(), dom.end(), cell); it != std::sregex_iterator(); ++it) {
    const std::string key = (*it)[1], value = (*it)[2];
    // key: OBS.MODE.PARAM.(value|err)
    const auto d1 = key.find('.'), d2 = key.find('.', d1 + 1), d3 = key.rfind('.');
    const std::string obs = key.substr(0, d1), mode = key.substr(d1 + 1, d2 - d1 - 1);
    const std::string param = key.substr(d2 + 1, d3 - d2 - 1), field = key.substr(d3 + 1);
    const auto& fit = obs == "joint" ? an["joint"] : an["observables"][obs][mode];
    const auto& v = fit[param][field];
    if (value == "null") {
      EXPECT_TRUE(v.is_null() || fit[param].contains("fixed")) << key;
    } else {
      ASSERT_TRUE(v.is_number()) << key;
      EXPECT_EQ(std::stod(value), v.get<double>()) << key;
    }
    ++checked;
  }
  EXPECT_GE(checked, 40);
}

}  // namespace
