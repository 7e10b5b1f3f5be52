// The pipeline end to end on a small scan, and its report in a real browser:
// every figure loads, and the numbers in the table are the fit's.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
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
  // N = 500 and strain 8: at N = 200 and strain 3 (and at N = 500, strain 4)
  // the joint fit's phi_J, or a mean-field collapse's master curve, came out
  // undetermined for some trajectories (a rank-deficient Jacobian), so what
  // the report showed hung on round-off. At N = 500 and strain 8, seeds 1, 2
  // and 3 all give every collapse and the joint phi_J.
  std::ofstream(scene) << R"([scene]
name = "small"
[system]
n = 500
[run]
strain = 8.0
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
                        "/report/collapse_S.dat", "/report/raw_T.png", "/report/scan_S.png", "/report/local_S.png",
                        "/report/collapse_S.svg", "/report/raw_T.svg", "/report/local_S.svg"})
    EXPECT_TRUE(fs::exists(dir + f)) << f;
  {  // The SVG is the same plot as the PNG (its key), and it is what the page embeds.
    std::ifstream svg(dir + "/report/collapse_S.svg");
    const std::string text((std::istreambuf_iterator<char>(svg)), {});
    EXPECT_NE(text.find("<svg"), std::string::npos);
    EXPECT_NE(text.find("fitted master curve, jammed"), std::string::npos);
    std::ifstream page(dir + "/report.html");
    const std::string html((std::istreambuf_iterator<char>(page)), {});
    EXPECT_NE(html.find("data:image/svg+xml;base64,"), std::string::npos);
    EXPECT_EQ(html.find("data:image/png;base64,"), std::string::npos);
  }
  // Each collapse draws one critical guide, with a finite positive amplitude
  // (the fitted one, or through the data where the fit has none).
  int collapses = 0;
  for (const auto& e : fs::directory_iterator(dir + "/report")) {
    const std::string name = e.path().filename().string();
    if (name.rfind("collapse_", 0) != 0 || e.path().extension() != ".gp") continue;
    std::ifstream gp(e.path());
    const std::string text((std::istreambuf_iterator<char>(gp)), {});
    std::smatch m;
    ASSERT_TRUE(std::regex_search(text, m, std::regex("crit\\(x\\) = ([^ ]+) \\* x\\*\\*"))) << name;
    const double amplitude = std::stod(m[1]);
    EXPECT_TRUE(std::isfinite(amplitude) && amplitude > 0) << name << ": " << m[1];
    std::size_t lines = 0;
    for (std::size_t at = text.find("crit(x) with lines"); at != std::string::npos; at = text.find("crit(x) with lines", at + 1)) ++lines;
    EXPECT_EQ(lines, 1u) << name;
    // Blocks of the .dat file, in drawing order: the bootstrap bands (0, 1),
    // the jammed and unjammed data (2, 3), the fitted master curves (4, 5).
    std::ifstream dat(dir + "/report/" + e.path().stem().string() + ".dat");
    const std::string data((std::istreambuf_iterator<char>(dat)), {});
    std::vector<std::string> blocks;
    for (std::size_t at = 0, next; (next = data.find("\n\n\n", at)) != std::string::npos; at = next + 3)
      blocks.push_back(data.substr(at, next - at));
    ASSERT_EQ(blocks.size(), 6u) << name << ": the two bands, the jammed and unjammed data, the two curves";
    // The master curves are drawn from the fit's spline, the bands below them.
    EXPECT_NE(text.find("index 4 using 1:2 with lines lw 2 lc 'red' title 'fitted master curve, jammed'"), std::string::npos)
        << name;
    EXPECT_NE(text.find("index 0 using 1:2:3 with filledcurves"), std::string::npos) << name;
    // Each band row's lower edge is below its upper one.
    int rows = 0;
    for (int k : {0, 1}) {
      std::istringstream band(blocks[k]);
      std::string line;
      while (std::getline(band, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream row(line);
        double x = 0, lo = 0, hi = 0;
        ASSERT_TRUE(row >> x >> lo >> hi) << name << ": " << line;
        EXPECT_LE(lo, hi) << name << " at x = " << x;
        ++rows;
      }
    }
    EXPECT_GE(rows, 40) << name;
    ++collapses;
  }
  EXPECT_GE(collapses, 2) << "free and mean-field collapses of S at least";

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

  // The first screen leads with the answer: joint phi_J, each observable's,
  // the exponents and the verdicts, before the figures; the full parameter
  // table comes last, collapsed.
  const auto answer = dom.find("id=\"answer\""), figures = dom.find("<h2>Figures</h2>"),
             table = dom.find("<details id=\"parameters\">");
  ASSERT_NE(answer, std::string::npos);
  ASSERT_NE(table, std::string::npos) << "the parameter table is collapsed by default";
  EXPECT_LT(answer, figures);
  EXPECT_LT(figures, table);
  const std::string first = dom.substr(answer, figures - answer);
  for (const char* k : {"joint.free.phi_J.value", "joint.free.phi_J.err", "S.free.phi_J.value", "T.free.x_gamma.value",
                        "S.free.y_gamma.err", "id=\"consistency\"", "window-verdicts", "window-test"})
    EXPECT_NE(first.find(k), std::string::npos) << k;

  // Every number in the answer and the parameter table equals the analysis JSON's.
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

TEST(Pipeline, AnalysesAddedToAFinishedScanReuseItsPointsAndReachTheReport) {
  const std::string dir = ::testing::TempDir() + "/pipe_an_" + std::to_string(getpid());
  fs::remove_all(dir);
  fs::create_directories(dir + "_scene");
  const std::string scene = dir + "_scene/an.toml";
  const std::string body = R"([scene]
name = "an"
[system]
n = 200
[run]
strain = 2.0
discard_strain = 0.5
[structure]
r_max = 2.0
dr = 0.05
every = 1
[grid]
phi = [0.80, 0.82, 0.84, 0.86, 0.88]
gdot = [1e-3, 3e-3, 1e-2]
)";
  std::ofstream(scene) << body;
  int status = 0;
  std::string out = run(std::string(JAMSCALE_BINARY) + " generate " + scene + " --out " + dir + " --jobs 2", &status);
  ASSERT_EQ(status, 0) << out;
  std::ifstream csv(dir + "/table.csv");
  std::string line, header;
  while (std::getline(csv, line))
    if (line.rfind("phi,", 0) == 0) header = line;
  EXPECT_NE(header.find(",g0,g0_err,h0,h0_err,"), std::string::npos) << header;

  std::ofstream(scene) << body << "[analysis]\nkinds = [\"viscosity\", \"garcia_rojo\", \"omega\", \"critical\", \"g0\", "
                                  "\"hatano_windows\"]\nphi_J = 0.843\nx_max = 1e6\n";  // every point in the 'zero-shear' fits
  out = run(std::string(JAMSCALE_BINARY) + " pipeline " + scene + " --out " + dir + " --bootstrap 5 --jobs 2", &status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(out.find("0 computed"), std::string::npos) << out;  // the points stand
  EXPECT_NE(out.find("analyses (phi_J = 0.843 from scene [analysis] phi_J)"), std::string::npos) << out;
  std::ifstream aj(dir + "/analysis.json");
  const nlohmann::json an = nlohmann::json::parse(aj);
  ASSERT_EQ(an["analyses"].size(), 7u);  // the six and the g(r) figures
  EXPECT_FALSE(an["analyses"]["critical"]["checks"].empty());
  EXPECT_FALSE(an["analyses"]["g0"]["checks"].empty());
  for (const auto& c : an["analyses"]["critical"]["checks"]) {
    EXPECT_TRUE(c["exponent"].is_number()) << c;
    EXPECT_GT(c["err"].get<double>(), 0.0) << c;  // every exponent with an error bar
  }
  for (const char* f : {"/report/eta_all.png", "/report/eta_L.png", "/report/omega.png", "/report/critical.png",
                        "/report/g0_ga.png", "/report/critical.gp", "/report/critical.dat", "/report/gr_ga.png",
                        "/report/gr_all.png", "/report/sk_all.png"})
    EXPECT_TRUE(fs::exists(dir + f)) << f;
  std::ifstream md(dir + "/report.md");
  const std::string text((std::istreambuf_iterator<char>(md)), {});
  EXPECT_NE(text.find("## Viscosity mu = S/gdot"), std::string::npos);
  EXPECT_NE(text.find("(g_0:critical)"), std::string::npos);

  // A change to what is simulated is still refused.
  std::ofstream(scene) << body << "[contact]\neta = 0.5\n";
  out = run(std::string(JAMSCALE_BINARY) + " generate " + scene + " --out " + dir, &status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find("holds another scene"), std::string::npos) << out;
}

// structure.r_min: bins over the first peak only. Where overlaps reach below
// r_min (pairs in the first bin) Z from g(r) would be low: such points are
// named and left out of the Z comparison; S(k) is not drawn.
TEST(Pipeline, FirstPeakBinsLeaveOutPointsWhoseOverlapsTheyCut) {
  const std::string dir = ::testing::TempDir() + "/pipe_rmin_" + std::to_string(getpid());
  fs::remove_all(dir);
  fs::create_directories(dir + "_scene");
  const std::string scene = dir + "_scene/peak.toml";
  std::ofstream(scene) << R"([scene]
name = "peak"
[system]
dim = 3
dispersion = "mono"
n = 250
[run]
strain = 1.5
discard_strain = 0.5
[structure]
r_min = 0.999
r_max = 1.01
dr = 1e-5
every = 1
[grid]
phi = [0.60, 0.66]
gdot = [1e-4, 1e-2]
[analysis]
kinds = ["g0"]
phi_J = 0.639
)";
  int status = 0;
  const std::string out =
      run(std::string(JAMSCALE_BINARY) + " pipeline " + scene + " --out " + dir + " --bootstrap 2 --jobs 2 --quiet", &status);
  ASSERT_EQ(status, 0) << out;
  std::ifstream aj(dir + "/analysis.json");
  const nlohmann::json st = nlohmann::json::parse(aj)["analyses"]["structure"];
  std::string skipped;
  for (const auto& k : st["skipped"]) skipped += k.get<std::string>() + "\n";
  // Dilute and slow (P ~ 1e-6): overlaps far below 1e-3. Jammed or fast: overlaps of 1e-3 and more.
  EXPECT_NE(skipped.find("pairs in the first bin"), std::string::npos) << skipped;
  EXPECT_NE(skipped.find("(phi 0.66, gdot 0.0001)"), std::string::npos) << skipped;
  EXPECT_NE(skipped.find("(phi 0.66, gdot 0.01)"), std::string::npos) << skipped;
  EXPECT_EQ(skipped.find("(phi 0.6, gdot 0.0001)"), std::string::npos) << skipped;
  EXPECT_NE(skipped.find("S(k) needs g(r) from r = 0"), std::string::npos) << skipped;
  std::string findings;
  for (const auto& f : st["findings"]) findings += f.get<std::string>();
  EXPECT_NE(findings.find("against the counted Z on "), std::string::npos) << findings;
  EXPECT_LT(st["values"]["Z_from_g_max_z"].get<double>(), 5.0) << findings;  // the compared points agree
  EXPECT_FALSE(fs::exists(dir + "/report/sk_all.png"));
  // 1100 bins per curve: the figure shows 1 in 3 (and the highest), the caption says so.
  std::ifstream dat(dir + "/report/gr_ga.dat");
  std::size_t rows = 0, most = 0;
  for (std::string line; std::getline(dat, line);) {
    if (line.rfind("# gdot", 0) == 0) rows = 0;
    if (!line.empty() && line[0] != '#') most = std::max(most, ++rows);
  }
  EXPECT_GE(most, 367u);
  EXPECT_LE(most, 368u);
  std::ifstream md(dir + "/report.md");
  const std::string text((std::istreambuf_iterator<char>(md)), {});
  EXPECT_NE(text.find("1 bin in 3 shown, and the highest"), std::string::npos);
}

TEST(Pipeline, CollectionRunsEachSceneThenYGammaAgainstDelta) {
  const std::string dir = ::testing::TempDir() + "/coll_" + std::to_string(getpid());
  fs::remove_all(dir);
  fs::create_directories(dir + "_scenes");
  for (const char* d : {"1.0", "2.0"}) {
    std::ofstream(dir + "_scenes/d" + std::string(d, 1) + ".toml") << "[scene]\nname = \"d" << d[0] << "\"\n[system]\nn = 200\n"
        "[contact]\ndelta = " << d << "\n[run]\nstrain = 1.5\ndiscard_strain = 0.5\n[grid]\nphi = [0.86]\n"
        "gdot = [1e-3, 3e-3, 1e-2]\n[analysis]\nkinds = [\"critical\"]\nphi_J = 0.84285\n";
  }
  const std::string coll = dir + "_scenes/yg.toml";
  std::ofstream(coll) << "[scene]\nname = \"yg\"\n[collection]\nscenes = [\"d1.toml\", \"d2.toml\"]\n";
  int status = 0;
  const std::string out = run(std::string(JAMSCALE_BINARY) + " pipeline " + coll + " --out " + dir + " --bootstrap 5 --jobs 2", &status);
  ASSERT_EQ(status, 0) << out;
  for (const char* f : {"/d1/report.html", "/d2/report.html", "/report.html", "/report.md", "/report/yg.png", "/report/ygd.png"})
    EXPECT_TRUE(fs::exists(dir + f)) << f;
  std::ifstream hj(dir + "/report.html");
  const std::string html((std::istreambuf_iterator<char>(hj)), {});
  std::size_t images = 0;
  for (std::size_t at = 0; (at = html.find("data:image/svg+xml;base64", at)) != std::string::npos; ++at) ++images;
  EXPECT_EQ(images, 2u);  // Figs. yg and ygd drawn (gnuplot ran) and embedded
  std::ifstream aj(dir + "/analysis.json");
  const nlohmann::json an = nlohmann::json::parse(aj);
  const auto& scan = an["analyses"]["delta_scan"];
  ASSERT_EQ(scan["checks"].size(), 4u) << scan;  // y_gamma and yp_gamma at two Delta
  EXPECT_DOUBLE_EQ(scan["checks"][0]["predicted"].get<double>(), 2.0 / 5.0);   // Delta = 1
  EXPECT_DOUBLE_EQ(scan["checks"][1]["predicted"].get<double>(), 4.0 / 6.0);   // Delta = 2
  // A part without the critical analysis is refused before anything runs.
  std::ofstream(dir + "_scenes/bad.toml") << "[grid]\nphi = [0.86]\ngdot = [1e-2]\n";
  std::ofstream(coll) << "[scene]\nname = \"yg\"\n[collection]\nscenes = [\"d1.toml\", \"bad.toml\"]\n";
  const std::string bad = run(std::string(JAMSCALE_BINARY) + " pipeline " + coll + " --out " + dir + "_bad", &status);
  EXPECT_NE(status, 0);
  EXPECT_NE(bad.find("bad.toml lacks [analysis] kinds = [\"critical\"]"), std::string::npos) << bad;
  EXPECT_FALSE(fs::exists(dir + "_bad"));
}

}  // namespace
