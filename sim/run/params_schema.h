// The inputs of a state point (RunParams), described once: for each field its
// name (the point file's /inputs attribute and the JSON key), where a scene
// sets it, its unit, its kind and its role. The point files, their identity
// check and the JSON outputs are written from this list, and
// tests/params_schema_test.cc holds every other format (scenes, the command
// line) to it, field by field: a field added here and forgotten there fails.
// Defaults are RunParams{}'s; ranges are checked by check_run_params
// (params_check.h), which also knows the checks across fields.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "run.h"

namespace jamscale {

struct ParamField {
  enum class Kind { number, integer, text };
  // physics: decides the results (compared by inputs_mismatch); how: the
  // thread count (same physics to round-off); structure: the g(r) settings,
  // compared where g(r) is taken.
  enum class Role { physics, how, structure };

  std::string name;       // e.g. "gr_r_max"
  std::string scene_key;  // e.g. "structure.r_max"; "grid.phi" for the grid; "" where a scene cannot set it
  std::string unit;       // e.g. "sigma_0"; "" for pure numbers and names
  Kind kind = Kind::number;
  Role role = Role::physics;
  // What a point file written before the field was recorded stands for; none:
  // every point file has it.
  std::optional<double> before_recorded;

  // The value: numbers and integers as doubles (exact for integers below
  // 2^53: a seed beyond is rounded, in point files as before; the JSON
  // writes the seed itself),
  // texts as their names (dispersion "poly", law "lj", ...).
  double (*number)(const RunParams&) = nullptr;
  void (*set_number)(RunParams&, double) = nullptr;
  std::string (*text)(const RunParams&) = nullptr;
  // false for a name the field does not know.
  bool (*set_text)(RunParams&, const std::string&) = nullptr;

  // The value as text: %.17g for numbers, the name for texts.
  std::string shown(const RunParams& p) const;
  bool same(const RunParams& a, const RunParams& b) const;
};

// In the point file's order (the order of its checksum): new fields go last.
const std::vector<ParamField>& param_fields();
const ParamField& param_field(const std::string& name);  // std::out_of_range for an unknown name

}  // namespace jamscale
