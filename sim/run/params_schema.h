// The inputs of a state point (RunParams), described once: for each field its
// name (the point file's /inputs attribute and the JSON key), where a scene
// sets it, its unit, its help text, its kind and its role. Every format is
// made from this list: the scene reader, the command line's options
// (apps/cli_common.h), the Python module's arguments, the point files with
// their identity check, and the JSON outputs. tests/params_schema_test.cc
// walks it through each of them, so a field added here reaches every format
// and a format that drops one fails there.
// Defaults are RunParams{}'s (and LawParams{}'s); ranges are checked by
// check_run_params (params_check.h), which also knows the checks across
// fields. Only what a range check cannot see is here: the names a text field
// accepts and the integers its member can hold.
#pragma once

#include <cstdint>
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
  std::string help;       // one or two sentences: what it is, and the accepted range in words
  Kind kind = Kind::number;
  Role role = Role::physics;
  // What a point file written before the field was recorded stands for; none:
  // every point file has it.
  std::optional<double> before_recorded;

  // Texts: the names accepted, as a message says them ("poly, bi or mono").
  std::string choices;
  // Integers: what the member can hold. A value outside is refused where it
  // is read, before it is narrowed (n = 4294967360 must not run as N = 64).
  std::int64_t lo = 0;
  std::uint64_t hi = 0;

  // The value: numbers and integers as doubles (exact for integers below
  // 2^53: a seed beyond is rounded, in point files as before; the JSON
  // writes the seed itself),
  // texts as their names (dispersion "poly", law "lj", ...).
  double (*number)(const RunParams&) = nullptr;
  void (*set_number)(RunParams&, double) = nullptr;
  std::string (*text)(const RunParams&) = nullptr;
  // Integers exactly (a seed beyond 2^53 too; an unsigned member's bits
  // through the int64, modular).
  std::int64_t (*integer)(const RunParams&) = nullptr;
  void (*set_integer)(RunParams&, std::int64_t) = nullptr;
  // false for a name the field does not know.
  bool (*set_text)(RunParams&, const std::string&) = nullptr;

  // The value as text: %.17g for numbers, the name for texts.
  std::string shown(const RunParams& p) const;
  bool same(const RunParams& a, const RunParams& b) const;
  // "run" and "dt" for "run.dt"; empty where a scene cannot set it.
  std::string scene_table() const;
  std::string scene_name() const;
};

// In the point file's order (the order of its checksum): new fields go last.
const std::vector<ParamField>& param_fields();
const ParamField& param_field(const std::string& name);  // std::out_of_range for an unknown name

}  // namespace jamscale
