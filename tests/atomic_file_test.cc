// The integrity layer (sim/table/atomic_file.h): every file jamscale writes and
// reads back (point files, checkpoints, table.h5, table.csv) carries a
// checksum over its bytes, checked before anything parses it. A damaged file
// is refused by name; none crashes or hangs a reader. Also the temporaries'
// clean-up.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>

#include "atomic_file.h"
#include "point_file.h"
#include "run.h"
#include "table.h"

namespace jamscale {
namespace {

namespace fs = std::filesystem;

std::string temp(const std::string& name) {
  return ::testing::TempDir() + "/integrity_" + std::to_string(getpid()) + "_" + name;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void spit(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

RunParams tiny_point() {
  RunParams p;
  p.n = 64;
  p.phi = 0.80;
  p.gdot = 1e-2;
  p.strain = 0.6;
  p.discard_strain = 0.1;
  p.series_rows = 16;
  return p;
}

// Flips one bit of every byte (or of every STRIDE-th one past the first 600)
// of the file at PATH in turn: READ must throw each time, and neither crash
// nor hang. Returns how many flips were caught.
std::size_t flip_every_byte(const std::string& path, std::size_t stride, const std::function<void()>& read) {
  const std::string good = slurp(path);
  std::size_t caught = 0, tried = 0;
  for (std::size_t i = 0; i < good.size(); i += i < 600 ? 1 : stride) {
    std::string bad = good;
    bad[i] = static_cast<char>(bad[i] ^ (1 << (i % 8)));
    spit(path, bad);
    ++tried;
    bool threw = false;
    try {
      read();
    } catch (const std::runtime_error&) {
      threw = true;
    }
    caught += threw;
    // Every byte counts: the block is compared whole (its zero padding too), the rest by its CRC.
    EXPECT_TRUE(threw) << path << ": a flip of byte " << i << " of " << good.size() << " was not caught";
  }
  spit(path, good);
  EXPECT_GE(tried, std::min<std::size_t>(500, good.size()));
  return caught;
}

TEST(Integrity, EveryFlippedByteOfAPointFileIsRefusedByName) {
  const RunParams p = tiny_point();
  const RunResult r = run_state_point(p);
  const std::string path = temp("point.h5");
  write_point_file(path, p, r, {{"scene_hash", "h"}, {"point", "0"}});
  PointRecord back;
  const std::size_t caught = flip_every_byte(path, 7, [&] { back = read_point_file(path); });
  EXPECT_GT(caught, 0u);
  // And the message names the file and says what is wrong.
  std::string bad = slurp(path);
  bad[bad.size() / 2] ^= 1;
  spit(path, bad);
  try {
    read_point_file(path);
    FAIL() << "a damaged point file was read";
  } catch (const PointFileError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": damaged (checksum"), std::string::npos) << e.what();
  }
}

TEST(Integrity, EveryFlippedByteOfACheckpointIsRefused) {
  const RunParams p = tiny_point();
  auto run = PointRun::start(p);
  run->advance(200);
  const std::string path = temp("checkpoint.h5");
  const PointIdentity id{"h", 3, p};
  write_checkpoint(path, run->checkpoint(), id);
  flip_every_byte(path, 11, [&] { read_checkpoint(path, id); });
}

Table small_table() {
  Table t;
  t.metadata = {{"format", "jamscale table 2"}, {"scene", "s"}, {"delta", "1"}};
  t.add_column("phi", {0.83, 0.84, 0.85});
  t.add_column("gdot", {1e-4, 1e-4, 1e-4});
  t.add_column("S", {1.5e-4, 2.5e-4, 3.5e-3});
  t.add_column("S_err", {1e-6, 2e-6, 3e-5});
  return t;
}

TEST(Integrity, EveryFlippedByteOfATableIsRefused) {
  const Table t = small_table();
  for (const std::string ext : {"h5", "csv"}) {
    const std::string path = temp("table." + ext);
    if (ext == "h5")
      write_table_h5(path, t);
    else
      write_table_csv(path, t);
    flip_every_byte(path, 3, [&] { read_table(path); });
  }
}

TEST(Integrity, FilesWrittenBeforeChecksumsStillRead) {
  // Such a file is the HDF5 image without the block: what jamscale wrote before.
  const RunParams p = tiny_point();
  const RunResult r = run_state_point(p);
  const std::string path = temp("old_point.h5");
  write_point_file(path, p, r, {{"scene_hash", "h"}});
  spit(path, slurp(path).substr(kH5UserBlock));
  const PointRecord back = read_point_file(path);
  EXPECT_EQ(back.result.S.value, r.S.value);
  EXPECT_EQ(back.result.series.size(), r.series.size());
}

TEST(Integrity, CsvTableOfJamscaleNeedsItsChecksumLineAUsersOwnDoesNot) {
  const std::string path = temp("checked.csv");
  write_table_csv(path, small_table());
  const std::string text = slurp(path);
  ASSERT_NE(text.find("\n# checksum: crc32 "), std::string::npos);
  EXPECT_EQ(read_table(path).data, small_table().data);
  // Without its last line (a truncated copy) it is refused, naming the file.
  spit(path, text.substr(0, text.rfind("# checksum")));
  try {
    read_table(path);
    FAIL() << "a jamscale table without its checksum line was read";
  } catch (const TableError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": no checksum line"), std::string::npos) << e.what();
  }
  // A table of format 1 (before checksums) is read as it was written.
  std::string old = text.substr(0, text.rfind("# checksum"));
  old.replace(old.find("jamscale table 2"), 16, "jamscale table 1");
  spit(path, old);
  EXPECT_EQ(read_table(path).data, small_table().data);
  // A user's own CSV has neither the format line nor a checksum: read as it is.
  spit(path, "phi,gdot,S,S_err\n0.84,1e-4,2e-4,1e-6\n");
  EXPECT_EQ(read_table(path).column("S")[0], 2e-4);
}

TEST(Temporaries, ThoseOfADeadProcessGoThoseOfALiveOneStay) {
  const std::string d = temp("temporaries");
  fs::remove_all(d);
  fs::create_directories(d);
  const long dead = 2000000000;  // above any pid_max: no such process
  ASSERT_NE(::kill(static_cast<pid_t>(dead), 0), 0);
  const std::string stale[] = {d + "/table.h5.tmp." + std::to_string(dead) + ".140211",
                               d + "/scene.toml.tmp." + std::to_string(dead) + ".scene"};
  const std::string live = temporary_name(d + "/table.csv", "1");
  const std::string fresh = d + "/table.h5.tmp." + std::to_string(dead) + ".2";  // another host's, being written
  const std::string not_ours = d + "/notes.tmp.txt";
  const auto two_minutes_ago = fs::file_time_type::clock::now() - std::chrono::minutes(2);
  for (const auto& f : {stale[0], stale[1], live, not_ours}) {
    spit(f, "x");
    fs::last_write_time(f, two_minutes_ago);
  }
  spit(fresh, "x");
  spit(d + "/table.csv", "kept");
  // Writing a file removes its own stale temporary first, and no other file's.
  write_file_atomically(d + "/table.h5", "new");
  EXPECT_FALSE(fs::exists(stale[0]));
  EXPECT_TRUE(fs::exists(stale[1]));
  EXPECT_EQ(remove_stale_temporaries(d), 1u);
  EXPECT_FALSE(fs::exists(stale[1]));
  EXPECT_TRUE(fs::exists(live)) << "a live process's";
  EXPECT_TRUE(fs::exists(fresh)) << "seconds old: perhaps another host's writer";
  EXPECT_TRUE(fs::exists(not_ours)) << "not named as jamscale names its temporaries";
  EXPECT_TRUE(fs::exists(d + "/table.csv"));
}

}  // namespace
}  // namespace jamscale
