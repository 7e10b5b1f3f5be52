// Grid generation: scenes, resume after kill -9, corrupt files, locks, full
// disks, shards and MPI; the merged table is the same whatever happened.
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>

#include "grid.h"
#include "point_file.h"
#include "run.h"
#include "scene.h"
#include "scan_helpers.h"
#include "table.h"

extern char** environ;


namespace jamscale {
namespace {

namespace fs = std::filesystem;
using namespace testing;

// --- generate -------------------------------------------------------------

TEST(Generate, WritesPointsAndTheDocumentedTable) {
  const std::string d = tmpdir("basic");
  const std::string scene = write_scene(d + "_scene", kSmall);
  const Outcome o = sh(gen(scene, d, "--jobs 2"));
  ASSERT_EQ(o.status, 0) << o.out;
  for (int k = 0; k < 6; ++k) EXPECT_TRUE(fs::exists(point_path(d, k))) << k;
  const Table t = read_table(d + "/table.csv");
  for (const char* c : {"phi", "gdot", "T", "T_err", "S", "S_err", "P", "P_err", "omega", "omega_err", "Z", "Z_err",
                        "N", "D", "strain"})
    EXPECT_TRUE(t.has(c)) << c;
  ASSERT_EQ(t.rows(), 6u);
  EXPECT_EQ(t.column("phi")[0], 0.80);
  EXPECT_EQ(t.column("gdot")[0], 3e-3);  // sorted by phi, then gdot
  EXPECT_EQ(t.column("N")[0], 200);
  for (double s : t.column("S_err")) EXPECT_GT(s, 0.0);
  const Table h = read_table(d + "/table.h5");
  EXPECT_EQ(h.data, t.data);
  // Point files carry provenance.
  const PointRecord r = read_point_file(point_path(d, 0));
  EXPECT_EQ(r.provenance.count("git_commit"), 1u);
  EXPECT_EQ(r.provenance.at("seed"), "1");
  EXPECT_GT(r.result.series.size(), 10u);
  // Running again skips everything and gives the same table.
  const std::string before = data_rows(d + "/table.csv");
  const Outcome again = sh(gen(scene, d));
  ASSERT_EQ(again.status, 0) << again.out;
  EXPECT_NE(again.out.find("6 already done"), std::string::npos) << again.out;
  EXPECT_EQ(data_rows(d + "/table.csv"), before);
}

TEST(Generate, KillNineThenResumeLosesNothingAndGivesTheSameTable) {
  const std::string ref = tmpdir("ref"), d = tmpdir("killed");
  const std::string scene = write_scene(d + "_scene", kSlow);
  ASSERT_EQ(sh(gen(scene, ref, "--jobs 2 --quiet")).status, 0);

  const std::string cmd = gen(scene, d, "--jobs 2 --quiet");
  // Kill -9 while a checkpoint of an unfinished point exists. Which points
  // have checkpoints at the instant of the kill depends on the machine's
  // load (a point can finish, and drop its checkpoint, between our look and
  // the kill), so the state after the kill is what counts: up to 5 tries.
  bool have_ckpt = false;
  for (int attempt = 0; attempt < 5 && !have_ckpt; ++attempt) {
    fs::remove_all(d);
    pid_t pid = 0;
    const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
    ASSERT_EQ(posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ), 0);
    // Wait until a checkpoint exists and, if possible, a point has finished.
    const auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      const bool ckpt = fs::exists(d + "/checkpoints") && !fs::is_empty(d + "/checkpoints");
      if (ckpt && fs::exists(d + "/points") && !fs::is_empty(d + "/points")) break;
    }
    ::kill(pid, SIGKILL);  // the shell; its child generate too:
    sh("pkill -9 -f -- '--out " + d + " ' || true");
    waitpid(pid, nullptr, 0);
    have_ckpt = fs::exists(d + "/checkpoints") && !fs::is_empty(d + "/checkpoints");
  }
  ASSERT_TRUE(have_ckpt) << "no checkpoint survived the kill in 5 tries";
  ASSERT_FALSE(fs::exists(d + "/table.csv"));

  std::map<std::string, std::pair<ino_t, long>> finished;
  for (const auto& e : fs::directory_iterator(d + "/points")) {
    // A kill during a write leaves a temporary, not a finished point: the rerun removes it.
    if (e.path().filename().string().find(".tmp.") != std::string::npos) continue;
    struct stat st {};
    stat(e.path().c_str(), &st);
    finished[e.path().filename()] = {st.st_ino, st.st_mtim.tv_nsec + 1000000000L * (st.st_mtim.tv_sec % 1000)};
  }
  const Outcome o = sh(gen(scene, d, "--jobs 2"));
  ASSERT_EQ(o.status, 0) << o.out;
  EXPECT_NE(o.out.find("resuming from its checkpoint at strain"), std::string::npos) << o.out;
  for (const auto& [name, id] : finished) {  // not recomputed, not rewritten
    struct stat st {};
    stat((d + "/points/" + name).c_str(), &st);
    EXPECT_EQ(st.st_ino, id.first) << name;
    EXPECT_EQ(st.st_mtim.tv_nsec + 1000000000L * (st.st_mtim.tv_sec % 1000), id.second) << name;
  }
  EXPECT_NE(o.out.find(std::to_string(finished.size()) + " already done"), std::string::npos) << o.out;
  EXPECT_EQ(data_rows(d + "/table.csv"), data_rows(ref + "/table.csv"));
  EXPECT_TRUE(fs::is_empty(d + "/checkpoints"));
}

// A kill -9 inside write_file_atomically leaves "<file>.tmp.<pid>.<thread>"
// beside the file; the next run must not keep it (this is what made the
// kill -9 test above fail now and then: the kill landed mid-write).
TEST(Generate, TemporariesOfAKilledWriteAreRemovedOnTheNextRun) {
  const std::string d = tmpdir("tmpleft");
  const std::string scene = write_scene(d + "_scene", kSmall);
  fs::create_directories(d + "/checkpoints");
  fs::create_directories(d + "/points");
  const std::string c_tmp = d + "/checkpoints/point_0002.h5.tmp.12345.678";
  const std::string p_tmp = d + "/points/point_0001.h5.tmp.12345.678";
  std::ofstream(c_tmp) << "half a checkpoint";
  std::ofstream(p_tmp) << "half a point";
  ASSERT_EQ(sh(gen(scene, d, "--quiet")).status, 0);
  EXPECT_FALSE(fs::exists(c_tmp));
  EXPECT_FALSE(fs::exists(p_tmp));
  EXPECT_TRUE(fs::is_empty(d + "/checkpoints"));
}

TEST(Generate, CorruptPointFileIsReportedByNameAndRecomputed) {
  const std::string d = tmpdir("corrupt");
  const std::string scene = write_scene(d + "_scene", kSmall);
  ASSERT_EQ(sh(gen(scene, d, "--quiet")).status, 0);
  const std::string before = data_rows(d + "/table.csv");
  const std::string victim = point_path(d, 3);
  fs::resize_file(victim, fs::file_size(victim) / 2);  // truncated
  {  // and another with one flipped byte in its time series of S
    const std::string other = point_path(d, 4);
    const double s5 = read_point_file(other).result.series[5].S;
    std::ifstream in(other, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    const auto at = bytes.find(std::string(reinterpret_cast<const char*>(&s5), sizeof s5));
    ASSERT_NE(at, std::string::npos);
    bytes[at + 3] ^= 0x10;
    std::ofstream(other, std::ios::binary | std::ios::trunc) << bytes;
  }
  const Outcome o = sh(gen(scene, d));
  ASSERT_EQ(o.status, 0) << o.out;
  EXPECT_NE(o.out.find("point_0003.h5"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("recomputing point 3"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("point_0004.h5"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("recomputing point 4"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("4 already done"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("2 corrupt files recomputed"), std::string::npos) << o.out;
  EXPECT_EQ(data_rows(d + "/table.csv"), before);
}

TEST(Generate, SecondProcessOnTheSameDirectoryRefuses) {
  const std::string d = tmpdir("locked");
  const std::string scene = write_scene(d + "_scene", kSmall);
  fs::create_directories(d);
  const int fd = ::open((d + "/.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const Outcome o = sh(gen(scene, d));
  ::close(fd);
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.out.find("in use by another jamscale process"), std::string::npos) << o.out;
  EXPECT_FALSE(fs::exists(d + "/table.csv"));
  EXPECT_FALSE(fs::exists(d + "/scene.toml"));  // refused before it wrote anything into DIR
  // A different scene on a used directory is refused too: never a mixed table.
  ASSERT_EQ(sh(gen(scene, d, "--quiet")).status, 0);
  std::string other = kSmall;
  other.replace(other.find("n = 200"), 7, "n = 300");
  const Outcome o2 = sh(gen(write_scene(d + "_other", other), d));
  EXPECT_NE(o2.status, 0);
  EXPECT_NE(o2.out.find("holds another scene"), std::string::npos) << o2.out;
  // And one refused by the lock leaves the running scan's scene.toml as it was.
  const int fd2 = ::open((d + "/.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_EQ(::flock(fd2, LOCK_EX | LOCK_NB), 0);
  const Outcome o3 = sh(gen(write_scene(d + "_other", other), d));
  ::close(fd2);
  EXPECT_NE(o3.out.find("in use by another jamscale process"), std::string::npos) << o3.out;
  std::ifstream in(d + "/scene.toml");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), std::string(kSmall));
}

TEST(Generate, UnwritableOrFullDiskGivesAClearErrorAndKeepsFinishedPoints) {
  const std::string base = tmpdir("unwritable");
  const std::string scene = write_scene(base + "_scene", kSmall);
  std::ofstream(base) << "a file, not a directory";
  const Outcome o = sh(gen(scene, base + "/sub"));
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.out.find("cannot create the directory"), std::string::npos) << o.out;

  // A file-size limit makes every write beyond it fail, as a full disk does.
  const std::string d = tmpdir("full");
  const Outcome full = sh("ulimit -f 24; " + gen(scene, d, "--jobs 1"));
  EXPECT_NE(full.status, 0) << full.out;
  EXPECT_NE(full.out.find("cannot write"), std::string::npos) << full.out;
  EXPECT_NE(full.out.find("finished points are intact"), std::string::npos) << full.out;
  std::size_t good = 0;
  for (const auto& e : fs::directory_iterator(d + "/points")) {
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << "left a temporary file: " << e.path();
    EXPECT_NO_THROW(read_point_file(e.path().string())) << e.path();
    ++good;
  }
  const Outcome resumed = sh(gen(scene, d));
  ASSERT_EQ(resumed.status, 0) << resumed.out;
  EXPECT_NE(resumed.out.find(std::to_string(good) + " already done"), std::string::npos) << resumed.out;
}

TEST(Generate, ShardsThenMergeEqualOneScan) {
  const std::string whole = tmpdir("whole"), d = tmpdir("shards");
  const std::string scene = write_scene(d + "_scene", kSmall);
  ASSERT_EQ(sh(gen(scene, whole, "--quiet")).status, 0);
  ASSERT_EQ(sh(gen(scene, d, "--shard 0/2 --quiet")).status, 0);
  EXPECT_FALSE(fs::exists(point_path(d, 1)));
  ASSERT_EQ(sh(gen(scene, d, "--shard 1/2 --quiet")).status, 0);
  const Outcome m = sh(std::string(JAMSCALE_BINARY) + " merge " + d);
  ASSERT_EQ(m.status, 0) << m.out;
  EXPECT_EQ(data_rows(d + "/table.csv"), data_rows(whole + "/table.csv"));
  const Outcome bad = sh(gen(scene, d, "--shard 2/2"));
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.out.find("--shard 2/2"), std::string::npos) << bad.out;
}

TEST(Generate, DryRunEstimatesCostAndRunsNothing) {
  const std::string d = tmpdir("dry");
  const std::string scene = write_scene(d + "_scene", kSmall);
  const Outcome o = sh(gen(scene, d, "--dry-run"));
  ASSERT_EQ(o.status, 0) << o.out;
  EXPECT_NE(o.out.find("ns/particle-step"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("total"), std::string::npos) << o.out;
  // Steps = strain / (gdot dt): 3 / (3e-3 * 0.2) = 5000 and 3 / (1e-2 * 0.2) = 1500.
  EXPECT_NE(o.out.find(" 5000 "), std::string::npos) << o.out;
  EXPECT_NE(o.out.find(" 1500 "), std::string::npos) << o.out;
  EXPECT_FALSE(fs::exists(d));
}

// The cost estimate (dry runs, --budget) times g(r) where a point takes it.
// Here g(r) out to 4 diameters at every step: a neighbour search over about
// 20 pairs per particle, and their binning, against the step's 3 listed
// pairs. The estimate must grow by far more than the machine's noise (25 %).
TEST(Generate, TheCostEstimateIncludesGOfR) {
  RunParams p;
  p.phi = 0.84;
  p.n = 500;
  p.gdot = 1e-3;
  p.sample_every = 1;
  const double plain = measure_throughput(p, 0.05, 2000).ns_per_particle_step;
  p.gr_r_max = 4.0;
  p.gr_dr = 0.001;
  p.gr_every = 1;
  const double with_gr = measure_throughput(p, 0.05, 2000).ns_per_particle_step;
  EXPECT_GT(with_gr, 1.5 * plain) << plain << " " << with_gr;
}

TEST(Generate, MpirunTwoRanksShareOneScanAndMergeOneTable) {
  if (sh("command -v mpirun").status != 0) GTEST_SKIP() << "mpirun not installed";
  const std::string serial = tmpdir("serial"), d = tmpdir("mpi");
  const std::string scene = write_scene(d + "_scene", kSmall);
  ASSERT_EQ(sh(gen(scene, serial, "--quiet")).status, 0);
  const Outcome o = sh("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 timeout 120 mpirun -np 2 "
                       "--oversubscribe " + gen(scene, d));
  ASSERT_EQ(o.status, 0) << o.out;
  EXPECT_NE(o.out.find("on each of 2 ranks"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("[rank 1] point"), std::string::npos) << "rank 1 ran no point: " << o.out;
  EXPECT_EQ(data_rows(d + "/table.csv"), data_rows(serial + "/table.csv"));
}

// --- foreign files, races, debris -----------------------------------------

// A reference scan of kSmall, and a copy of its scene for other directories.
struct Reference {
  std::string scene, dir;
};
const Reference& small_reference() {
  static const Reference r = [] {
    Reference x{write_scene(tmpdir("ref_scene"), kSmall), tmpdir("ref")};
    EXPECT_EQ(sh(gen(x.scene, x.dir, "--quiet")).status, 0);
    return x;
  }();
  return r;
}

TEST(Generate, ACheckpointOfAnotherPointIsNamedAndNotResumed) {
  const Reference& ref = small_reference();
  const std::string d = tmpdir("foreign_ckpt");
  const Scene sc = load_scene(ref.scene);
  fs::create_directories(d + "/checkpoints");
  {
    auto run = PointRun::start(sc.point(1));
    run->advance(500);
    // Point 1's checkpoint under point 0's name.
    write_checkpoint(checkpoint_path(d, 0), run->checkpoint(), {scene_hash(simulation_identity(sc)), 1, sc.point(1)});
  }
  const Outcome o = sh(gen(ref.scene, d));
  ASSERT_EQ(o.status, 0) << o.out;
  EXPECT_NE(o.out.find("point_0000.h5: the checkpoint of point 1, not of point 0; restarting point 0"),
            std::string::npos) << o.out;
  EXPECT_EQ(data_rows(d + "/table.csv"), data_rows(ref.dir + "/table.csv"));
}

TEST(Generate, APointFileCopiedOverAnotherIsNamedAndRecomputedAndMergeRefusesIt) {
  const Reference& ref = small_reference();
  const std::string d = tmpdir("foreign_point");
  fs::copy(ref.dir, d, fs::copy_options::recursive);
  fs::copy_file(point_path(d, 1), point_path(d, 0), fs::copy_options::overwrite_existing);
  const Outcome m = sh(std::string(JAMSCALE_BINARY) + " merge " + d);
  EXPECT_NE(m.status, 0) << m.out;
  EXPECT_NE(m.out.find("point_0000.h5: the file of point 1, not of point 0"), std::string::npos) << m.out;
  EXPECT_NE(m.out.find("table incomplete: 1 of 6 points"), std::string::npos) << m.out;
  const Outcome o = sh(gen(ref.scene, d));
  ASSERT_EQ(o.status, 0) << o.out;
  EXPECT_NE(o.out.find("recomputing point 0"), std::string::npos) << o.out;
  EXPECT_EQ(data_rows(d + "/table.csv"), data_rows(ref.dir + "/table.csv"));
}

TEST(Generate, ACheckpointRunWithAnotherThreadCountIsRefusedAndKept) {
  const Reference& ref = small_reference();
  const std::string d = tmpdir("threads_ckpt");
  const Scene sc = load_scene(ref.scene);
  fs::create_directories(d + "/checkpoints");
  RunParams p = sc.point(0);
  p.threads = 2;
  {
    auto run = PointRun::start(p);
    run->advance(500);
    write_checkpoint(checkpoint_path(d, 0), run->checkpoint(), {scene_hash(simulation_identity(sc)), 0, p});
  }
  const Outcome o = sh(gen(ref.scene, d, "--threads 1"));
  EXPECT_NE(o.status, 0) << o.out;
  EXPECT_NE(o.out.find("point_0000.h5: run with --threads 2, resumed with 1"), std::string::npos) << o.out;
  EXPECT_TRUE(fs::exists(checkpoint_path(d, 0)));
  const Outcome again = sh(gen(ref.scene, d, "--threads 2 --quiet"));
  EXPECT_EQ(again.status, 0) << again.out;
}

// generate locks DIR before it writes anything there: a second generate with
// another scene, started while the first is between its lock and its
// scene.toml (held there by the test hook), is refused and changes nothing.
TEST(Generate, ASecondSceneInTheFirstOnesWindowIsRefusedAndWritesNothing) {
  const std::string d = tmpdir("race");
  const std::string hold = tmpdir("race_hold");
  const std::string first = write_scene(d + "_scene1", kSmall);
  std::string other_text = kSmall;
  other_text.replace(other_text.find("n = 200"), 7, "n = 256");
  const std::string second = write_scene(d + "_scene2", other_text);
  Outcome a;
  std::thread t([&] { a = sh("JAMSCALE_TEST_HOLD_PREPARE=" + hold + " " + gen(first, d, "--quiet")); });
  for (int i = 0; i < 3000 && !fs::exists(hold); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(fs::exists(hold)) << "the first generate never reached its window";
  const Outcome b = sh(gen(second, d, "--quiet"));
  const bool scene_written_meanwhile = fs::exists(d + "/scene.toml");
  fs::remove(hold);
  t.join();
  EXPECT_NE(b.status, 0);
  EXPECT_NE(b.out.find("in use by another jamscale process"), std::string::npos) << b.out;
  EXPECT_FALSE(scene_written_meanwhile);
  ASSERT_EQ(a.status, 0) << a.out;
  std::ifstream in(d + "/scene.toml");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), std::string(kSmall));
  const Table t1 = read_table(d + "/table.h5");
  EXPECT_EQ(t1.column("N")[0], 200);
}

TEST(Merge, RefusesADirectoryInUseAndWritesNoTable) {
  const Reference& ref = small_reference();
  const std::string d = tmpdir("merge_locked");
  fs::copy(ref.dir, d, fs::copy_options::recursive);
  fs::remove(d + "/table.csv");
  fs::remove(d + "/table.h5");
  const int fd = ::open((d + "/.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const Outcome m = sh(std::string(JAMSCALE_BINARY) + " merge " + d);
  ::close(fd);
  EXPECT_NE(m.status, 0);
  EXPECT_NE(m.out.find("in use by another jamscale process"), std::string::npos) << m.out;
  EXPECT_FALSE(fs::exists(d + "/table.csv"));
  EXPECT_EQ(sh(std::string(JAMSCALE_BINARY) + " merge " + d).status, 0);
  EXPECT_EQ(data_rows(d + "/table.csv"), data_rows(ref.dir + "/table.csv"));
}

// A kill while table.h5, table.csv or scene.toml is written leaves its
// temporary in DIR itself: the next run removes it (a live process's stays).
TEST(Generate, TemporariesOfTheTableAndSceneAreRemovedOnTheNextRun) {
  const Reference& ref = small_reference();
  const std::string d = tmpdir("tmp_top");
  fs::copy(ref.dir, d, fs::copy_options::recursive);
  const std::string dead = ".tmp.2000000000.1";  // above any pid_max: no such process
  const std::string stale[] = {d + "/table.h5" + dead, d + "/table.csv" + dead, d + "/scene.toml" + dead,
                               d + "/checkpoints/point_0004.h5" + dead};
  const auto two_minutes_ago = fs::file_time_type::clock::now() - std::chrono::minutes(2);
  for (const auto& f : stale) {
    std::ofstream(f) << "half a file";
    fs::last_write_time(f, two_minutes_ago);  // a minute at least: younger ones may be another host's writer's
  }
  const std::string live = d + "/table.csv.tmp." + std::to_string(getpid()) + ".1";
  std::ofstream(live) << "being written";
  fs::last_write_time(live, two_minutes_ago);
  ASSERT_EQ(sh(gen(ref.scene, d, "--quiet")).status, 0);
  for (const auto& f : stale) EXPECT_FALSE(fs::exists(f)) << f;
  EXPECT_TRUE(fs::exists(live));
}

TEST(Fit, ADamagedTableIsRefusedByNameAndFitsNothing) {
  const Reference& ref = small_reference();
  const std::string d = tmpdir("fit_damaged");
  fs::create_directories(d);
  for (const std::string f : {"table.h5", "table.csv"}) {
    std::ifstream in(ref.dir + "/" + f, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    bytes[bytes.size() - 40] ^= 4;  // one bit of a number
    std::ofstream(d + "/" + f, std::ios::binary) << bytes;
    const Outcome o = sh(std::string(JAMSCALE_BINARY) + " fit " + d + "/" + f + " --bootstrap 0");
    EXPECT_EQ(o.status, 2) << o.out;
    EXPECT_NE(o.out.find(d + "/" + f + ": damaged (checksum"), std::string::npos) << o.out;
    EXPECT_EQ(o.out.find("phi_J"), std::string::npos) << o.out;
  }
}

}  // namespace
}  // namespace jamscale
