// The table of state points (sim/table/table.cc): CSV and HDF5 round trips.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "scan_helpers.h"
#include "table.h"

namespace jamscale {
namespace {

namespace fs = std::filesystem;
using namespace testing;

// --- tables ---------------------------------------------------------------

TEST(Table, CsvAndHdf5RoundTripExactly) {
  Table t;
  t.add_column("phi", {0.8, 0.84285, 1.0 / 3.0});
  t.add_column("S", {1e-7, 2.5e-4, 3.14159e-3});
  t.metadata = {{"scene", "x"}, {"D", "2"}};
  const std::string d = tmpdir("table");
  fs::create_directories(d);
  write_table_csv(d + "/t.csv", t);
  write_table_h5(d + "/t.h5", t);
  for (const auto& path : {d + "/t.csv", d + "/t.h5"}) {
    const Table r = read_table(path);
    EXPECT_EQ(r.columns, t.columns) << path;
    EXPECT_EQ(r.data, t.data) << path;
    EXPECT_EQ(r.metadata, t.metadata) << path;
  }
}

}  // namespace
}  // namespace jamscale
