// One state point on disk (HDF5): a finished point with its inputs, results,
// time series and provenance; or a checkpoint of a running one. Files are
// written under a temporary name and renamed, carry a checksum over their
// numbers, and are validated completely when read.
#pragma once

#include <map>
#include <stdexcept>
#include <string>

#include "atomic_file.h"
#include "run.h"

namespace jamscale {

// A file that is missing, truncated or corrupt (the message names it).
struct PointFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// A file that could not be written (disk full, unwritable directory).
using WriteError = FileWriteError;

using Provenance = std::map<std::string, std::string>;

struct PointRecord {
  RunParams params;
  RunResult result;  // series included
  Provenance provenance;
};

void write_point_file(const std::string& path, const RunParams& p, const RunResult& r, const Provenance& prov);
PointRecord read_point_file(const std::string& path);

// Checkpoints are tied to the scene (its hash) and the point's parameters.
void write_checkpoint(const std::string& path, const PointCheckpoint& c, const std::string& scene_hash);
PointCheckpoint read_checkpoint(const std::string& path, const std::string& scene_hash);

}  // namespace jamscale
