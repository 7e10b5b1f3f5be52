#include "grid.h"

#include "blow_up.h"
#include "cadence.h"
#include "params_check.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

namespace jamscale {

namespace fs = std::filesystem;

namespace {

int lock_file(const std::string& path, bool shared, const std::string& what) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw GridError(path + ": cannot create the lock file (" + std::strerror(errno) + ")");
  if (::flock(fd, (shared ? LOCK_SH : LOCK_EX) | LOCK_NB) != 0) {
    char buf[64] = {0};
    const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
    ::close(fd);
    std::string holder = n > 0 ? std::string(buf, n) : "unknown";
    holder.erase(holder.find_last_not_of(" \n") + 1);
    throw GridError(what + " is in use by another jamscale process (pid " + holder +
                    "); wait for it or use another directory");
  }
  if (!shared) {
    const std::string pid = std::to_string(getpid()) + "\n";
    if (::ftruncate(fd, 0) == 0) {
      const ssize_t w = ::pwrite(fd, pid.data(), pid.size(), 0);
      (void)w;
    }
  }
  return fd;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void remove_temporaries_of(const std::string& path) {
  const fs::path p(path);
  const std::string prefix = p.filename().string() + ".tmp.";
  std::error_code ec;
  std::vector<fs::path> stale;
  for (const auto& e : fs::directory_iterator(p.parent_path(), ec))
    if (e.path().filename().string().rfind(prefix, 0) == 0) stale.push_back(e.path());
  for (const auto& f : stale) fs::remove(f, ec);
}

}  // namespace

DirLock::DirLock(const std::string& dir, bool shared, const std::string& shard_tag) {
  fd_ = lock_file(dir + "/.lock", shared, dir);
  if (!shard_tag.empty()) {
    try {
      shard_fd_ = lock_file(dir + "/.lock." + shard_tag, false, dir + " shard " + shard_tag);
    } catch (...) {
      ::close(fd_);
      throw;
    }
  }
}

DirLock::~DirLock() {
  if (shard_fd_ >= 0) ::close(shard_fd_);
  if (fd_ >= 0) ::close(fd_);
}

namespace {

// Test hook (tests/generate_test.cc): with JAMSCALE_TEST_HOLD_PREPARE=FILE,
// prepare_directory creates FILE once it holds the locks and waits until FILE
// is removed, so that a test can run a second process in that window.
void test_hold() {
  const char* f = std::getenv("JAMSCALE_TEST_HOLD_PREPARE");
  if (!f || !*f) return;
  std::ofstream(f) << getpid() << "\n";
  for (int i = 0; i < 6000 && fs::exists(f); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
}

// A blocking exclusive flock, released with the object.
struct PrepareLock {
  int fd;
  explicit PrepareLock(const std::string& path) : fd(::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644)) {
    if (fd < 0) throw GridError(path + ": cannot create the lock file (" + std::strerror(errno) + ")");
    while (::flock(fd, LOCK_EX) != 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);  // never go on without the lock
      throw GridError(path + ": cannot lock (" + std::strerror(err) + "; a file system without flock?)");
    }
  }
  ~PrepareLock() { ::close(fd); }
};

}  // namespace

bool prepare_directory(const std::string& dir, const Scene& scene) {
  std::error_code ec;  // DIR exists: open_scan_directory made it
  fs::create_directories(fs::path(dir) / "points", ec);
  if (!ec) fs::create_directories(fs::path(dir) / "checkpoints", ec);
  if (ec) throw GridError("--out " + dir + ": cannot create the directory (" + ec.message() + ")");
  const PrepareLock prepare(dir + "/.lock.prepare");
  for (const char* sub : {"", "/points", "/checkpoints"}) remove_stale_temporaries(dir + sub);
  test_hold();
  const std::string stored = dir + "/scene.toml";
  if (fs::exists(stored)) {
    const std::string old_text = read_file(stored);
    if (old_text != scene.text) {
      bool same = false;
      try {
        same = simulation_identity(parse_scene_text(old_text, stored)) == simulation_identity(scene);
      } catch (const SceneError&) {
      }
      if (!same)
        throw GridError("--out " + dir + " holds another scene (" + stored + " differs from " + scene.path +
                        " in more than its [analysis]); use a new --out");
      // Only the analysis (or comments) changed: the points stand; keep the new text.
      write_file_atomically(stored, scene.text);
    }
    return true;
  }
  try {
    write_file_atomically(stored, scene.text);
  } catch (const FileWriteError& e) {
    throw GridError("--out " + dir + ": cannot write scene.toml (" + e.what() + ")");
  }
  return false;
}

ScanDirectory open_scan_directory(const std::string& dir, const Scene& scene, bool shared, const std::string& shard_tag) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw GridError("--out " + dir + ": exists and is not a directory");
  fs::create_directories(dir, ec);
  if (ec) throw GridError("--out " + dir + ": cannot create the directory (" + ec.message() + ")");
  ScanDirectory d;
  d.lock = std::make_unique<DirLock>(dir, shared, shard_tag);
  d.existed = prepare_directory(dir, scene);
  return d;
}

std::string point_path(const std::string& dir, std::size_t k) {
  char name[64];
  std::snprintf(name, sizeof name, "/points/point_%04zu.h5", k);
  return dir + name;
}

std::string checkpoint_path(const std::string& dir, std::size_t k) {
  char name[64];
  std::snprintf(name, sizeof name, "/checkpoints/point_%04zu.h5", k);
  return dir + name;
}

double planned_steps(const Scene& scene, std::size_t k) {
  const RunParams p = scene.point(k);
  return std::ceil(p.strain / (p.gdot * p.dt));
}

std::vector<std::size_t> shard_points(const Scene& scene, std::size_t index, std::size_t count, bool cheap_first) {
  std::vector<std::size_t> ks;
  for (std::size_t k = index; k < scene.points(); k += count) ks.push_back(k);
  std::stable_sort(ks.begin(), ks.end(), [&](std::size_t a, std::size_t b) {
    return cheap_first ? planned_steps(scene, a) < planned_steps(scene, b)
                       : planned_steps(scene, a) > planned_steps(scene, b);
  });
  return ks;
}

GridReport run_grid(const Scene& scene, const GridOptions& opt) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const std::string hash = scene_hash(simulation_identity(scene));
  const std::string legacy_hash = scene_hash(legacy_simulation_identity(scene));
  const double checkpoint_seconds = opt.checkpoint_seconds > 0 ? opt.checkpoint_seconds : scene.checkpoint_seconds;
  const std::vector<std::size_t> mine = shard_points(scene, opt.shard_index, opt.shard_count, opt.cheap_first);

  GridReport report;
  report.total = mine.size();
  GridProgress progress;
  progress.total = mine.size();
  for (std::size_t k : mine) progress.steps_total += planned_steps(scene, k);
  progress.steps_left = progress.steps_total;
  std::mutex mu;  // guards report, progress and the first error
  std::exception_ptr first_error;
  std::atomic<bool> stop{false};

  std::map<std::size_t, std::pair<double, double>> running;  // point -> (strain, planned)
  auto publish = [&](const std::string& line) {
    std::ostringstream os;
    for (const auto& [k, st] : running) os << (os.tellp() ? ", " : "") << "point " << k << " at strain " << std::setprecision(3) << st.first << "/" << st.second;
    progress.running = os.str();
    if (!line.empty()) progress.log.push_back(line);
    if (opt.on_progress) opt.on_progress(progress);
    progress.log.clear();
  };

  std::atomic<std::size_t> cursor{0};
  auto next = [&]() -> std::optional<std::size_t> {
    if (opt.next_point) return opt.next_point();
    const std::size_t i = cursor.fetch_add(1);
    if (i >= mine.size()) return std::nullopt;
    return mine[i];
  };

  auto work = [&]() {
    double busy = 0;
    while (!stop) {
      const auto k = next();
      if (!k) break;
      const auto tb = clock::now();
      RunParams p = scene.point(*k);
      p.threads = opt.threads;
      const std::string ppath = point_path(opt.dir, *k);
      const std::string cpath = checkpoint_path(opt.dir, *k);
      // A kill -9 during a write leaves "<file>.tmp.<pid>.<thread>" behind.
      // Point k is this worker's alone (shards split the points), so any
      // temporary of its files is stale.
      remove_temporaries_of(ppath);
      remove_temporaries_of(cpath);
      try {
        const PointIdentity identity{hash, *k, p, legacy_hash};
        if (fs::exists(ppath)) {
          try {
            check_point_identity(ppath, read_point_file(ppath), identity);
            // A run killed between writing the point file and removing its
            // checkpoint leaves the checkpoint behind: it is stale now.
            std::error_code stale;
            fs::remove(cpath, stale);
            std::lock_guard<std::mutex> lock(mu);
            ++report.skipped;
            ++progress.done;
            progress.steps_left -= planned_steps(scene, *k);
            publish("");
            continue;
          } catch (const PointFileError& e) {
            std::lock_guard<std::mutex> lock(mu);
            ++report.corrupt;
            publish(std::string(e.what()) + "; recomputing point " + std::to_string(*k));
            fs::remove(ppath);
          }
        }
        std::unique_ptr<PointRun> run;
        if (fs::exists(cpath)) {
          try {
            const PointCheckpoint c = read_checkpoint(cpath, identity);
            run = PointRun::resume(p, &c);
            std::lock_guard<std::mutex> lock(mu);
            ++report.resumed;
            std::ostringstream os;
            os << "point " << *k << ": resuming from its checkpoint at strain " << run->strain();
            publish(os.str());
          } catch (const ThreadCountMismatch&) {
            throw;  // the user's choice to make: one line, and the checkpoint kept
          } catch (const std::exception& e) {
            std::lock_guard<std::mutex> lock(mu);
            publish(std::string(e.what()) + "; restarting point " + std::to_string(*k) + " from scratch");
            std::error_code ec;
            fs::remove(cpath, ec);
            run.reset();
          }
        }
        if (!run) run = PointRun::start(p);
        const double planned = planned_steps(scene, *k);
        {
          std::lock_guard<std::mutex> lock(mu);
          progress.steps_left -= static_cast<double>(run->steps());
        }
        // Slices of about 1e6 particle-steps keep checkpoint and progress
        // checks off the hot path.
        const long slice = std::max<long>({1L, resolved_sample_every(p.sample_every, p.gdot, p.dt, p.gr_r_max > 0.0),
                                            1'000'000L / p.n});
        auto last_ckpt = clock::now();
        long reported = run->steps();
        while (!run->advance(slice)) {
          if (stop) {  // another point failed: keep this one's progress for the rerun
            try {
              write_checkpoint(cpath, run->checkpoint(), identity);
            } catch (const std::exception&) {
            }
            return;
          }
          {
            std::lock_guard<std::mutex> lock(mu);
            progress.steps_left -= static_cast<double>(run->steps() - reported);
            progress.steps_run += static_cast<double>(run->steps() - reported);
            reported = run->steps();
            running[*k] = {run->strain(), p.strain};
            publish("");
          }
          if (std::chrono::duration<double>(clock::now() - last_ckpt).count() >= checkpoint_seconds) {
            write_checkpoint(cpath, run->checkpoint(), identity);
            last_ckpt = clock::now();
          }
        }
        const RunResult r = run->result();
        Provenance prov = opt.provenance;
        prov["seed"] = std::to_string(p.seed);
        prov["scene"] = scene.name;
        prov["scene_hash"] = hash;
        prov["point"] = std::to_string(*k);
        write_point_file(ppath, p, r, prov);
        std::error_code ec;
        fs::remove(cpath, ec);
        std::lock_guard<std::mutex> lock(mu);
        running.erase(*k);
        ++report.computed;
        ++progress.done;
        progress.steps_left -= planned - static_cast<double>(reported);
        progress.steps_run += static_cast<double>(run->steps() - reported);
        std::ostringstream os;
        os << "point " << *k << " done: phi " << p.phi << " gdot " << p.gdot << "  S " << r.S.value << " +- "
           << r.S.err << "  (" << std::lround(r.wall_seconds) << " s)";
        publish(os.str());
      } catch (const BlowUp& e) {
        std::lock_guard<std::mutex> lock(mu);
        report.failures.push_back("point " + std::to_string(*k) + " (phi " + format_number(p.phi) + ", gdot " +
                                  format_number(p.gdot) + "): " + e.what());
        ++progress.done;
        publish(report.failures.back());
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!first_error) first_error = std::current_exception();
        stop = true;
      }
      busy += std::chrono::duration<double>(clock::now() - tb).count();
    }
    std::lock_guard<std::mutex> lock(mu);
    report.busy_seconds += busy;
  };

  const int jobs = std::max(1, opt.jobs);
  std::vector<std::thread> pool;
  for (int j = 1; j < jobs; ++j) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  report.wall_seconds = std::chrono::duration<double>(clock::now() - t0).count();
  if (first_error) std::rethrow_exception(first_error);
  return report;
}

}  // namespace jamscale
