// Runs a shell command for the tests that drive the jamscale binary, and
// captures its status and its stdout and stderr together.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace jamscale::testing {

struct Outcome {
  int status;
  std::string out;
};

inline Outcome sh(const std::string& cmd) {
  // ctest runs the tests of a file as parallel processes: unique names.
  static int calls = 0;
  const std::string f = ::testing::TempDir() + "/sh_" + std::to_string(getpid()) + "_" + std::to_string(++calls);
  const int rc = std::system(("(" + cmd + ") >" + f + " 2>&1").c_str());
  std::ifstream in(f);
  return {WEXITSTATUS(rc), std::string((std::istreambuf_iterator<char>(in)), {})};
}

}  // namespace jamscale::testing
