// Point files of a scan -> DIR/table.h5 and DIR/table.csv.
#pragma once

#include <string>

#include "point_file.h"
#include "scene.h"
#include "table.h"

namespace jamscale::cli {

struct MergeSummary {
  std::size_t present = 0, total = 0;
  // The points' own wall seconds, summed: each point runs on one core, so
  // this is the CPU time the table cost (an upper bound where cores were
  // shared), over all the sittings a resumed point took.
  double point_seconds = 0;
  std::vector<std::string> problems;  // corrupt or missing point files
};

// Builds the table from every valid point file of DIR (rows sorted by phi,
// then gdot), with the scene's metadata, and writes both formats atomically.
MergeSummary merge_directory(const std::string& dir, const Scene& scene, const Provenance& prov);

}  // namespace jamscale::cli
