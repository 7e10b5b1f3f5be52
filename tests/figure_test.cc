// The one renderer of the report's figures (apps/figure.cc): the data file
// it writes, block by block, whatever gnuplot then makes of it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "figure.h"

namespace jamscale::cli {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> blocks_of(const std::string& path) {
  std::ifstream in(path);
  const std::string data((std::istreambuf_iterator<char>(in)), {});
  std::vector<std::string> blocks;
  for (std::size_t at = 0, next; (next = data.find("\n\n\n", at)) != std::string::npos; at = next + 3)
    blocks.push_back(data.substr(at, next - at));
  return blocks;
}

// An empty layer keeps its block (a row of NaN, which gnuplot leaves out):
// were it empty, gnuplot would merge it with the next block and every later
// `index k` would draw another layer's data.
TEST(Figure, EveryDataLayerIsOneBlockEvenWhenEmptyAndFunctionsAreNone) {
  const std::string dir = ::testing::TempDir() + "/figure_" + std::to_string(getpid());
  fs::create_directories(dir);
  Plot p = make_plot("f", "a test", "x", "y_1", true, true);
  p.layers.push_back(data_layer(Layer::Kind::error_bars, "first", {1, 2}, {3, 4}, {0.1, 0.2}));
  p.layers.push_back(data_layer(Layer::Kind::error_bars, "empty", {}, {}, {}));
  p.layers.push_back(function_layer("2 * x", "a line"));
  p.layers.push_back(data_layer(Layer::Kind::line, "third", {5, 6}, {NAN, 8}));
  render(p, dir);  // gnuplot may be missing here: the data and script are written first
  const auto b = blocks_of(dir + "/f.dat");
  ASSERT_EQ(b.size(), 3u);
  EXPECT_NE(b[1].find("nan nan nan"), std::string::npos) << b[1];
  EXPECT_NE(b[2].find("# third"), std::string::npos);
  EXPECT_NE(b[2].find("nan 0"), std::string::npos) << "a NaN row is written as it is: " << b[2];
  std::ifstream gp(dir + "/f.gp");
  const std::string script((std::istreambuf_iterator<char>(gp)), {});
  EXPECT_NE(script.find("'f.dat' index 2 using 1:2 with lines title 'third'"), std::string::npos) << script;
  EXPECT_NE(script.find("2 * x with lines title 'a line'"), std::string::npos) << script;
  EXPECT_NE(script.find("set ylabel 'y\\_1'"), std::string::npos) << script;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace jamscale::cli
