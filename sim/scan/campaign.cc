#include "campaign.h"

#include <unistd.h>

#include <filesystem>

#include "grid.h"
#include "point_file.h"

namespace jamscale {

namespace fs = std::filesystem;

namespace {

// Adjacent rows averaged in pairs (an odd last row dropped) until at most
// max_rows remain: the series is kept only to be looked at; the results were
// computed from the full one.
void shorten(RunResult& r, std::size_t max_rows) {
  static constexpr double SeriesRow::*kMeans[] = {&SeriesRow::T, &SeriesRow::S, &SeriesRow::P, &SeriesRow::Z,
                                                  &SeriesRow::S_kinetic, &SeriesRow::P_kinetic};
  while (r.series.size() > max_rows && r.series.size() >= 2) {
    std::vector<SeriesRow> half(r.series.size() / 2);
    for (std::size_t i = 0; i < half.size(); ++i) {
      half[i] = r.series[2 * i];
      for (auto f : kMeans) half[i].*f = 0.5 * (r.series[2 * i].*f + r.series[2 * i + 1].*f);
    }
    r.series = std::move(half);
    r.series_block *= 2;
  }
}

fs::file_time_type modified(const std::string& path) {
  std::error_code ec;
  const auto t = fs::last_write_time(path, ec);
  return ec ? fs::file_time_type::min() : t;
}

}  // namespace

PackSummary pack_points(const std::string& dir, const std::string& dest, const Scene& scene,
                        std::size_t series_rows, bool checkpoints) {
  PackSummary s;
  fs::create_directories(fs::path(dest) / "points");
  if (checkpoints) fs::create_directories(fs::path(dest) / "checkpoints");
  for (std::size_t k = 0; k < scene.points(); ++k) {
    const std::string src = point_path(dir, k), dst = point_path(dest, k);
    std::error_code ec;
    if (fs::exists(src)) {
      ++s.points;
      if (fs::exists(dst)) {
        bool ours = true;  // a finished point does not change, if DEST's file is that point's
        try {
          RunParams expected = scene.point(k);
          expected.threads = 0;
          check_point_identity(dst, read_point_file(dst), {"", k, expected});
        } catch (const PointFileError&) {
          ours = false;  // damaged or another point's: packed again from DIR below
        }
        if (ours) {
          fs::remove(checkpoint_path(dest, k), ec);
          continue;
        }
      }
      PointRecord rec = read_point_file(src);
      shorten(rec.result, series_rows);
      rec.provenance["packed"] = "series averaged to " + std::to_string(rec.result.series.size()) +
                                 " rows by jamscale pack (results from the full series)";
      write_point_file(dst, rec.params, rec.result, rec.provenance);
      fs::remove(checkpoint_path(dest, k), ec);
      ++s.packed;
    } else if (checkpoints && fs::exists(checkpoint_path(dir, k))) {
      const std::string c = checkpoint_path(dir, k), cd = checkpoint_path(dest, k);
      // Copied as they are (a checkpoint continues bit for bit); only when newer.
      if (fs::exists(cd) && modified(cd) >= modified(c) && fs::file_size(cd) == fs::file_size(c)) continue;
      const std::string tmp = temporary_name(cd, "pack");
      fs::copy_file(c, tmp, fs::copy_options::overwrite_existing);
      fs::rename(tmp, cd);
      ++s.checkpoints;
    }
  }
  return s;
}

SeedSummary seed_points(const std::string& dir, const std::string& from, const Scene& scene,
                        const std::vector<std::size_t>& points) {
  SeedSummary s;
  const std::string hash = scene_hash(simulation_identity(scene));
  // Copied under a temporary name beside the target, then renamed.
  auto copy_in = [&](const std::string& src, const std::string& dst) {
    const std::string tmp = temporary_name(dst, "seed");
    fs::copy_file(src, tmp, fs::copy_options::overwrite_existing);
    fs::rename(tmp, dst);
  };
  for (std::size_t k : points) {
    const std::string src = point_path(from, k), dst = point_path(dir, k);
    if (fs::exists(dst)) continue;
    RunParams expected = scene.point(k);
    expected.threads = 0;
    const PointIdentity identity{hash, k, expected, scene_hash(legacy_simulation_identity(scene))};
    try {
      if (fs::exists(src)) {
        try {
          const PointRecord rec = read_point_file(src);
          check_point_identity(src, rec, identity);
          copy_in(src, dst);
          std::error_code ec;
          fs::remove(checkpoint_path(dir, k), ec);
          ++s.points;
          continue;
        } catch (const PointFileError& e) {
          s.refused.push_back(e.what());
        }
      }
      const std::string c = checkpoint_path(from, k), cd = checkpoint_path(dir, k);
      if (fs::exists(c) && !fs::exists(cd)) {
        try {
          read_checkpoint(c, identity);  // any thread count: generate's resume checks it
          copy_in(c, cd);
          ++s.checkpoints;
        } catch (const PointFileError& e) {
          s.refused.push_back(e.what());
        }
      }
    } catch (const fs::filesystem_error& e) {
      s.refused.push_back(std::string("point ") + std::to_string(k) + ": " + e.what());
    }
  }
  return s;
}

}  // namespace jamscale
