// A scene: everything about a scan of (phi, gdot) points, read from TOML.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "run.h"

namespace jamscale {

// A scene file that cannot be used: one line naming the file, the key, the
// value and the accepted range.
struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Scene {
  std::string name;
  std::string description;
  std::string path;
  std::string text;             // the file as read, kept with every output
  RunParams base;               // phi and gdot are set per point
  bool dt_given = false;
  std::vector<double> phi;
  std::vector<double> gdot;
  std::vector<std::string> observables{"T", "S", "P", "omega", "Z"};
  double checkpoint_seconds = 300.0;
  // [analysis]: the paper's analyses beyond the collapse (fit/analysis.h),
  // the reference phi_J they use (NAN: the pipeline's fitted one) and the
  // zero-shear cut x_max of the scaling variable.
  std::vector<std::string> analyses;
  double analysis_phi_J = NAN;
  double analysis_x_max = 3.0;

  std::size_t points() const { return phi.size() * gdot.size(); }
  // Point k: phi[k / gdot.size()], gdot[k % gdot.size()], seed base.seed + k.
  RunParams point(std::size_t k) const;
};

// The analysis names a scene may list (fit/analysis.h's analysis_kinds()).
const std::vector<std::string>& scene_analysis_kinds();

// A collection: several scenes run one after the other and analysed
// together (e.g. Figs. yg, ygd: one scene per Delta). TOML with [scene]
// name and description and [collection] scenes (paths relative to the file)
// and analysis (delta_scan).
struct Collection {
  std::string name, description, path, text;
  std::vector<std::string> scenes;  // resolved paths
  std::string analysis = "delta_scan";
};
// nullopt when the file is no collection (has no [collection] table);
// SceneError for a bad one (each listed scene is loaded and checked).
std::optional<Collection> load_collection(const std::string& path);

// Parses and validates (every point's parameters, with the key named).
Scene parse_scene_text(const std::string& text, const std::string& path);
Scene load_scene(const std::string& path);

// The scene as TOML (toml++'s writer), with a header comment: what a scaled
// scene (pipeline --budget) is stored as.
std::string scene_to_toml(const Scene& s, const std::string& comment);

// FNV-1a hash of the scene text, hex: identifies a scene across runs.
std::string scene_hash(const std::string& text);

// What decides the points' results: the scene less its [analysis] table,
// its comments and run.checkpoint_seconds, as canonical TOML. Two scenes with
// the same identity share a scan directory and its checkpoints (so analyses
// can be added to a finished scan, and the checkpoint interval changed).
std::string simulation_identity(const Scene& s);
// The identity as checkpoints written before their point and inputs were
// recorded hashed it (checkpoint_seconds included): such checkpoints are
// recognised by this alone.
std::string legacy_simulation_identity(const Scene& s);

}  // namespace jamscale
