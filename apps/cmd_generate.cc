// jamscale generate SCENE --out DIR: every (phi, gdot) point of a scene, in
// parallel, resumable, across MPI ranks; then the merged table.
// jamscale merge DIR: the table from whatever points DIR holds.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <iostream>
#include <memory>
#include <thread>

#include "campaign.h"
#include "cli_common.h"
#include "commands.h"
#include "grid.h"
#include "merge.h"
#include "mpi_farm.h"
#include "run.h"

namespace jamscale::cli {

namespace {

MpiFarm* g_farm = nullptr;

struct GenerateOptions {
  std::string scene;
  std::string out;
  int jobs = 0;
  int threads = 1;
  bool resume = false;
  std::string shard;
  bool dry_run = false;
  double checkpoint_every = 0;
  bool quiet = false;
  std::string from;
  bool cheap_first = false;
};

Provenance provenance_map() {
  Provenance p;
  const nlohmann::json j = provenance();
  for (const auto& [k, v] : j.items()) p[k] = v.get<std::string>();
  return p;
}

Scene load(const std::string& path) {
  try {
    return load_scene(path);
  } catch (const SceneError& e) {
    throw InvalidValue(e.what());
  }
}

std::string duration(double s) {
  char buf[64];
  if (s < 120)
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 7200)
    std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
  else if (s < 172800)
    std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  else
    std::snprintf(buf, sizeof buf, "%.1f days", s / 86400);
  return buf;
}

void dry_run(const Scene& scene, const std::vector<std::size_t>& mine, int jobs) {
  // The simulator's measured speed on this scene's system, at its middle point.
  const RunParams mid = scene.point(mine[mine.size() / 2]);
  const long timed = std::clamp<long>(3'000'000 / mid.n, 200, 20000);
  // A few hundred steps first: the soft start's relaxation is not the steady state.
  const Throughput t = measure_throughput(mid, 500 * mid.gdot * mid.dt, timed);
  std::printf("jamscale generate --dry-run: scene %s, %zu points, measured %.1f ns/particle-step (D=%d N=%d)\n",
              scene.name.c_str(), mine.size(), t.ns_per_particle_step, mid.dim, mid.n);
  std::printf("  %6s %10s %10s %14s %12s\n", "point", "phi", "gdot", "steps", "wall");
  double total = 0, longest = 0;
  for (std::size_t k : mine) {
    const RunParams p = scene.point(k);
    const double steps = planned_steps(scene, k);
    const double wall = steps * p.n * t.ns_per_particle_step * 1e-9;
    total += wall;
    longest = std::max(longest, wall);
    std::printf("  %6zu %10.6g %10.3g %14.4g %12s\n", k, p.phi, p.gdot, steps, duration(wall).c_str());
  }
  const double span = std::max(longest, total / std::max(1, jobs));
  std::printf("  total %s of CPU; about %s of wall time on %d job%s%s\n", duration(total).c_str(),
              duration(span).c_str(), jobs, jobs == 1 ? "" : "s",
              scene.base.target_error > 0 ? " (upper bound: runs stop at their target error)" : "");
}

// Progress: one line on a terminal, log lines otherwise.
class Display {
 public:
  // Under MPI (rank >= 0) every rank writes log lines only.
  explicit Display(bool quiet, int rank) : quiet_(quiet), rank_(rank), tty_(rank < 0 && isatty(fileno(stdout))) {}
  void operator()(const GridProgress& g) {
    using clock = std::chrono::steady_clock;
    const auto now = clock::now();
    for (const auto& line : g.log) {
      if (shown_) std::printf("\r%*s\r", 100, "");
      shown_ = false;
      if (!quiet_) std::printf("%s%s\n", prefix().c_str(), line.c_str());
    }
    if (quiet_ || !tty_) return std::fflush(stdout), void();
    if (std::chrono::duration<double>(now - last_).count() < 0.25 && g.log.empty()) return;
    last_ = now;
    const double sec = std::chrono::duration<double>(now - t0_).count();
    const double frac = g.steps_total > 0 ? 1.0 - g.steps_left / g.steps_total : 0.0;
    const std::string eta = g.steps_run > 0 ? duration(sec * std::max(0.0, g.steps_left) / g.steps_run) : "?";
    std::printf("\rpoints %zu/%zu  %s  work %.0f%%  ETA %s      ", g.done, g.total, g.running.c_str(), 100 * frac,
                eta.c_str());
    std::fflush(stdout);
    shown_ = true;
  }
  void finish() {
    if (shown_) std::printf("\r%*s\r", 100, "");
    shown_ = false;
  }

 private:
  std::string prefix() const { return rank_ >= 0 ? "[rank " + std::to_string(rank_) + "] " : ""; }
  bool quiet_;
  int rank_;
  bool tty_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now(), last_{};
};

void parse_shard(const std::string& s, std::size_t& index, std::size_t& count) {
  const auto slash = s.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("");
    const long i = std::stol(s.substr(0, slash)), n = std::stol(s.substr(slash + 1));
    if (n < 1 || i < 0 || i >= n) throw std::invalid_argument("");
    index = static_cast<std::size_t>(i);
    count = static_cast<std::size_t>(n);
  } catch (...) {
    reject("--shard", s, "I/N with 0 <= I < N (e.g. 0/4 for the first of 4 array tasks)");
  }
}

void generate(const GenerateOptions& o) {
  MpiFarm& farm = *g_farm;
  const Scene scene = load(o.scene);
  std::size_t shard_index = 0, shard_count = 1;
  if (!o.shard.empty()) parse_shard(o.shard, shard_index, shard_count);
  if (o.shard.size() && farm.active()) reject("--shard", o.shard, "not under mpirun (the ranks share the scan)");
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (o.jobs < 0 || o.jobs > 4096) reject("--jobs", std::to_string(o.jobs), "1 to 4096 (0: all cores)");
  const int jobs = o.jobs > 0 ? o.jobs : (farm.active() ? 1 : hw);
  if (o.threads < 1 || o.threads > 256) reject("--threads", std::to_string(o.threads), "1 to 256");
  if (o.checkpoint_every < 0) reject("--checkpoint-every", str(o.checkpoint_every), "> 0 seconds");
  const auto mine = shard_points(scene, shard_index, shard_count, o.cheap_first);
  if (mine.empty()) reject("--shard", o.shard, "a shard with at least one of the " + std::to_string(scene.points()) + " points");
  if (o.dry_run) {
    if (farm.rank() == 0) dry_run(scene, mine, jobs * farm.size());
    return;
  }

  // Rank 0 prepares and locks DIR; every rank hears whether that worked.
  std::unique_ptr<DirLock> lock;
  std::string verdict;
  bool existed = false;
  if (farm.rank() == 0) {
    try {
      const std::string tag = shard_count > 1 ? std::to_string(shard_index) + "of" + std::to_string(shard_count) : "";
      ScanDirectory d = open_scan_directory(o.out, scene, shard_count > 1, tag);  // the lock first
      lock = std::move(d.lock);
      existed = d.existed;
    } catch (const GridError& e) {
      verdict = e.what();
    }
  }
  if (farm.rank() == 0 && verdict.empty() && !o.from.empty()) {
    if (!std::filesystem::is_directory(o.from + "/points"))
      verdict = "--from " + o.from + ": no points/ folder there (a folder written by jamscale pack)";
    else {
      const SeedSummary seeded = seed_points(o.out, o.from, scene, mine);
      for (const auto& r : seeded.refused) std::printf("  not taken from %s: %s\n", o.from.c_str(), r.c_str());
      if (!o.quiet)
        std::printf("jamscale generate: %zu finished point%s and %zu checkpoint%s taken from %s\n", seeded.points,
                    seeded.points == 1 ? "" : "s", seeded.checkpoints, seeded.checkpoints == 1 ? "" : "s",
                    o.from.c_str());
    }
  }
  verdict = farm.broadcast(verdict);
  if (!verdict.empty()) {
    if (farm.rank() == 0) throw InvalidValue(verdict);
    return;
  }
  Display display(o.quiet, farm.active() ? farm.rank() : -1);
  if (farm.rank() == 0 && !o.quiet)
    std::printf("jamscale generate: scene %s, %zu points%s into %s (%s), %d job%s%s\n", scene.name.c_str(),
                mine.size(), shard_count > 1 ? (" (shard " + o.shard + ")").c_str() : "", o.out.c_str(),
                existed ? "resuming" : "new", jobs, jobs == 1 ? "" : "s",
                farm.active() ? (" on each of " + std::to_string(farm.size()) + " ranks").c_str() : "");

  GridOptions g;
  g.dir = o.out;
  g.jobs = jobs;
  g.threads = o.threads;
  g.shard_index = shard_index;
  g.shard_count = shard_count;
  g.cheap_first = o.cheap_first;
  g.provenance = provenance_map();
  g.checkpoint_seconds = o.checkpoint_every;
  if (farm.active()) {
    g.next_point = [&farm, &mine]() -> std::optional<std::size_t> {
      const std::size_t i = farm.next();
      if (i >= mine.size()) return std::nullopt;
      return mine[i];
    };
  }
  g.on_progress = [&display](const GridProgress& p) { display(p); };
  GridReport report;
  try {
    report = run_grid(scene, g);
  } catch (const std::exception& e) {
    display.finish();
    if (farm.active()) {
      std::fprintf(stderr, "jamscale: error: [rank %d] %s\n", farm.rank(), e.what());
      farm.abort(4);
    }
    throw InvalidValue(std::string(e.what()) + " (finished points are intact; fix and rerun to resume)");
  }
  display.finish();
  farm.barrier();
  if (farm.rank() != 0) return;

  const double util = report.wall_seconds > 0 ? report.busy_seconds / (report.wall_seconds * jobs) : 0.0;
  const MergeSummary m = merge_directory(o.out, scene, g.provenance);
  if (!o.quiet) {
    std::printf("  %zu computed (%zu resumed from checkpoints), %zu already done, %zu corrupt files recomputed; "
                "%.1f s, utilisation %.0f%% of %d jobs%s\n",
                report.computed, report.resumed, report.skipped, report.corrupt, report.wall_seconds, 100 * util,
                jobs, farm.active() ? " (rank 0)" : "");
    std::printf("  table: %s/table.h5 and %s/table.csv, %zu of %zu points\n", o.out.c_str(), o.out.c_str(),
                m.present, m.total);
  }
  for (const auto& f : report.failures) std::fprintf(stderr, "jamscale: point failed: %s\n", f.c_str());
  if (!report.failures.empty())
    throw InvalidValue(std::to_string(report.failures.size()) + " point(s) failed (see above); the table holds the others");
  if (shard_count == 1 && m.present < m.total)
    throw InvalidValue("table incomplete: " + std::to_string(m.total - m.present) + " point(s) missing");
}

struct PackOptions {
  std::string dir, dest;
  int rows = 256;
  bool checkpoints = false;
};

void pack(const PackOptions& o) {
  const Scene scene = load(o.dir + "/scene.toml");
  if (o.rows < 16 || o.rows > 65536) reject("--rows", std::to_string(o.rows), "16 to 65536");
  if (std::filesystem::exists(o.dest + "/scene.toml")) {
    const Scene there = load(o.dest + "/scene.toml");
    if (simulation_identity(there) != simulation_identity(scene))
      reject("DEST", o.dest, "a folder packed from the same scene (its scene.toml differs in more than [analysis])");
  }
  std::filesystem::create_directories(o.dest);
  for (const char* sub : {"", "/points", "/checkpoints"}) remove_stale_temporaries(o.dest + sub);  // an earlier pack killed
  write_file_atomically(o.dest + "/scene.toml", scene.text);
  const PackSummary s = pack_points(o.dir, o.dest, scene, static_cast<std::size_t>(o.rows), o.checkpoints);
  const MergeSummary m = merge_directory(o.dest, scene, provenance_map());
  std::printf("jamscale pack: %zu new of %zu finished points packed into %s/points, %zu checkpoint%s; "
              "table of %zu of %zu points, %.4g CPU hours in them\n",
              s.packed, s.points, o.dest.c_str(), s.checkpoints, s.checkpoints == 1 ? "" : "s", m.present, m.total,
              m.point_seconds / 3600);
}

void merge(const std::string& dir) {
  const std::string scene_file = dir + "/scene.toml";
  const Scene scene = load(scene_file);
  // Not while a generate writes DIR: its table would be partial, or overwrite the generate's.
  std::unique_ptr<DirLock> lock;
  try {
    lock = std::make_unique<DirLock>(dir, false);
  } catch (const GridError& e) {
    throw InvalidValue(e.what());
  }
  remove_stale_temporaries(dir);
  const MergeSummary m = merge_directory(dir, scene, provenance_map());
  std::printf("jamscale merge: %s/table.h5 and %s/table.csv, %zu of %zu points, %.4g CPU hours in them\n",
              dir.c_str(), dir.c_str(), m.present, m.total, m.point_seconds / 3600);
  for (const auto& p : m.problems) std::printf("  %s\n", p.c_str());
  if (m.present < m.total)
    throw InvalidValue("table incomplete: " + std::to_string(m.total - m.present) + " of " + std::to_string(m.total) +
                       " points missing or refused (named above)");
}

}  // namespace

void set_farm(MpiFarm* farm) { g_farm = farm; }
int farm_rank() { return g_farm->rank(); }

void print_cost_estimate(const Scene& scene, int jobs) {
  std::vector<std::size_t> all(scene.points());
  for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
  dry_run(scene, all, jobs);
}

void generate_scan(const std::string& scene, const std::string& out, int jobs, bool quiet) {
  GenerateOptions o;
  o.scene = scene;
  o.out = out;
  o.jobs = jobs;
  o.quiet = quiet;
  generate(o);
}

void add_generate(CLI::App& root) {
  auto o = std::make_shared<GenerateOptions>();
  CLI::App* sub = root.add_subcommand(
      "generate",
      "Run every (phi, gdot) point of a scene (TOML, see data/scenes/ and docs/data-format.md) into DIR:\n"
      "one HDF5 file per point, checkpoints of long points, then DIR/table.h5 and DIR/table.csv.\n"
      "Rerunning on the same DIR resumes. Under mpirun the ranks share the points dynamically.");
  sub->add_option("scene", o->scene, "Scene file (TOML)")->required();
  sub->add_option("--out", o->out, "Output directory")->required();
  sub->add_option("--jobs", o->jobs, "Points run at once (default: all cores; 1 per rank under mpirun)");
  sub->add_option("--threads", o->threads,
                  "Threads per point (pair loop and update; for large N, with --jobs x --threads <= cores)")
      ->capture_default_str();
  sub->add_flag("--resume", o->resume, "Resume an interrupted scan (also the default when DIR holds the same scene)");
  sub->add_option("--shard", o->shard, "Run only points k with k mod N = I (I/N, for job arrays; then jamscale merge)");
  sub->add_flag("--dry-run", o->dry_run, "Print each point's steps and estimated wall time, run nothing");
  sub->add_option("--checkpoint-every", o->checkpoint_every,
                  "Seconds between checkpoints of a running point (default: the scene's run.checkpoint_seconds, 300)");
  sub->add_flag("--quiet", o->quiet, "No progress or log lines");
  sub->add_option("--from", o->from,
                  "Take the finished points (and checkpoints) of this packed folder (jamscale pack) as done: "
                  "a campaign resumed in a fresh clone");
  sub->add_flag("--cheap-first", o->cheap_first,
                "Run the shortest points first (a usable table early; default: the longest first, so that the "
                "jobs end together)");
  sub->callback([o] { generate(*o); });

  auto dir = std::make_shared<std::string>();
  CLI::App* m = root.add_subcommand("merge", "Merge the point files of DIR (from generate, e.g. its shards) into DIR/table.h5 and DIR/table.csv.");
  m->add_option("dir", *dir, "Directory written by jamscale generate")->required();
  m->callback([dir] { merge(*dir); });

  auto po = std::make_shared<PackOptions>();
  CLI::App* p = root.add_subcommand(
      "pack",
      "Pack the finished points of scan DIR into DEST (a folder to commit): DEST/points holds each point's inputs,\n"
      "results and provenance with its time series averaged down to --rows rows, plus DEST/scene.toml and the\n"
      "table (DEST/table.h5, DEST/table.csv). `generate SCENE --out DIR2 --from DEST` then resumes the campaign.");
  p->add_option("dir", po->dir, "Scan directory written by jamscale generate")->required();
  p->add_option("dest", po->dest, "Folder to pack into (created; points already there are kept)")->required();
  p->add_option("--rows", po->rows, "Rows of time series kept per point (means of adjacent rows)")->capture_default_str();
  p->add_flag("--checkpoints", po->checkpoints,
              "Also copy the checkpoints of running points (a long point then resumes where it was)");
  p->callback([po] { pack(*po); });
}

}  // namespace jamscale::cli
