// What the scan tests share: scratch directories, small scenes, and the
// jamscale binary's generate command line (tests/shell.h runs it).
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "shell.h"

namespace jamscale::testing {

namespace fs = std::filesystem;

inline std::string tmpdir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "/gen_" + std::to_string(getpid()) + "_" + name;
  fs::remove_all(d);
  return d;
}

inline std::string write_scene(const std::string& dir, const std::string& text) {
  fs::create_directories(dir);
  const std::string path = dir + "/scene.toml";
  std::ofstream(path) << text;
  return path;
}

inline const char* const kSmall = R"([scene]
name = "small"
[system]
n = 200
[run]
strain = 3.0
discard_strain = 0.5
[grid]
phi = [0.80, 0.84, 0.88]
gdot = [1e-2, 3e-3]
)";

// Points that take about a second each, checkpointed often.
inline const char* const kSlow = R"([scene]
name = "slow"
[system]
n = 1000
[run]
strain = 2.0
discard_strain = 0.5
checkpoint_seconds = 0.1
[grid]
phi = [0.82, 0.86]
gdot = [3e-4, 1e-3]
)";

inline std::string data_rows(const std::string& csv) {
  std::ifstream in(csv);
  std::string line, out;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') out += line + "\n";
  return out;
}

inline std::string gen(const std::string& scene, const std::string& dir, const std::string& extra = "") {
  return std::string(JAMSCALE_BINARY) + " generate " + scene + " --out " + dir + " " + extra;
}

}  // namespace jamscale::testing
