// A scan of (phi, gdot) points into a directory: every finished point in its
// own file, long points checkpointed, interrupted scans resumed, independent
// points run in parallel. Layout of DIR (docs/data-format.md):
//   DIR/scene.toml             the scene as given (a different scene is refused)
//   DIR/points/point_NNNN.h5   finished points
//   DIR/checkpoints/point_NNNN.h5  running points' last checkpoints
//   DIR/.lock                  held while a generate (or a merge) runs
//   DIR/.lock.prepare          held while a process checks or stores scene.toml
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "point_file.h"
#include "scene.h"

namespace jamscale {

struct GridError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// An exclusive (or, for shards, shared) advisory lock on DIR/.lock.
class DirLock {
 public:
  // Throws GridError naming the holder when another generate holds DIR.
  DirLock(const std::string& dir, bool shared, const std::string& shard_tag = "");
  ~DirLock();
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;

 private:
  int fd_ = -1;
  int shard_fd_ = -1;
};

// Creates DIR and its folders, stores the scene; refuses a DIR that holds
// another scene. Returns true when DIR already held this scene. Runs under an
// exclusive lock of DIR/.lock.prepare that every process takes (shards
// included), and removes the stale temporaries of DIR, DIR/points and
// DIR/checkpoints. Called by open_scan_directory, holding DIR's DirLock.
bool prepare_directory(const std::string& dir, const Scene& scene);

// A generate's way into DIR: creates DIR, locks it (before anything else is
// written into it), then prepare_directory. Throws GridError.
struct ScanDirectory {
  std::unique_ptr<DirLock> lock;
  bool existed = false;
};
ScanDirectory open_scan_directory(const std::string& dir, const Scene& scene, bool shared, const std::string& shard_tag);

std::string point_path(const std::string& dir, std::size_t k);
std::string checkpoint_path(const std::string& dir, std::size_t k);

struct GridProgress {
  std::size_t total = 0;          // points in this process's share
  std::size_t done = 0;           // finished (skipped or computed)
  // Planned steps (strain / (gdot dt)) of the share; what is left of them;
  // how many of them this process has run (for the ETA).
  double steps_total = 0, steps_left = 0, steps_run = 0;
  std::string running;            // "point 3 at strain 1.2/10, ..."
  std::vector<std::string> log;   // lines to print (point finished, resumed, corrupt)
};

struct GridOptions {
  std::string dir;
  int jobs = 1;
  int threads = 1;  // OpenMP threads per point (RunParams::threads)
  std::size_t shard_index = 0, shard_count = 1;
  bool cheap_first = false;  // shortest points first (a usable table early in a long campaign)
  Provenance provenance;
  double checkpoint_seconds = 0;  // <= 0: the scene's
  // Hands out the next point index; empty: an in-process counter. Under MPI
  // the farm supplies one shared across ranks. Must be thread-safe.
  std::function<std::optional<std::size_t>()> next_point;
  // Called (serialised) whenever something changes.
  std::function<void(const GridProgress&)> on_progress;
};

struct GridReport {
  std::size_t total = 0, skipped = 0, computed = 0, resumed = 0, corrupt = 0;
  std::vector<std::string> failures;  // points that blew up, with the reason
  double wall_seconds = 0;
  double busy_seconds = 0;  // summed over workers: utilisation = busy / (wall jobs)
};

// Runs this process's points (the shard, as handed out). Throws WriteError
// when a file cannot be written; finished points stay intact.
GridReport run_grid(const Scene& scene, const GridOptions& opt);

// Points of a shard, most expensive (smallest gdot) first, so that the jobs
// finish together; or, with cheap_first, the cheapest first.
std::vector<std::size_t> shard_points(const Scene& scene, std::size_t index, std::size_t count,
                                      bool cheap_first = false);

// Planned steps of point k (strain / (gdot dt), the cap for target-error runs).
double planned_steps(const Scene& scene, std::size_t k);

}  // namespace jamscale
