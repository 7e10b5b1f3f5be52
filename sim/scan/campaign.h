// A campaign: a scan too long for one sitting, kept in a repository. Its
// finished points are packed into a small folder (DEST/points: each point's
// inputs, results and provenance, the time series averaged down to a few
// hundred rows) that is committed; a later `generate --from DEST`, in a fresh
// clone, takes those points as done and runs only the rest. Checkpoints of
// running points can be packed too, so that a long point resumes where it was.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "scene.h"

namespace jamscale {

struct PackSummary {
  std::size_t points = 0, packed = 0, checkpoints = 0;
};

// Copies the finished points of scan DIR into DEST/points (compact, at most
// series_rows rows of series) that DEST lacks or holds in an older state, and,
// with checkpoints, the checkpoints of points not finished into
// DEST/checkpoints (a finished point's stale checkpoint in DEST is removed).
PackSummary pack_points(const std::string& dir, const std::string& dest, const Scene& scene,
                        std::size_t series_rows, bool checkpoints);

struct SeedSummary {
  std::size_t points = 0, checkpoints = 0;
  std::vector<std::string> refused;  // files of DEST not taken, with the reason
};

// Seeds scan DIR (prepared, locked) from DEST, for the points given (a
// shard's): every point file of DEST whose scene and inputs are point k's,
// where DIR has no point k; every checkpoint of DEST for the scene, where DIR
// has neither point nor checkpoint k. A file that cannot be read or copied is
// named in refused, not thrown.
SeedSummary seed_points(const std::string& dir, const std::string& from, const Scene& scene,
                        const std::vector<std::size_t>& points);

}  // namespace jamscale
