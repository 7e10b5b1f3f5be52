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

// A checkpoint run with another thread count than the resume asks for: the
// thread count changes the trajectory (to round-off), so the two are not mixed.
struct ThreadCountMismatch : PointFileError {
  using PointFileError::PointFileError;
};

// Which point of which scene a file stands for: a file whose identity is not
// the point's is never used (docs/data-format.md, "Identity").
struct PointIdentity {
  std::string scene_hash;  // recorded; checked only for checkpoints without inputs (below)
  std::size_t index = 0;
  RunParams params;        // the point's inputs, threads included
  std::string legacy_scene_hash = "";  // legacy_simulation_identity's hash, for those checkpoints
};

// Empty where the recorded inputs FILE are EXPECTED's (every physics input and
// the g(r) settings where FILE records them, NaN gr_r_max where not; threads
// apart), else the first difference, e.g. "phi 0.84, not 0.845".
std::string inputs_mismatch(const RunParams& file, const RunParams& expected);

// Point files record their inputs (threads and g(r) settings included) and,
// in the provenance, "scene_hash" and "point" (the index).
void write_point_file(const std::string& path, const RunParams& p, const RunResult& r, const Provenance& prov);
PointRecord read_point_file(const std::string& path);
// PointFileError unless REC is point ID.index with its inputs (the index
// where the file records it: files before did not).
void check_point_identity(const std::string& path, const PointRecord& rec, const PointIdentity& id);

// Checkpoints record the identity and are refused (PointFileError naming the
// difference) unless it is the expected one; ThreadCountMismatch where only
// the thread count differs (not checked where the expected params.threads is
// 0: any). Checkpoints written before identities were recorded are checked
// by scene hash alone (scene_hash or legacy_scene_hash).
void write_checkpoint(const std::string& path, const PointCheckpoint& c, const PointIdentity& id);
PointCheckpoint read_checkpoint(const std::string& path, const PointIdentity& expected);

}  // namespace jamscale
